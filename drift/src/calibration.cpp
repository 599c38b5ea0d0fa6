// Sensor-error calibration: the value type and the Ceres fit (see calibration.hpp, physics.md §5).

#include "auvgrav/drift/calibration.hpp"

#include "auvgrav/models/conventions.hpp"
#include "auvgrav/models/time.hpp"
#include "calibration_residuals.hpp"

#include <ceres/ceres.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace auvgrav::drift {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::int64_t kNsPerDay = 86'400LL * kNsPerSecond;
constexpr int kB0 = 0, kB1 = 1, kC = 2, kD = 3, kA = 4, kTau = 5;

/// Resolution floors of the regressors (solver units) below which a Jacobian column counts as zero in
/// the observability test: 1 µs in t − t0 (day), 1e-6 K in T − T_ref, 1e-9 K/s = 3.6e-6 K/h in dT/dt,
/// 1e-9 in the settling shape 1 − e^{−Δt/τ}, 1e-9 mGal/day in ∂/∂τ. b0 has none (its regressor is 1).
constexpr double kRegressorFloor[kNumParameters] = {0.0, 1e-6 / 86400.0, 1e-6, 3.6e-6, 1e-9, 1e-9};
/// A parameter takes part in a near-null direction when its component there exceeds this fraction of
/// the direction's largest component.
constexpr double kInvolvedComponent = 0.1;
/// Conditioning below which the fit warns that the estimates are poorly determined (but keeps them).
constexpr double kPoorReciprocalCondition = 1e-4;
/// More unknown-reference groups than this switch the solver and the covariance to sparse algebra.
constexpr int kSparseGroups = 20;

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

[[noreturn]] void bad(const std::string& field, const std::string& why) {
  throw std::invalid_argument("fit_calibration: " + field + ": " + why);
}

double median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  double m = *mid;
  if (v.size() % 2 == 0) m = 0.5 * (m + *std::max_element(v.begin(), mid));
  return m;
}

std::string_view source_name(CalibrationObservation::Source s) {
  switch (s) {
    case CalibrationObservation::Source::kTie: return "tie";
    case CalibrationObservation::Source::kStatic: return "static";
    case CalibrationObservation::Source::kBench: return "bench";
    case CalibrationObservation::Source::kCrossover: return "crossover";
  }
  return "?";
}

/// The solver value of a parameter expressed in its SI unit.
double si_from_block(int k, double v) { return v * detail::kBlockToSI[k]; }
double block_from_si(int k, double v) { return v / detail::kBlockToSI[k]; }

/// One robust-loss object per observation (threshold in whitened units, so that the transition is at
/// the same residual in m/s² for every observation). Ownership passes to the ceres::Problem.
ceres::LossFunction* make_loss(FitOptions::Loss loss, double scale_whitened) {
  switch (loss) {
    case FitOptions::Loss::kNone: return nullptr;
    case FitOptions::Loss::kHuber: return new ceres::HuberLoss(scale_whitened);
    case FitOptions::Loss::kCauchy: return new ceres::CauchyLoss(scale_whitened);
  }
  return nullptr;
}

/// The fit: owns the ceres::Problem and the parameter blocks.
class Fitter {
 public:
  Fitter(const std::vector<CalibrationObservation>& obs, const FitOptions& opt) : obs_(obs), opt_(opt) {
    validate_and_set_up();
    build_problem();
  }

  CalibrationModel run();

 private:
  struct Conditioning {
    double rcond = 1.0;        // σ_min/σ_max of the equilibrated Jacobian
    int blame = -1;            // parameter to fix, or −1 when well conditioned
    std::vector<int> involved; // model parameters in the near-null direction(s)
    bool offsets_involved = false;  // group offsets take part too
    bool zero_column = false;  // the blamed parameter's regressor is below its floor
  };

  void validate_and_set_up();
  bool use_sparse() const {
    return n_groups_ > kSparseGroups && (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE) ||
                                         ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::EIGEN_SPARSE));
  }
  static ceres::SparseLinearAlgebraLibraryType sparse_library() {
    return ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE) ? ceres::SUITE_SPARSE
                                                                                : ceres::EIGEN_SPARSE;
  }
  void build_problem();
  void reset_initial_values();
  double solve_once();
  void solve();
  Conditioning conditioning(bool robust_weights, double nominal_a_block, bool blame_smallest = false);
  std::string reason(int k, const Conditioning& cond) const;
  void fix(int k, const std::string& why);
  bool compute_covariance();
  CalibrationModel result();

  const std::vector<CalibrationObservation>& obs_;
  const FitOptions& opt_;

  // Set-up.
  std::int64_t t0_ns_ = 0, t_min_ns_ = 0, t_max_ns_ = 0;
  double t_ref_degC_ = 0, span_day_ = 0, tau_init_day_ = 1, tau_lo_ = 0, tau_hi_ = 0, loss_scale_mps2_ = 0;
  std::vector<int> group_index_;  // per observation, −1 or 0..n_groups−1
  int n_groups_ = 0;
  std::vector<std::string> notes_;  // extra data_used text

  // Problem.
  ceres::Problem problem_;
  double p_[kNumParameters] = {0, 0, 0, 0, 0, 1};
  std::vector<double> offsets_;
  double zero_offset_ = 0;  // constant block for known-reference observations
  std::array<bool, kNumParameters> free_{};
  std::vector<ceres::CostFunction*> costs_;
  std::vector<ceres::LossFunction*> losses_;
  std::vector<double> loss_scale_whitened_;
  ceres::CostFunction* prior_cost_ = nullptr;
  // Scalar priors (FitOptions::priors) in solver units; sigma 0 = none. held_: fixed at the prior value.
  std::array<double, kNumParameters> prior_value_{}, prior_sigma_{};
  std::array<bool, kNumParameters> held_{};
  std::array<double, kNumParameters> prior_sigma_report_{};  // solver units, thermal_prior included
  std::vector<std::string> warnings_;
  Eigen::MatrixXd covariance_block_;  // covariance of the free parameters, solver units
};

