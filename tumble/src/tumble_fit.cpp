// Tumble calibration: position detection and the Ceres fit (see tumble_fit.hpp).

#include "auvgrav/tumble/tumble_fit.hpp"

#include "auvgrav/models/conventions.hpp"
#include "auvgrav/models/normal_gravity.hpp"
#include "auvgrav/models/tide.hpp"
#include "auvgrav/models/time.hpp"

#include <ceres/ceres.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

namespace auvgrav::tumble {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::int64_t kNsPerDay = 86'400LL * kNsPerSecond;
// Solver units: mGal, ppm, µrad (sines × 1e6), mGal/K, mGal/day.
constexpr double kToSI[kTumbleParameters] = {1e-5, 1e-5, 1e-5, 1e-6, 1e-6, 1e-6, 1e-6, 1e-6, 1e-6,
                                             1e-5, 1e-5, 1e-5, 1e-5, 1e-5, 1e-5};
const char* const kNames[kTumbleParameters] = {"bias_x",    "bias_y",    "bias_z",    "scale_x",  "scale_y",
                                               "scale_z",   "alpha_yx",  "alpha_zx",  "alpha_zy", "thermal_x",
                                               "thermal_y", "thermal_z", "drift_x",   "drift_y",  "drift_z"};
const char* const kUnits[kTumbleParameters] = {"m/s^2", "m/s^2", "m/s^2", "1", "1", "1", "1", "1", "1",
                                               "m/s^2/K", "m/s^2/K", "m/s^2/K", "m/s^2/day", "m/s^2/day",
                                               "m/s^2/day"};

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

double median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// One position: (|A(m − b)| − g_ref)/σ, parameters in solver units.
struct PositionResidual {
  Eigen::Vector3d m;
  double dt_day, dtemp, g_ref, sigma;
  template <typename T>
  bool operator()(const T* p, T* r) const {
    models::TriaxErrorModel<T> em;
    for (int i = 0; i < 3; ++i) {
      em.bias_mps2[i] = (p[i] + p[12 + i] * T(dt_day) + p[9 + i] * T(dtemp)) * T(1e-5);
      em.scale[i] = p[3 + i] * T(1e-6);
      em.alpha[i] = p[6 + i] * T(1e-6);
    }
    const Eigen::Matrix<T, 3, 1> raw(T(m.x()), T(m.y()), T(m.z()));
    const Eigen::Matrix<T, 3, 1> f = em.true_from_raw(raw);
    r[0] = (f.norm() - T(g_ref)) / T(sigma);
    return true;
  }
};

// Gaussian prior on parameter k (solver units).
struct PriorResidual {
  int k;
  double value, sigma;
  template <typename T>
  bool operator()(const T* p, T* r) const {
    r[0] = (p[k] - T(value)) / T(sigma);
    return true;
  }
};

}  // namespace

const char* tumble_parameter_name(int k) { return (k >= 0 && k < kTumbleParameters) ? kNames[k] : "?"; }
const char* tumble_parameter_unit(int k) { return (k >= 0 && k < kTumbleParameters) ? kUnits[k] : "?"; }

double iir_settling_s(double corner_hz, double fraction) {
  if (!(corner_hz > 0) || !std::isfinite(corner_hz)) throw std::invalid_argument("iir_settling_s: corner_hz must be > 0");
  if (!(fraction > 0 && fraction < 1)) throw std::invalid_argument("iir_settling_s: fraction must be in (0, 1)");
  auto tail = [](double x) {  // e^{-x} Σ_{k<5} x^k/k!
    double term = 1, sum = 1;
    for (int k = 1; k < 5; ++k) {
      term *= x / k;
      sum += term;
    }
    return std::exp(-x) * sum;
  };
  double lo = 0, hi = 1;
  while (tail(hi) > fraction) hi *= 2;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (tail(mid) > fraction ? lo : hi) = mid;
  }
  return hi / (2 * kPi * corner_hz);
}

