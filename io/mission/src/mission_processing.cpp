#include "auvgrav/io/mission/mission_processing.hpp"

#include "auvgrav/engine/lowpass.hpp"
#include "auvgrav/io/formats/binary.hpp"
#include "auvgrav/io/formats/calibration_file.hpp"
#include "auvgrav/io/formats/prefetch_source.hpp"
#include "auvgrav/io/mission/input_checks.hpp"
#include "auvgrav/io/mission/track_metadata.hpp"
#include "auvgrav/io/formats/staged_file.hpp"
#include "auvgrav/io/formats/track_writers.hpp"
#include "auvgrav/models/conventions.hpp"
#include "auvgrav/models/time.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <ostream>
#include <sstream>
#include <stdexcept>

namespace auvgrav::io {

void feed_pipeline(engine::Pipeline& pipeline, TriaxSource& triax, NavSource& nav, double nav_time_offset_s,
                   const PassProgress& progress) {
  const std::int64_t offset_ns = static_cast<std::int64_t>(std::llround(nav_time_offset_s * 1e9));
  TriaxSample t;
  NavSample n;
  bool have_t = triax.next(t), have_n = nav.next(n);
  std::uint64_t count = 0;
  while (have_t || have_n) {
    // Navigation first when its (triax-clock) time is not later: the pipeline then has the fix
    // that covers the triax epoch as soon as possible, and its queue stays short.
    if (have_n && (!have_t || n.t_ns - offset_ns <= t.t_ns)) {
      pipeline.push_nav(n);
      have_n = nav.next(n);
    } else {
      pipeline.push_triax(t);
      ++count;
      if (progress && (count & 0xFFFF) == 0) progress(t.t_ns, count);
      have_t = triax.next(t);
    }
  }
  pipeline.finish();
  if (progress) progress(0, count);
}

// ------------------------------------------------------------------------------------------ ties

void EpochLowPass::make(double dt_s) {
  engine::LowPassConfig lc;
  lc.channels = 3;
  lc.mode = engine::LowPassMode::kZeroPhase;
  lc.output_interval_s = std::min(10.0, average_s_);
  lc.max_gap_s = std::max(5.0, 1.5 * dt_s);
  lp_ = std::make_unique<engine::LowPassFilter>(
      engine::LowPassDesign(kind_ == engine::FilterKind::kBoxcar ? engine::LowPassKind::kBoxcar
                                                                 : engine::LowPassKind::kBlackman,
                            length_s_, dt_s),
      lc);
}

TieObservationCollector::TieObservationCollector(std::vector<GravityTie> ties, const CalibrationPlan& plan,
                                                 engine::FilterKind filter_kind, double filter_length_s)
    : ties_(std::move(ties)),
      length_s_(filter_length_s),
      plan_(plan),
      lp_(filter_kind, filter_length_s, plan.average_s),
      n_per_tie_(ties_.size(), 0) {
  std::sort(ties_.begin(), ties_.end(),
            [](const GravityTie& a, const GravityTie& b) { return a.t_start_ns < b.t_start_ns; });
}

// Epochs of the IIR model's warm-up (EpochTerms::iir_model_warming_up) are not calibration data: a tie or
// rest that holds some is averaged without them (the collector's filter restarts across the hole). A
// 10-s navigation gap in the CLI tests' dock tie had put b0 at −0.9 ± 181.8 mGal instead of 14.9 ± 0.16.
void TieObservationCollector::on_epoch(const engine::EpochTerms& e) {
  if (e.iir_model_warming_up()) return;
  // Only epochs within one filter length of a tie window need filtering.
  const std::int64_t reach = static_cast<std::int64_t>(length_s_ * 1e9);
  bool near = false;
  for (const auto& t : ties_) near = near || (e.t_ns >= t.t_start_ns - reach && e.t_ns <= t.t_end_ns + reach);
  if (!near) return;
  const std::int64_t margin = static_cast<std::int64_t>(plan_.tie_margin_s * 1e9);
  for (const auto& t : ties_)
    if (e.t_ns >= t.t_start_ns + margin && e.t_ns <= t.t_end_ns - margin) {
      sum_up_[0] += e.up_x;
      sum_up_[1] += e.up_y;
      ++n_up_;
      break;
    }
  lp_.push(e.t_ns, e.gravity_at_sensor_mps2(), e.temp_degC, e.dtemp_dt_Kps,
           [this](std::int64_t t, double g, double temp, double dtemp) { on_filtered(t, g, temp, dtemp); });
}

void TieObservationCollector::on_filtered(std::int64_t t_ns, double g, double temp, double dtemp) {
  const std::int64_t margin = static_cast<std::int64_t>(plan_.tie_margin_s * 1e9);
  const std::int64_t half = static_cast<std::int64_t>(0.5 * length_s_ * 1e9);
  engine::EpochTerms e;
  e.t_ns = t_ns;
  e.temp_degC = temp;
  e.dtemp_dt_Kps = dtemp;
  int tie = -1;
  for (std::size_t i = 0; i < ties_.size(); ++i) {
    if (t_ns - half >= ties_[i].t_start_ns + margin && t_ns + half <= ties_[i].t_end_ns - margin) {
      tie = static_cast<int>(i);
      break;
    }
  }
  if (tie < 0) {
    if (bin_.n > 0) close_bin();
    return;
  }
  const std::int64_t bin_ns = static_cast<std::int64_t>(plan_.average_s * 1e9);
  if (bin_.n > 0 && (bin_.tie != tie || e.t_ns - bin_.start_ns >= bin_ns)) close_bin();
  if (bin_.n == 0) {
    bin_.tie = tie;
    bin_.start_ns = e.t_ns;
  }
  ++n_per_tie_[static_cast<std::size_t>(tie)];
  const double err = g - ties_[static_cast<std::size_t>(tie)].g_mps2;
  bin_.sum_err += err;
  bin_.sum_err2 += err * err;
  bin_.sum_t += seconds_from_ns(e.t_ns - bin_.start_ns);
  bin_.sum_temp += e.temp_degC;
  bin_.sum_dtemp += e.dtemp_dt_Kps;
  ++bin_.n;
}

void TieObservationCollector::close_bin() {
  // Only full bins (at least 90 % of the nominal count is not known here; require ≥ 2 epochs).
  if (bin_.n >= 2) {
    const double n = static_cast<double>(bin_.n);
    const double mean = bin_.sum_err / n;
    const double var = std::max(0.0, bin_.sum_err2 / n - mean * mean) * n / (n - 1.0);
    bins_.push_back({bin_.tie, bin_.start_ns + static_cast<std::int64_t>(std::llround(bin_.sum_t / n * 1e9)), mean,
                     bin_.sum_temp / n, bin_.sum_dtemp / n, std::sqrt(var / n)});
  }
  bin_ = Bin{};
}

std::vector<drift::CalibrationObservation> TieObservationCollector::finish() {
  lp_.flush([this](std::int64_t t, double g, double temp, double dtemp) { on_filtered(t, g, temp, dtemp); });
  if (bin_.n > 0) close_bin();
  // Noise per bin from successive differences (robust: 1.4826·MAD / √2), over all ties.
  std::vector<double> diffs;
  for (std::size_t i = 1; i < bins_.size(); ++i)
    if (bins_[i].tie == bins_[i - 1].tie) diffs.push_back(bins_[i].err - bins_[i - 1].err);
  double sigma = 0;
  if (diffs.size() >= 3) {
    std::vector<double> d = diffs;
    std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
    const double med = d[d.size() / 2];
    for (auto& x : d) x = std::abs(x - med);
    std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
    sigma = 1.4826 * d[d.size() / 2] / std::sqrt(2.0);
  }
  // Floor: the configured sensor white noise through a bin average, σ = S/√(2·T) (one-sided density);
  // with fewer than three bins there is no scatter to measure and the floor is the σ.
  sigma = std::max(sigma, std::max(noise_floor_mps2_, 1e-9));
  std::vector<drift::CalibrationObservation> out;
  out.reserve(bins_.size());
  for (const auto& b : bins_) {
    drift::CalibrationObservation o;
    o.t_ns = b.t_ns;
    o.temp_degC = b.temp;
    o.dtemp_dt_Kps = b.dtemp;
    o.error_mps2 = b.err;
    o.sigma_mps2 = std::max(sigma, b.sigma_within);
    o.source = drift::CalibrationObservation::Source::kTie;
    out.push_back(o);
  }
  return out;
}

// ------------------------------------------------------------------------------------------ static periods

namespace {

std::int64_t ns_from_s(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

/// 1.4826·MAD / √2 of successive differences (the tie collector's bin scatter).
double successive_difference_sigma(std::vector<double> d) {
  if (d.size() < 3) return 0.0;
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  const double med = d[d.size() / 2];
  for (auto& x : d) x = std::abs(x - med);
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  return 1.4826 * d[d.size() / 2] / std::sqrt(2.0);
}

std::vector<std::pair<std::int64_t, std::int64_t>> trimmed(const std::vector<std::pair<std::int64_t, std::int64_t>>& w,
                                                           double margin_s) {
  std::vector<std::pair<std::int64_t, std::int64_t>> out;
  const std::int64_t m = ns_from_s(margin_s);
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (w[i].second - w[i].first <= 2 * m)
      throw std::invalid_argument("static window " + std::to_string(i) + " [" + models::format_iso8601_utc_ns(w[i].first) +
                                  ", " + models::format_iso8601_utc_ns(w[i].second) + "] is not longer than twice " +
                                  "calibration.static.margin_s (" + std::to_string(margin_s) + " s)");
    out.emplace_back(w[i].first + m, w[i].second - m);
  }
  return out;
}

}  // namespace

std::vector<std::pair<std::int64_t, std::int64_t>> read_static_windows(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open the static-windows file '" + path + "'");
  std::vector<std::pair<std::int64_t, std::int64_t>> out;
  std::string line;
  int no = 0;
  while (std::getline(in, line)) {
    ++no;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos) continue;
    const auto comma = line.find(',');
    const std::string where = path + ":" + std::to_string(no) + ": ";
    if (comma == std::string::npos || line.find(',', comma + 1) != std::string::npos)
      throw std::runtime_error(where + "expected \"start,end\" (ISO 8601 UTC or Unix seconds)");
    const auto strip = [](std::string t) {
      const auto a = t.find_first_not_of(" \t\r"), b = t.find_last_not_of(" \t\r");
      return a == std::string::npos ? std::string() : t.substr(a, b - a + 1);
    };
    std::int64_t t[2];
    const std::string parts[2] = {strip(line.substr(0, comma)), strip(line.substr(comma + 1))};
    for (int k = 0; k < 2; ++k) {
      try {
        t[k] = parse_time_field(parts[k]);
      } catch (const std::invalid_argument& e) {
        throw std::runtime_error(where + (k == 0 ? "start" : "end") + ": " + e.what());
      }
    }
    if (t[1] <= t[0]) throw std::runtime_error(where + "the window's end must be after its start");
    out.emplace_back(t[0], t[1]);
  }
  return out;
}

