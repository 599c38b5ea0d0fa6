#pragma once
/// @file calibration.hpp
/// The sensor-error calibration of the triax's gravity output and its robust least-squares fit
/// (physics.md §5):
///
///   g_meas − g_true = b0 + b1·(t − t0)[day] + c·(T − T_ref) + d·dT/dt + a·(1 − exp(−(t − t0)/τ))
///
/// the linear daily drift and linear thermal correction the seed applies, plus the rate term (housing
/// lag) and the exponential settling of long seafloor deployments of flipping quartz triaxes.
/// SI inside: b0, a in m/s²; b1 in (m/s²)/day; c in (m/s²)/K; d in (m/s²)/(K/s); τ in days; T in degC.
/// The drift part is DriftModel, the thermal part ThermalModel (their headers); this header adds
/// the fit from what a user has (ties at known stations, static periods, a bench run, crossovers, an
/// earlier bench calibration as a prior) and the fitted value type the engine applies.
///
/// Observability (a parameter the data cannot determine is reported, never invented). Before
/// solving (unweighted, τ at its initial value, a at a nominal 1 mGal) and again at the solution
/// (with the robust-loss weights √ρ'), the whitened (1/σ) Jacobian of the residuals with respect to
/// the free parameters (and the group offsets) is column-equilibrated: each column scaled to unit
/// norm, except that a column whose regressor stays below a physical resolution floor — 1 µs in
/// t − t0, 1e-6 K in T − T_ref, 1e-9 K/s in dT/dt — counts as zero. Its singular values (square roots
/// of the eigenvalues of the equilibrated normal matrix) are computed. If σ_min / σ_max <
/// kMinReciprocalCondition = 1e-6 (condition number > 1e6), the parameters taking part in the
/// near-null direction (|component| > 0.1 × its largest) are identified and the lowest-priority of
/// them (priority b0 > b1 > c > d > a > τ; group offsets are never fixed) is fixed — b0, b1, c, d, a
/// at 0, τ at its initial value — and named in CalibrationModel::warnings() with the reason; with
/// FitOptions::strict the fit throws std::invalid_argument instead. The test repeats until the rest
/// is well conditioned; a failing ceres::Covariance::Compute is treated the same way. τ also counts
/// as not observable when it ends on its search bound, or when the settling amplitude is not
/// significant (|a| < 2σ_a: without settling in the data τ means nothing); a is then re-estimated
/// with τ fixed. A parameter that passes is estimated with its 1σ from ceres::Covariance, which may
/// still be large (a reciprocal condition number below 1e-4 adds a warning): observable is not the
/// same as useful; read the σ.

#include "auvgrav/drift/drift_model.hpp"
#include "auvgrav/thermal/thermal_model.hpp"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace auvgrav::drift {

/// One constraint on the sensor error at an epoch.
///
/// With group < 0 the reference is known: error_mps2 = g_meas − g_reference (a tie at a station of
/// known gravity, a bench run against the local gravity corrected for tide). Observations sharing a
/// group ≥ 0 have a common *unknown* reference, estimated as a nuisance offset: the readings of a
/// static period at a site of unknown gravity, or the two sides of a crossover (error_mps2 = the
/// line's value at the intersection; only differences within the group constrain the model). Any
/// common reference subtracted from all members of a group (e.g. normal gravity) does not matter.
struct CalibrationObservation {
  enum class Source { kTie, kStatic, kBench, kCrossover };

  std::int64_t t_ns = 0;      ///< epoch, ns UTC (conventions.hpp)
  double temp_degC = 0;       ///< sensor temperature T
  double dtemp_dt_Kps = 0;    ///< dT/dt, K/s (thermal::temperature_rate_Kps gives it from a series)
  double error_mps2 = 0;      ///< g_meas − g_reference, m/s²
  double sigma_mps2 = 0;      ///< 1σ of error_mps2, > 0
  Source source = Source::kTie;  ///< where it came from (reported in data_used; does not change the fit)
  std::int64_t group = -1;    ///< unknown-reference group (see above), −1 = known reference
};