std::vector<StaticPosition> detect_positions(const std::vector<TriaxSample>& samples, const DetectOptions& o) {
  if (!(o.motion_threshold_mps2_per_s > 0)) throw std::invalid_argument("detect_positions: motion_threshold_mps2_per_s must be > 0");
  if (!(o.iir_corner_hz >= 0)) throw std::invalid_argument("detect_positions: iir_corner_hz must be >= 0");
  if (!(o.min_dwell_s > 0) || !(o.block_s > 0) || !(o.margin_before_s >= 0))
    throw std::invalid_argument("detect_positions: min_dwell_s and block_s must be > 0, margin_before_s >= 0");
  const double settle = std::isfinite(o.settle_s) ? o.settle_s
                        : o.iir_corner_hz > 0     ? iir_settling_s(o.iir_corner_hz, 1e-10)
                                                  : 0.0;
  if (!(settle >= 0)) throw std::invalid_argument("detect_positions: settle_s must be >= 0");
  const std::size_t n = samples.size();
  std::vector<char> moving(n, 0);
  for (std::size_t k = 1; k < n; ++k) {
    const double dt = seconds_from_ns(samples[k].t_ns - samples[k - 1].t_ns);
    if (!(dt > 0))
      throw std::invalid_argument("detect_positions: sample " + std::to_string(k) + " is not after the one before it");
    const Eigen::Vector3d d(samples[k].ax_mps2 - samples[k - 1].ax_mps2, samples[k].ay_mps2 - samples[k - 1].ay_mps2,
                            samples[k].az_mps2 - samples[k - 1].az_mps2);
    if (d.norm() / dt > o.motion_threshold_mps2_per_s || (samples[k].status & kTriaxStatusClipped) != 0) moving[k] = 1;
  }
  const auto settle_ns = static_cast<std::int64_t>(std::llround(settle * 1e9));
  const auto margin_ns = static_cast<std::int64_t>(std::llround(o.margin_before_s * 1e9));
  std::vector<StaticPosition> out;
  std::size_t k = 0;
  std::int64_t last_moving_t = INT64_MIN;  // none yet: the first run starts at the data's start
  while (k < n) {
    if (moving[k]) {
      last_moving_t = samples[k].t_ns;
      ++k;
      continue;
    }
    std::size_t e = k;
    while (e < n && !moving[e]) ++e;
    // The run [k, e): usable from last_moving + settle, to the next moving sample − margin.
    const std::int64_t t_from = last_moving_t == INT64_MIN ? samples[k].t_ns : last_moving_t + settle_ns;
    const std::int64_t t_to = e < n ? samples[e].t_ns - margin_ns : samples[e - 1].t_ns;
    std::vector<std::size_t> idx;
    for (std::size_t j = k; j < e; ++j)
      if (samples[j].t_ns >= t_from && samples[j].t_ns <= t_to) idx.push_back(j);
    if (!idx.empty() && seconds_from_ns(samples[idx.back()].t_ns - samples[idx.front()].t_ns) >= o.min_dwell_s) {
      StaticPosition p;
      p.t_start_ns = samples[idx.front()].t_ns;
      p.t_end_ns = samples[idx.back()].t_ns;
      double tsum = 0, temp = 0;
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (std::size_t j : idx) {
        sum += Eigen::Vector3d(samples[j].ax_mps2, samples[j].ay_mps2, samples[j].az_mps2);
        tsum += seconds_from_ns(samples[j].t_ns - p.t_start_ns);
        temp += samples[j].temp_degC;
      }
      const double nn = static_cast<double>(idx.size());
      p.mean_mps2 = sum / nn;
      p.temp_degC = temp / nn;
      p.t_mean_ns = p.t_start_ns + static_cast<std::int64_t>(std::llround(tsum / nn * 1e9));
      p.n_samples = static_cast<int>(idx.size());
      // Block means: their scatter / √(blocks) is the σ of the mean, correlated noise included.
      const auto block_ns = static_cast<std::int64_t>(std::llround(o.block_s * 1e9));
      std::vector<Eigen::Vector3d> blocks;
      Eigen::Vector3d bs = Eigen::Vector3d::Zero();
      int bn = 0;
      std::int64_t b0 = p.t_start_ns;
      for (std::size_t j : idx) {
        if (samples[j].t_ns - b0 >= block_ns && bn > 0) {
          blocks.push_back(bs / bn);
          bs.setZero();
          bn = 0;
          b0 = samples[j].t_ns;
        }
        bs += Eigen::Vector3d(samples[j].ax_mps2, samples[j].ay_mps2, samples[j].az_mps2);
        ++bn;
      }
      if (bn > 0) blocks.push_back(bs / bn);
      Eigen::Vector3d var = Eigen::Vector3d::Zero();
      if (blocks.size() >= 2) {
        Eigen::Vector3d bm = Eigen::Vector3d::Zero();
        for (const auto& b : blocks) bm += b;
        bm /= static_cast<double>(blocks.size());
        for (const auto& b : blocks) var += (b - bm).cwiseAbs2();
        var /= static_cast<double>(blocks.size() - 1) * static_cast<double>(blocks.size());
      }
      // Floor: the output quantum's rounding (3e-8 m/s² / √12) and 1e-9 m/s² of anything else.
      p.sigma_mps2 = (var.array() + 1e-18).sqrt().matrix();
      out.push_back(p);
    }
    k = e;
  }
  return out;
}