StaticObservationCollector::StaticObservationCollector(const CalibrationPlan& plan,
                                                       std::vector<std::pair<std::int64_t, std::int64_t>> declared,
                                                       engine::FilterKind filter_kind, double filter_length_s)
    : plan_(plan),
      length_s_(filter_length_s),
      detector_(plan.static_periods.detector, trimmed(declared, plan.static_periods.margin_s)),
      declared_(trimmed(declared, plan.static_periods.margin_s)),
      lp_(filter_kind, filter_length_s, plan.average_s) {}

void StaticObservationCollector::on_epoch(const engine::EpochTerms& e) {
  detector_.on_epoch(e);
  if (e.iir_model_warming_up()) return;
  lp_.push(e.t_ns, e.gravity_at_sensor_mps2() + e.free_water_mps2 - e.gamma_surface_mps2, e.temp_degC,
           e.dtemp_dt_Kps, [this](std::int64_t t, double u, double temp, double dtemp) { on_filtered(t, u, temp, dtemp); });
}

void StaticObservationCollector::on_filtered(std::int64_t t_ns, double u, double temp, double dtemp) {
  if (!(std::isfinite(u) && std::isfinite(temp) && std::isfinite(dtemp))) return;
  const std::int64_t bin_ns = ns_from_s(plan_.average_s);
  // Fixed grid: floor(t / bin) · bin (t ≥ 0 for any real mission; floor division for negatives too).
  std::int64_t start = (t_ns / bin_ns) * bin_ns;
  if (t_ns < 0 && start != t_ns) start -= bin_ns;
  if (bin_.n > 0 && bin_.start_ns != start) close_bin();
  if (bin_.n == 0) {
    bin_ = Bin{};
    bin_.start_ns = start;
    bin_.first_ns = t_ns;
  }
  bin_.last_ns = t_ns;
  bin_.sum_u += u;
  bin_.sum_u2 += u * u;
  bin_.sum_t += seconds_from_ns(t_ns - bin_.start_ns);
  bin_.sum_temp += temp;
  bin_.sum_dtemp += dtemp;
  ++bin_.n;
}

void StaticObservationCollector::close_bin() {
  if (bin_.n >= 2) pending_.push_back(bin_);
  bin_ = Bin{};
  prune(false);
}

int StaticObservationCollector::period_of(const Bin& b) const {
  const std::int64_t half = ns_from_s(0.5 * length_s_);
  const auto inside = [&](std::int64_t lo, std::int64_t hi) { return b.first_ns - half >= lo && b.last_ns + half <= hi; };
  for (std::size_t i = 0; i < declared_.size(); ++i)
    if (inside(declared_[i].first, declared_[i].second)) return static_cast<int>(i);
  const std::int64_t margin = ns_from_s(plan_.static_periods.margin_s);
  const auto& det = detector_.detected();
  for (std::size_t i = 0; i < det.size(); ++i)
    if (inside(det[i].start_ns + margin, det[i].end_ns - margin)) return static_cast<int>(declared_.size() + i);
  return -1;
}

void StaticObservationCollector::prune(bool all) {
  // A bin that ends before the detector's open candidate (less one filter length) can only belong to a
  // period already closed, or to none: assign it now and forget it.
  const std::int64_t keep_from = detector_.open_since_ns() == INT64_MAX
                                     ? INT64_MAX
                                     : detector_.open_since_ns() - ns_from_s(length_s_);
  std::size_t k = 0;
  for (; k < pending_.size(); ++k) {
    const Bin& b = pending_[k];
    if (!all && b.last_ns >= keep_from) break;
    const int p = period_of(b);
    if (p < 0) continue;
    const double n = static_cast<double>(b.n);
    const double mean = b.sum_u / n;
    const double var = std::max(0.0, b.sum_u2 / n - mean * mean) * n / (n - 1.0);
    kept_.push_back({p, b.start_ns + ns_from_s(b.sum_t / n), mean, b.sum_temp / n, b.sum_dtemp / n, std::sqrt(var / n)});
  }
  pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(k));
}

std::vector<drift::CalibrationObservation> StaticObservationCollector::finish(std::vector<StaticPeriodUse>& periods,
                                                                             int& n_groups) {
  lp_.flush([this](std::int64_t t, double u, double temp, double dtemp) { on_filtered(t, u, temp, dtemp); });
  if (bin_.n > 0) close_bin();
  detector_.finish();
  prune(true);

  periods.clear();
  for (const auto& p : detector_.declared()) {
    StaticPeriodUse u;
    u.period = p;
    const auto& s = p.stats;
    if (s.n_epochs == 0)
      throw std::runtime_error("declared static window [" + models::format_iso8601_utc_ns(p.start_ns) + ", " +
                               models::format_iso8601_utc_ns(p.end_ns) + "] (after the margin) holds no processed epoch");
    if (s.n_moving_blocks > 0)
      throw std::runtime_error("declared static window [" + models::format_iso8601_utc_ns(p.start_ns) + ", " +
                               models::format_iso8601_utc_ns(p.end_ns) + "] (after the margin): the vehicle is not at rest in " +
                               std::to_string(s.n_moving_blocks) + " of its " + std::to_string(s.n_blocks) + " blocks, first at " +
                               models::format_iso8601_utc_ns(s.first_moving_ns) + " (" + s.first_moving_reason +
                               "); fix the window or the calibration.static thresholds");
    u.note = "declared; checked: at rest in all " + std::to_string(s.n_blocks) + " blocks";
    periods.push_back(u);
  }
  std::vector<bool> excluded(periods.size(), false);
  for (const auto& p : detector_.detected()) {
    StaticPeriodUse u;
    u.period = p;
    u.note = "detected";
    bool skip = false;
    for (const auto& d : declared_)
      if (p.start_ns < d.second && p.end_ns > d.first) {
        u.note = "detected, overlaps a declared window: not used";
        skip = true;
      }
    for (const auto& x : exclusions_)
      if (p.start_ns < x.second && p.end_ns > x.first) {
        u.note = "detected, overlaps a tie window (used as the tie): not used";
        skip = true;
      }
    periods.push_back(u);
    excluded.push_back(skip);
  }
  // Per-period bins (declared first, then detected); drop detected periods that overlap a declared one.
  std::vector<int> bins(periods.size(), 0);
  for (const auto& k : kept_) ++bins[static_cast<std::size_t>(k.period)];
  std::vector<engine::StaticPeriod*> used;
  for (std::size_t i = 0; i < periods.size(); ++i) {
    if (excluded[i]) continue;
    if (bins[i] < 2) {
      periods[i].note += bins[i] == 0 ? ", no bin with its filter windows inside it: not used"
                                      : ", only 1 bin: not used (its offset would absorb it)";
      continue;
    }
    periods[i].bins = bins[i];
    used.push_back(&periods[i].period);
  }
  const int n_sites = engine::assign_sites(used, plan_.static_periods.detector);
  n_groups = 0;
  std::vector<int> group_of(periods.size(), -1);
  for (std::size_t i = 0; i < periods.size(); ++i) {
    if (periods[i].bins == 0) continue;
    group_of[i] = plan_.static_periods.per_site ? periods[i].period.site : n_groups;
    periods[i].group = group_of[i];
    ++n_groups;
  }
  if (plan_.static_periods.per_site) n_groups = n_sites;

  // σ: scatter of successive bins within a period, with the floors.
  std::vector<double> diffs;
  for (std::size_t i = 1; i < kept_.size(); ++i)
    if (kept_[i].period == kept_[i - 1].period && group_of[static_cast<std::size_t>(kept_[i].period)] >= 0)
      diffs.push_back(kept_[i].u - kept_[i - 1].u);
  const double sigma = std::max(successive_difference_sigma(diffs), std::max(noise_floor_mps2_, 1e-9));
  std::vector<drift::CalibrationObservation> out;
  for (const auto& k : kept_) {
    const int g = group_of[static_cast<std::size_t>(k.period)];
    if (g < 0) continue;
    drift::CalibrationObservation o;
    o.t_ns = k.t_ns;
    o.temp_degC = k.temp;
    o.dtemp_dt_Kps = k.dtemp;
    o.error_mps2 = k.u;
    o.sigma_mps2 = std::max(sigma, k.sigma_within);
    o.source = drift::CalibrationObservation::Source::kStatic;
    o.group = g;
    out.push_back(o);
  }
  return out;
}

// ------------------------------------------------------------------------------------------ passes