void Fitter::validate_and_set_up() {
  if (obs_.empty()) bad("observations", "no observations (need at least one)");
  std::map<std::int64_t, int> groups;
  double t_sum = 0;
  int n_temp = 0;
  t_min_ns_ = obs_.front().t_ns;
  t_max_ns_ = obs_.front().t_ns;
  std::vector<double> sigmas;
  sigmas.reserve(obs_.size());
  for (std::size_t i = 0; i < obs_.size(); ++i) {
    const auto& o = obs_[i];
    const std::string f = "observations[" + std::to_string(i) + "].";
    if (!std::isfinite(o.temp_degC)) bad(f + "temp_degC", "not finite (" + num(o.temp_degC) + ")");
    if (!std::isfinite(o.dtemp_dt_Kps)) bad(f + "dtemp_dt_Kps", "not finite (" + num(o.dtemp_dt_Kps) + ")");
    if (!std::isfinite(o.error_mps2)) bad(f + "error_mps2", "not finite (" + num(o.error_mps2) + ")");
    if (!std::isfinite(o.sigma_mps2) || !(o.sigma_mps2 > 0))
      bad(f + "sigma_mps2", "must be finite and > 0 (got " + num(o.sigma_mps2) + ")");
    if (o.group < -1) bad(f + "group", "must be -1 (known reference) or >= 0 (got " + std::to_string(o.group) + ")");
    t_min_ns_ = std::min(t_min_ns_, o.t_ns);
    t_max_ns_ = std::max(t_max_ns_, o.t_ns);
    t_sum += o.temp_degC;
    ++n_temp;
    sigmas.push_back(o.sigma_mps2);
    if (o.group >= 0) groups.emplace(o.group, static_cast<int>(groups.size()));
  }
  n_groups_ = static_cast<int>(groups.size());
  group_index_.resize(obs_.size(), -1);
  for (std::size_t i = 0; i < obs_.size(); ++i)
    if (obs_[i].group >= 0) group_index_[i] = groups.at(obs_[i].group);
  offsets_.assign(static_cast<std::size_t>(n_groups_), 0.0);

  // Differences of epochs are later taken in int64 ns; keep them far from overflow (±292 years).
  constexpr std::uint64_t kCentury_ns = 100ULL * 366ULL * static_cast<std::uint64_t>(kNsPerDay);
  const auto apart = [](std::int64_t lo, std::int64_t hi) {  // hi − lo for lo ≤ hi, without overflow
    return static_cast<std::uint64_t>(hi) - static_cast<std::uint64_t>(lo);
  };
  if (apart(t_min_ns_, t_max_ns_) > kCentury_ns) bad("observations", "span more than 100 years");
  if (opt_.t0_ns == std::numeric_limits<std::int64_t>::min()) {
    t0_ns_ = t_min_ns_;
  } else {
    t0_ns_ = opt_.t0_ns;
    const bool far = (t0_ns_ < t_min_ns_ && apart(t0_ns_, t_min_ns_) > kCentury_ns) ||
                     (t0_ns_ > t_max_ns_ && apart(t_max_ns_, t0_ns_) > kCentury_ns);
    if (far) bad("options.t0_ns", "more than 100 years from the observations");
    if (opt_.settling && t0_ns_ > t_min_ns_)
      bad("options.t0_ns", "with settling, t0 (" + models::format_iso8601_utc_ns(t0_ns_) +
                               ") may not be after the first observation (" +
                               models::format_iso8601_utc_ns(t_min_ns_) + "): the settling term starts at t0");
  }
  if (std::isnan(opt_.t_ref_degC)) {
    t_ref_degC_ = t_sum / n_temp;
  } else {
    if (!std::isfinite(opt_.t_ref_degC)) bad("options.t_ref_degC", "not finite (" + num(opt_.t_ref_degC) + ")");
    t_ref_degC_ = opt_.t_ref_degC;
  }
  if (std::isnan(opt_.loss_scale_mps2)) {
    loss_scale_mps2_ = 3.0 * median(sigmas);
  } else {
    if (!std::isfinite(opt_.loss_scale_mps2) || !(opt_.loss_scale_mps2 > 0))
      bad("options.loss_scale_mps2", "must be finite and > 0 (got " + num(opt_.loss_scale_mps2) + ")");
    loss_scale_mps2_ = opt_.loss_scale_mps2;
  }
  span_day_ = static_cast<double>(t_max_ns_ - t_min_ns_) / static_cast<double>(kNsPerDay);
  const double span_for_tau = std::max(span_day_, 1e-6);
  if (std::isnan(opt_.tau_initial_day)) {
    tau_init_day_ = span_day_ > 0 ? span_day_ / 4.0 : 1.0;
  } else {
    if (!std::isfinite(opt_.tau_initial_day) || !(opt_.tau_initial_day > 0))
      bad("options.tau_initial_day", "must be finite and > 0 (got " + num(opt_.tau_initial_day) + ")");
    tau_init_day_ = opt_.tau_initial_day;
  }
  for (int k = 0; k < kNumParameters; ++k) {
    const auto& pr = opt_.priors[static_cast<std::size_t>(k)];
    const std::string f = "options.priors." + std::string(parameter_name(kAllParameters[static_cast<std::size_t>(k)]));
    if (pr.set) {
      if (!std::isfinite(pr.value)) bad(f + ".value", "not finite (" + num(pr.value) + ")");
      if (!std::isfinite(pr.sigma) || !(pr.sigma > 0)) bad(f + ".sigma", "must be finite and > 0 (got " + num(pr.sigma) + ")");
      if (k == kTau && !(pr.value > 0)) bad(f + ".value", "tau must be > 0 day (got " + num(pr.value) + ")");
    }
    const double b = opt_.plausible_abs[static_cast<std::size_t>(k)];
    if (!std::isfinite(b) || b < 0) bad("options.plausible_abs", "must be finite and >= 0 (got " + num(b) + ")");
  }
  // With a prior on a (and settling not fitted), τ is the prior's value.
  if (!opt_.settling && opt_.priors[kA].set && opt_.priors[kTau].set) tau_init_day_ = opt_.priors[kTau].value;
  tau_lo_ = std::min(span_for_tau / 1000.0, tau_init_day_);
  tau_hi_ = std::max(100.0 * span_for_tau, tau_init_day_);
}

