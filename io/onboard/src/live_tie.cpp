// The bench calibration's level re-estimated onboard from the mission's dock ties (live_tie.hpp).
#include "auvgrav/io/onboard/live_tie.hpp"

#include "auvgrav/models/conventions.hpp"
#include "auvgrav/models/time.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace auvgrav::io {
namespace {

constexpr std::size_t kB0 = static_cast<std::size_t>(drift::Parameter::kB0);
constexpr std::size_t kB1 = static_cast<std::size_t>(drift::Parameter::kB1);

std::int64_t ns_from_s(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

std::string fmt(const char* f, double a, double b) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}

}  // namespace

LiveTieCalibration::LiveTieCalibration(const drift::CalibrationModel& bench, std::vector<GravityTie> ties,
                                       const ProcessConfig& config, double b1_change_mps2_per_day)
    : provisional_(drift::CalibrationModel::none()),
      current_(drift::CalibrationModel::none()),
      b1_change_(b1_change_mps2_per_day),
      config_(config) {
  if (bench.is_none())
    throw std::invalid_argument("--ties: the tie re-estimates the b0 of a calibration; give one (--calibration or "
                                "calibration.prior_file)");
  if (!(std::isfinite(b1_change_) && b1_change_ >= 0))
    throw std::invalid_argument("--tie-b1-change-mgal-per-day: must be finite and >= 0");
  // The drift rate and the level may change between the bench and the mission (assumption, live_tie.hpp).
  provisional_ = drift::carried_from_bench(bench, kMps2PerMgal * kDefaultB0ChangeMgal, b1_change_,
                                           "; applied onboard extrapolated from the bench (provisional until a mission tie)");
  current_ = provisional_;
  std::sort(ties.begin(), ties.end(),
            [](const GravityTie& a, const GravityTie& b) { return a.t_start_ns < b.t_start_ns; });
  const double floor = config.engine.sensor_white_mps2_per_rthz / std::sqrt(2.0 * config.calibration.average_s);
  noise_floor_mps2_ = floor;
  // Static rests on the fly: with the same keys as post-processing (live_tie.hpp).
  if (config.calibration.fit == CalibrationPlan::Fit::kStatic || config.calibration.fit == CalibrationPlan::Fit::kTiesStatic) {
    rest_detector_ = std::make_unique<engine::StaticDetector>(config.calibration.static_periods.detector);
    rest_lp_ = std::make_unique<EpochLowPass>(config.engine.filter_kind, config.engine.filter_length_s,
                                              config.calibration.average_s);
  }
  for (const auto& t : ties) {
    LiveTieUse u;
    u.tie = t;
    uses_.push_back(u);
    // One collector per tie (the post-processing collector, ties taken one at a time): each closes on its own.
    collectors_.push_back(std::make_unique<TieObservationCollector>(std::vector<GravityTie>{t}, config.calibration,
                                                                   config.engine.filter_kind,
                                                                   config.engine.filter_length_s));
    collectors_.back()->set_noise_floor(floor);
  }
}

LiveTieCalibration::~LiveTieCalibration() = default;

std::optional<std::size_t> LiveTieCalibration::on_epoch(const engine::EpochTerms& e) {
  std::optional<std::size_t> changed;
  if (rest_detector_) {
    rest_detector_->on_epoch(e);
    if (!e.iir_model_warming_up())  // not calibration data (mission_processing.cpp, the collectors)
      rest_lp_->push(e.t_ns, e.gravity_at_sensor_mps2() + e.free_water_mps2 - e.gamma_surface_mps2, e.temp_degC,
                     e.dtemp_dt_Kps, [this](std::int64_t t, double u, double temp, double dtemp) {
                       rest_filtered(t, u, temp, dtemp);
                     });
    const auto& det = rest_detector_->detected();
    while (rests_seen_ < det.size()) close_rest(det[rests_seen_++], e.t_ns);
    // Bins older than the detector's open candidate (less one filter length) can belong to no later rest.
    const std::int64_t open = rest_detector_->open_since_ns();
    const std::int64_t keep_from = open == INT64_MAX ? INT64_MAX : open - ns_from_s(config_.engine.filter_length_s);
    while (!rest_recent_.empty() && rest_recent_.front().last_ns < keep_from) rest_recent_.pop_front();
  }
  for (std::size_t i = 0; i < uses_.size(); ++i) {
    if (uses_[i].closed) continue;
    if (e.t_ns > uses_[i].tie.t_end_ns) {
      uses_[i].applied_from_t_ns = e.t_ns;
      close(i);
      if (uses_[i].used) changed = i;
      continue;
    }
    collectors_[i]->on_epoch(e);
  }
  return changed;
}