namespace {

engine::EngineConfig engine_config(const ProcessConfig& c, const std::optional<engine::TimeOffsetEstimate>& off) {
  engine::EngineConfig e = c.engine;
  if (off && off->reliable) e.nav_time_offset_s = off->offset_s;
  return e;
}

// The drift's and the settling's t0: the mission's start (its first navigation fix, on the triax clock),
// not the first observation. The settling runs from the power-on, and a mission whose first tie is lost
// (outside the data) had its t0 at the end tie: the model then held no settling, with no uncertainty, for
// the whole mission before it (calibration.cpp: "the settling starts at t0"), and sigma missed the drawn
// settling (1.3 mGal at the start of the survey, σ 0.3: 34 % within 1σ). From the start, b0 carries the
// settling prior's uncertainty there, and those outputs are flagged calibration uncertain.
std::int64_t mission_t0(const TimeSpan& nav, double nav_time_offset_s,
                        const std::vector<drift::CalibrationObservation>& observations) {
  std::int64_t t0 = std::numeric_limits<std::int64_t>::max();
  for (const auto& o : observations) t0 = std::min(t0, o.t_ns);
  if (nav.samples > 0) t0 = std::min(t0, nav.min_ns - ns_from_s(nav_time_offset_s));
  return observations.empty() && nav.samples == 0 ? std::numeric_limits<std::int64_t>::min() : t0;
}

drift::FitOptions fit_options(const CalibrationPlan& plan, const std::optional<drift::CalibrationModel>& prior) {
  drift::FitOptions o;
  o.drift_rate = plan.drift_rate;
  o.thermal = plan.thermal;
  o.thermal_rate = plan.thermal_rate;
  o.settling = plan.settling;
  const bool bench = prior && !prior->is_none();
  if (bench) {
    o.thermal_prior = *prior;
    o.t_ref_degC = prior->t_ref_degC();
  }
  // Priors (CalibrationPlan::Prior): the bench's values where it estimated them, else the class defaults.
  const auto& pr = plan.prior;
  const auto set = [&](drift::Parameter p, double value, double sigma) {
    auto& x = o.priors[static_cast<std::size_t>(p)];
    x.set = true;
    x.value = value;
    x.sigma = sigma;
  };
  using drift::Parameter;
  const auto from_bench = [&](Parameter p) { return bench && prior->parameter(p).estimated; };
  if (from_bench(Parameter::kB1)) {
    const auto e = prior->parameter(Parameter::kB1);
    set(Parameter::kB1, e.value, std::hypot(e.sigma, kMps2PerMgal * pr.b1_change_sigma_mgal_per_day));
  } else {
    set(Parameter::kB1, 0.0, kMps2PerMgal * pr.b1_sigma_mgal_per_day);
  }
  if (from_bench(Parameter::kC)) {
    const auto e = prior->parameter(Parameter::kC);
    set(Parameter::kC, e.value, e.sigma);
  } else {
    set(Parameter::kC, 0.0, kMps2PerMgal * pr.thermal_sigma_mgal_per_K);
  }
  // d only when it is in the model (thermal_rate): held at 0 ± a broad σ it would swamp sigma in every
  // descent, for a term most missions never show.
  if (plan.thermal_rate) {
    if (from_bench(Parameter::kD)) {
      const auto e = prior->parameter(Parameter::kD);
      set(Parameter::kD, e.value, e.sigma);
    } else {
      set(Parameter::kD, 0.0, kMps2PerMgal * 3600.0 * pr.thermal_rate_sigma_mgal_per_K_per_h);
    }
  }
  if (pr.settling_sigma_mgal > 0) {
    set(Parameter::kA, 0.0, kMps2PerMgal * pr.settling_sigma_mgal);
    set(Parameter::kTau, pr.settling_tau_day, pr.settling_tau_day);
  }
  o.plausible_abs[static_cast<std::size_t>(Parameter::kB1)] = kMps2PerMgal * pr.max_abs_b1_mgal_per_day;
  o.plausible_abs[static_cast<std::size_t>(Parameter::kC)] = kMps2PerMgal * pr.max_abs_thermal_mgal_per_K;
  o.plausible_abs[static_cast<std::size_t>(Parameter::kA)] = kMps2PerMgal * pr.max_abs_settling_mgal;
  return o;
}

}  // namespace

engine::TimeOffsetEstimate estimate_offset(const ProcessConfig& config, const MissionInputs& inputs, double window_s) {
  auto triax = open_mission_triax(inputs);
  auto nav = open_mission_nav(inputs);
  std::vector<TriaxSample> ts;
  std::vector<NavSample> ns;
  TriaxSample t;
  NavSample n;
  const std::int64_t window_ns = static_cast<std::int64_t>(window_s * 1e9);
  while (triax->next(t)) {
    if (!ts.empty() && t.t_ns - ts.front().t_ns > window_ns) break;
    if (std::isfinite(t.v_mps2)) ts.push_back(t);
  }
  while (nav->next(n)) {
    if (!ns.empty() && n.t_ns - ns.front().t_ns > window_ns + 2 * static_cast<std::int64_t>(config.engine.max_time_offset_s * 1e9)) break;
    if (std::isfinite(n.depth_m)) ns.push_back(n);
  }
  return engine::estimate_time_offset(ts, ns, config.engine.max_time_offset_s, config.engine.iir_corner_hz);
}

namespace {

// Pass 1's navigation, written to the NavCache file as it is read.
class CachingNavSource final : public NavSource {
 public:
  CachingNavSource(NavSource& src, const std::string& path) : src_(src), out_(path, BinaryRecordType::kNav) {}
  bool next(NavSample& s) override {
    if (!src_.next(s)) return false;
    out_.write(s);
    return true;
  }
  const ReaderStats& stats() const override { return src_.stats(); }
  void close() { out_.close(); }

 private:
  NavSource& src_;
  BinaryWriter out_;
};

}  // namespace

namespace {
std::string inflate_for_correlation(std::vector<drift::CalibrationObservation>& obs, std::size_t first, std::size_t last,
                                    const drift::CalibrationModel& fitted, std::int64_t step_ns, bool remove_group_means,
                                    const char* what, bool& changed);
}  // namespace

FitReport fit_from_ties(const ProcessConfig& config, const MissionInputs& inputs,
                        const std::optional<drift::CalibrationModel>& prior, const PassProgress& progress,
                        NavCache* nav_cache) {
  if (inputs.ties.empty()) throw std::runtime_error("calibration.fit = ties needs a ties file (--ties)");
  FitReport rep;
  rep.ties = read_ties(inputs.ties);
  if (rep.ties.empty()) throw std::runtime_error("'" + inputs.ties + "' has no ties: nothing to fit the drift to");
  std::optional<engine::TimeOffsetEstimate> off;
  if (config.engine.estimate_time_offset) off = estimate_offset(config, inputs);
  TieObservationCollector collector(rep.ties, config.calibration, config.engine.filter_kind,
                                    config.engine.filter_length_s);
  collector.set_noise_floor(config.engine.sensor_white_mps2_per_rthz / std::sqrt(2.0 * config.calibration.average_s));
  const engine::EngineConfig ec = engine_config(config, off);
  engine::Pipeline pipeline(ec, drift::CalibrationModel::none(), {},
                            [&](const engine::EpochTerms& e) { collector.on_epoch(e); });
  // Light pass: the collector only needs the epochs (sensor time − the IIR delay) near the tie windows;
  // the pipeline processes the triax epochs of [tie start − one output-filter length − 300 s, tie end +
  // one filter length + 60 s] only (the tie margin is not subtracted; 300 s ≥ the outlier test's 5-minute
  // reference and the 60 s dT/dt history).
  // The navigation is fed in full (the IIR chain, the first fix), so these epochs are bit for bit those
  // of a full run (for triax times that increase into each window). The triax reader passes over the
  // lines outside the windows after parsing their time only (csv_reader.hpp; pass 2 reads, validates
  // and reports every line). AUVGRAV_FULL_TIE_PASS=1: read and process all.
  TimeWindows triax_windows;
  if (!std::getenv("AUVGRAV_FULL_TIE_PASS")) {
    const double delay_s = ec.iir_corner_hz > 0 ? 5.0 / (2.0 * kPi * ec.iir_corner_hz) : 0.0;
    const auto delay_ns = static_cast<std::int64_t>(std::llround(delay_s * 1e9));
    const auto reach_ns = static_cast<std::int64_t>(std::ceil(std::max(0.0, ec.filter_length_s) * 1e9));
    std::vector<std::pair<std::int64_t, std::int64_t>> windows;
    for (const auto& t : rep.ties) {
      windows.emplace_back(t.t_start_ns - reach_ns + delay_ns - 300 * kNsPerSecond,
                           t.t_end_ns + reach_ns + delay_ns + 60 * kNsPerSecond);
    }
    triax_windows = windows;
    pipeline.restrict_to_windows(std::move(windows));
  }
  auto triax = open_mission_triax(inputs);
  if (!triax_windows.empty()) triax->restrict_to_windows(std::move(triax_windows));
  auto nav = open_mission_nav(inputs);
  TimeSpan nav_span;  // (the tie pass reads every fix: its first is the mission's start)
  if (nav_cache) {
    nav_cache->written = false;
    CachingNavSource caching(*nav, nav_cache->path);
    SpanNavSource spanned(caching);
    feed_pipeline(pipeline, *triax, spanned, ec.nav_time_offset_s, progress);
    nav_span = spanned.span();
    caching.close();
    nav_cache->stats = nav->stats();
    nav_cache->written = true;
  } else {
    SpanNavSource spanned(*nav);
    feed_pipeline(pipeline, *triax, spanned, ec.nav_time_offset_s, progress);
    nav_span = spanned.span();
  }
  rep.counters = pipeline.counters();
  rep.observations = collector.finish();
  rep.tie_up_set = collector.mean_up(rep.tie_up[0], rep.tie_up[1]);
  if (rep.observations.empty()) {
    throw std::runtime_error("no processed epochs fall inside the tie windows of '" + inputs.ties +
                             "' (check the tie times against the data, and calibration.tie_margin_s)");
  }
  drift::FitOptions opts = fit_options(config.calibration, prior);
  opts.t0_ns = mission_t0(nav_span, ec.nav_time_offset_s, rep.observations);
  std::ostringstream used;
  used << rep.observations.size() << " bins of " << config.calibration.average_s << " s in " << rep.ties.size()
       << " tie window(s) of " << inputs.ties;
  if (prior && !prior->is_none()) used << "; thermal prior from an earlier calibration";
  opts.data_used = used.str();
  drift::CalibrationModel fitted = drift::fit_calibration(rep.observations, opts);
  {
    bool changed = false;
    const std::string note = inflate_for_correlation(rep.observations, 0, rep.observations.size(), fitted,
                                                     ns_from_s(1.5 * config.calibration.average_s), false, "tie", changed);
    if (changed) {
      opts.data_used += note;
      fitted = drift::fit_calibration(rep.observations, opts);
    }
  }
  // The tie values' own uncertainty (common to the bins of a tie) enters b0 (see the header).
  drift::CalibrationModel::Contents c = fitted.contents();
  double tie_var = 0;
  for (const auto& t : rep.ties) tie_var += t.sigma_mps2 * t.sigma_mps2;
  tie_var /= static_cast<double>(rep.ties.size() * rep.ties.size());
  const int ib0 = static_cast<int>(drift::Parameter::kB0);
  if (c.parameters[static_cast<std::size_t>(ib0)].estimated && tie_var > 0) {
    c.covariance(ib0, ib0) += tie_var;
    c.warnings.push_back("b0 variance includes the tie values' own uncertainty (" +
                         std::to_string(mgal_from_mps2(std::sqrt(tie_var))) + " mGal)");
  }
  // A tie the data do not reach is named: the fit rests on the others (a lost start tie leaves b0 and the
  // settling to be extrapolated back from the end, flagged calibration uncertain where σ > 1 mGal).
  for (std::size_t i = 0; i < collector.ties().size(); ++i) {
    if (collector.epochs_per_tie()[i] > 0) continue;
    const GravityTie& t = collector.ties()[i];
    c.warnings.push_back("the tie " + models::format_iso8601_utc_ns(t.t_start_ns) + " – " +
                         models::format_iso8601_utc_ns(t.t_end_ns) +
                         " gave no observations (no processed epoch inside it less calibration.tie_margin_s: outside "
                         "the data or in a gap): the calibration rests on the other ties");
  }
  rep.model = drift::CalibrationModel(c);
  return rep;
}

