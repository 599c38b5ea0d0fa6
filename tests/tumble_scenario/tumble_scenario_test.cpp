// Issue 12, items 2 and 6: the tumble scenario's truth recovered by the tumble fit over several seeds, and the
// seed's Figure 4 (strong motion with a tilt: the aligned gravity vector is invariant, the raw one shifts).
// The simulator makes its own specific force (ECEF, scenarios/simulator.hpp) and error model
// (raw = f + b + s∘f + (M − I)f + …); the truth here is converted to the fit's convention by
// models::decompose_sensitivity (an LQ decomposition), not by the fit's own formulas.

#include "auvgrav/io/config/scenario_file.hpp"
#include "auvgrav/models/conventions.hpp"
#include "auvgrav/models/triax_alignment.hpp"
#include "auvgrav/scenarios/simulator.hpp"
#include "auvgrav/tumble/tumble_fit.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>
#include <string>
#include <vector>

namespace {

using namespace auvgrav;

struct Collect : scenarios::SimulationSink {
  std::vector<TriaxSample> triax;
  std::vector<scenarios::TruthSample> truth;
  void on_triax(const TriaxSample& s, const scenarios::TruthSample& t) override {
    triax.push_back(s);
    truth.push_back(t);
  }
  void on_nav(const NavSample&) override {}
  void on_tie(const GravityTie&) override {}
};

Collect simulate(const scenarios::Scenario& sc) {
  scenarios::Simulator sim(sc);
  Collect c;
  sim.run(c);
  return c;
}

std::string scenario_path(const char* name) { return std::string(AUVGRAV_SOURCE_DIR) + "/scenarios/" + name; }

// The simulator's raw-model matrix I + diag(s) + (M − I) (scenario.hpp Sensor).
Eigen::Matrix3d simulator_sensitivity(const scenarios::Sensor& sn) {
  const Eigen::Vector3d d = Eigen::Vector3d(sn.misalignment_urad[0], sn.misalignment_urad[1], sn.misalignment_urad[2]) * 1e-6;
  const Eigen::Vector3d o =
      Eigen::Vector3d(sn.nonorthogonality_urad[0], sn.nonorthogonality_urad[1], sn.nonorthogonality_urad[2]) * 1e-6;
  Eigen::Matrix3d e;
  e << 0, -d.z() + o.z(), d.y() + o.y(), d.z() + o.z(), 0, -d.x() + o.x(), -d.y() + o.y(), d.x() + o.x(), 0;
  Eigen::Matrix3d k = Eigen::Matrix3d::Identity() + e;
  for (int i = 0; i < 3; ++i) k(i, i) += sn.scale_ppm[i] * 1e-6;
  return k;
}

tumble::TumbleCalibration fit(const scenarios::Scenario& sc, const Collect& c) {
  tumble::DetectOptions d;
  d.iir_corner_hz = sc.sensor.iir_corner_hz;
  const auto positions = tumble::detect_positions(c.triax, d);
  tumble::TumbleFitOptions o;
  o.site.lat_deg = sc.trajectory.origin_lat_deg;
  o.site.lon_deg = sc.trajectory.origin_lon_deg;
  o.site.height_m = sc.environment.geoid_height_m;
  return tumble::fit_tumble(positions, o);
}

class TumbleScenario : public ::testing::TestWithParam<std::uint64_t> {};

TEST_P(TumbleScenario, RecoversBiasScaleAndNonOrthogonality) {
  scenarios::Scenario sc = io::load_scenario(scenario_path("tumble_calibration.yaml"));
  sc.seed = GetParam();
  const Collect c = simulate(sc);
  const tumble::TumbleCalibration cal = fit(sc, c);
  // 2 runs × (24 positions + the soak) = 50 static positions, 18 directions.
  EXPECT_GE(cal.n_positions, 48);
  EXPECT_LE(cal.n_positions, 52);
  EXPECT_EQ(cal.n_directions, 18);
  const scenarios::Sensor& sn = sc.sensor;
  const models::SensitivitySplit truth = models::decompose_sensitivity(simulator_sensitivity(sn));
  const double t0_day = static_cast<double>(cal.t0_ns - c.triax.front().t_ns) / 86400e9;
  for (int i = 0; i < 3; ++i) {
    const double b_true = mps2_from_mgal(sn.bias_mgal[i] + sn.drift_mgal_per_day[i] * t0_day +
                                         sn.thermal_mgal_per_degC[i] * (cal.t_ref_degC - sn.t_ref_degC));
    const double db_mgal = mgal_from_mps2(cal.model.bias_mps2[i] - b_true);
    const double ds_ppm = (cal.model.scale[i] - truth.scale[i]) * 1e6;
    const double da_urad = (cal.model.alpha[i] - truth.alpha[i]) * 1e6;
    const double dc = mgal_from_mps2(cal.thermal_mps2_per_K[i]) - sn.thermal_mgal_per_degC[i];
    const double dr = mgal_from_mps2(cal.drift_mps2_per_day[i]) - sn.drift_mgal_per_day[i];
    std::printf("axis %d: bias %+.4f mGal (sigma %.4f), scale %+.4f ppm (sigma %.4f), alpha %+.4f urad (sigma %.4f), "
                "thermal %+.4f mGal/K, drift %+.3f mGal/day\n",
                i, db_mgal, mgal_from_mps2(std::sqrt(cal.covariance(i, i))), ds_ppm,
                1e6 * std::sqrt(cal.covariance(3 + i, 3 + i)), da_urad, 1e6 * std::sqrt(cal.covariance(6 + i, 6 + i)), dc,
                dr);
    EXPECT_LE(std::abs(db_mgal), 0.5) << "bias axis " << i;
    EXPECT_LE(std::abs(ds_ppm), 0.5) << "scale axis " << i;
    EXPECT_LE(std::abs(da_urad), 2.0) << "alpha " << i;
    EXPECT_LE(std::abs(dc), 0.05) << "thermal axis " << i;  // mGal/K: 0.5 mGal over the 10 K to a mission
  }
  std::printf("residual RMS %.4f mGal, chi2/dof %.2f, warnings %zu\n", mgal_from_mps2(cal.residual_rms_mps2),
              cal.chi2_per_dof, cal.warnings.size());
  // The fit's own σ (χ²-scaled) does not exclude the truth: |error| < 5σ for bias and scale.
  for (int i = 0; i < 3; ++i) {
    const double b_true = mps2_from_mgal(sn.bias_mgal[i] + sn.drift_mgal_per_day[i] * t0_day +
                                         sn.thermal_mgal_per_degC[i] * (cal.t_ref_degC - sn.t_ref_degC));
    EXPECT_LT(std::abs(cal.model.bias_mps2[i] - b_true), 5 * std::sqrt(cal.covariance(i, i))) << "bias axis " << i;
    EXPECT_LT(std::abs(cal.model.scale[i] - truth.scale[i]), 5 * std::sqrt(cal.covariance(3 + i, 3 + i))) << i;
  }
}

INSTANTIATE_TEST_SUITE_P(Seeds, TumbleScenario, ::testing::Values(20260612u, 2u, 3u));

// Seed Figure 4: "Without the alignment matrix (red), there appears to be a shift in the measured G vector.
// The aligned measurement (blue) is invariant before and after the earthquake". strong_motion.yaml with the
// tumble scenario's sensor (same errors) and a co-seismic tilt of the frame (3° of pitch over the 30 min):
// V before (first 8 min) vs after (last 8 min), raw and with the tumble calibration applied.
TEST(SeedFigure4, AlignedVectorInvariantRawShifts) {
  scenarios::Scenario tsc = io::load_scenario(scenario_path("tumble_calibration.yaml"));
  const tumble::TumbleCalibration cal = fit(tsc, simulate(tsc));

  scenarios::Scenario sc = io::load_scenario(scenario_path("strong_motion.yaml"));
  for (int i = 0; i < 3; ++i) sc.sensor.nonorthogonality_urad[i] = tsc.sensor.nonorthogonality_urad[i];
  sc.sensor.settling_mgal[2] = 0.0;
  sc.sensor.mount_enabled = false;
  sc.motion.tilt_pitch_deg_per_day = 3.0 * 48.0;  // 3° in 30 min
  // The day after the tumble (the strong_motion file is dated 2011): the fit's drift rates extrapolate from
  // the tumble's t0, which over 15 years would be meaningless.
  sc.trajectory.start_time_utc = "2026-06-13T06:00:00Z";
  const Collect c = simulate(sc);
  const std::int64_t t0 = c.triax.front().t_ns;
  double raw_before = 0, raw_after = 0, al_before = 0, al_after = 0;
  int nb = 0, na = 0;
  for (const auto& s : c.triax) {
    const double t = static_cast<double>(s.t_ns - t0) * 1e-9;
    const Eigen::Vector3d raw(s.ax_mps2, s.ay_mps2, s.az_mps2);
    const double v_raw = raw.norm();
    const double v_al = cal.correct(raw, s.t_ns, s.temp_degC).norm();
    if (t < 480) {
      raw_before += v_raw;
      al_before += v_al;
      ++nb;
    } else if (t > 1800 - 480) {
      raw_after += v_raw;
      al_after += v_al;
      ++na;
    }
  }
  ASSERT_GT(nb, 1000);
  ASSERT_GT(na, 1000);
  const double raw_shift = mgal_from_mps2(raw_after / na - raw_before / nb);
  const double al_shift = mgal_from_mps2(al_after / na - al_before / nb);
  std::printf("Figure 4: V after - before: raw %+.3f mGal, aligned %+.4f mGal\n", raw_shift, al_shift);
  EXPECT_GT(std::abs(raw_shift), 1.0);   // the unaligned vector shifts (bias and non-orthogonality × tilt)
  EXPECT_LT(std::abs(al_shift), 0.1);    // the aligned one is invariant
}

}  // namespace