void LiveTieCalibration::rest_filtered(std::int64_t t_ns, double u, double temp, double dtemp) {
  if (!(std::isfinite(u) && std::isfinite(temp) && std::isfinite(dtemp))) return;
  const std::int64_t bin_ns = ns_from_s(config_.calibration.average_s);
  std::int64_t start = (t_ns / bin_ns) * bin_ns;
  if (t_ns < 0 && start != t_ns) start -= bin_ns;
  if (rest_bin_.n > 0 && rest_bin_.start_ns != start) {
    if (rest_bin_.n >= 2) {
      const double n = static_cast<double>(rest_bin_.n);
      rest_recent_.push_back({rest_bin_.start_ns + ns_from_s(rest_bin_.sum_t / n), rest_bin_.first_ns, rest_bin_.last_ns,
                              rest_bin_.sum_u / n, rest_bin_.sum_temp / n, rest_bin_.sum_dtemp / n});
    }
    rest_bin_ = RestBin{};
  }
  if (rest_bin_.n == 0) {
    rest_bin_.start_ns = start;
    rest_bin_.first_ns = t_ns;
  }
  rest_bin_.last_ns = t_ns;
  rest_bin_.sum_u += u;
  rest_bin_.sum_t += seconds_from_ns(t_ns - rest_bin_.start_ns);
  rest_bin_.sum_temp += temp;
  rest_bin_.sum_dtemp += dtemp;
  ++rest_bin_.n;
}

void LiveTieCalibration::visit_stats(const RestVisit& v, double& r_mean, double& r_var,
                                     Eigen::Matrix<double, drift::kNumParameters, 1>& g_mean) const {
  const double n = static_cast<double>(v.bins.size());
  double sum = 0, sum2 = 0;
  g_mean.setZero();
  for (const auto& b : v.bins) {
    const double r = b.u - current_.error_mps2(b.t_ns, b.temp, b.dtemp);
    sum += r;
    sum2 += r * r;
    g_mean += current_.gradient(b.t_ns, b.temp, b.dtemp);
  }
  r_mean = sum / n;
  g_mean /= n;
  const double s2 = std::max(0.0, (sum2 - n * r_mean * r_mean) / (n - 1.0));
  const double span_s = seconds_from_ns(v.bins.back().t_ns - v.bins.front().t_ns);
  const double n_eff = std::clamp(span_s / config_.engine.filter_length_s + 1.0, 1.0, n);
  r_var = std::max(s2, noise_floor_mps2_ * noise_floor_mps2_) / n_eff;
}