namespace {

std::vector<std::string> parameter_sources(const drift::CalibrationModel& m, const CalibrationPlan& plan, bool ties,
                                           int static_groups, bool prior) {
  std::vector<std::string> out;
  const bool requested[drift::kNumParameters] = {true, plan.drift_rate, plan.thermal, plan.thermal_rate, plan.settling,
                                                 plan.settling};
  for (auto p : drift::kAllParameters) {
    const int k = static_cast<int>(p);
    const std::string name(drift::parameter_name(p));
    const auto e = m.parameter(p);
    std::string src;
    const auto uk = static_cast<std::size_t>(k);
    const double prior_sigma = m.contents().prior_sigma[uk];
    const std::string prior_name = prior && p != drift::Parameter::kA ? "bench prior" : "default prior";
    if (m.contents().held_at_prior[uk]) {
      src = prior_name + " (held, not fitted)";
    } else if (e.estimated && prior_sigma > 0 && e.sigma > 0.7 * prior_sigma) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "%s (the data add little: sigma %.3g of the prior's %.3g %s)", prior_name.c_str(),
                    e.sigma, prior_sigma, std::string(drift::parameter_unit(p)).c_str());
      src = buf;
    } else if (e.estimated) {
      if (p == drift::Parameter::kB0) {
        src = "ties";  // the static periods' offsets absorb the level: only the ties fix it
      } else {
        if (ties) src = "ties";
        if (static_groups > 0)
          src += std::string(src.empty() ? "" : " + ") + "static periods (" + std::to_string(static_groups) + " groups)";
        if (prior_sigma > 0) src += " + " + prior_name;
      }
    } else if (!requested[k]) {
      src = "not estimated (not requested)";
    } else {
      src = "fixed: not observable";
      for (const auto& w : m.warnings())
        if (w.rfind(name + " not observable", 0) == 0) src = "fixed: " + w;
    }
    out.push_back(src);
  }
  return out;
}

}  // namespace

namespace {

// From a first fit's residuals over observations [first, last) (each group's mean removed when
// remove_group_means): the marginal σ_m and the lag-1 correlation ρ of successive bins (at most step_ns
// apart, same group); every bin's σ becomes max(σ, σ_m·√((1+ρ)/(1−ρ))), the AR(1) effective number of
// bins. Bins of a tie or a rest share slow errors (the sensor's 1/f noise, the motion removal's slow
// residual) that the scatter of successive bins does not show: without this, one 1-h tie "measured" the
// settling's slope to ±0.6 mGal and the track missed by 3σ. Returns a note for data_used.
std::string inflate_for_correlation(std::vector<drift::CalibrationObservation>& obs, std::size_t first, std::size_t last,
                                    const drift::CalibrationModel& fitted, std::int64_t step_ns, bool remove_group_means,
                                    const char* what, bool& changed) {
  changed = false;
  std::map<std::int64_t, std::pair<double, int>> group_mean;
  std::vector<double> r(obs.size(), 0.0);
  for (std::size_t i = first; i < last; ++i) {
    const auto& o = obs[i];
    r[i] = o.error_mps2 - fitted.error_mps2(o.t_ns, o.temp_degC, o.dtemp_dt_Kps);
    auto& gm = group_mean[remove_group_means ? o.group : -1];
    gm.first += r[i];
    ++gm.second;
  }
  double ss = 0, s01 = 0, s00 = 0;
  int n = 0;
  for (std::size_t i = first; i < last; ++i) {
    if (remove_group_means) {
      const auto& gm = group_mean[obs[i].group];
      r[i] -= gm.first / gm.second;
    }
    ss += r[i] * r[i];
    ++n;
    if (i > first && obs[i].group == obs[i - 1].group && obs[i].t_ns - obs[i - 1].t_ns <= step_ns) {
      s01 += r[i] * r[i - 1];
      s00 += r[i - 1] * r[i - 1];
    }
  }
  const int dof = n - (remove_group_means ? static_cast<int>(group_mean.size()) : 0);
  if (dof < 10 || !(s00 > 0)) return "";
  const double sigma_m = std::sqrt(ss / dof);
  const double rho = std::clamp(s01 / s00, 0.0, 0.99);
  const double sigma_eff = sigma_m * std::sqrt((1 + rho) / (1 - rho));
  for (std::size_t i = first; i < last; ++i) {
    if (sigma_eff > obs[i].sigma_mps2) {
      obs[i].sigma_mps2 = sigma_eff;
      changed = true;
    }
  }
  char note[200];
  std::snprintf(note, sizeof note, "; %s bins: residual %.3g mGal, lag-1 correlation %.2f, sigma %.3g mGal per bin (AR(1))",
                what, mgal_from_mps2(sigma_m), rho, mgal_from_mps2(sigma_eff));
  return note;
}

}  // namespace