/// The parameters of the model, in priority order (see the file comment).
enum class Parameter { kB0, kB1, kC, kD, kA, kTau };
inline constexpr int kNumParameters = 6;
inline constexpr std::array<Parameter, kNumParameters> kAllParameters = {
    Parameter::kB0, Parameter::kB1, Parameter::kC, Parameter::kD, Parameter::kA, Parameter::kTau};

/// "b0", "b1", "c", "d", "a", "tau": the names used in warnings and messages.
std::string_view parameter_name(Parameter p);
/// The SI unit of the parameter: "m/s^2", "m/s^2/day", "m/s^2/K", "m/s^2/(K/s)", "m/s^2", "day".
std::string_view parameter_unit(Parameter p);

/// Reciprocal condition-number threshold of the observability test (see the file comment).
inline constexpr double kMinReciprocalCondition = 1e-6;

/// One parameter of a CalibrationModel, SI (see parameter_unit).
struct ParameterEstimate {
  double value = 0;        ///< estimate, or the value it was fixed at when not estimated
  double sigma = 0;        ///< 1σ (√ of the covariance diagonal); 0 when not estimated
  bool estimated = false;  ///< false: fixed (not requested, or not observable — see warnings)
};

/// A fitted (or read, or empty) calibration. Value type: validated at construction, immutable after.
class CalibrationModel {
 public:
  /// Everything a calibration holds, for constructing one (the fit, the file reader).
  struct Contents {
    std::int64_t t0_ns = 0;    ///< epoch of t0 in the drift and settling terms
    double t_ref_degC = 0;     ///< reference temperature T_ref
    /// Values (and `estimated` flags) indexed by Parameter; sigma is ignored and taken from covariance.
    std::array<ParameterEstimate, kNumParameters> parameters{};
    /// Covariance of the parameters, SI, indexed by Parameter; rows/columns of parameters not
    /// estimated must be zero. Symmetric, non-negative diagonal.
    Eigen::Matrix<double, kNumParameters, kNumParameters> covariance =
        Eigen::Matrix<double, kNumParameters, kNumParameters>::Zero();
    double residual_rms_mps2 = 0;  ///< RMS of (model − error) over all observations
    int n_observations = 0;        ///< observations used
    int n_downweighted = 0;        ///< of them, in the robust loss's outlier region at the solution
    std::string data_used;         ///< free text: what the fit was made from
    std::vector<std::string> warnings;  ///< unobservable parameters, poor conditioning, σ mismatch
    /// Per parameter: the prior σ the fit used (0: none), and whether the value was held at the prior
    /// (not fitted; its σ is the prior's). Written to calibration.json; for the parameter sources.
    std::array<double, kNumParameters> prior_sigma{};
    std::array<bool, kNumParameters> held_at_prior{};
  };

  /// Validates: finite numbers; τ > 0; n_downweighted ∈ [0, n_observations]; covariance finite,
  /// symmetric (relative 1e-9), diagonal ≥ 0, zero outside the estimated parameters.
  /// @throws std::invalid_argument naming the field.
  explicit CalibrationModel(Contents contents);

  /// No calibration: all terms zero, nothing estimated, σ = 0 (the engine flags kFlagNoCalibration).
  static CalibrationModel none();
  /// True for none() (nothing estimated and all values zero).
  bool is_none() const;