void Fitter::build_problem() {
  p_[kTau] = tau_init_day_;
  free_ = {true, opt_.drift_rate, opt_.thermal, opt_.thermal_rate, opt_.settling, opt_.settling};
  if (!opt_.settling) p_[kA] = 0.0;
  for (int k = 0; k < kNumParameters; ++k) {
    const auto& pr = opt_.priors[static_cast<std::size_t>(k)];
    if (!pr.set || k == kTau) continue;
    prior_value_[static_cast<std::size_t>(k)] = block_from_si(k, pr.value);
    prior_sigma_[static_cast<std::size_t>(k)] = block_from_si(k, pr.sigma);
  }
  // The settling amplitude with a prior is estimated (MAP) at the prior's τ even without `settling`.
  if (!opt_.settling && prior_sigma_[kA] > 0) free_[kA] = true;
  // Not requested but known: held at the prior, its variance carried (result()).
  for (int k : {kB1, kC, kD})
    if (!free_[static_cast<std::size_t>(k)] && prior_sigma_[static_cast<std::size_t>(k)] > 0) {
      held_[static_cast<std::size_t>(k)] = true;
      p_[k] = prior_value_[static_cast<std::size_t>(k)];
    }

  costs_.reserve(obs_.size());
  losses_.reserve(obs_.size());
  for (std::size_t i = 0; i < obs_.size(); ++i) {
    const auto& o = obs_[i];
    const double dt_day = static_cast<double>(o.t_ns - t0_ns_) / static_cast<double>(kNsPerDay);
    ceres::CostFunction* cost =
        detail::ObservationResidual::Create(dt_day, o.temp_degC, o.dtemp_dt_Kps, t_ref_degC_, o.error_mps2, o.sigma_mps2);
    const double scale_w = loss_scale_mps2_ / o.sigma_mps2;
    ceres::LossFunction* loss = make_loss(opt_.loss, scale_w);
    double* offset = group_index_[i] >= 0 ? &offsets_[static_cast<std::size_t>(group_index_[i])] : &zero_offset_;
    problem_.AddResidualBlock(cost, loss, &p_[kB0], &p_[kB1], &p_[kC], &p_[kD], &p_[kA], &p_[kTau], offset);
    costs_.push_back(cost);
    losses_.push_back(loss);
    loss_scale_whitened_.push_back(scale_w);
  }

  // Prior on c, d from an earlier calibration.
  if (opt_.thermal_prior && (opt_.thermal || opt_.thermal_rate)) {
    const CalibrationModel& prior = *opt_.thermal_prior;
    std::vector<int> idx;
    if (opt_.thermal && prior.parameter(Parameter::kC).estimated) idx.push_back(kC);
    if (opt_.thermal_rate && prior.parameter(Parameter::kD).estimated) idx.push_back(kD);
    if (idx.empty()) {
      warnings_.push_back("thermal_prior ignored: it estimated none of the thermal parameters this fit estimates");
    } else {
      const int m = static_cast<int>(idx.size());
      Eigen::MatrixXd cov(m, m);
      for (int r = 0; r < m; ++r)
        for (int q = 0; q < m; ++q)
          cov(r, q) = prior.covariance()(idx[static_cast<std::size_t>(r)], idx[static_cast<std::size_t>(q)]) /
                      (detail::kBlockToSI[idx[static_cast<std::size_t>(r)]] * detail::kBlockToSI[idx[static_cast<std::size_t>(q)]]);
      Eigen::LLT<Eigen::MatrixXd> llt_cov(cov);
      if (llt_cov.info() != Eigen::Success || !(cov.diagonal().minCoeff() > 0))
        bad("options.thermal_prior", "the covariance of its c/d is not positive definite");
      const Eigen::MatrixXd info = cov.inverse();
      Eigen::LLT<Eigen::MatrixXd> llt(info);
      const Eigen::MatrixXd R = llt.matrixU();  // info = RᵀR
      double c0 = 0, d0 = 0, r00 = 0, r01 = 0, r11 = 0;
      if (m == 2) {
        r00 = R(0, 0), r01 = R(0, 1), r11 = R(1, 1);
      } else if (idx[0] == kC) {
        r00 = R(0, 0);
      } else {
        r11 = R(0, 0);
      }
      c0 = block_from_si(kC, prior.parameter(Parameter::kC).value);
      d0 = block_from_si(kD, prior.parameter(Parameter::kD).value);
      prior_cost_ = detail::ThermalPriorResidual::Create(c0, d0, r00, r01, r11);
      problem_.AddResidualBlock(prior_cost_, nullptr, &p_[kC], &p_[kD]);
      for (int k : idx) prior_sigma_[static_cast<std::size_t>(k)] = 0;  // (no scalar prior on top)
      for (int k : idx) prior_sigma_report_[static_cast<std::size_t>(k)] = std::sqrt(cov(k == kC ? 0 : m - 1, k == kC ? 0 : m - 1));
      std::string names;
      for (int k : idx) names += std::string(names.empty() ? "" : ", ") + std::string(parameter_name(kAllParameters[static_cast<std::size_t>(k)]));
      notes_.push_back("Gaussian prior on " + names + " from an earlier calibration (t0 " +
                       models::format_iso8601_utc_ns(prior.t0_ns()) + ")");
    }
  }

  for (int k = 0; k < kNumParameters; ++k) {
    const double sg = prior_sigma_[static_cast<std::size_t>(k)];
    if (sg > 0) prior_sigma_report_[static_cast<std::size_t>(k)] = sg;
    if (sg > 0 && free_[static_cast<std::size_t>(k)])
      problem_.AddResidualBlock(detail::ScalarPriorResidual::Create(prior_value_[static_cast<std::size_t>(k)], sg), nullptr, &p_[k]);
  }
  {
    std::string names;
    for (int k = 0; k < kNumParameters; ++k)
      if (prior_sigma_[static_cast<std::size_t>(k)] > 0)
        names += std::string(names.empty() ? "" : ", ") + std::string(parameter_name(kAllParameters[static_cast<std::size_t>(k)])) +
                 (held_[static_cast<std::size_t>(k)] ? " (held)" : "");
    if (!names.empty()) notes_.push_back("Gaussian priors on " + names);
  }
  for (int k = 0; k < kNumParameters; ++k)
    if (!free_[static_cast<std::size_t>(k)]) problem_.SetParameterBlockConstant(&p_[k]);
  // The zero-offset block exists only if some observation has a known reference.
  if (std::any_of(group_index_.begin(), group_index_.end(), [](int g) { return g < 0; }))
    problem_.SetParameterBlockConstant(&zero_offset_);
  problem_.SetParameterLowerBound(&p_[kTau], 0, tau_lo_);
  problem_.SetParameterUpperBound(&p_[kTau], 0, tau_hi_);
}

void Fitter::reset_initial_values() {
  // A robust start: b0 from the median of the known-reference errors, each group offset from the
  // median of its members (mGal), everything else at zero (τ is set by the caller).
  std::vector<double> known;
  std::vector<std::vector<double>> grouped(static_cast<std::size_t>(n_groups_));
  for (std::size_t i = 0; i < obs_.size(); ++i) {
    const double e_mgal = mgal_from_mps2(obs_[i].error_mps2);
    if (group_index_[i] < 0)
      known.push_back(e_mgal);
    else
      grouped[static_cast<std::size_t>(group_index_[i])].push_back(e_mgal);
  }
  if (free_[kB0]) p_[kB0] = known.empty() ? 0.0 : median(known);
  for (int k : {kB1, kC, kD, kA})
    if (free_[static_cast<std::size_t>(k)]) p_[k] = prior_sigma_[static_cast<std::size_t>(k)] > 0 ? prior_value_[static_cast<std::size_t>(k)] : 0.0;
  for (std::size_t g = 0; g < grouped.size(); ++g) offsets_[g] = median(grouped[g]) - p_[kB0];
}

