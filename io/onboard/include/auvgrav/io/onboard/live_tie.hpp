#pragma once
/// @file live_tie.hpp
/// The level (b0) of a bench calibration re-estimated onboard from the mission's own dock ties
/// (`auvgrav live --ties`, `replay --ties`): what a real mission has between a bench run days earlier and
/// the dive.
///
/// Model and assumptions (README "Onboard"):
///   - Until a tie has closed, the bench calibration is applied extrapolated to the mission ("provisional"):
///     its b1, c, d and their covariance as fitted, but the drift rate may change between the bench and
///     the mission (a power cycle, transport) by σ_Δb1 (default 0.3 mGal/day, 1σ; `--tie-b1-change-mgal-per-day`),
///     so var(b1) += σ_Δb1². Over Δt days from the bench's t0 that gives the extrapolated b0 an uncertainty
///     σ_Δb1·Δt (1.8 mGal after 6 days), which enters every output's sigma through the calibration covariance.
///     Epochs are flagged engine::kFlagCalibrationProvisional.
///   - Each tie (t_start..t_end, station g ± σ_tie) is collected with io::TieObservationCollector (the engine's
///     output low-pass, bins of calibration.average_s inside [t_start + margin, t_end − margin]). When the first
///     epoch after t_end arrives, the level is re-estimated at the tie: t0 moves to the bins' mean time t̄ and
///       b0 = Σ w_i (e_i − m(t_i, T_i, dT/dt_i)) / Σ w_i,  w_i = 1/σ_i²,
///     e_i = g at the sensor − tie g of bin i, m the bench model without b0 (b1·(t − t̄), c·(T − T_ref), d·dT/dt,
///     settling restarting at t̄ — the sensor was powered up for the mission). Its variance: the bins' σ with
///     the bins within one filter length counted as one (n_eff = span / filter length + 1, at most n), the
///     tie value's σ_tie², and the covariance of the bench terms it depends on (b0 = ē − Σ_k ∂m/∂p_k · p_k:
///     Σ' = A Σ Aᵀ, which also gives the cross-covariances with c, d). b1, c, d, a, τ keep their values.
///     The update applies from the next epoch on; epochs are no longer flagged provisional.
///   - A tie whose window gives no usable bins (no data, vehicle not there) is reported with a warning and the
///     calibration stays as it was (the provisional one keeps its extrapolation σ). A later tie updates again.
///   - Static rests detected on the fly (with `calibration.fit: static` or `ties+static`, the same keys and
///     detector as post-processing, engine/static_detector.hpp): the true gravity of a rest site is unknown,
///     so one rest says nothing about the level; a *revisit* of a site (within site_radius_m and
///     site_depth_tolerance_m of an earlier rest) does. Each rest is averaged in calibration.average_s bins
///     of the motion-corrected vertical gravity u = g at the sensor + free-water − γ (the static collector's
///     quantity), inside [start + margin, end − margin] less half a filter length. At a revisit the residual
///     means r̄ = mean(u − m(t, T, dT/dt)) of the two visits, with the calibration in force m, differ by
///       y = r̄₂ − r̄₁ = (ḡ₂ − ḡ₁)·δp + noise,   ḡ = mean ∂m/∂p over the visit's bins,
///     a linear observation of the parameter error δp in which b0 cancels. It updates the calibration as
///     one Kalman step: K = Σhᵀ/(hΣhᵀ + R), p += K·y, Σ = (I − K h) Σ, with R = var(r̄₁) + var(r̄₂) +
///     (kRestSiteGradientMps2PerM · distance)². var(r̄): the bins' scatter about the model over
///     n_eff = span / filter length + 1 independent values, at least the sensor noise through the bin. A
///     revisit whose y exceeds 5·√(hΣhᵀ + R) is not used and says why (the vehicle was not where it was,
///     or the site's gravity differs). The update applies from the next epoch (flags as before: provisional
///     until a tie).
/// Deterministic: a function of the epoch sequence only, so replay reproduces live bit for bit.

#include "auvgrav/drift/calibration.hpp"
#include "auvgrav/engine/pipeline.hpp"
#include "auvgrav/engine/static_detector.hpp"
#include "auvgrav/io/mission/mission_processing.hpp"
#include "auvgrav/io/config/process_config.hpp"
#include "auvgrav/models/samples.hpp"

#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace auvgrav::io {

/// Default between-calibration change of the drift rate, 1σ (see the file comment).
inline constexpr double kDefaultB1ChangeMgalPerDay = drift::kBenchToMissionB1ChangeMgalPerDay;
/// Default change of the level b0 between the bench and the mission, 1σ (drift::carried_from_bench).
/// Until a mission tie, the outputs carry it in sigma and are flagged calibration provisional.
inline constexpr double kDefaultB0ChangeMgal = drift::kBenchToMissionB0ChangeMgal;

/// Assumed horizontal gravity gradient between two visits of a rest site, (m/s²)/m: 1 mGal/km, 1σ (a
/// typical anomaly gradient; within the 100-m site radius it is at most 0.1 mGal). Enters R of a revisit.
inline constexpr double kRestSiteGradientMps2PerM = 1e-5 / 1000.0;