FitReport fit_from_static(const ProcessConfig& config, const MissionInputs& inputs,
                          const std::optional<drift::CalibrationModel>& prior, const PassProgress& progress) {
  const bool with_ties = config.calibration.fit == CalibrationPlan::Fit::kTiesStatic;
  FitReport rep;
  if (with_ties) {
    if (inputs.ties.empty()) throw std::runtime_error("calibration.fit = ties+static needs a ties file (--ties)");
    rep.ties = read_ties(inputs.ties);
    if (rep.ties.empty()) throw std::runtime_error("'" + inputs.ties + "' has no ties: nothing to fix b0 with");
  }
  const auto& st = config.calibration.static_periods;
  auto windows = st.windows;
  if (!st.windows_file.empty()) {
    const auto more = read_static_windows(st.windows_file);
    windows.insert(windows.end(), more.begin(), more.end());
  }
  if (!st.detect && windows.empty())
    throw std::runtime_error("calibration.static: detect is false and no windows are declared: no static periods");
  std::optional<engine::TimeOffsetEstimate> off;
  if (config.engine.estimate_time_offset) off = estimate_offset(config, inputs);
  const engine::EngineConfig ec = engine_config(config, off);
  const double floor = config.engine.sensor_white_mps2_per_rthz / std::sqrt(2.0 * config.calibration.average_s);
  CalibrationPlan plan = config.calibration;
  if (!st.detect) {
    // No detection: thresholds still check the declared windows, but no period is detected (a run can
    // never reach this duration).
    plan.static_periods.detector.min_duration_s = 1e18;
  }
  StaticObservationCollector stat(plan, windows, config.engine.filter_kind, config.engine.filter_length_s);
  stat.set_noise_floor(floor);
  std::unique_ptr<TieObservationCollector> tie;
  if (with_ties) {
    tie = std::make_unique<TieObservationCollector>(rep.ties, config.calibration, config.engine.filter_kind,
                                                    config.engine.filter_length_s);
    tie->set_noise_floor(floor);
    std::vector<std::pair<std::int64_t, std::int64_t>> tw;
    for (const auto& t : rep.ties) tw.emplace_back(t.t_start_ns, t.t_end_ns);
    stat.set_exclusions(std::move(tw));
  }
  engine::Pipeline pipeline(ec, drift::CalibrationModel::none(), {}, [&](const engine::EpochTerms& e) {
    stat.on_epoch(e);
    if (tie) tie->on_epoch(e);
  });
  auto triax = open_mission_triax(inputs);
  auto nav = open_mission_nav(inputs);
  SpanNavSource spanned(*nav);
  feed_pipeline(pipeline, *triax, spanned, ec.nav_time_offset_s, progress);
  rep.counters = pipeline.counters();
  std::vector<drift::CalibrationObservation> so = stat.finish(rep.static_periods, rep.static_groups);
  if (so.empty()) {
    std::string found = std::to_string(rep.static_periods.size()) + " period(s) found";
    for (const auto& p : rep.static_periods) found += "; " + models::format_iso8601_utc_ns(p.period.start_ns) + ": " + p.note;
    throw std::runtime_error("no static period gave calibration observations (" + found +
                             "); check calibration.static (thresholds, min_duration_s, margin_s, windows)");
  }
  if (tie) {
    rep.observations = tie->finish();
    rep.tie_up_set = tie->mean_up(rep.tie_up[0], rep.tie_up[1]);
    if (rep.observations.empty())
      throw std::runtime_error("no processed epochs fall inside the tie windows of '" + inputs.ties + "'");
  }
  const std::size_t n_tie_bins = rep.observations.size();
  rep.observations.insert(rep.observations.end(), so.begin(), so.end());
  drift::FitOptions opts = fit_options(config.calibration, prior);
  opts.t0_ns = mission_t0(spanned.span(), ec.nav_time_offset_s, rep.observations);
  std::ostringstream used;
  int n_used = 0;
  for (const auto& p : rep.static_periods) n_used += p.bins > 0 ? 1 : 0;
  used << so.size() << " bins of " << config.calibration.average_s << " s in " << n_used << " static period(s) ("
       << rep.static_groups << (st.per_site ? " site(s)" : " period offset(s)") << ", each with a free offset)";
  if (with_ties) used << " and " << n_tie_bins << " bins in " << rep.ties.size() << " tie window(s) of " << inputs.ties;
  if (prior && !prior->is_none()) used << "; thermal prior from an earlier calibration";
  opts.data_used = used.str();
  drift::CalibrationModel fitted = drift::fit_calibration(rep.observations, opts);
  // Correlated bins: the static bins are averages of low-passed epochs and carry slow residuals (the
  // motion removal of a hovering vehicle, the filter's own memory), so the successive differences that
  // set their σ understate the error of the period as a whole (inflate_for_correlation).
  {
    bool changed = false;
    const std::string note = inflate_for_correlation(rep.observations, n_tie_bins, rep.observations.size(), fitted,
                                                     ns_from_s(1.5 * config.calibration.average_s), true, "static", changed);
    opts.data_used = used.str() + note;
    if (changed) fitted = drift::fit_calibration(rep.observations, opts);
  }
  drift::CalibrationModel::Contents c = fitted.contents();
  const int ib0 = static_cast<int>(drift::Parameter::kB0);
  if (with_ties && c.parameters[static_cast<std::size_t>(ib0)].estimated) {
    double tie_var = 0;
    for (const auto& t : rep.ties) tie_var += t.sigma_mps2 * t.sigma_mps2;
    tie_var /= static_cast<double>(rep.ties.size() * rep.ties.size());
    if (tie_var > 0) {
      c.covariance(ib0, ib0) += tie_var;
      c.warnings.push_back("b0 variance includes the tie values' own uncertainty (" +
                           std::to_string(mgal_from_mps2(std::sqrt(tie_var))) + " mGal)");
    }
  }
  for (const auto& u : rep.static_periods) {
    if (!u.period.declared || u.bins == 0) continue;
    for (const auto& t : rep.ties)
      if (u.period.start_ns < t.t_end_ns && u.period.end_ns > t.t_start_ns)
        c.warnings.push_back("declared static window from " + models::format_iso8601_utc_ns(u.period.start_ns) +
                             " overlaps the tie window from " + models::format_iso8601_utc_ns(t.t_start_ns) +
                             ": its data enter the fit twice (as the tie and as a static period)");
  }
  rep.model = drift::CalibrationModel(c);
  rep.parameter_sources = parameter_sources(rep.model, config.calibration, with_ties, rep.static_groups,
                                            prior && !prior->is_none());
  return rep;
}

FitReport fit_mission_calibration(const ProcessConfig& config, const MissionInputs& inputs,
                                  const std::optional<drift::CalibrationModel>& prior, const PassProgress& progress,
                                  NavCache* nav_cache) {
  switch (config.calibration.fit) {
    case CalibrationPlan::Fit::kTies: {
      FitReport rep = fit_from_ties(config, inputs, prior, progress, nav_cache);
      rep.parameter_sources = parameter_sources(rep.model, config.calibration, true, 0, prior && !prior->is_none());
      return rep;
    }
    case CalibrationPlan::Fit::kStatic:
    case CalibrationPlan::Fit::kTiesStatic:
      return fit_from_static(config, inputs, prior, progress);
    case CalibrationPlan::Fit::kNone:
      break;
  }
  throw std::invalid_argument("calibration.fit = none: nothing to fit");
}

namespace {

// The in-mission estimate of the horizontal biases (drift/horizontal_bias.hpp), from the track's own
// pass: per output only time, anomaly, ū − u_ref and whether it is usable (40 B per output: 10 MB for 30
// days at 10 s) are kept, and the pass's output windows go to a scratch file (WindowFile). After the fit
// the output stage runs again over those windows with the estimate (it removes b·(ū − u_ref) and carries
// the estimate's covariance in sigma): bit for bit the outputs of a second engine pass, at the cost of
// the output stage alone (engine/output_stage.hpp).
struct TiltCollector {
  double rx = 0, ry = 0;
  std::int64_t t0 = INT64_MIN;
  std::vector<drift::TiltSample> samples;
  explicit TiltCollector(const engine::EngineConfig& ec)
      : rx(ec.tilt_reference_set ? ec.tilt_reference_up[0] : 0.0), ry(ec.tilt_reference_set ? ec.tilt_reference_up[1] : 0.0) {}
  void add(const engine::TrackPoint& p) {
    constexpr std::uint32_t kNotUsable = engine::kFlagNavGap | engine::kFlagClipped | engine::kFlagFilterEdge |
                                         engine::kFlagRejectedInput | engine::kFlagNoCalibration;
    if (t0 == INT64_MIN) t0 = p.t_ns;
    drift::TiltSample x;
    x.t_s = seconds_from_ns(p.t_ns - t0);
    x.value_mps2 = p.anomaly_mps2;
    x.dx = p.up_x - rx;
    x.dy = p.up_y - ry;
    x.usable = (p.flags & kNotUsable) == 0 && std::isfinite(p.anomaly_mps2);
    samples.push_back(x);
  }
};

// The output windows of a pass, in an unlinked scratch file in OUT (plain records, read back by the same
// process): 200 B per output, 52 MB for 30 days at 10 s, so memory stays flat.
class WindowFile {
 public:
  explicit WindowFile(const std::string& dir) : file_(dir, ".windows") {
    f_ = std::fopen(file_.path().c_str(), "w+b");
    if (!f_) throw std::runtime_error("cannot create a scratch file in '" + dir + "'");
    std::setvbuf(f_, nullptr, _IOFBF, 1 << 20);
  }
  ~WindowFile() {
    if (f_) std::fclose(f_);
  }
  WindowFile(const WindowFile&) = delete;
  WindowFile& operator=(const WindowFile&) = delete;
  void write(const engine::FilteredWindow& w) {
    if (std::fwrite(&w, sizeof w, 1, f_) != 1) throw std::runtime_error("cannot write the scratch file of output windows (disk full?)");
    ++count_;
  }
  void rewind() {
    if (std::fflush(f_) != 0) throw std::runtime_error("cannot write the scratch file of output windows (disk full?)");
    std::rewind(f_);
  }
  bool read(engine::FilteredWindow& w) { return std::fread(&w, sizeof w, 1, f_) == 1; }
  std::int64_t count() const { return count_; }

 private:
  ScratchFile file_;
  std::FILE* f_ = nullptr;
  std::int64_t count_ = 0;
};

void estimate_horizontal_bias(std::vector<drift::TiltSample> samples, engine::EngineConfig& ec, ProcessSummary& sum) {
  drift::HorizontalBiasOptions o;
  o.prior_sigma_mps2 = ec.horizontal_bias_mps2;
  char buf[160];
  std::snprintf(buf, sizeof buf, ec.sensor_correction ? "tumble prior 0 +- %.3g mGal" : "default prior 0 +- %.3g mGal (no tumble)",
                mgal_from_mps2(ec.horizontal_bias_mps2));
  o.prior_source = buf;
  // The field at the vehicle is smooth on the scale the output filter passes: knots 3 filter lengths
  // apart (900 s, 1.35 km at 1.5 m/s for the 300-s filter), 6 filter lengths of level flight either side
  // of each attitude event, one independent residual per filter length.
  o.knot_spacing_s = 3.0 * ec.filter_length_s;
  o.pad_s = 6.0 * ec.filter_length_s;
  o.correlation_s = ec.filter_length_s;
  o.max_gap_s = std::max(60.0, 3.0 * ec.output_interval_s);
  auto est = drift::estimate_horizontal_bias(samples, o);
  samples = {};
  for (const auto& w : est.warnings) sum.warnings.push_back(w);
  if (est.refused) {
    // The mission contradicts the prior: the leak keeps the plain σ_h·|d| form, σ_h widened to what the
    // data say, so the pitched outputs are flagged rather than wrong.
    ec.horizontal_bias_mps2 = std::max({ec.horizontal_bias_mps2, est.sigma_mps2[0], est.sigma_mps2[1]});
  }
  if (est.ran && !est.refused) {
    ec.horizontal_bias_set = true;
    ec.horizontal_bias_estimate_mps2[0] = est.b_mps2[0];
    ec.horizontal_bias_estimate_mps2[1] = est.b_mps2[1];
    for (int k = 0; k < 4; ++k) ec.horizontal_bias_cov_mps2sq[k] = est.cov_mps2sq[k];
    sum.horizontal_bias_applied = true;
  }
  sum.horizontal_bias = std::move(est);
}

}  // namespace