double Fitter::solve_once() {
  ceres::Solver::Options so;
  // DENSE_QR for the usual handful of parameters; with many group offsets (crossover networks) the
  // Jacobian is sparse and a sparse Cholesky of the normal equations is far faster.
  so.linear_solver_type = ceres::DENSE_QR;
  if (use_sparse()) {
    so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    so.sparse_linear_algebra_library_type = sparse_library();
  }
  so.max_num_iterations = 200;
  so.function_tolerance = 1e-12;
  so.gradient_tolerance = 1e-14;
  so.parameter_tolerance = 1e-12;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem_, &summary);
  if (!summary.IsSolutionUsable())
    throw std::runtime_error("fit_calibration: the solver did not produce a usable solution: " + summary.BriefReport());
  return summary.final_cost;
}

void Fitter::solve() {
  bool any_free = n_groups_ > 0;
  for (bool f : free_) any_free = any_free || f;
  if (!any_free) return;
  if (!free_[kTau]) {
    reset_initial_values();
    solve_once();
    return;
  }
  // τ enters nonlinearly: start from several time constants and keep the lowest cost.
  std::vector<double> starts = {tau_init_day_};
  for (double f : {1.0 / 30.0, 0.1, 1.0 / 3.0, 1.0}) {
    const double t = std::clamp(f * span_day_, tau_lo_, tau_hi_);
    if (std::none_of(starts.begin(), starts.end(), [&](double s) { return std::abs(s - t) <= 1e-9 * s; }))
      starts.push_back(t);
  }
  double best_cost = std::numeric_limits<double>::infinity();
  std::array<double, kNumParameters> best_p{};
  std::vector<double> best_offsets;
  for (double tau0 : starts) {
    reset_initial_values();
    p_[kTau] = tau0;
    const double cost = solve_once();
    if (cost < best_cost) {
      best_cost = cost;
      std::copy(std::begin(p_), std::end(p_), best_p.begin());
      best_offsets = offsets_;
    }
  }
  std::copy(best_p.begin(), best_p.end(), std::begin(p_));
  offsets_ = best_offsets;
}

Fitter::Conditioning Fitter::conditioning(bool robust_weights, double nominal_a_block, bool blame_smallest) {
  // Columns: the free model parameters, then all group offsets.
  std::vector<int> cols;
  for (int k = 0; k < kNumParameters; ++k)
    if (free_[static_cast<std::size_t>(k)]) cols.push_back(k);
  const int n_model = static_cast<int>(cols.size());
  const int n = n_model + n_groups_;
  Conditioning out;
  if (n_model == 0) return out;

  const double saved_a = p_[kA];
  if (!std::isnan(nominal_a_block)) p_[kA] = nominal_a_block;

  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(n, n);
  double base2 = 0;  // squared norm of the b0 column (for the regressor floors)
  double jac[7];
  double* jac_ptrs[7];
  for (int b = 0; b < 7; ++b) jac_ptrs[b] = &jac[b];
  std::vector<int> pos(7);
  std::vector<double> row(7);
  for (std::size_t i = 0; i < obs_.size(); ++i) {
    double* offset = group_index_[i] >= 0 ? &offsets_[static_cast<std::size_t>(group_index_[i])] : &zero_offset_;
    const double* params[7] = {&p_[0], &p_[1], &p_[2], &p_[3], &p_[4], &p_[5], offset};
    double r = 0;
    costs_[i]->Evaluate(params, &r, jac_ptrs);
    double w = 1.0;
    if (robust_weights && losses_[i] != nullptr) {
      double rho[3];
      losses_[i]->Evaluate(r * r, rho);
      w = std::sqrt(std::max(rho[1], 0.0));
    }
    base2 += (w * jac[kB0]) * (w * jac[kB0]);
    int m = 0;
    for (int c = 0; c < n_model; ++c) {
      pos[static_cast<std::size_t>(m)] = c;
      row[static_cast<std::size_t>(m++)] = w * jac[cols[static_cast<std::size_t>(c)]];
    }
    if (group_index_[i] >= 0) {
      pos[static_cast<std::size_t>(m)] = n_model + group_index_[i];
      row[static_cast<std::size_t>(m++)] = w * jac[6];
    }
    for (int u = 0; u < m; ++u)
      for (int v = 0; v < m; ++v)
        N(pos[static_cast<std::size_t>(u)], pos[static_cast<std::size_t>(v)]) += row[static_cast<std::size_t>(u)] * row[static_cast<std::size_t>(v)];
  }
  if (prior_cost_ != nullptr) {
    const double* params[2] = {&p_[kC], &p_[kD]};
    double r[2], jc[2], jd[2];
    double* jp[2] = {jc, jd};
    prior_cost_->Evaluate(params, r, jp);
    const int ic = free_[kC] ? static_cast<int>(std::find(cols.begin(), cols.end(), kC) - cols.begin()) : -1;
    const int id = free_[kD] ? static_cast<int>(std::find(cols.begin(), cols.end(), kD) - cols.begin()) : -1;
    for (int e = 0; e < 2; ++e) {
      if (ic >= 0) N(ic, ic) += jc[e] * jc[e];
      if (id >= 0) N(id, id) += jd[e] * jd[e];
      if (ic >= 0 && id >= 0) {
        N(ic, id) += jc[e] * jd[e];
        N(id, ic) += jc[e] * jd[e];
      }
    }
  }
  for (int c = 0; c < n_model; ++c) {
    const double sg = prior_sigma_[static_cast<std::size_t>(cols[static_cast<std::size_t>(c)])];
    if (sg > 0) N(c, c) += 1.0 / (sg * sg);
  }
  p_[kA] = saved_a;

  // Column equilibration with the resolution floors.
  const double base = std::sqrt(base2);
  Eigen::VectorXd scale(n);
  std::vector<bool> zero(static_cast<std::size_t>(n), false);
  for (int c = 0; c < n; ++c) {
    const double norm = std::sqrt(std::max(N(c, c), 0.0));
    const double floor = c < n_model ? base * kRegressorFloor[cols[static_cast<std::size_t>(c)]] : 0.0;
    zero[static_cast<std::size_t>(c)] = !(norm > floor);
    const double s = std::max(norm, floor);
    scale(c) = s > 0 ? 1.0 / s : 1.0;
  }
  const Eigen::MatrixXd Nn = scale.asDiagonal() * N * scale.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Nn);
  const Eigen::VectorXd lambda = eig.eigenvalues().cwiseMax(0.0);  // ascending
  const double lmax = lambda(n - 1);
  out.rcond = lmax > 0 ? std::sqrt(lambda(0) / lmax) : 0.0;

  const double thr2 = kMinReciprocalCondition * kMinReciprocalCondition;
  std::set<int> involved;
  for (int e = 0; e < n; ++e) {
    const bool singular = lmax <= 0 || lambda(e) < thr2 * lmax;
    if (!singular && !(blame_smallest && e == 0)) continue;
    const double vmax = eig.eigenvectors().col(e).cwiseAbs().maxCoeff();
    for (int c = 0; c < n_model; ++c)
      if (std::abs(eig.eigenvectors()(c, e)) > kInvolvedComponent * vmax) involved.insert(cols[static_cast<std::size_t>(c)]);
    // The offsets count together (many small components can carry the direction).
    if (n_groups_ > 0)
      out.offsets_involved = out.offsets_involved ||
                             eig.eigenvectors().col(e).tail(n_groups_).norm() > kInvolvedComponent * vmax;
    if (involved.empty()) {  // only offsets in the direction: blame the largest model component
      int best = 0;
      for (int c = 1; c < n_model; ++c)
        if (std::abs(eig.eigenvectors()(c, e)) > std::abs(eig.eigenvectors()(best, e))) best = c;
      involved.insert(cols[static_cast<std::size_t>(best)]);
    }
  }
  // A zero column is its own null direction even if the eigen-solver mixes it with others.
  for (int c = 0; c < n_model; ++c)
    if (zero[static_cast<std::size_t>(c)]) involved.insert(cols[static_cast<std::size_t>(c)]);
  if (involved.empty()) return out;
  out.involved.assign(involved.begin(), involved.end());
  out.blame = *involved.rbegin();  // lowest priority = highest index
  const auto it = std::find(cols.begin(), cols.end(), out.blame);
  out.zero_column = zero[static_cast<std::size_t>(it - cols.begin())];
  return out;
}