  std::int64_t t0_ns() const { return c_.t0_ns; }
  double t_ref_degC() const { return c_.t_ref_degC; }
  /// Value, 1σ and status of one parameter, SI.
  ParameterEstimate parameter(Parameter p) const;
  /// Full covariance, SI, indexed by Parameter (zero rows/columns for fixed parameters).
  const Eigen::Matrix<double, kNumParameters, kNumParameters>& covariance() const { return c_.covariance; }
  /// The estimated parameters in Parameter order, and their covariance in that order.
  std::vector<Parameter> estimated_parameters() const;
  Eigen::MatrixXd estimated_covariance() const;
  double residual_rms_mps2() const { return c_.residual_rms_mps2; }
  int n_observations() const { return c_.n_observations; }
  int n_downweighted() const { return c_.n_downweighted; }
  const std::string& data_used() const { return c_.data_used; }
  const std::vector<std::string>& warnings() const { return c_.warnings; }
  const Contents& contents() const { return c_; }

  /// The drift part (b0, b1, a, τ) and the thermal part (c, d, T_ref) as the templated models.
  DriftModel<double> drift_model() const;
  thermal::ThermalModel<double> thermal_model() const;

  /// Days from t0 to t_ns.
  double elapsed_day(std::int64_t t_ns) const;
  /// Drift part b0 + b1·(t−t0) + a·(1 − e^{−(t−t0)/τ}), m/s². The settling term starts at t0 and is
  /// 0 before it (it is not continued backwards, where the exponential would grow without bound).
  double drift_error_mps2(std::int64_t t_ns) const;
  /// Thermal part c·(T − T_ref) + d·dT/dt, m/s².
  double thermal_error_mps2(double temp_degC, double dtemp_dt_Kps) const;
  /// Total sensor error, m/s²: the correction the engine subtracts from g_meas.
  double error_mps2(std::int64_t t_ns, double temp_degC, double dtemp_dt_Kps) const;
  /// 1σ of error_mps2 from the parameter covariance, √(gᵀ Σ g) with g = ∂error/∂parameters.
  double sigma_mps2(std::int64_t t_ns, double temp_degC, double dtemp_dt_Kps) const;
  /// drift_error_mps2, thermal_error_mps2 and sigma_mps2 in one call, bit for bit the same values (the
  /// engine's per-epoch call: one exponential and one parameter lookup instead of three of each).
  struct Evaluation {
    double drift_mps2 = 0, thermal_mps2 = 0, sigma_mps2 = 0;
  };
  Evaluation evaluate(std::int64_t t_ns, double temp_degC, double dtemp_dt_Kps) const;
  /// The gradient g used by sigma_mps2, SI, indexed by Parameter.
  Eigen::Matrix<double, kNumParameters, 1> gradient(std::int64_t t_ns, double temp_degC,
                                                    double dtemp_dt_Kps) const;

 private:
  Contents c_;
};

/// A Gaussian prior on one parameter, SI (parameter_unit): what is known before these data — a bench
/// calibration propagated to the mission, or a documented default for the sensor class
/// (io/process_config.hpp, calibration.prior). With a prior the fit is a MAP estimate: the parameter
/// can never be "not observable"; it stays near the prior where the data say little (compare the
/// posterior σ with the prior's: CalibrationModel::Contents::prior_sigma).
struct ParameterPrior {
  bool set = false;
  double value = 0;
  double sigma = 0;  ///< > 0 when set
};

/// How fit_calibration models and weighs the data.
struct FitOptions {
  enum class Loss { kNone, kHuber, kCauchy };

