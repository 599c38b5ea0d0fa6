#pragma once
/// @file simulator.hpp
/// The synthetic-mission simulator: a Scenario in, triax / navigation / tie / truth samples out, streamed
/// to a sink in time order (bounded memory, whatever the mission length). Deterministic for a seed.
///
/// Physics, independent of the engine's correction code:
///   - The trajectory (speed, course, depth profiles from the plan, plus band-limited heave, attitude
///     and shaking) is evaluated with second-order automatic differentiation (jet2.hpp), so the sensor's
///     ECEF position r(t) comes with exact ṙ and r̈ (lever arm included through the attitude).
///   - Specific force in ECEF:  f_e = r̈ + 2ω×ṙ + ω×(ω×r) − G(r) − δg_water − δg_anomaly − δg_tide,
///     G = WGS84 gravitation (GeographicLib NormalGravity::V0). Inside the water column the magnitude of
///     normal gravity follows the free-water gradient (models::WaterColumn), not the exterior field
///     continued downward: δg_water scales the normal-gravity vector to γ(N) + (0.3086 − 4πGρ_w)·d.
///     Anomaly: prisms + point masses (models/prism.hpp) + a regional gradient; tide: Longman (1959).
///   - f_e is rotated to ENU at the navigation point, to body with the true attitude, to the sensor with
///     the mount rotation, then the sensor error model is applied (bias, scale, misalignment, drift +
///     settling, thermal, white + flicker noise), clipping at full scale, the 5-stage IIR at the internal
///     rate, decimation to the log rate, quantisation.
///   - Navigation samples are the truth at the nav reference point plus the navigation error model, at
///     the nav rate, stamped with the nav clock (true time + time_offset_s).

#include "auvgrav/models/samples.hpp"
#include "auvgrav/scenarios/scenario.hpp"

#include <cstdint>
#include <functional>
#include <memory>

namespace auvgrav::scenarios {

/// Truth at one triax output epoch. Error terms are their contribution to the reported total vector V
/// (projected on the true specific-force direction and passed through the same IIR as the output).
struct TruthSample {
  std::int64_t t_ns = 0;
  double lat_deg = 0, lon_deg = 0;
  double depth_m = 0;            ///< sensor depth below the sea surface
  double g_true_mps2 = 0;        ///< |gravity| at the sensor: normal (free-water) + anomaly + tide
  double gamma_depth_mps2 = 0;   ///< normal gravity at the sensor depth through the water column
  double anomaly_mps2 = 0;       ///< true anomaly at the sensor (downward component)
  double tide_mps2 = 0;          ///< Longman tide effect included in g_true (upward-positive convention)
  double f_true_mps2 = 0;        ///< |specific force| before sensor errors (unfiltered)
  double bias_mps2 = 0, scale_mps2 = 0, misalignment_mps2 = 0, drift_mps2 = 0, thermal_mps2 = 0,
         noise_mps2 = 0;
  double temp_degC = 0;          ///< true sensor temperature
  double v_east_mps = 0, v_north_mps = 0, v_up_mps = 0;
  double heading_deg = 0, pitch_deg = 0, roll_deg = 0;  ///< true vehicle attitude
  int line_id = -1;
  bool clipped = false;
};

/// Receives the simulator's output in time order.
class SimulationSink {
 public:
  virtual ~SimulationSink() = default;
  virtual void on_triax(const TriaxSample& sample, const TruthSample& truth) = 0;
  virtual void on_nav(const NavSample& sample) = 0;
  virtual void on_tie(const GravityTie& tie) = 0;
  /// Progress: fraction of the mission simulated, [0, 1]. Called about once per simulated minute.
  virtual void on_progress(double /*fraction*/) {}
};

struct SimulationStats {
  std::int64_t internal_steps = 0;
  std::int64_t triax_samples = 0;
  std::int64_t nav_samples = 0;
  std::int64_t nav_dropouts = 0;
  std::int64_t clipped_samples = 0;
  std::int64_t ties = 0;
  double duration_s = 0;
  /// The Z axis's drawn change since the bench (Scenario::since_bench; 0 without it).
  double b1_change_mgal_per_day = 0;
  double settling_change_mgal = 0;
};

class Simulator {
 public:
  /// @throws std::invalid_argument if the scenario cannot be simulated (message names the field).
  explicit Simulator(const Scenario& scenario);
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  /// Mission duration in seconds (from the plan).
  double duration_s() const;
  /// Runs the whole mission into `sink`.
  SimulationStats run(SimulationSink& sink);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace auvgrav::scenarios