std::string Fitter::reason(int k, const Conditioning& cond) const {
  double tmin = obs_.front().temp_degC, tmax = tmin, rmin = obs_.front().dtemp_dt_Kps, rmax = rmin;
  bool all_grouped = true;
  for (const auto& o : obs_) {
    tmin = std::min(tmin, o.temp_degC), tmax = std::max(tmax, o.temp_degC);
    rmin = std::min(rmin, o.dtemp_dt_Kps), rmax = std::max(rmax, o.dtemp_dt_Kps);
    all_grouped = all_grouped && o.group >= 0;
  }
  std::string specific;
  switch (k) {
    case kB0:
      if (all_grouped) specific = "every observation has an unknown reference (group), so the group offsets absorb b0";
      break;
    case kB1:
      if (t_min_ns_ == t_max_ns_) specific = "all observations are at one epoch";
      break;
    case kC:
      if (tmax - tmin < 1e-6) specific = "the temperature is constant (" + num(tmin) + " degC)";
      break;
    case kD:
      if (rmax - rmin < 1e-9) specific = "dT/dt is constant (" + num(rmin) + " K/s)";
      break;
    default:
      specific = "the data span " + num(span_day_) + " days";
      break;
  }
  std::string others;
  for (int j : cond.involved)
    if (j != k) others += std::string(others.empty() ? "" : ", ") + std::string(parameter_name(kAllParameters[static_cast<std::size_t>(j)]));
  if (cond.offsets_involved) others += std::string(others.empty() ? "" : ", ") + "the group offsets";
  std::string generic;
  if (cond.zero_column)
    generic = "it has no effect on any residual";
  else if (!others.empty())
    generic = "indistinguishable from " + others + " in these data";
  else
    generic = "indistinguishable from the other terms in these data";
  generic += " (reciprocal condition number " + num(cond.rcond) + " < " + num(kMinReciprocalCondition) + ")";
  return specific.empty() ? generic : specific + "; " + generic;
}

void Fitter::fix(int k, const std::string& why) {
  const Parameter par = kAllParameters[static_cast<std::size_t>(k)];
  const double value = k == kTau ? tau_init_day_ : 0.0;
  const std::string msg = std::string(parameter_name(par)) + " not observable: " + why + "; fixed at " + num(value) +
                          " " + std::string(parameter_unit(par));
  if (opt_.strict) throw std::invalid_argument("fit_calibration: parameter " + msg);
  warnings_.push_back(msg);
  free_[static_cast<std::size_t>(k)] = false;
  p_[k] = value;
  problem_.SetParameterBlockConstant(&p_[k]);
  if (k == kA && free_[kTau]) fix(kTau, "the settling amplitude a is fixed at 0");
}

bool Fitter::compute_covariance() {
  std::vector<const double*> blocks;
  for (int k = 0; k < kNumParameters; ++k)
    if (free_[static_cast<std::size_t>(k)]) blocks.push_back(&p_[k]);
  const int m = static_cast<int>(blocks.size());
  covariance_block_ = Eigen::MatrixXd::Zero(m, m);
  if (m == 0) return true;
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  if (use_sparse()) {  // SPARSE_QR fails on a rank-deficient Jacobian, which our own test has excluded
    co.algorithm_type = ceres::SPARSE_QR;
    co.sparse_linear_algebra_library_type = sparse_library();
  }
  // Our own (equilibrated) test above decides observability; Ceres' check on the raw Jacobian is a
  // backstop against a numerically singular information matrix: σ_min/σ_max < 1e-9.
  co.min_reciprocal_condition_number = 1e-18;
  co.apply_loss_function = true;
  ceres::Covariance covariance(co);
  if (!covariance.Compute(blocks, &problem_)) return false;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> cov(m, m);
  if (!covariance.GetCovarianceMatrix(blocks, cov.data())) return false;
  if (!cov.allFinite()) return false;
  covariance_block_ = cov;
  return true;
}