  bool drift_rate = true;     ///< estimate b1
  bool thermal = true;        ///< estimate c
  bool thermal_rate = false;  ///< estimate d
  bool settling = false;      ///< estimate a and τ
  Loss loss = Loss::kHuber;   ///< robust loss on each observation
  /// Residual (m/s², not whitened) where the robust loss leaves the quadratic region;
  /// NaN = 3 × the median observation sigma.
  double loss_scale_mps2 = std::numeric_limits<double>::quiet_NaN();
  /// T_ref; NaN = the mean temperature of the observations.
  double t_ref_degC = std::numeric_limits<double>::quiet_NaN();
  /// t0; INT64_MIN = the first observation. With settling it may not be after the first observation.
  std::int64_t t0_ns = std::numeric_limits<std::int64_t>::min();
  /// Initial τ (days), also its value when τ is fixed as not observable; NaN = span / 4. The fit
  /// also starts from span × {1/30, 1/10, 1/3, 1} and keeps the best; τ is bounded to
  /// [span / 1000, 100 × span].
  double tau_initial_day = std::numeric_limits<double>::quiet_NaN();
  /// Throw instead of fixing an unobservable requested parameter.
  bool strict = false;
  /// Optional earlier calibration (e.g. a bench fit) whose c and d (those it estimated, with their
  /// covariance) enter as a Gaussian prior on c and d, when this fit estimates them. b0, b1, a, τ
  /// are mission-specific and are not carried over.
  std::optional<CalibrationModel> thermal_prior;
  /// Free text prepended to the generated data_used summary.
  std::string data_used;
  /// Priors per parameter (Parameter order; b0's is usually left unset: the ties set the level).
  /// - a requested parameter with a prior is estimated MAP (prior residual (p − value)/σ);
  /// - a parameter not requested but with a prior is held at the prior value, and its prior variance
  ///   enters the covariance ("held at prior"), so that sigma carries it (e.g. drift_rate false: b1
  ///   from the bench, with the bench's σ and the change since);
  /// - a (the settling amplitude) with a prior is estimated MAP at τ = priors[τ].value even when
  ///   `settling` is false (τ then fixed): the settling is modelled as far as the data show it, and
  ///   its uncertainty is carried otherwise.
  /// thermal_prior, when given, supplies c and d instead (with their correlation).
  std::array<ParameterPrior, kNumParameters> priors{};
  /// Plausibility bounds |value| ≤ bound per parameter, SI (0 = none): an estimate beyond its bound is
  /// not believed; the parameter is held at its prior (or 0) and a warning says why.
  std::array<double, kNumParameters> plausible_abs{};
};

/// Fits the model to the observations: one AutoDiff residual per observation (whitened by its σ,
/// wrapped in the robust loss), one nuisance offset per group, Levenberg–Marquardt with DENSE_QR,
/// covariance from ceres::Covariance (at the solution, loss applied; it assumes the stated σ —
/// a warning says when the inlier residuals disagree with them by more than a factor 2).
/// @throws std::invalid_argument naming the field for bad input: no observations, non-finite
///         temp/rate/error/sigma, sigma ≤ 0, bad options (loss scale ≤ 0, tau_initial ≤ 0, t0 after
///         the first observation with settling, t0 more than 100 years from the data); and, with
///         strict, naming a requested parameter that is not observable.
/// @throws std::runtime_error when the solver fails to produce a usable solution.
CalibrationModel fit_calibration(const std::vector<CalibrationObservation>& observations,
                                 const FitOptions& options);

/// Default change of the drift rate b1 between a bench calibration and the mission, 1σ, mGal/day.
inline constexpr double kBenchToMissionB1ChangeMgalPerDay = 0.3;
/// Default change of the level b0 between the bench and the mission, 1σ, mGal: a quartz triax that is
/// powered down, shipped and restarted comes back with an offset of a few mGal (assumption; the
/// simulator's mission restarts the drift, which the bench extrapolated over 6 days misses by 4.9 mGal).
inline constexpr double kBenchToMissionB0ChangeMgal = 5.0;

/// A bench calibration carried to a mission it has no data of: var(b1) += b1_change², var(b0) +=
/// b0_change² (both marked estimated), each said in the warnings, and `note` appended to data_used.
/// Until a mission tie fixes b0, this is what the calibration's σ honestly is.
/// @param b0_change_mps2          1σ change of the level, m/s² (≥ 0)
/// @param b1_change_mps2_per_day  1σ change of the drift rate, m/s²/day (≥ 0)
/// @throws std::invalid_argument for a negative or non-finite change, or a none() calibration.
CalibrationModel carried_from_bench(const CalibrationModel& bench, double b0_change_mps2, double b1_change_mps2_per_day,
                                    const std::string& note);

}  // namespace auvgrav::drift