void LiveTieCalibration::close_rest(const engine::StaticPeriod& p, std::int64_t t_epoch_ns) {
  LiveRestUse r;
  r.period = p;
  const std::int64_t margin = ns_from_s(config_.calibration.static_periods.margin_s);
  const std::int64_t half = ns_from_s(0.5 * config_.engine.filter_length_s);
  RestVisit v;
  v.lat_deg = p.stats.lat_deg;
  v.lon_deg = p.stats.lon_deg;
  v.depth_m = p.stats.depth_m;
  for (const auto& b : rest_recent_)
    if (b.first_ns - half >= p.start_ns + margin && b.last_ns + half <= p.end_ns - margin) v.bins.push_back(b);
  r.bins = static_cast<int>(v.bins.size());
  const auto when = models::format_iso8601_utc_ns(p.start_ns) + " .. " + models::format_iso8601_utc_ns(p.end_ns);
  if (v.bins.size() < 3) {
    r.note = "not used: fewer than 3 bins inside [start + margin, end - margin] less half a filter length";
    rests_.push_back(r);
    return;
  }
  const auto& dc = config_.calibration.static_periods.detector;
  int site = -1;
  for (std::size_t i = 0; i < visits_.size() && site < 0; ++i)
    if (engine::horizontal_distance_m(visits_[i].lat_deg, visits_[i].lon_deg, v.lat_deg, v.lon_deg) <= dc.site_radius_m &&
        std::abs(visits_[i].depth_m - v.depth_m) <= dc.site_depth_tolerance_m)
      site = static_cast<int>(i);
  if (site < 0) {
    v.site = static_cast<int>(visits_.size());
    r.site = v.site;
    r.note = "first visit of site " + std::to_string(v.site + 1) + fmt(" (%.0f m deep, %.0f bins): kept for a revisit", v.depth_m,
                                                                      static_cast<double>(v.bins.size()));
    visits_.push_back(std::move(v));
    rests_.push_back(r);
    return;
  }
  r.site = site;
  v.site = site;
  const RestVisit& ref = visits_[static_cast<std::size_t>(site)];
  double r1 = 0, var1 = 0, r2 = 0, var2 = 0;
  Eigen::Matrix<double, drift::kNumParameters, 1> g1, g2;
  visit_stats(ref, r1, var1, g1);
  visit_stats(v, r2, var2, g2);
  const Eigen::Matrix<double, drift::kNumParameters, 1> h = g2 - g1;  // b0 cancels
  const double dist = engine::horizontal_distance_m(ref.lat_deg, ref.lon_deg, v.lat_deg, v.lon_deg);
  const double R = var1 + var2 + std::pow(kRestSiteGradientMps2PerM * dist, 2);
  drift::CalibrationModel::Contents c = current_.contents();
  const double S = h.dot(c.covariance * h) + R;
  const double y = r2 - r1;
  r.innovation_mps2 = y;
  r.innovation_sigma_mps2 = std::sqrt(S);
  r.b1_before_mps2_per_day = c.parameters[kB1].value;
  r.b1_before_sigma = std::sqrt(c.covariance(kB1, kB1));
  if (!(std::abs(y) <= 5.0 * std::sqrt(S))) {
    r.note = "revisit of site " + std::to_string(site + 1) +
             fmt(" not used: it differs from the model by %.3f mGal, %.1f sigma (was the vehicle where it rested "
                 "before? does the site's gravity differ?)",
                 mgal_from_mps2(y), std::abs(y) / std::sqrt(S));
    rests_.push_back(r);
    return;
  }
  const Eigen::Matrix<double, drift::kNumParameters, 1> K = c.covariance * h / S;
  for (int k = 0; k < drift::kNumParameters; ++k) c.parameters[static_cast<std::size_t>(k)].value += K[k] * y;
  Eigen::Matrix<double, drift::kNumParameters, drift::kNumParameters> cov =
      (Eigen::Matrix<double, drift::kNumParameters, drift::kNumParameters>::Identity() - K * h.transpose()) * c.covariance;
  c.covariance = 0.5 * (cov + cov.transpose());
  const double days = seconds_from_ns(v.bins.back().t_ns - ref.bins.back().t_ns) / kSecondsPerDay;
  c.data_used += "; a revisit of rest site " + std::to_string(site + 1) + " (" + when + fmt(", %.2f days after the last visit, %.0f m away) updated b1, c, d, a onboard", days, dist);
  current_ = drift::CalibrationModel(c);
  rest_updated_ = true;
  r.used = true;
  r.applied_from_t_ns = t_epoch_ns;
  r.b1_after_mps2_per_day = c.parameters[kB1].value;
  r.b1_after_sigma = std::sqrt(c.covariance(kB1, kB1));
  r.note = "revisit of site " + std::to_string(site + 1) + fmt(" after %.2f days: residual %.3f", days, mgal_from_mps2(y)) +
           fmt(" +- %.3f mGal; b1 ", mgal_from_mps2(std::sqrt(S)), 0) +
           fmt("%.3f +- %.3f", mgal_from_mps2(r.b1_before_mps2_per_day), mgal_from_mps2(r.b1_before_sigma)) +
           fmt(" -> %.3f +- %.3f mGal/day", mgal_from_mps2(r.b1_after_mps2_per_day), mgal_from_mps2(r.b1_after_sigma));
  visits_[static_cast<std::size_t>(site)] = std::move(v);
  rests_.push_back(r);
}

void LiveTieCalibration::finish() {
  for (auto& u : uses_) {
    if (u.closed) continue;
    u.note = "not used: the data ended before the tie window did";
  }
}