/// One static rest live detected, and what it did.
struct LiveRestUse {
  engine::StaticPeriod period;   ///< as detected (epoch times, mean position)
  int site = -1;                 ///< site index, in order of first visit
  int bins = 0;                  ///< average_s bins inside the usable window
  bool used = false;             ///< a revisit that updated the calibration
  std::int64_t applied_from_t_ns = 0;  ///< the epoch after which the update applies
  double innovation_mps2 = 0, innovation_sigma_mps2 = 0;  ///< y and √(hΣhᵀ + R) of a revisit
  double b1_before_mps2_per_day = 0, b1_before_sigma = 0, b1_after_mps2_per_day = 0, b1_after_sigma = 0;
  std::string note;              ///< what was done, or why not
};

/// One tie as live used it.
struct LiveTieUse {
  GravityTie tie;
  bool closed = false;        ///< its window has ended in the data
  bool used = false;          ///< it gave a b0
  std::int64_t epochs = 0;    ///< filtered epochs inside the usable window
  int bins = 0;               ///< average_s bins
  std::int64_t applied_from_t_ns = 0;  ///< the epoch after which the new calibration applies
  double b0_before_mps2 = 0, b0_before_sigma_mps2 = 0;  ///< level b0 + b1·(t − t0) + settling at t̄, and its 1σ
  double b0_after_mps2 = 0, b0_after_sigma_mps2 = 0;    ///< the re-estimated b0 at t̄ (the new t0)
  std::int64_t t_ns = 0;      ///< t̄, the bins' mean time (the new t0)
  bool up_set = false;        ///< the tie's mean up direction (sensor frame) is known: the leak's reference
  double up[2] = {0, 0};
  std::string note;           ///< what was done, or why not
};

class LiveTieCalibration {
 public:
  /// @param bench   the bench calibration (not none)
  /// @param ties    the mission's ties (any order)
  /// @param b1_change_mps2_per_day  σ_Δb1, (m/s²)/day, ≥ 0
  /// @throws std::invalid_argument for a none calibration or a negative/non-finite σ_Δb1.
  LiveTieCalibration(const drift::CalibrationModel& bench, std::vector<GravityTie> ties, const ProcessConfig& config,
                     double b1_change_mps2_per_day);
  ~LiveTieCalibration();

  /// The calibration to start with: the bench one with var(b1) += σ_Δb1² and var(b0) += (kDefaultB0ChangeMgal)².
  const drift::CalibrationModel& provisional() const { return provisional_; }
  /// The calibration in force (provisional until a tie was used).
  const drift::CalibrationModel& current() const { return current_; }
  /// True once a tie gave a b0.
  bool updated() const { return updated_; }

  /// Feed every epoch (the pipeline's EpochTap). Returns the tie index when a tie closed with this epoch
  /// and gave a new calibration (current()), to apply from the next epoch; a tie that closed without usable
  /// bins returns nothing (ties()[i].note says why).
  std::optional<std::size_t> on_epoch(const engine::EpochTerms& e);
  /// True (once) when a static-rest revisit updated current() during the last on_epoch.
  bool take_rest_update() {
    const bool u = rest_updated_;
    rest_updated_ = false;
    return u;
  }
  /// Rests detected so far (calibration.fit static or ties+static); empty when rests are off.
  const std::vector<LiveRestUse>& rests() const { return rests_; }
  bool rests_enabled() const { return rest_detector_ != nullptr; }
  /// Ties whose window had not ended when the data did: noted as not closed.
  void finish();

  const std::vector<LiveTieUse>& ties() const { return uses_; }
  /// Ties closed so far (a tie closed by epoch e has applied_from_t_ns == e.t_ns).
  std::size_t closed_count() const { return n_closed_; }
  double b1_change_mps2_per_day() const { return b1_change_; }

 private:
  void close(std::size_t i);
  struct RestBin {
    std::int64_t start_ns = 0, first_ns = 0, last_ns = 0;
    double sum_u = 0, sum_t = 0, sum_temp = 0, sum_dtemp = 0;
    std::int64_t n = 0;
  };
  struct RestSample {  // one closed bin: its means
    std::int64_t t_ns, first_ns, last_ns;
    double u, temp, dtemp;
  };
  struct RestVisit {
    int site;
    double lat_deg, lon_deg, depth_m;
    std::vector<RestSample> bins;
  };
  void rest_filtered(std::int64_t t_ns, double u, double temp, double dtemp);
  void close_rest(const engine::StaticPeriod& p, std::int64_t t_epoch_ns);
  // r̄, var(r̄) and ḡ of a visit under the calibration in force.
  void visit_stats(const RestVisit& v, double& r_mean, double& r_var,
                   Eigen::Matrix<double, drift::kNumParameters, 1>& g_mean) const;
  std::unique_ptr<engine::StaticDetector> rest_detector_;
  std::unique_ptr<EpochLowPass> rest_lp_;
  RestBin rest_bin_;
  std::deque<RestSample> rest_recent_;  // closed bins not older than the detector's open candidate
  std::vector<RestVisit> visits_;       // the latest visit of each site
  std::vector<LiveRestUse> rests_;
  std::size_t rests_seen_ = 0;
  bool rest_updated_ = false;
  double noise_floor_mps2_ = 0;
  drift::CalibrationModel provisional_, current_;
  bool updated_ = false;
  std::size_t n_closed_ = 0;
  double b1_change_;
  ProcessConfig config_;
  std::vector<LiveTieUse> uses_;
  std::vector<std::unique_ptr<TieObservationCollector>> collectors_;
};

}  // namespace auvgrav::io
