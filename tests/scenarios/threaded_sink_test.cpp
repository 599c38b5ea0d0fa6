// ThreadedSink: the target sees exactly the calls, in exactly the order, of a direct run; a target's
// exception reaches the producer; leaving without finish() neither hangs nor delivers what was queued.
#include "auvgrav/scenarios/simulator.hpp"
#include "auvgrav/scenarios/threaded_sink.hpp"
#include "../support/quiet_scenario.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

using namespace auvgrav;
using namespace auvgrav::scenarios;

namespace {

// Every call as one line, doubles by their bits: equal logs mean the same calls, values and order.
struct Log : SimulationSink {
  std::vector<std::string> lines;
  std::vector<std::string> nav_lines;  // with split_nav: on_nav's apart (it may run on another thread)
  bool split_nav = false;
  std::thread::id thread, nav_thread;
  template <typename T>
  static std::string bytes(const T& v) {
    std::string s(sizeof(T), '\0');
    std::memcpy(s.data(), &v, sizeof(T));
    return s;
  }
  void on_triax(const TriaxSample& s, const TruthSample& t) override {
    thread = std::this_thread::get_id();
    lines.push_back("T" + std::to_string(s.t_ns) + bytes(s.az_mps2) + bytes(s.temp_degC) + bytes(t.g_true_mps2) +
                    bytes(t.anomaly_mps2));
  }
  void on_nav(const NavSample& s) override {
    nav_thread = std::this_thread::get_id();
    (split_nav ? nav_lines : lines).push_back("N" + std::to_string(s.t_ns) + bytes(s.lat_deg));
  }
  void on_tie(const GravityTie& t) override { lines.push_back("G" + std::to_string(t.t_start_ns) + bytes(t.g_mps2)); }
  void on_progress(double f) override { lines.push_back("P" + bytes(f)); }
};

// Half an hour: a tie at the dock, a cruise, with noise on (values that differ sample to sample).
Scenario short_mission() {
  Scenario s = test::quiet_scenario();
  s.sensor.noise_enabled = true;
  s.navigation.errors_enabled = true;
  Leg dock = test::leg(Leg::Kind::kStatic, 0, 0, 0, 300);
  dock.tie = true;
  s.trajectory.legs = {dock, test::leg(Leg::Kind::kCruise, 90, 1.5, 20, 1500)};
  return s;
}

TEST(ThreadedSink, DeliversTheSameCallsInTheSameOrder) {
  const Scenario sc = short_mission();
  Log direct;
  const SimulationStats a = Simulator(sc).run(direct);
  ASSERT_GT(a.triax_samples, 1000);
  ASSERT_GT(a.nav_samples, 100);
  for (const std::size_t block : {std::size_t{1}, std::size_t{7}, std::size_t{4096}}) {
    Log via;
    SimulationStats b;
    {
      ThreadedSink t(via, block, 2);
      b = Simulator(sc).run(t);
      t.finish();
      t.finish();  // a second call does nothing
    }
    EXPECT_EQ(b.triax_samples, a.triax_samples);
    ASSERT_EQ(via.lines.size(), direct.lines.size()) << "block " << block;
    EXPECT_TRUE(via.lines == direct.lines) << "block " << block;
    EXPECT_NE(via.thread, std::this_thread::get_id()) << "the target ran on the worker";
  }
}

TEST(ThreadedSink, NavOnTheCallerKeepsEachKindsOrder) {
  const Scenario sc = short_mission();
  Log direct;
  direct.split_nav = true;
  Simulator(sc).run(direct);
  Log via;
  via.split_nav = true;
  {
    ThreadedSink t(via, 64, 3, /*nav_on_caller=*/true);
    Simulator(sc).run(t);
    t.finish();
  }
  ASSERT_GT(direct.nav_lines.size(), 100u);
  EXPECT_TRUE(via.nav_lines == direct.nav_lines);
  EXPECT_TRUE(via.lines == direct.lines);  // the triax, ties and progress, in order
  EXPECT_EQ(via.nav_thread, std::this_thread::get_id());
  EXPECT_NE(via.thread, std::this_thread::get_id());
}

struct Failing : SimulationSink {
  int left;
  explicit Failing(int n) : left(n) {}
  void on_triax(const TriaxSample&, const TruthSample&) override {
    if (--left < 0) throw std::runtime_error("disk full");
  }
  void on_nav(const NavSample&) override {}
  void on_tie(const GravityTie&) override {}
};

TEST(ThreadedSink, TheTargetsExceptionReachesTheProducer) {
  const Scenario sc = short_mission();
  Failing target(100);
  ThreadedSink t(target, 64, 3);
  try {
    Simulator(sc).run(t);
    t.finish();
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "disk full");
  }
  EXPECT_THROW(t.finish(), std::runtime_error);  // and again: the outcome stays known
}

TEST(ThreadedSink, LeavingWithoutFinishDoesNotHang) {
  Log target;
  {
    ThreadedSink t(target, 4, 2);
    TriaxSample s;
    TruthSample tr;
    for (int i = 0; i < 3; ++i) t.on_triax(s, tr);  // in the current block only: never handed over
  }
  EXPECT_TRUE(target.lines.empty());
}

TEST(ThreadedSink, RefusesABadShape) {
  Log target;
  EXPECT_THROW(ThreadedSink(target, 0, 2), std::invalid_argument);
  EXPECT_THROW(ThreadedSink(target, 16, 1), std::invalid_argument);
}

}  // namespace