void LiveTieCalibration::close(std::size_t i) {
  LiveTieUse& u = uses_[i];
  u.closed = true;
  ++n_closed_;
  const std::vector<drift::CalibrationObservation> obs = collectors_[i]->finish();
  u.epochs = collectors_[i]->epochs_per_tie().front();
  u.bins = static_cast<int>(obs.size());
  u.up_set = collectors_[i]->mean_up(u.up[0], u.up[1]);
  if (obs.empty()) {
    u.note = std::string("not used: no usable epochs in the tie window (filter windows inside [t_start + ") +
             fmt("%.0f s, t_end - %.0f s]", config_.calibration.tie_margin_s, config_.calibration.tie_margin_s) +
             "); calibration kept (" + (updated_ ? "the last tie's b0" : "the bench's, extrapolated") + ")";
    return;
  }
  // t̄: the bins' mean time, the new t0.
  double sum_dt_s = 0;
  for (const auto& o : obs) sum_dt_s += seconds_from_ns(o.t_ns - obs.front().t_ns);
  const std::int64_t t_bar = obs.front().t_ns + static_cast<std::int64_t>(
                                                     std::llround(sum_dt_s / static_cast<double>(obs.size()) * 1e9));
  u.t_ns = t_bar;
  u.b0_before_mps2 = current_.drift_error_mps2(t_bar);
  u.b0_before_sigma_mps2 = current_.sigma_mps2(t_bar, current_.t_ref_degC(), 0.0);  // drift part only

  // The model without b0, t0 moved to t̄ (settling restarts there).
  drift::CalibrationModel::Contents c = current_.contents();
  c.t0_ns = t_bar;
  c.parameters[kB0].value = 0;
  const drift::CalibrationModel m0(c);
  double sw = 0, swr = 0;
  Eigen::Matrix<double, drift::kNumParameters, 1> g_bar = Eigen::Matrix<double, drift::kNumParameters, 1>::Zero();
  for (const auto& o : obs) {
    const double w = 1.0 / (o.sigma_mps2 * o.sigma_mps2);
    sw += w;
    swr += w * (o.error_mps2 - m0.error_mps2(o.t_ns, o.temp_degC, o.dtemp_dt_Kps));
    g_bar += w * m0.gradient(o.t_ns, o.temp_degC, o.dtemp_dt_Kps);
  }
  g_bar /= sw;
  const double b0 = swr / sw;
  // Statistical σ: bins closer than one filter length share data through the low-pass.
  const double span_s = seconds_from_ns(obs.back().t_ns - obs.front().t_ns);
  const double n = static_cast<double>(obs.size());
  const double n_eff = std::clamp(span_s / config_.engine.filter_length_s + 1.0, 1.0, n);
  const double stat_var = (1.0 / sw) * (n / n_eff);
  const double tie_var = u.tie.sigma_mps2 * u.tie.sigma_mps2;
  // b0 = ē − Σ_k ḡ_k p_k (k ≠ b0): Σ' = A Σ Aᵀ with row b0 of A = −ḡᵀ (b0's own column 0), plus the noise.
  Eigen::Matrix<double, drift::kNumParameters, drift::kNumParameters> A =
      Eigen::Matrix<double, drift::kNumParameters, drift::kNumParameters>::Identity();
  A.row(kB0) = -g_bar.transpose();
  A(kB0, kB0) = 0;
  Eigen::Matrix<double, drift::kNumParameters, drift::kNumParameters> cov = A * c.covariance * A.transpose();
  cov(kB0, kB0) += stat_var + tie_var;
  cov = 0.5 * (cov + cov.transpose()).eval();
  c.covariance = cov;
  c.parameters[kB0].value = b0;
  c.parameters[kB0].estimated = true;
  c.data_used = provisional_.data_used() + "; b0 re-estimated onboard at the tie " +
                models::format_iso8601_utc_ns(u.tie.t_start_ns) + " .. " +
                models::format_iso8601_utc_ns(u.tie.t_end_ns) + " (" + std::to_string(obs.size()) + " bins of " +
                fmt("%.0f s; statistical sigma %.3f mGal", config_.calibration.average_s, mgal_from_mps2(std::sqrt(stat_var))) +
                fmt(", tie sigma %.3f mGal)", mgal_from_mps2(u.tie.sigma_mps2), 0);
  current_ = drift::CalibrationModel(c);
  updated_ = true;
  u.used = true;
  u.b0_after_mps2 = b0;
  u.b0_after_sigma_mps2 = std::sqrt(cov(kB0, kB0));
  const double days = static_cast<double>(t_bar - provisional_.t0_ns()) / (kSecondsPerDay * 1e9);
  u.note = "b0 at the tie " + fmt("%.3f +- %.3f mGal", mgal_from_mps2(u.b0_before_mps2), mgal_from_mps2(u.b0_before_sigma_mps2)) +
           " (bench model " + fmt("%.2f days after its t0) -> %.3f", days, mgal_from_mps2(b0)) +
           fmt(" +- %.3f mGal from %.0f bins", mgal_from_mps2(u.b0_after_sigma_mps2), n) + " (" +
           std::to_string(u.epochs) + " filtered epochs); b1, c, d from the bench";
}

}  // namespace auvgrav::io