CalibrationModel Fitter::run() {
  // 1. Before solving: the parameters that enter linearly (τ at its initial value, a at a nominal
  //    1 mGal so that the τ column is not trivially zero), unweighted.
  for (;;) {
    const Conditioning c = conditioning(false, free_[kA] ? 1.0 : kNaN);
    if (c.blame < 0) break;
    fix(c.blame, reason(c.blame, c));
  }
  // 2. Solve, then re-test at the solution with the robust weights; fix and re-solve as needed.
  for (int round = 0; round < 4 * kNumParameters; ++round) {
    solve();
    const Conditioning c = conditioning(true, kNaN);
    if (c.blame >= 0) {
      fix(c.blame, reason(c.blame, c));
      continue;
    }
    if (!compute_covariance()) {
      const Conditioning s = conditioning(true, kNaN, true);
      if (s.blame < 0) throw std::runtime_error("fit_calibration: ceres::Covariance failed with no parameter to blame");
      fix(s.blame, "ceres::Covariance could not invert the information matrix (the direction involving it is "
                   "numerically singular, reciprocal condition number " + num(s.rcond) + ")");
      continue;
    }
    if (free_[kTau]) {
      const double tau = p_[kTau];
      if (tau <= tau_lo_ * (1 + 1e-6) || tau >= tau_hi_ * (1 - 1e-6)) {
        fix(kTau, "the fit ran to its bound (" + num(tau) + " day of [" + num(tau_lo_) + ", " + num(tau_hi_) +
                      "]): the data do not resolve the settling time constant");
        continue;
      }
      // Index of a in the free list.
      int ia = 0;
      for (int k = 0; k < kA; ++k) ia += free_[static_cast<std::size_t>(k)] ? 1 : 0;
      const double sa = std::sqrt(std::max(covariance_block_(ia, ia), 0.0));
      if (!(std::abs(p_[kA]) > 2.0 * sa)) {
        fix(kTau, "the settling amplitude a = " + num(p_[kA]) + " +/- " + num(sa) +
                      " mGal is not significant (< 2 sigma), so tau is undetermined");
        continue;
      }
    }
    // Plausibility: an estimate beyond its bound is not believed (held at its prior, or 0).
    bool refit = false;
    for (int k = 0; k < kNumParameters; ++k) {
      const double bound = opt_.plausible_abs[static_cast<std::size_t>(k)];
      if (!(bound > 0) || !free_[static_cast<std::size_t>(k)]) continue;
      const double v = si_from_block(k, p_[k]);
      if (std::abs(v) <= bound) continue;
      const Parameter par = kAllParameters[static_cast<std::size_t>(k)];
      const bool has_prior = prior_sigma_[static_cast<std::size_t>(k)] > 0;
      const double back = has_prior ? prior_value_[static_cast<std::size_t>(k)] : (k == kTau ? tau_init_day_ : 0.0);
      warnings_.push_back(std::string(parameter_name(par)) + " implausible: the fit gave " + num(v) + " " +
                          std::string(parameter_unit(par)) + ", beyond the bound " + num(bound) +
                          " of this sensor class; held at " + (has_prior ? "its prior " : "") + num(si_from_block(k, back)) +
                          " instead (check the ties and the data)");
      free_[static_cast<std::size_t>(k)] = false;
      held_[static_cast<std::size_t>(k)] = has_prior;
      p_[k] = back;
      problem_.SetParameterBlockConstant(&p_[k]);
      if (k == kA && free_[kTau]) {
        free_[kTau] = false;
        p_[kTau] = tau_init_day_;
        problem_.SetParameterBlockConstant(&p_[kTau]);
      }
      refit = true;
    }
    if (refit) continue;
    if (c.rcond < kPoorReciprocalCondition)
      warnings_.push_back("poorly conditioned (reciprocal condition number " + num(c.rcond) +
                          "): the estimates are strongly correlated; read their sigmas and the covariance");
    return result();
  }
  throw std::runtime_error("fit_calibration: the observability checks did not settle");
}

CalibrationModel Fitter::result() {
  CalibrationModel::Contents out;
  out.t0_ns = t0_ns_;
  out.t_ref_degC = t_ref_degC_;
  std::vector<int> free_idx;
  for (int k = 0; k < kNumParameters; ++k) {
    out.parameters[static_cast<std::size_t>(k)].value = si_from_block(k, p_[k]);
    out.parameters[static_cast<std::size_t>(k)].estimated = free_[static_cast<std::size_t>(k)];
    if (free_[static_cast<std::size_t>(k)]) free_idx.push_back(k);
  }
  for (std::size_t u = 0; u < free_idx.size(); ++u)
    for (std::size_t v = 0; v < free_idx.size(); ++v)
      out.covariance(free_idx[u], free_idx[v]) = covariance_block_(static_cast<Eigen::Index>(u), static_cast<Eigen::Index>(v)) *
                                                  detail::kBlockToSI[free_idx[u]] * detail::kBlockToSI[free_idx[v]];
  // Held at the prior: estimated in the sense of carrying a σ — the prior's (correlations ignored).
  for (int k = 0; k < kNumParameters; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    out.prior_sigma[uk] = si_from_block(k, prior_sigma_report_[uk]);
    out.held_at_prior[uk] = held_[uk];
    if (held_[uk]) {
      out.parameters[uk].estimated = true;
      out.covariance(k, k) = std::pow(si_from_block(k, prior_sigma_[uk]), 2);
    }
  }
  out.covariance = 0.5 * (out.covariance + out.covariance.transpose()).eval();

  // Residuals at the solution.
  double ss_si = 0, ss_in = 0;
  int n_in = 0, n_down = 0;
  for (std::size_t i = 0; i < obs_.size(); ++i) {
    double* offset = group_index_[i] >= 0 ? &offsets_[static_cast<std::size_t>(group_index_[i])] : &zero_offset_;
    const double* params[7] = {&p_[0], &p_[1], &p_[2], &p_[3], &p_[4], &p_[5], offset};
    double r = 0;
    costs_[i]->Evaluate(params, &r, nullptr);
    ss_si += (r * obs_[i].sigma_mps2) * (r * obs_[i].sigma_mps2);
    if (opt_.loss != FitOptions::Loss::kNone && std::abs(r) > loss_scale_whitened_[i]) {
      ++n_down;
    } else {
      ss_in += r * r;
      ++n_in;
    }
  }
  const int n_free = static_cast<int>(free_idx.size()) + n_groups_;
  out.residual_rms_mps2 = std::sqrt(ss_si / static_cast<double>(obs_.size()));
  out.n_observations = static_cast<int>(obs_.size());
  out.n_downweighted = n_down;
  const int dof = n_in - n_free;
  if (dof >= 10) {
    const double ratio = std::sqrt(ss_in / dof);
    if (ratio > 2.0 || ratio < 0.5)
      warnings_.push_back("the inlier residuals are " + num(ratio) +
                          " times the stated observation sigmas: the reported sigmas assume the stated ones");
  }

  // data_used: what went in.
  std::map<std::string_view, int> by_source;
  double tmin = obs_.front().temp_degC, tmax = tmin;
  for (const auto& o : obs_) {
    ++by_source[source_name(o.source)];
    tmin = std::min(tmin, o.temp_degC), tmax = std::max(tmax, o.temp_degC);
  }
  std::ostringstream du;
  if (!opt_.data_used.empty()) du << opt_.data_used << "; ";
  du << obs_.size() << " observations (";
  bool first = true;
  for (const auto& [name, count] : by_source) {
    du << (first ? "" : ", ") << count << " " << name;
    first = false;
  }
  du << ")";
  if (n_groups_ > 0) du << " in " << n_groups_ << " unknown-reference groups plus known-reference ones";
  du << " from " << models::format_iso8601_utc_ns(t_min_ns_) << " to " << models::format_iso8601_utc_ns(t_max_ns_)
     << " (" << num(span_day_) << " days), temperature " << num(tmin) << " to " << num(tmax) << " degC";
  const char* loss_name = opt_.loss == FitOptions::Loss::kHuber ? "Huber" : opt_.loss == FitOptions::Loss::kCauchy ? "Cauchy" : "none";
  du << "; robust loss " << loss_name;
  if (opt_.loss != FitOptions::Loss::kNone) du << " at " << num(mgal_from_mps2(loss_scale_mps2_)) << " mGal";
  for (const auto& note : notes_) du << "; " << note;
  out.data_used = du.str();
  out.warnings = warnings_;
  return CalibrationModel(std::move(out));
}

}  // namespace