ProcessSummary process_mission(const ProcessConfig& config, const MissionInputs& inputs,
                               const std::optional<drift::CalibrationModel>& prior, const std::string& out_dir,
                               const PassProgress& progress) {
  const auto start = std::chrono::steady_clock::now();
  ProcessSummary sum;
  sum.config = config;
  sum.inputs = inputs;
  sum.out_dir = out_dir;
  // Every output is written under a ".partial" name and renamed only when the run is complete (at the
  // end, after the checks): a failed or killed run leaves nothing under a final name (staged_file.hpp).
  // The pass-1 cache of versions before this one had a name; a stale one from a killed run is removed.
  {
    std::error_code ec;
    std::filesystem::remove(std::filesystem::path(out_dir) / ".nav_pass1.auvgrav1", ec);
  }
  {
    // Up front, cheaply: a stream without a single sample (the span scan explains it).
    TriaxSample t0;
    NavSample n0;
    if (!open_mission_triax(inputs)->next(t0) || !open_mission_nav(inputs)->next(n0))
      throw std::runtime_error(explain_inputs(inputs, config.engine.nav_time_offset_s));
  }
  std::filesystem::create_directories(out_dir);
  if (config.engine.estimate_time_offset) {
    sum.time_offset = estimate_offset(config, inputs);
  } else {
    // Not asked to estimate the clock offset: check the configured one against the data all the same.
    // A reliable estimate more than kOffsetTolerance_s away is used instead, and said so: a wrong offset
    // turns every vertical acceleration into an error (0.5 s: 0.28 → 0.48 mGal RMS on the survey).
    constexpr double kOffsetTolerance_s = 0.05;
    const auto check = estimate_offset(config, inputs);
    if (check.reliable && std::abs(check.offset_s - config.engine.nav_time_offset_s) > kOffsetTolerance_s) {
      char buf[400];
      std::snprintf(buf, sizeof buf,
                    "the data show a nav-triax clock offset of %.3f s (correlation %.2f), the configured "
                    "nav_time_offset_s is %.3f s: using %.3f s; set nav_time_offset_s or estimate_time_offset: true",
                    check.offset_s, check.correlation, config.engine.nav_time_offset_s, check.offset_s);
      sum.warnings.push_back(buf);
      sum.time_offset = check;
    }
  }

  // Pass 1 keeps the navigation it parsed for pass 2 when it comes from CSV (parsing is most of the
  // cost of a nav line; the binary copy reads back ~15x faster, bit for bit). AUVGRAV_NO_NAV_CACHE=1: not.
  // The cache is a ScratchFile: unlinked from the folder at once, so that no exit, kill -9 included,
  // leaves it behind, and no later run can read a stale one.
  struct CacheFile {
    NavCache cache;
    std::optional<ScratchFile> file;
  } nav_cache;
  if (inputs.record.empty() && !inputs.nav.empty() && !is_binary_file(inputs.nav.front()) &&
      !std::getenv("AUVGRAV_NO_NAV_CACHE")) {
    nav_cache.file.emplace(out_dir, ".nav_pass1");
    nav_cache.cache.path = nav_cache.file->path();
  }

  // The tilt at which the fit's ties fixed b0 (FitReport::tie_up): pass 2's leak σ is relative to it.
  bool tilt_reference_set = false;
  double tilt_reference[2] = {0, 0};
  // Calibration: fitted (pass 1) to the ties and/or static periods, or the prior as it is, or none.
  const auto fit = config.calibration.fit;
  bool fitted = false;  // calibration.json is written with the track, at the end
  std::uint32_t calibration_flags = 0;  // OR-ed into every epoch (a calibration carried without a tie)
  const bool static_fit = fit == CalibrationPlan::Fit::kStatic || fit == CalibrationPlan::Fit::kTiesStatic;
  if ((fit == CalibrationPlan::Fit::kTies && !inputs.ties.empty()) || static_fit) {
    // The fit pass uses the offset estimated above (not estimated a second time).
    ProcessConfig fit_config = config;
    if (sum.time_offset) {
      fit_config.engine = engine_config(config, sum.time_offset);
      fit_config.engine.estimate_time_offset = false;
    }
    FitReport rep;
    try {
      rep = fit_mission_calibration(fit_config, inputs, prior, progress,
                                    nav_cache.cache.path.empty() ? nullptr : &nav_cache.cache);
    } catch (const std::runtime_error& e) {
      // The fit found no data: blame the inputs when their time stamps show why (input_checks.hpp).
      const std::string why = explain_inputs(inputs, engine_config(fit_config, sum.time_offset).nav_time_offset_s);
      if (why.empty()) throw;
      throw std::runtime_error(why + " (the calibration fit then failed: " + e.what() + ")");
    }
    sum.calibration = rep.model;
    sum.static_periods = rep.static_periods;
    sum.parameter_sources = rep.parameter_sources;
    if (rep.tie_up_set && sum.calibration.parameter(drift::Parameter::kB0).estimated) {
      tilt_reference_set = true;
      tilt_reference[0] = rep.tie_up[0];
      tilt_reference[1] = rep.tie_up[1];
    }
    const std::size_t n_static = static_cast<std::size_t>(std::count_if(
        rep.observations.begin(), rep.observations.end(),
        [](const drift::CalibrationObservation& o) { return o.source == drift::CalibrationObservation::Source::kStatic; }));
    std::string src;
    if (!rep.ties.empty())
      src = std::to_string(rep.ties.size()) + " tie(s) (" + std::to_string(rep.observations.size() - n_static) + " bins)";
    if (static_fit) {
      int n_used = 0;
      for (const auto& p : rep.static_periods) n_used += p.bins > 0 ? 1 : 0;
      src += std::string(src.empty() ? "" : " and ") + std::to_string(n_used) + " static period(s) in " +
             std::to_string(rep.static_groups) + " group(s) (" + std::to_string(n_static) + " bins)";
    }
    sum.calibration_source = "fitted to " + src +
                             (prior && !prior->is_none() ? ", thermal prior from the given calibration" : "");
    fitted = true;
  } else if (fit == CalibrationPlan::Fit::kTies && inputs.ties.empty() && !(prior && !prior->is_none())) {
    throw std::runtime_error("calibration.fit = ties but no ties file was given (--ties), and no calibration "
                             "(--calibration) either; give one, or set calibration.fit: none");
  } else if (prior && !prior->is_none() && inputs.ties.empty()) {
    // A calibration and no tie of this mission: it is carried from its own data (a bench's, days
    // before), so its level and drift rate may have changed since, as live assumes until a tie
    // (drift::carried_from_bench). Taken as it was, the main job's mission processed without its ties was
    // 4.7 mGal off with a sigma of 0.17 mGal and no flag; now its sigma carries the 5 mGal and its
    // outputs are flagged calibration provisional.
    sum.calibration = drift::carried_from_bench(
        *prior, kMps2PerMgal * drift::kBenchToMissionB0ChangeMgal,
        kMps2PerMgal * drift::kBenchToMissionB1ChangeMgalPerDay,
        "; carried to this mission without a tie (provisional)");
    sum.calibration_source = "given calibration file, extrapolated (provisional: no tie of this mission)";
    calibration_flags = engine::kFlagCalibrationProvisional;
    char buf[300];
    std::snprintf(buf, sizeof buf,
                  "no ties (--ties): the given calibration is carried to this mission with b0 +- %.3g mGal and b1 +- "
                  "%.3g mGal/day assumed; every output is flagged calibration provisional",
                  drift::kBenchToMissionB0ChangeMgal, drift::kBenchToMissionB1ChangeMgalPerDay);
    sum.warnings.push_back(buf);
  } else if (prior && !prior->is_none()) {
    sum.calibration = *prior;
    sum.calibration_source = "given calibration file";
  } else {
    sum.calibration_source = "none";
  }

  // Pass 2: the track.
  engine::EngineConfig ec = engine_config(config, sum.time_offset);
  if (tilt_reference_set) {
    ec.tilt_reference_set = true;
    ec.tilt_reference_up[0] = tilt_reference[0];
    ec.tilt_reference_up[1] = tilt_reference[1];
  }
  TrackWriterOptions track_options;
  track_options.staged = true;
  track_options.netcdf = netcdf_track_options(config, sum.calibration, sum.calibration_source, "auvgrav process");
  TrackWriterSet writers(out_dir, track_options);
  std::vector<double> speeds;
  const auto write_point = [&](const engine::TrackPoint& p) {
    writers.write(p);
    if (p.speed_mps > 0.05 && speeds.size() < 100000) speeds.push_back(p.speed_mps);
  };
  // With the horizontal-bias estimate, this pass runs without it and keeps its windows; the output
  // stage then runs again with it (TiltCollector, WindowFile).
  const bool estimate_bias = config.calibration.horizontal_bias;
  engine::EngineConfig run_ec = ec;
  run_ec.horizontal_bias_set = false;
  std::optional<TiltCollector> tilts;
  std::optional<WindowFile> windows;
  if (estimate_bias) {
    tilts.emplace(ec);
    windows.emplace(out_dir);
  }
  engine::Pipeline pipeline(estimate_bias ? run_ec : ec, sum.calibration, [&](const engine::TrackPoint& p) {
    if (tilts) {
      tilts->add(p);
    } else {
      write_point(p);
    }
  });
  if (windows) pipeline.set_window_tap([&](const engine::FilteredWindow& w) { windows->write(w); });
  if (calibration_flags != 0) pipeline.set_calibration(sum.calibration, calibration_flags);
  auto triax = open_mission_triax(inputs);
  const bool cached = nav_cache.cache.written;
  std::unique_ptr<NavSource> nav;
  if (cached) {
    nav = std::make_unique<BinaryNavReader>(std::vector<std::string>{nav_cache.cache.path});
  } else {
    nav = open_mission_nav(inputs);
  }
  // Text (and recorded) triax is parsed on a second core, a block ahead of the engine: −17 % wall time,
  // +6 % CPU from CSV at 20 Hz (README, Performance, "A reader thread"). Not binary: its reading costs
  // less than the hand-over. AUVGRAV_READ_THREAD=0: on this thread.
  std::optional<PrefetchTriaxSource> triax_ahead;
  const char* read_thread = std::getenv("AUVGRAV_READ_THREAD");
  const bool threaded_read = read_thread == nullptr || std::string(read_thread) != "0";
  if (threaded_read && dynamic_cast<const BinaryTriaxReader*>(triax.get()) == nullptr) triax_ahead.emplace(*triax);
  SpanTriaxSource triax_span(triax_ahead ? static_cast<TriaxSource&>(*triax_ahead) : *triax);
  SpanNavSource nav_span(*nav);
  feed_pipeline(pipeline, triax_span, nav_span, ec.nav_time_offset_s, progress);
  engine::RunCounters counters = pipeline.counters();
  if (estimate_bias) {
    estimate_horizontal_bias(std::move(tilts->samples), ec, sum);
    tilts.reset();
    if (windows->count() > 0) {
      engine::OutputStage stage = pipeline.output_stage(ec);
      windows->rewind();
      engine::FilteredWindow w;
      std::int64_t n = 0;
      while (windows->read(w)) {
        write_point(stage.emit(w));
        ++n;
      }
      if (n != windows->count())
        throw std::runtime_error("the scratch file of output windows read back " + std::to_string(n) + " of " +
                                 std::to_string(windows->count()) + " windows");
      counters.outputs = stage.outputs();
      counters.outputs_flagged = stage.outputs_flagged();
    }
    windows.reset();
  }
  writers.close();
  sum.counters = counters;
  sum.noise = pipeline.noise_estimates();
  for (std::string& w : navigation_warnings(sum.noise, ec, pipeline)) sum.warnings.push_back(std::move(w));
  sum.triax_reader = triax_ahead ? triax_ahead->stats() : triax->stats();
  sum.nav_reader = cached ? nav_cache.cache.stats : nav->stats();
  sum.outputs = writers.points();
  check_run_result(sum.counters, sum.outputs, triax_span.span(), sum.triax_reader, nav_span.span(), sum.nav_reader,
                   ec.nav_time_offset_s, triax_inputs_name(inputs), nav_inputs_name(inputs));
  sum.filter_taps = pipeline.filter_taps();
  sum.filter_delay_s = pipeline.filter_delay_s();
  if (sum.filter_taps > 0) {
    const double dt = pipeline.filter_length_s() / sum.filter_taps;
    const engine::LowPassDesign d(ec.filter_kind == engine::FilterKind::kBoxcar ? engine::LowPassKind::kBoxcar
                                                                               : engine::LowPassKind::kBlackman,
                                  ec.filter_length_s, dt);
    sum.filter_cutoff_3db_hz = d.cutoff_3db_hz();
  }
  if (!speeds.empty()) {
    std::nth_element(speeds.begin(), speeds.begin() + static_cast<std::ptrdiff_t>(speeds.size() / 2), speeds.end());
    sum.median_speed_mps = speeds[speeds.size() / 2];
  }
  sum.half_wavelength_m = sum.median_speed_mps * pipeline.filter_length_s() / 2.0;
  sum.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  sum.samples_per_s = sum.elapsed_s > 0 ? static_cast<double>(sum.counters.triax_in) / sum.elapsed_s : 0.0;
  // Complete: write the calibration and the summaries, then rename everything to its final name — the
  // track first, then its calibration, summary.txt and, last, summary.json (a summary.json beside a track
  // means the whole set is complete, from one run).
  const std::filesystem::path dir(out_dir);
  std::optional<StagedFile> cal_file;
  if (fitted) {
    cal_file.emplace((dir / "calibration.json").string());
    write_calibration(sum.calibration, cal_file->path());
  }
  StagedFile json_file((dir / "summary.json").string()), txt_file((dir / "summary.txt").string());
  write_summary_json(sum, json_file.path());
  {
    std::ofstream txt(txt_file.path());
    write_summary_text(sum, txt);
    txt.close();
    if (!txt) throw std::runtime_error("cannot write '" + txt_file.path() + "'");
  }
  writers.commit();
  if (cal_file) cal_file->commit();
  txt_file.commit();
  json_file.commit();
  return sum;
}