Eigen::Matrix3d TumbleCalibration::alignment_matrix() const { return models::alignment_from_model(model); }

Eigen::Vector3d TumbleCalibration::bias_mps2(std::int64_t t_ns, double temp_degC) const {
  const double dt_day = static_cast<double>(t_ns - t0_ns) / static_cast<double>(kNsPerDay);
  Eigen::Vector3d b;
  for (int i = 0; i < 3; ++i)
    b[i] = model.bias_mps2[i] + drift_mps2_per_day[i] * dt_day + thermal_mps2_per_K[i] * (temp_degC - t_ref_degC);
  return b;
}

Eigen::Vector3d TumbleCalibration::correct(const Eigen::Vector3d& raw, std::int64_t t_ns, double temp_degC) const {
  models::TriaxErrorModel<double> m = model;
  const Eigen::Vector3d b = bias_mps2(t_ns, temp_degC);
  for (int i = 0; i < 3; ++i) m.bias_mps2[i] = b[i];
  return m.true_from_raw(raw);
}

double TumbleCalibration::bias_sigma_mps2(int axis, std::int64_t t_ns, double temp_degC) const {
  if (axis < 0 || axis > 2) throw std::invalid_argument("bias_sigma_mps2: axis must be 0, 1 or 2");
  const double dt_day = static_cast<double>(t_ns - t0_ns) / static_cast<double>(kNsPerDay);
  Eigen::Matrix<double, kTumbleParameters, 1> g = Eigen::Matrix<double, kTumbleParameters, 1>::Zero();
  g[axis] = 1;
  g[9 + axis] = temp_degC - t_ref_degC;
  g[12 + axis] = dt_day;
  return std::sqrt(std::max(0.0, g.dot(covariance * g)));
}