// ---------------------------------------------------------------------------------------------------

std::string_view parameter_name(Parameter p) {
  switch (p) {
    case Parameter::kB0: return "b0";
    case Parameter::kB1: return "b1";
    case Parameter::kC: return "c";
    case Parameter::kD: return "d";
    case Parameter::kA: return "a";
    case Parameter::kTau: return "tau";
  }
  return "?";
}

std::string_view parameter_unit(Parameter p) {
  switch (p) {
    case Parameter::kB0: return "m/s^2";
    case Parameter::kB1: return "m/s^2/day";
    case Parameter::kC: return "m/s^2/K";
    case Parameter::kD: return "m/s^2/(K/s)";
    case Parameter::kA: return "m/s^2";
    case Parameter::kTau: return "day";
  }
  return "?";
}

CalibrationModel::CalibrationModel(Contents contents) : c_(std::move(contents)) {
  const auto fail = [](const std::string& field, const std::string& why) {
    throw std::invalid_argument("CalibrationModel: " + field + ": " + why);
  };
  if (!std::isfinite(c_.t_ref_degC)) fail("t_ref_degC", "not finite");
  for (Parameter p : kAllParameters) {
    const auto& e = c_.parameters[static_cast<std::size_t>(p)];
    if (!std::isfinite(e.value)) fail(std::string(parameter_name(p)), "value not finite");
  }
  if (!(c_.parameters[static_cast<std::size_t>(Parameter::kTau)].value > 0)) fail("tau", "must be > 0 day");
  if (!std::isfinite(c_.residual_rms_mps2) || c_.residual_rms_mps2 < 0) fail("residual_rms_mps2", "must be finite and >= 0");
  if (c_.n_observations < 0) fail("n_observations", "must be >= 0");
  if (c_.n_downweighted < 0 || c_.n_downweighted > c_.n_observations)
    fail("n_downweighted", "must be in [0, n_observations]");
  const auto& C = c_.covariance;
  if (!C.allFinite()) fail("covariance", "not finite");
  for (int i = 0; i < kNumParameters; ++i) {
    const bool est_i = c_.parameters[static_cast<std::size_t>(i)].estimated;
    const std::string name_i(parameter_name(kAllParameters[static_cast<std::size_t>(i)]));
    if (C(i, i) < 0) fail("covariance", "negative variance of " + name_i);
    for (int j = 0; j < kNumParameters; ++j) {
      const bool est_j = c_.parameters[static_cast<std::size_t>(j)].estimated;
      const std::string name_j(parameter_name(kAllParameters[static_cast<std::size_t>(j)]));
      if ((!est_i || !est_j) && C(i, j) != 0)
        fail("covariance", "nonzero entry (" + name_i + ", " + name_j + ") of a parameter that is not estimated");
      const double tol = 1e-9 * std::sqrt(C(i, i) * C(j, j));
      if (std::abs(C(i, j) - C(j, i)) > tol) fail("covariance", "not symmetric at (" + name_i + ", " + name_j + ")");
    }
  }
  for (Parameter p : kAllParameters) {
    auto& e = c_.parameters[static_cast<std::size_t>(p)];
    const int k = static_cast<int>(p);
    e.sigma = e.estimated ? std::sqrt(C(k, k)) : 0.0;
  }
}

CalibrationModel CalibrationModel::none() {
  Contents c;
  c.parameters[static_cast<std::size_t>(Parameter::kTau)].value = 1.0;
  c.data_used = "none";
  return CalibrationModel(std::move(c));
}

bool CalibrationModel::is_none() const {
  for (Parameter p : kAllParameters) {
    const auto& e = c_.parameters[static_cast<std::size_t>(p)];
    if (e.estimated) return false;
    if (p != Parameter::kTau && e.value != 0) return false;
  }
  return true;
}

ParameterEstimate CalibrationModel::parameter(Parameter p) const { return c_.parameters[static_cast<std::size_t>(p)]; }

std::vector<Parameter> CalibrationModel::estimated_parameters() const {
  std::vector<Parameter> out;
  for (Parameter p : kAllParameters)
    if (c_.parameters[static_cast<std::size_t>(p)].estimated) out.push_back(p);
  return out;
}

Eigen::MatrixXd CalibrationModel::estimated_covariance() const {
  const auto est = estimated_parameters();
  const auto m = static_cast<Eigen::Index>(est.size());
  Eigen::MatrixXd out(m, m);
  for (Eigen::Index u = 0; u < m; ++u)
    for (Eigen::Index v = 0; v < m; ++v)
      out(u, v) = c_.covariance(static_cast<int>(est[static_cast<std::size_t>(u)]), static_cast<int>(est[static_cast<std::size_t>(v)]));
  return out;
}

DriftModel<double> CalibrationModel::drift_model() const {
  DriftModel<double> m;
  m.b0_mps2 = parameter(Parameter::kB0).value;
  m.b1_mps2_per_day = parameter(Parameter::kB1).value;
  m.a_mps2 = parameter(Parameter::kA).value;
  m.tau_day = parameter(Parameter::kTau).value;
  return m;
}