// ------------------------------------------------------------------------------------------ summary

namespace {

nlohmann::ordered_json reader_json(const ReaderStats& r) {
  nlohmann::ordered_json j;
  j["lines_read"] = r.lines_read;
  j["samples"] = r.samples;
  nlohmann::ordered_json bad = nlohmann::ordered_json::object();
  for (int i = 0; i < kBadLineReasons; ++i)
    if (r.bad[static_cast<std::size_t>(i)] > 0) bad[to_string(static_cast<BadLine>(i))] = r.bad[static_cast<std::size_t>(i)];
  j["bad_lines"] = bad;
  j["messages"] = r.messages;
  return j;
}

nlohmann::ordered_json calibration_json(const drift::CalibrationModel& m) {
  nlohmann::ordered_json j;
  for (auto p : drift::kAllParameters) {
    const auto e = m.parameter(p);
    const bool is_tau = p == drift::Parameter::kTau;
    const double scale = is_tau ? 1.0 : kMgalPerMps2;
    std::string unit = is_tau ? "day" : std::string(drift::parameter_unit(p));
    if (!is_tau) unit.replace(0, 5, "mGal");
    j[std::string(drift::parameter_name(p))] = {{"value", e.value * scale}, {"sigma", e.sigma * scale},
                                                 {"estimated", e.estimated}, {"unit", unit}};
  }
  j["t_ref_degC"] = m.t_ref_degC();
  j["residual_rms_mgal"] = mgal_from_mps2(m.residual_rms_mps2());
  j["n_observations"] = m.n_observations();
  j["warnings"] = m.warnings();
  return j;
}

nlohmann::ordered_json static_period_json(const StaticPeriodUse& u) {
  const auto& p = u.period;
  const auto& st = p.stats;
  return {{"start", models::format_iso8601_utc_ns(p.start_ns)},
          {"end", models::format_iso8601_utc_ns(p.end_ns)},
          {"duration_s", seconds_from_ns(p.end_ns - p.start_ns)},
          {"source", p.declared ? "declared" : "detected"},
          {"used", u.bins > 0},
          {"group", u.group},
          {"site", p.site},
          {"bins", u.bins},
          {"lat_deg", st.lat_deg},
          {"lon_deg", st.lon_deg},
          {"depth_m", st.depth_m},
          {"max_speed_mps", st.max_speed_mps},
          {"max_depth_range_m", st.max_depth_range_m},
          {"max_heading_range_deg", st.max_heading_range_deg},
          {"max_gravity_std_mgal", st.max_gravity_std_mgal},
          {"note", u.note}};
}

}  // namespace

std::vector<std::string> navigation_warnings(const engine::NoiseEstimates& noise, const engine::EngineConfig& config,
                                             const engine::Pipeline& pipeline) {
  std::vector<std::string> out;
  // The navigation noise the sigma uses is the data's; say when it disagrees with the configuration.
  const auto disagree = [&](const char* what, double est, double cfg, const char* unit) {
    if (!(cfg > 0) || (est <= 2.0 * cfg && est >= 0.5 * cfg)) return;
    char buf[300];
    std::snprintf(buf, sizeof buf, "the %s noise in the data is %.3g %s, the configuration says %.3g %s: sigma uses the data's",
                  what, est, unit, cfg, unit);
    out.push_back(buf);
  };
  if (noise.depth_estimated) disagree("pressure depth", noise.depth_noise_m, config.depth_noise_m, "m");
  if (noise.velocity_estimated) disagree("DVL velocity", noise.velocity_noise_mps, config.velocity_noise_mps, "m/s");
  // The depth noise's term of sigma on its own above 1 mGal: the track is honest but of little use, and
  // the cause is usually the chain's configuration, not the data. The vertical acceleration is the
  // depth's second difference over the navigation's step; only the sensor's IIR (modelled at
  // iir_corner_hz) smooths it before triax samples read it, and samples further apart than the step
  // take its noise in unsmoothed (aliased below the output filter's band).
  constexpr double kDepthNoiseWarning_mps2 = 1e-5;  // 1 mGal
  const double depth_term_mps2 = noise.depth_noise_m * noise.depth_noise_gain_mps2_per_m;
  if (depth_term_mps2 > kDepthNoiseWarning_mps2 && pipeline.filter_taps() > 0) {
    const double dt_triax = pipeline.filter_length_s() / static_cast<double>(pipeline.filter_taps());
    char buf[700];
    std::snprintf(buf, sizeof buf,
                  "the pressure depth's noise (%.3g m per fix%s) reaches every output at %.3g mGal through the "
                  "vertical acceleration (its second difference over %.3g s, the sensor IIR modelled at %.3g Hz%s, "
                  "triax samples %.3g s apart, the filter): sigma carries it. Check iir_corner_hz against the "
                  "sensor's own IIR, or log the triax at least as fast as the navigation",
                  noise.depth_noise_m, noise.depth_estimated ? ", estimated" : ", configured",
                  mgal_from_mps2(depth_term_mps2), seconds_from_ns(noise.nav_grid_step_ns), config.iir_corner_hz,
                  config.iir_corner_hz > 0 ? "" : ": not modelled", dt_triax);
    out.push_back(buf);
  }
  if (noise.nav_irregular_steps > 0) {
    out.push_back(std::to_string(noise.nav_irregular_steps) +
                  " navigation intervals are more than 25 % off the grid step of " +
                  std::to_string(seconds_from_ns(noise.nav_grid_step_ns)) +
                  " s (dropped fixes or jitter): the fixes were put on the uniform grid");
  }
  return out;
}