TumbleCalibration fit_tumble(const std::vector<StaticPosition>& positions, const TumbleFitOptions& opt) {
  const int n = static_cast<int>(positions.size());
  if (opt.min_positions < 9) throw std::invalid_argument("fit_tumble: min_positions must be >= 9 (9 unknowns)");
  if (n < opt.min_positions)
    throw std::invalid_argument("fit_tumble: " + std::to_string(n) + " static positions; at least " +
                                std::to_string(opt.min_positions) +
                                " are needed for the 9 unknowns (3 biases, 3 scale factors, 3 non-orthogonality "
                                "angles): nothing can be resolved");
  if (!std::isfinite(opt.site.lat_deg) || std::abs(opt.site.lat_deg) > 90)
    throw std::invalid_argument("fit_tumble: site.lat_deg must be given, in [-90, 90]");
  if (!(opt.thermal_prior_sigma_mps2_per_K > 0) || !(opt.drift_prior_sigma_mps2_per_day > 0))
    throw std::invalid_argument("fit_tumble: the thermal and drift prior sigmas must be > 0");
  for (const auto& p : positions)
    if (!p.mean_mps2.allFinite() || !p.sigma_mps2.allFinite() || !std::isfinite(p.temp_degC) || p.mean_mps2.norm() < 1.0)
      throw std::invalid_argument("fit_tumble: a position is not finite or not in 1 G (|mean| < 1 m/s^2)");
  // Distinct directions (greedy clusters 5° apart).
  std::vector<Eigen::Vector3d> dirs;
  const double cos_sep = std::cos(rad_from_deg(opt.min_direction_separation_deg));
  bool any_offaxis[3] = {false, false, false};  // XY, XZ, YZ planes
  for (const auto& p : positions) {
    const Eigen::Vector3d u = p.mean_mps2.normalized();
    bool seen = false;
    for (const auto& d : dirs) seen = seen || d.dot(u) > cos_sep;
    if (!seen) dirs.push_back(u);
    const double lim = std::sin(rad_from_deg(10.0));
    if (std::abs(u.x()) > lim && std::abs(u.y()) > lim) any_offaxis[0] = true;
    if (std::abs(u.x()) > lim && std::abs(u.z()) > lim) any_offaxis[1] = true;
    if (std::abs(u.y()) > lim && std::abs(u.z()) > lim) any_offaxis[2] = true;
  }
  const int n_dirs = static_cast<int>(dirs.size());
  if (n_dirs < 9) {
    std::string what;
    if (!any_offaxis[0]) what += " alpha_yx (no up direction between X and Y)";
    if (!any_offaxis[1]) what += " alpha_zx (none between X and Z)";
    if (!any_offaxis[2]) what += " alpha_zy (none between Y and Z)";
    throw std::invalid_argument("fit_tumble: only " + std::to_string(n_dirs) + " distinct up directions (" +
                                num(opt.min_direction_separation_deg) + " deg apart) among " + std::to_string(n) +
                                " positions; at least 9 are needed." +
                                (what.empty() ? std::string() : " Cannot resolve:" + what));
  }

  TumbleCalibration cal;
  cal.positions = positions;
  cal.n_positions = n;
  cal.n_directions = n_dirs;
  cal.lat_deg = opt.site.lat_deg;
  cal.lon_deg = opt.site.lon_deg;
  cal.height_m = opt.site.height_m;
  if (std::isfinite(opt.site.g_mps2)) {
    if (std::abs(opt.site.g_mps2 - 9.8) > 0.1) throw std::invalid_argument("fit_tumble: site.g_mps2 must be within 0.1 of 9.8");
    cal.g_reference_mps2 = opt.site.g_mps2;
    cal.g_source = "given";
  } else {
    cal.g_reference_mps2 =
        models::NormalGravity::WGS84().gamma_mps2(opt.site.lat_deg, models::EllipsoidalHeight(opt.site.height_m));
    cal.g_source = "WGS84 normal gravity at " + num(opt.site.lat_deg) + " deg, " + num(opt.site.height_m) + " m";
  }
  cal.t0_ns = opt.t0_ns != std::numeric_limits<std::int64_t>::min() ? opt.t0_ns : positions.front().t_mean_ns;
  double tmean = 0, tmin = 1e300, tmax = -1e300;
  for (const auto& p : positions) {
    tmean += p.temp_degC / n;
    tmin = std::min(tmin, p.temp_degC);
    tmax = std::max(tmax, p.temp_degC);
  }
  cal.t_ref_degC = std::isfinite(opt.t_ref_degC) ? opt.t_ref_degC : tmean;

  // σ per position along its direction.
  std::vector<double> sig(n), gref(n), dt_day(n), dtemp(n);
  for (int k = 0; k < n; ++k) {
    const auto& p = positions[k];
    const Eigen::Vector3d u = p.mean_mps2.normalized();
    sig[k] = std::sqrt(u.cwiseAbs2().dot(p.sigma_mps2.cwiseAbs2()));
    if (!(sig[k] > 0)) sig[k] = 1e-9;
    double tide = 0;
    if (opt.site.tide) tide = models::longman_tide(p.t_mean_ns, opt.site.lat_deg, opt.site.lon_deg, opt.site.height_m).total_mps2;
    gref[k] = cal.g_reference_mps2 + tide;
    dt_day[k] = static_cast<double>(p.t_mean_ns - cal.t0_ns) / static_cast<double>(kNsPerDay);
    dtemp[k] = p.temp_degC - cal.t_ref_degC;
  }
  const double loss_scale = std::isfinite(opt.loss_scale_mps2) ? opt.loss_scale_mps2 : 3.0 * median(sig);
  if (!(loss_scale > 0)) throw std::invalid_argument("fit_tumble: loss_scale_mps2 must be > 0");

  double p[kTumbleParameters] = {0};
  for (int i = 0; i < 3; ++i) p[9 + i] = opt.thermal_prior_mps2_per_K[i] / 1e-5;
  const double sig_c = opt.thermal_prior_sigma_mps2_per_K / 1e-5, sig_r = opt.drift_prior_sigma_mps2_per_day / 1e-5;

  auto build = [&](ceres::Problem& problem, bool robust, std::vector<ceres::ResidualBlockId>* ids) {
    for (int k = 0; k < n; ++k) {
      auto* cost = new ceres::AutoDiffCostFunction<PositionResidual, 1, kTumbleParameters>(
          new PositionResidual{positions[k].mean_mps2, dt_day[k], dtemp[k], gref[k], sig[k]});
      ceres::LossFunction* loss = robust ? new ceres::HuberLoss(loss_scale / sig[k]) : nullptr;
      auto id = problem.AddResidualBlock(cost, loss, p);
      if (ids) ids->push_back(id);
    }
    for (int i = 0; i < 3; ++i) {
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PriorResidual, 1, kTumbleParameters>(
                                   new PriorResidual{9 + i, opt.thermal_prior_mps2_per_K[i] / 1e-5, sig_c}),
                               nullptr, p);
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PriorResidual, 1, kTumbleParameters>(
                                   new PriorResidual{12 + i, 0.0, sig_r}),
                               nullptr, p);
    }
  };

  // Observability of (b, s, α): the position rows of the Jacobian at the start, column-equilibrated.
  {
    ceres::Problem probe;
    std::vector<ceres::ResidualBlockId> ids;
    build(probe, false, &ids);
    ceres::Problem::EvaluateOptions eo;
    eo.residual_blocks = ids;
    ceres::CRSMatrix crs;
    probe.Evaluate(eo, nullptr, nullptr, nullptr, &crs);
    Eigen::MatrixXd j = Eigen::MatrixXd::Zero(crs.num_rows, 9);
    for (int r = 0; r < crs.num_rows; ++r)
      for (int q = crs.rows[r]; q < crs.rows[r + 1]; ++q)
        if (crs.cols[q] < 9) j(r, crs.cols[q]) = crs.values[q];
    for (int c = 0; c < 9; ++c) {
      const double nrm = j.col(c).norm();
      if (nrm > 0) j.col(c) /= nrm;
    }
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(j, Eigen::ComputeFullV);
    const auto& sv = svd.singularValues();
    const double rc = sv[0] > 0 ? sv[8] / sv[0] : 0.0;
    if (rc < 1e-6) {
      const Eigen::VectorXd v = svd.matrixV().col(8);
      const double vmax = v.cwiseAbs().maxCoeff();
      std::string names;
      for (int c = 0; c < 9; ++c)
        if (std::abs(v[c]) > 0.1 * vmax) names += std::string(names.empty() ? "" : ", ") + kNames[c];
      throw std::invalid_argument("fit_tumble: the positions cannot resolve " + names +
                                  " (reciprocal condition " + num(rc) +
                                  " < 1e-6): add positions that tilt gravity between the axes involved");
    }
    if (rc < 1e-4) cal.warnings.push_back("poorly conditioned design (reciprocal condition " + num(rc) + ")");
  }

  ceres::Problem problem;
  std::vector<ceres::ResidualBlockId> ids;
  build(problem, true, &ids);
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = 200;
  so.function_tolerance = 1e-14;
  so.gradient_tolerance = 1e-16;
  so.parameter_tolerance = 1e-14;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  if (!summary.IsSolutionUsable()) throw std::runtime_error("fit_tumble: the solver failed: " + summary.message);

  // Residuals, χ², down-weighted count.
  double ss = 0, chi2 = 0;
  cal.residuals_mps2.resize(n);
  for (int k = 0; k < n; ++k) {
    double r = 0;
    PositionResidual{positions[k].mean_mps2, dt_day[k], dtemp[k], gref[k], sig[k]}(p, &r);
    cal.residuals_mps2[k] = r * sig[k];
    ss += cal.residuals_mps2[k] * cal.residuals_mps2[k];
    chi2 += r * r;
    if (std::abs(cal.residuals_mps2[k]) > loss_scale) ++cal.n_downweighted;
  }
  cal.residual_rms_mps2 = std::sqrt(ss / n);
  const int dof = std::max(1, n - 9);
  cal.chi2_per_dof = chi2 / dof;

  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.null_space_rank = -1;
  co.min_reciprocal_condition_number = 1e-14;
  ceres::Covariance covariance(co);
  std::vector<std::pair<const double*, const double*>> blocks = {{p, p}};
  if (!covariance.Compute(blocks, &problem)) throw std::runtime_error("fit_tumble: ceres::Covariance failed");
  Eigen::Matrix<double, kTumbleParameters, kTumbleParameters, Eigen::RowMajor> cov;
  covariance.GetCovarianceBlock(p, p, cov.data());
  if (cal.chi2_per_dof > 1.0) {
    cov *= cal.chi2_per_dof;
    if (cal.chi2_per_dof > 4.0)
      cal.warnings.push_back("residuals exceed their stated sigma (reduced chi2 " + num(cal.chi2_per_dof) +
                             "); the covariance is scaled by it");
  }
  for (int a = 0; a < kTumbleParameters; ++a)
    for (int b = 0; b < kTumbleParameters; ++b) cal.covariance(a, b) = cov(a, b) * kToSI[a] * kToSI[b];
  // The reference gravity's σ: a common relative scale error of all three axes.
  if (opt.site.g_sigma_mps2 > 0) {
    const double rel = opt.site.g_sigma_mps2 / cal.g_reference_mps2;
    for (int a = 3; a < 6; ++a)
      for (int b = 3; b < 6; ++b) cal.covariance(a, b) += rel * rel;
  }
  for (int i = 0; i < 3; ++i) {
    cal.model.bias_mps2[i] = p[i] * kToSI[i];
    cal.model.scale[i] = p[3 + i] * kToSI[3 + i];
    cal.model.alpha[i] = p[6 + i] * kToSI[6 + i];
    cal.thermal_mps2_per_K[i] = p[9 + i] * kToSI[9 + i];
    cal.drift_mps2_per_day[i] = p[12 + i] * kToSI[12 + i];
  }
  for (int k = 0; k < kTumbleParameters; ++k) cal.source[k] = "tumble";
  for (int i = 0; i < 3; ++i) {
    const double sc = std::sqrt(cal.covariance(9 + i, 9 + i)) / opt.thermal_prior_sigma_mps2_per_K;
    if (sc > 0.5)
      cal.source[9 + i] = "prior (the data add little: sigma " + num(sc) + " x the prior's; temperature span " +
                          num(tmax - tmin) + " K)";
    const double sr = std::sqrt(cal.covariance(12 + i, 12 + i)) / opt.drift_prior_sigma_mps2_per_day;
    if (sr > 0.5) cal.source[12 + i] = "prior (the data add little: sigma " + num(sr) + " x the prior's)";
  }
  if (cal.n_downweighted > 0)
    cal.warnings.push_back(std::to_string(cal.n_downweighted) + " positions in the robust loss's outlier region");
  return cal;
}

}  // namespace auvgrav::tumble