thermal::ThermalModel<double> CalibrationModel::thermal_model() const {
  thermal::ThermalModel<double> m;
  m.c_mps2_per_K = parameter(Parameter::kC).value;
  m.d_mps2_per_Kps = parameter(Parameter::kD).value;
  m.t_ref_degC = c_.t_ref_degC;
  return m;
}

double CalibrationModel::elapsed_day(std::int64_t t_ns) const {
  // Split to keep nanosecond resolution without overflow for any pair of valid epochs.
  const double whole = static_cast<double>(t_ns / kNsPerDay) - static_cast<double>(c_.t0_ns / kNsPerDay);
  const double rest = static_cast<double>(t_ns % kNsPerDay - c_.t0_ns % kNsPerDay) / static_cast<double>(kNsPerDay);
  return whole + rest;
}

double CalibrationModel::drift_error_mps2(std::int64_t t_ns) const {
  const double dt = elapsed_day(t_ns);
  DriftModel<double> m = drift_model();
  if (dt < 0) m.a_mps2 = 0;  // the settling starts at t0
  return m.error_mps2(dt);
}

double CalibrationModel::thermal_error_mps2(double temp_degC, double dtemp_dt_Kps) const {
  return thermal_model().error_mps2(temp_degC, dtemp_dt_Kps);
}

double CalibrationModel::error_mps2(std::int64_t t_ns, double temp_degC, double dtemp_dt_Kps) const {
  return drift_error_mps2(t_ns) + thermal_error_mps2(temp_degC, dtemp_dt_Kps);
}

Eigen::Matrix<double, kNumParameters, 1> CalibrationModel::gradient(std::int64_t t_ns, double temp_degC,
                                                                    double dtemp_dt_Kps) const {
  const double dt = elapsed_day(t_ns);
  const double a = parameter(Parameter::kA).value;
  const double tau = parameter(Parameter::kTau).value;
  Eigen::Matrix<double, kNumParameters, 1> g;
  const double e = dt >= 0 ? std::exp(-dt / tau) : 1.0;
  g << 1.0, dt, temp_degC - c_.t_ref_degC, dtemp_dt_Kps,
      dt >= 0 ? 1.0 - e : 0.0,                      // ∂/∂a
      dt >= 0 ? -a * dt * e / (tau * tau) : 0.0;    // ∂/∂τ of a·(1 − e^{−Δt/τ})
  return g;
}

double CalibrationModel::sigma_mps2(std::int64_t t_ns, double temp_degC, double dtemp_dt_Kps) const {
  const auto g = gradient(t_ns, temp_degC, dtemp_dt_Kps);
  return std::sqrt(std::max(0.0, g.dot(c_.covariance * g)));
}

CalibrationModel::Evaluation CalibrationModel::evaluate(std::int64_t t_ns, double temp_degC, double dtemp_dt_Kps) const {
  // The expressions of drift_error_mps2 (DriftModel::error_mps2), thermal_error_mps2
  // (ThermalModel::error_mps2), gradient and sigma_mps2, in their order: the same bits.
  const double dt = elapsed_day(t_ns);
  const auto value = [this](Parameter p) { return c_.parameters[static_cast<std::size_t>(p)].value; };  // (no copy: per epoch)
  const double b0 = value(Parameter::kB0), b1 = value(Parameter::kB1);
  const double a = value(Parameter::kA), tau = value(Parameter::kTau);
  const double c = value(Parameter::kC), d = value(Parameter::kD);
  const double e = std::exp(-dt / tau);
  Evaluation r;
  r.drift_mps2 = b0 + b1 * dt + (dt < 0 ? 0.0 : a) * (1.0 - e);
  r.thermal_mps2 = c * (temp_degC - c_.t_ref_degC) + d * dtemp_dt_Kps;
  Eigen::Matrix<double, kNumParameters, 1> g;
  const double eg = dt >= 0 ? e : 1.0;
  g << 1.0, dt, temp_degC - c_.t_ref_degC, dtemp_dt_Kps, dt >= 0 ? 1.0 - eg : 0.0, dt >= 0 ? -a * dt * eg / (tau * tau) : 0.0;
  r.sigma_mps2 = std::sqrt(std::max(0.0, g.dot(c_.covariance * g)));
  return r;
}

CalibrationModel fit_calibration(const std::vector<CalibrationObservation>& observations, const FitOptions& options) {
  Fitter fitter(observations, options);
  return fitter.run();
}

CalibrationModel carried_from_bench(const CalibrationModel& bench, double b0_change_mps2, double b1_change_mps2_per_day,
                                    const std::string& note) {
  if (bench.is_none()) throw std::invalid_argument("carried_from_bench: no calibration to carry");
  if (!(std::isfinite(b0_change_mps2) && b0_change_mps2 >= 0))
    throw std::invalid_argument("carried_from_bench: b0_change_mps2 must be finite and >= 0");
  if (!(std::isfinite(b1_change_mps2_per_day) && b1_change_mps2_per_day >= 0))
    throw std::invalid_argument("carried_from_bench: b1_change_mps2_per_day must be finite and >= 0");
  CalibrationModel::Contents c = bench.contents();
  const auto b1 = static_cast<std::size_t>(Parameter::kB1), b0 = static_cast<std::size_t>(Parameter::kB0);
  char buf[160];
  if (b1_change_mps2_per_day > 0) {
    c.parameters[b1].estimated = true;
    c.covariance(static_cast<Eigen::Index>(b1), static_cast<Eigen::Index>(b1)) +=
        b1_change_mps2_per_day * b1_change_mps2_per_day;
    std::snprintf(buf, sizeof buf,
                  "b1 variance inflated by (%.3g mGal/day)^2 for a change of the drift rate between the bench and "
                  "the mission (assumed)",
                  mgal_from_mps2(b1_change_mps2_per_day));
    c.warnings.emplace_back(buf);
  }
  c.parameters[b0].estimated = true;
  c.covariance(static_cast<Eigen::Index>(b0), static_cast<Eigen::Index>(b0)) += b0_change_mps2 * b0_change_mps2;
  std::snprintf(buf, sizeof buf,
                "b0 variance inflated by (%.3g mGal)^2 for a change of the level between the bench and the mission "
                "(assumed)",
                mgal_from_mps2(b0_change_mps2));
  c.warnings.emplace_back(buf);
  c.data_used += note;
  return CalibrationModel(c);
}

}  // namespace auvgrav::drift
