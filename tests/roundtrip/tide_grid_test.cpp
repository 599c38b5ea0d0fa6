// The engine's tide comes from a 60-s grid of Longman evaluations, linear in time between the nodes and
// held at the position of the interval's first epoch (pipeline.cpp, tide_correction). Against the Longman
// tide evaluated directly at every epoch's own time and position, the error must stay within the bound
// the code states: ≤ 2e-4 mGal, also on a fast leg (10 m/s) and while diving.
#include "auvgrav/engine/pipeline.hpp"
#include "auvgrav/models/conventions.hpp"
#include "auvgrav/models/tide.hpp"
#include "auvgrav/scenarios/simulator.hpp"
#include "../support/quiet_scenario.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

using namespace auvgrav;
using namespace auvgrav::scenarios;

namespace {

using test::leg;

struct Feed : SimulationSink {
  engine::Pipeline* p = nullptr;
  void on_triax(const TriaxSample& x, const TruthSample&) override { p->push_triax(x); }
  void on_nav(const NavSample& x) override { p->push_nav(x); }
  void on_tie(const GravityTie&) override {}
};

}  // namespace

TEST(TideGrid, WithinTheStatedBoundOfTheDirectEvaluation) {
  Scenario s = test::quiet_scenario();
  s.environment.tide_enabled = true;
  s.sensor.log_rate_hz = 5.0;
  s.sensor.internal_rate_hz = 5.0;
  s.navigation.rate_hz = 5.0;
  s.trajectory.max_vertical_speed_mps = 1.0;
  // A dive to 1000 m, a 10 m/s leg east, a slow leg north: 7 h, over a tidal quarter cycle and more.
  s.trajectory.legs = {leg(Leg::Kind::kCruise, 90, 1.5, 1000, 3 * 3600), leg(Leg::Kind::kCruise, 90, 10.0, 1000, 2 * 3600),
                       leg(Leg::Kind::kCruise, 0, 1.5, 200, 2 * 3600)};
  engine::EngineConfig cfg;
  cfg.tide = true;
  cfg.filter_length_s = 120;
  cfg.output_interval_s = 10;
  std::int64_t epochs = 0;
  double max_err_mps2 = 0, max_tide_mps2 = 0, sum_err = 0;
  engine::Pipeline p(cfg, drift::CalibrationModel::none(), {}, [&](const engine::EpochTerms& e) {
    const double direct = models::longman_tide(e.t_ns, e.lat_deg, e.lon_deg, -e.depth_m).correction_mps2();
    const double err = e.tide_mps2 - direct;
    max_err_mps2 = std::max(max_err_mps2, std::abs(err));
    max_tide_mps2 = std::max(max_tide_mps2, std::abs(direct));
    sum_err += err;
    ++epochs;
  });
  Feed f;
  f.p = &p;
  Simulator sim(s);
  sim.run(f);
  p.finish();
  ASSERT_GT(epochs, 100000);
  // The comparison means something: the tide itself is tens of µGal or more over these 7 h.
  EXPECT_GT(mgal_from_mps2(max_tide_mps2), 0.02);
  EXPECT_LE(mgal_from_mps2(max_err_mps2), 2e-4);
  // No bias either: the mean error is far below the bound.
  EXPECT_LE(std::abs(mgal_from_mps2(sum_err / static_cast<double>(epochs))), 5e-5);
  RecordProperty("max_err_mgal", std::to_string(mgal_from_mps2(max_err_mps2)));
  std::printf("tide grid: %lld epochs, max |tide| %.4f mGal, max |grid - direct| %.3g mGal\n",
              static_cast<long long>(epochs), mgal_from_mps2(max_tide_mps2), mgal_from_mps2(max_err_mps2));
}