void write_summary_json(const ProcessSummary& s, const std::string& path) {
  nlohmann::ordered_json j;
  j["auvgrav_version"] = AUVGRAV_VERSION;
  j["inputs"] = {{"triax", s.inputs.triax}, {"nav", s.inputs.nav}, {"ties", s.inputs.ties}};
  const auto& c = s.counters;
  nlohmann::ordered_json rej = nlohmann::ordered_json::object();
  for (int i = 0; i < static_cast<int>(engine::Reject::kCount); ++i)
    rej[engine::to_string(static_cast<engine::Reject>(i))] = c.rejected[static_cast<std::size_t>(i)];
  j["samples"] = {{"triax_in", c.triax_in}, {"triax_used", c.triax_used}, {"nav_in", c.nav_in},
                  {"nav_used", c.nav_used},   {"rejected", rej},           {"triax_gaps", c.triax_gaps},
                  {"nav_gaps", c.nav_gaps}};
  j["readers"] = {{"triax", reader_json(s.triax_reader)}, {"nav", reader_json(s.nav_reader)}};
  const auto& e = s.config.engine;
  j["engine"] = {{"mode", engine::to_string(e.mode)},
                 {"iir_corner_hz", e.iir_corner_hz},
                 {"nav_time_offset_s", s.time_offset && s.time_offset->reliable ? s.time_offset->offset_s : e.nav_time_offset_s},
                 {"tide", e.tide},
                 {"water_density_kgm3", e.water_density_kgm3},
                 {"geoid_height_m", e.geoid_height_m}};
  if (s.time_offset) {
    j["time_offset_estimate"] = {{"offset_s", s.time_offset->offset_s},
                                 {"correlation", s.time_offset->correlation},
                                 {"reliable", s.time_offset->reliable},
                                 {"message", s.time_offset->message}};
  }
  j["navigation_noise"] = {{"depth_noise_m", s.noise.depth_noise_m},
                           {"depth_estimated", s.noise.depth_estimated},
                           {"velocity_noise_mps", s.noise.velocity_noise_mps},
                           {"velocity_estimated", s.noise.velocity_estimated},
                           {"attitude_noise_deg", deg_from_rad(s.noise.attitude_noise_rad)},
                           {"attitude_estimated", s.noise.attitude_estimated},
                           {"depth_noise_gain_mgal_per_m", mgal_from_mps2(s.noise.depth_noise_gain_mps2_per_m)},
                           {"nav_grid_step_s", seconds_from_ns(s.noise.nav_grid_step_ns)},
                           {"nav_irregular_steps", s.noise.nav_irregular_steps}};
  j["warnings"] = s.warnings;
  j["filter"] = {{"kind", engine::to_string(e.filter_kind)},
                 {"length_s", e.filter_length_s},
                 {"mode", engine::to_string(e.filter_mode)},
                 {"output_interval_s", e.output_interval_s},
                 {"taps", s.filter_taps},
                 {"delay_s", s.filter_delay_s},
                 {"cutoff_3db_hz", s.filter_cutoff_3db_hz},
                 {"median_speed_mps", s.median_speed_mps},
                 {"half_wavelength_m", s.half_wavelength_m}};
  j["calibration"] = calibration_json(s.calibration);
  j["calibration"]["source"] = s.calibration_source;
  j["calibration"]["fit"] = to_string(s.config.calibration.fit);
  if (!s.parameter_sources.empty()) {
    nlohmann::ordered_json ps = nlohmann::ordered_json::object();
    for (std::size_t k = 0; k < s.parameter_sources.size() && k < drift::kAllParameters.size(); ++k)
      ps[std::string(drift::parameter_name(drift::kAllParameters[k]))] = s.parameter_sources[k];
    j["calibration"]["parameter_sources"] = ps;
  }
  if (!s.static_periods.empty() || s.config.calibration.fit == CalibrationPlan::Fit::kStatic ||
      s.config.calibration.fit == CalibrationPlan::Fit::kTiesStatic) {
    nlohmann::ordered_json arr = nlohmann::ordered_json::array();
    for (const auto& u : s.static_periods) arr.push_back(static_period_json(u));
    j["calibration"]["static_periods"] = arr;
  }
  if (s.horizontal_bias) {
    const auto& h = *s.horizontal_bias;
    j["calibration"]["horizontal_bias"] = {
        {"bx_mgal", mgal_from_mps2(h.b_mps2[0])}, {"by_mgal", mgal_from_mps2(h.b_mps2[1])},
        {"bx_sigma_mgal", mgal_from_mps2(h.sigma_mps2[0])}, {"by_sigma_mgal", mgal_from_mps2(h.sigma_mps2[1])},
        {"correlation", h.sigma_mps2[0] > 0 && h.sigma_mps2[1] > 0 ? h.cov_mps2sq[1] / (h.sigma_mps2[0] * h.sigma_mps2[1]) : 0.0},
        {"source_bx", h.source[0]}, {"source_by", h.source[1]},
        {"applied", s.horizontal_bias_applied}, {"refused", h.refused},
        {"events", h.events}, {"windows", h.windows}, {"points", h.points},
        {"nuisance_parameters", h.nuisance_parameters}, {"n_effective", h.n_effective},
        {"residual_sigma_mgal", mgal_from_mps2(h.residual_sigma_mps2)},
        {"information_ratio", {h.information_ratio[0], h.information_ratio[1]}},
        {"chi2_vs_prior", h.chi2_vs_prior},
        {"field_step_sigma_mgal", mgal_from_mps2(h.field_step_sigma_mps2)},
        {"field_step_pairs", h.field_step_pairs}};
  }
  j["outputs"] = {{"points", s.outputs}, {"flagged", c.outputs_flagged}};
  j["performance"] = {{"elapsed_s", s.elapsed_s}, {"triax_samples_per_s", s.samples_per_s}};
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
  out << j.dump(2) << '\n';
}

void write_summary_text(const ProcessSummary& s, std::ostream& out) {
  const auto& c = s.counters;
  out << "auvgrav process — run summary\n";
  out << "  triax samples    in " << c.triax_in << ", used " << c.triax_used << "\n";
  out << "  nav samples      in " << c.nav_in << ", used " << c.nav_used << "\n";
  for (int i = 0; i < static_cast<int>(engine::Reject::kCount); ++i) {
    const auto n = c.rejected[static_cast<std::size_t>(i)];
    if (n > 0) out << "  rejected         " << engine::to_string(static_cast<engine::Reject>(i)) << ": " << n << "\n";
  }
  for (const auto* r : {&s.triax_reader, &s.nav_reader}) {
    for (int i = 0; i < kBadLineReasons; ++i) {
      const auto n = r->bad[static_cast<std::size_t>(i)];
      if (n > 0) out << "  bad input lines  " << (r == &s.triax_reader ? "triax " : "nav ") << to_string(static_cast<BadLine>(i)) << ": " << n << "\n";
    }
    for (const auto& m : r->messages) out << "                   " << m << "\n";
  }
  if (c.triax_gaps + c.nav_gaps > 0) out << "  gaps             triax " << c.triax_gaps << ", nav " << c.nav_gaps << "\n";
  if (s.time_offset)
    out << "  time offset      " << s.time_offset->offset_s << " s (correlation " << s.time_offset->correlation
        << (s.time_offset->reliable ? "" : ", NOT reliable: " + s.time_offset->message) << ")\n";
  out << "  mode             " << engine::to_string(s.config.engine.mode) << "\n";
  out << "  filter           " << engine::to_string(s.config.engine.filter_kind) << " " << s.config.engine.filter_length_s
      << " s, " << s.filter_taps << " taps, " << engine::to_string(s.config.engine.filter_mode) << ", −3 dB at "
      << s.filter_cutoff_3db_hz << " Hz, delay " << s.filter_delay_s << " s\n";
  out << "  resolution       " << s.half_wavelength_m << " m half-wavelength at " << s.median_speed_mps << " m/s\n";
  out << "  calibration      " << s.calibration_source << "\n";
  for (auto p : drift::kAllParameters) {
    const auto e = s.calibration.parameter(p);
    if (!e.estimated) continue;
    const bool tau = p == drift::Parameter::kTau;
    std::string unit = tau ? "day" : std::string(drift::parameter_unit(p));
    if (!tau) unit.replace(0, 5, "mGal");
    out << "                   " << drift::parameter_name(p) << " = " << (tau ? e.value : mgal_from_mps2(e.value)) << " ± "
        << (tau ? e.sigma : mgal_from_mps2(e.sigma)) << " " << unit << "\n";
  }
  for (std::size_t k = 0; k < s.parameter_sources.size() && k < drift::kAllParameters.size(); ++k)
    out << "  source of " << std::left << std::setw(6) << drift::parameter_name(drift::kAllParameters[k]) << " "
        << s.parameter_sources[k] << "\n";
  if (s.horizontal_bias) {
    const auto& h = *s.horizontal_bias;
    const char* axis[2] = {"bx", "by"};
    for (int k = 0; k < 2; ++k)
      out << "                   " << axis[k] << " = " << mgal_from_mps2(h.b_mps2[k]) << " ± "
          << mgal_from_mps2(h.sigma_mps2[k]) << " mGal (horizontal bias" << (s.horizontal_bias_applied ? ", removed" : ", not applied")
          << ")\n";
    for (int k = 0; k < 2; ++k)
      out << "  source of " << std::left << std::setw(6) << axis[k] << " " << h.source[k] << "\n";
  }
  for (const auto& u : s.static_periods) {
    const auto& p = u.period;
    out << "  static period    " << models::format_iso8601_utc_ns(p.start_ns).substr(0, 19) << " to "
        << models::format_iso8601_utc_ns(p.end_ns).substr(0, 19) << " ("
        << (p.declared ? "declared" : "detected") << ", " << seconds_from_ns(p.end_ns - p.start_ns) / 3600.0 << " h, depth "
        << p.stats.depth_m << " m, site " << p.site << ", group " << u.group << ", " << u.bins << " bins): " << u.note
        << "\n";
  }
  for (const auto& w : s.calibration.warnings()) out << "  warning          " << w << "\n";
  for (const auto& w : s.warnings) out << "warning            " << w << "\n";
  out << "  outputs          " << s.outputs << " points (" << c.outputs_flagged << " flagged)\n";
  out << "  time             " << s.elapsed_s << " s (" << s.samples_per_s << " triax samples/s)\n";
}

}  // namespace auvgrav::io
