// Scenario files: io/config/include/auvgrav/io/config/scenario_file.hpp.
// Defaults are those of scenarios/scenario.hpp; refusals are checked for the key path and the 1-based line,
// which each case marks in its YAML text with "#<-" (so the expected line is not hand-counted).
#include "auvgrav/io/config/scenario_file.hpp"

#include "auvgrav/models/conventions.hpp"
#include "auvgrav/models/frames.hpp"
#include "auvgrav/models/rotation.hpp"
#include "auvgrav/models/tilt.hpp"
#include "auvgrav/models/time.hpp"
#include "auvgrav/scenarios/plan.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

using auvgrav::io::CalibrationPlan;
using auvgrav::io::installation_keys;
using auvgrav::io::load_scenario;
using auvgrav::io::load_scenario_file;
using auvgrav::io::parse_scenario;
using auvgrav::io::parse_scenario_file;
using auvgrav::io::ProcessConfig;
using auvgrav::io::ScenarioError;
using auvgrav::io::ScenarioFile;
using auvgrav::io::write_process_config;
using auvgrav::io::write_resolved_scenario;
using auvgrav::engine::FilterKind;
using auvgrav::engine::FilterMode;
using auvgrav::engine::MotionMode;
namespace fs = std::filesystem;
using namespace auvgrav::scenarios;

namespace {

// ---- field-by-field comparison (exact: the round trip must be bit-identical) ----------------------------

void expect_same(const Oscillation& a, const Oscillation& b, const std::string& what) {
  SCOPED_TRACE(what);
  EXPECT_EQ(a.enabled, b.enabled);
  EXPECT_EQ(a.amplitude, b.amplitude);
  EXPECT_EQ(a.f_min_hz, b.f_min_hz);
  EXPECT_EQ(a.f_max_hz, b.f_max_hz);
}

void expect_same3(const double (&a)[3], const double (&b)[3], const std::string& what) {
  for (int i = 0; i < 3; ++i) EXPECT_EQ(a[i], b[i]) << what << "[" << i << "]";
}

void expect_same(const Leg& a, const Leg& b, const std::string& what) {
  SCOPED_TRACE(what);
  EXPECT_EQ(a.kind, b.kind);
  EXPECT_EQ(a.label, b.label);
  EXPECT_EQ(a.line_id, b.line_id);
  EXPECT_EQ(a.heading_deg, b.heading_deg);
  EXPECT_EQ(a.speed_mps, b.speed_mps);
  EXPECT_EQ(a.depth_m, b.depth_m);
  EXPECT_EQ(a.length_m, b.length_m);
  EXPECT_EQ(a.duration_s, b.duration_s);
  EXPECT_EQ(a.tie, b.tie);
}

void expect_same(const Trajectory& a, const Trajectory& b) {
  EXPECT_EQ(a.origin_lat_deg, b.origin_lat_deg);
  EXPECT_EQ(a.origin_lon_deg, b.origin_lon_deg);
  EXPECT_EQ(a.start_time_utc, b.start_time_utc);
  EXPECT_EQ(a.turn_radius_m, b.turn_radius_m);
  EXPECT_EQ(a.max_accel_mps2, b.max_accel_mps2);
  EXPECT_EQ(a.max_vertical_speed_mps, b.max_vertical_speed_mps);
  ASSERT_EQ(a.legs.size(), b.legs.size());
  for (std::size_t i = 0; i < a.legs.size(); ++i) expect_same(a.legs[i], b.legs[i], "leg " + std::to_string(i));
}

void expect_same(const Motion& a, const Motion& b) {
  expect_same(a.heave, b.heave, "heave");
  expect_same(a.pitch, b.pitch, "pitch");
  expect_same(a.roll, b.roll, "roll");
  expect_same(a.heading_wander, b.heading_wander, "heading_wander");
  EXPECT_EQ(a.tilt_pitch_deg_per_day, b.tilt_pitch_deg_per_day);
  EXPECT_EQ(a.tilt_roll_deg_per_day, b.tilt_roll_deg_per_day);
}

void expect_same(const Shaking& a, const Shaking& b) {
  EXPECT_EQ(a.enabled, b.enabled);
  EXPECT_EQ(a.start_s, b.start_s);
  EXPECT_EQ(a.duration_s, b.duration_s);
  EXPECT_EQ(a.peak_accel_mps2, b.peak_accel_mps2);
  EXPECT_EQ(a.vertical_ratio, b.vertical_ratio);
  EXPECT_EQ(a.f_min_hz, b.f_min_hz);
  EXPECT_EQ(a.f_max_hz, b.f_max_hz);
}

void expect_same(const AnomalyField& a, const AnomalyField& b) {
  EXPECT_EQ(a.seafloor_depth_m, b.seafloor_depth_m);
  EXPECT_EQ(a.gradient_east_mgal_per_km, b.gradient_east_mgal_per_km);
  EXPECT_EQ(a.gradient_north_mgal_per_km, b.gradient_north_mgal_per_km);
  ASSERT_EQ(a.prisms.size(), b.prisms.size());
  for (std::size_t i = 0; i < a.prisms.size(); ++i) {
    const Prism &p = a.prisms[i], &q = b.prisms[i];
    EXPECT_EQ(p.west_m, q.west_m);
    EXPECT_EQ(p.east_m, q.east_m);
    EXPECT_EQ(p.south_m, q.south_m);
    EXPECT_EQ(p.north_m, q.north_m);
    EXPECT_EQ(p.top_below_seafloor_m, q.top_below_seafloor_m);
    EXPECT_EQ(p.thickness_m, q.thickness_m);
    EXPECT_EQ(p.density_contrast_kgm3, q.density_contrast_kgm3);
  }
  ASSERT_EQ(a.point_masses.size(), b.point_masses.size());
  for (std::size_t i = 0; i < a.point_masses.size(); ++i) {
    const PointMass &p = a.point_masses[i], &q = b.point_masses[i];
    EXPECT_EQ(p.east_m, q.east_m);
    EXPECT_EQ(p.north_m, q.north_m);
    EXPECT_EQ(p.depth_below_seafloor_m, q.depth_below_seafloor_m);
    EXPECT_EQ(p.mass_kg, q.mass_kg);
  }
}

void expect_same(const Environment& a, const Environment& b) {
  EXPECT_EQ(a.water_density_kgm3, b.water_density_kgm3);
  EXPECT_EQ(a.geoid_height_m, b.geoid_height_m);
  EXPECT_EQ(a.tide_enabled, b.tide_enabled);
  EXPECT_EQ(a.surface_temp_degC, b.surface_temp_degC);
  EXPECT_EQ(a.temp_gradient_degC_per_m, b.temp_gradient_degC_per_m);
  EXPECT_EQ(a.deep_temp_degC, b.deep_temp_degC);
  EXPECT_EQ(a.daily_temp_amplitude_degC, b.daily_temp_amplitude_degC);
}

void expect_same(const Sensor& a, const Sensor& b) {
  EXPECT_EQ(a.log_rate_hz, b.log_rate_hz);
  EXPECT_EQ(a.internal_rate_hz, b.internal_rate_hz);
  EXPECT_EQ(a.iir_corner_hz, b.iir_corner_hz);
  EXPECT_EQ(a.iir_enabled, b.iir_enabled);
  EXPECT_EQ(a.full_scale_g, b.full_scale_g);
  EXPECT_EQ(a.clipping_enabled, b.clipping_enabled);
  EXPECT_EQ(a.quantum_mps2, b.quantum_mps2);
  EXPECT_EQ(a.bias_enabled, b.bias_enabled);
  expect_same3(a.bias_mgal, b.bias_mgal, "bias_mgal");
  EXPECT_EQ(a.scale_enabled, b.scale_enabled);
  expect_same3(a.scale_ppm, b.scale_ppm, "scale_ppm");
  EXPECT_EQ(a.misalignment_enabled, b.misalignment_enabled);
  expect_same3(a.misalignment_urad, b.misalignment_urad, "misalignment_urad");
  EXPECT_EQ(a.mount_enabled, b.mount_enabled);
  EXPECT_EQ(a.mount_pitch_deg, b.mount_pitch_deg);
  EXPECT_EQ(a.mount_roll_deg, b.mount_roll_deg);
  EXPECT_EQ(a.mount_yaw_deg, b.mount_yaw_deg);
  expect_same3(a.lever_arm_m, b.lever_arm_m, "lever_arm_m");
  EXPECT_EQ(a.drift_enabled, b.drift_enabled);
  expect_same3(a.drift_mgal_per_day, b.drift_mgal_per_day, "drift_mgal_per_day");
  expect_same3(a.settling_mgal, b.settling_mgal, "settling_mgal");
  EXPECT_EQ(a.settling_tau_day, b.settling_tau_day);
  EXPECT_EQ(a.thermal_enabled, b.thermal_enabled);
  expect_same3(a.thermal_mgal_per_degC, b.thermal_mgal_per_degC, "thermal_mgal_per_degC");
  EXPECT_EQ(a.t_ref_degC, b.t_ref_degC);
  EXPECT_EQ(a.housing_time_constant_s, b.housing_time_constant_s);
  EXPECT_EQ(a.noise_enabled, b.noise_enabled);
  EXPECT_EQ(a.white_mps2_per_rthz, b.white_mps2_per_rthz);
  EXPECT_EQ(a.flicker_mps2_per_rthz_at_1mhz, b.flicker_mps2_per_rthz_at_1mhz);
}

void expect_same(const Navigation& a, const Navigation& b) {
  EXPECT_EQ(a.rate_hz, b.rate_hz);
  EXPECT_EQ(a.time_offset_s, b.time_offset_s);
  EXPECT_EQ(a.time_jitter_s, b.time_jitter_s);
  EXPECT_EQ(a.errors_enabled, b.errors_enabled);
  EXPECT_EQ(a.position_drift_fraction, b.position_drift_fraction);
  EXPECT_EQ(a.fix_interval_s, b.fix_interval_s);
  EXPECT_EQ(a.fix_sigma_m, b.fix_sigma_m);
  EXPECT_EQ(a.velocity_noise_mps, b.velocity_noise_mps);
  EXPECT_EQ(a.velocity_bias_mps, b.velocity_bias_mps);
  EXPECT_EQ(a.heading_noise_deg, b.heading_noise_deg);
  EXPECT_EQ(a.heading_bias_deg, b.heading_bias_deg);
  EXPECT_EQ(a.pitch_roll_noise_deg, b.pitch_roll_noise_deg);
  EXPECT_EQ(a.pitch_roll_bias_deg, b.pitch_roll_bias_deg);
  EXPECT_EQ(a.depth_noise_m, b.depth_noise_m);
  EXPECT_EQ(a.dropout_probability, b.dropout_probability);
}

void expect_same(const Scenario& a, const Scenario& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.description, b.description);
  EXPECT_EQ(a.seed, b.seed);
  {
    SCOPED_TRACE("trajectory");
    expect_same(a.trajectory, b.trajectory);
  }
  {
    SCOPED_TRACE("motion");
    expect_same(a.motion, b.motion);
  }
  {
    SCOPED_TRACE("shaking");
    expect_same(a.shaking, b.shaking);
  }
  {
    SCOPED_TRACE("anomaly");
    expect_same(a.anomaly, b.anomaly);
  }
  {
    SCOPED_TRACE("environment");
    expect_same(a.environment, b.environment);
  }
  {
    SCOPED_TRACE("sensor");
    expect_same(a.sensor, b.sensor);
  }
  {
    SCOPED_TRACE("navigation");
    expect_same(a.navigation, b.navigation);
  }
  EXPECT_EQ(a.ties.sigma_mgal, b.ties.sigma_mgal);
  EXPECT_EQ(a.ties.errors_enabled, b.ties.errors_enabled);
  ASSERT_EQ(a.expect.size(), b.expect.size());
  for (std::size_t i = 0; i < a.expect.size(); ++i) {
    EXPECT_EQ(a.expect[i].metric, b.expect[i].metric);
    EXPECT_EQ(a.expect[i].max, b.expect[i].max);
    EXPECT_EQ(a.expect[i].min, b.expect[i].min);
  }
}

// ---- files -------------------------------------------------------------------------------------------------

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "auvgrav_scenario_file_test_" + name;
  std::ofstream out(path, std::ios::binary);
  out << text;
  return path;
}

std::string resolved_text(const Scenario& s) {
  std::ostringstream out;
  write_resolved_scenario(s, out);
  return out.str();
}

/// Writes, reloads and compares: the resolved file must give an identical Scenario, and writing that again
/// must give the same text.
void expect_round_trip(const Scenario& s, const std::string& name) {
  SCOPED_TRACE("round trip of " + name);
  const std::string text = resolved_text(s);
  const std::string path = write_temp(name + ".resolved.yaml", text);
  Scenario again;
  try {
    again = load_scenario(path);
  } catch (const ScenarioError& e) {
    FAIL() << "the resolved file does not load: " << e.what() << "\n" << text;
  }
  expect_same(s, again);
  EXPECT_EQ(resolved_text(again), text);
}

const std::string kMinimal =
    "name: minimal\n"
    "plan:\n"
    "  - static: {duration_s: 60}\n";

std::string shipped(const std::string& file) { return std::string(AUVGRAV_SOURCE_DIR) + "/scenarios/" + file; }

}  // namespace

// ---- defaults ----------------------------------------------------------------------------------------------

TEST(ScenarioFile, MinimalFileTakesEveryDefault) {
  const Scenario s = load_scenario(write_temp("minimal.yaml", kMinimal));
  Scenario expected;
  expected.name = "minimal";
  Leg leg;
  leg.kind = Leg::Kind::kStatic;
  leg.duration_s = 60.0;
  expected.trajectory.legs = {leg};
  expect_same(s, expected);
  // Spot checks against the literal defaults of scenario.hpp, so a changed default is noticed here too.
  EXPECT_EQ(s.sensor.iir_corner_hz, 0.16);
  EXPECT_EQ(s.sensor.bias_mgal[1], -15.0);
  EXPECT_EQ(s.motion.heave.amplitude, 0.3);
  EXPECT_EQ(s.motion.heading_wander.f_min_hz, 0.002);
  EXPECT_EQ(s.navigation.rate_hz, 10.0);
  EXPECT_EQ(s.trajectory.start_time_utc, "2026-01-01T00:00:00Z");
  EXPECT_EQ(s.seed, 1u);
  EXPECT_TRUE(s.expect.empty());
}

TEST(ScenarioFile, ValuesAreReadIntoTheirFields) {
  const std::string yaml = R"(name: values
description: "two\nlines"
seed: 18446744073709551
trajectory: {origin_lat_deg: -33.5, origin_lon_deg: 151.25, start_time_utc: "2020-02-29T12:00:00.5Z"}
motion:
  heave: {amplitude_m: 0.7}
  pitch: {enabled: false, amplitude_deg: 2.5, f_min_hz: 0.01, f_max_hz: 0.2}
  tilt_roll_deg_per_day: 1.0e-3
shaking: {enabled: true, start_s: 10, duration_s: 20, peak_accel_mps2: 4.9, vertical_ratio: 0.5, f_min_hz: 1, f_max_hz: 2}
anomaly:
  seafloor_depth_m: 3000
  prisms: [{west_m: -10, east_m: 10, south_m: -5, north_m: 5, top_below_seafloor_m: 0, thickness_m: 1, density_contrast_kgm3: -100}]
  point_masses:
    - {east_m: 1, north_m: 2, depth_below_seafloor_m: 3, mass_kg: -4e9}
environment: {water_density_kgm3: 1025, tide_enabled: false}
sensor: {log_rate_hz: 10, internal_rate_hz: 100, iir_corner_hz: 2, bias_mgal: [1, 2, 3], noise_enabled: false}
navigation: {rate_hz: 5, time_offset_s: -0.25, time_jitter_s: 0.01, dropout_probability: 0.01}
ties: {sigma_mgal: 0.05, errors_enabled: false}
plan:
  - cruise: {label: a, heading_deg: 45, speed_mps: 2, depth_m: 50, duration_s: 100, line_id: 7}
expect:
  - {metric: max_abs_error_mgal, max: 3}
  - {metric: within_2sigma_fraction, min: 0.9, max: 0.99}
  - {metric: within_1sigma_fraction, min: 0.5}
)";
  const Scenario s = parse_scenario(yaml, "values.yaml");
  EXPECT_EQ(s.description, "two\nlines");
  EXPECT_EQ(s.seed, 18446744073709551u);
  EXPECT_EQ(s.trajectory.origin_lat_deg, -33.5);
  EXPECT_EQ(s.trajectory.origin_lon_deg, 151.25);
  EXPECT_EQ(s.trajectory.start_time_utc, "2020-02-29T12:00:00.5Z");
  EXPECT_EQ(s.motion.heave.amplitude, 0.7);
  EXPECT_TRUE(s.motion.heave.enabled);     // default kept beside the overridden amplitude
  EXPECT_EQ(s.motion.heave.f_max_hz, 0.1);
  EXPECT_FALSE(s.motion.pitch.enabled);
  EXPECT_EQ(s.motion.pitch.amplitude, 2.5);
  EXPECT_EQ(s.motion.tilt_roll_deg_per_day, 1.0e-3);
  EXPECT_TRUE(s.shaking.enabled);
  EXPECT_EQ(s.shaking.peak_accel_mps2, 4.9);
  EXPECT_EQ(s.anomaly.seafloor_depth_m, 3000.0);
  ASSERT_EQ(s.anomaly.prisms.size(), 1u);
  EXPECT_EQ(s.anomaly.prisms[0].density_contrast_kgm3, -100.0);
  ASSERT_EQ(s.anomaly.point_masses.size(), 1u);
  EXPECT_EQ(s.anomaly.point_masses[0].mass_kg, -4e9);
  EXPECT_EQ(s.environment.water_density_kgm3, 1025.0);
  EXPECT_FALSE(s.environment.tide_enabled);
  EXPECT_EQ(s.sensor.log_rate_hz, 10.0);
  EXPECT_EQ(s.sensor.bias_mgal[2], 3.0);
  EXPECT_FALSE(s.sensor.noise_enabled);
  EXPECT_EQ(s.navigation.time_offset_s, -0.25);
  EXPECT_EQ(s.navigation.time_jitter_s, 0.01);
  EXPECT_EQ(s.ties.sigma_mgal, 0.05);
  ASSERT_EQ(s.trajectory.legs.size(), 1u);
  const Leg& leg = s.trajectory.legs[0];
  EXPECT_EQ(leg.kind, Leg::Kind::kCruise);
  EXPECT_EQ(leg.label, "a");
  EXPECT_EQ(leg.heading_deg, 45.0);
  EXPECT_EQ(leg.duration_s, 100.0);
  EXPECT_EQ(leg.length_m, 0.0);
  EXPECT_EQ(leg.line_id, 7);
  ASSERT_EQ(s.expect.size(), 3u);
  EXPECT_EQ(s.expect[0].metric, "max_abs_error_mgal");
  EXPECT_EQ(s.expect[0].max, 3.0);
  EXPECT_TRUE(std::isinf(s.expect[0].min) && s.expect[0].min < 0);  // no lower bound
  EXPECT_EQ(s.expect[1].metric, "within_2sigma_fraction");
  EXPECT_EQ(s.expect[1].min, 0.9);
  EXPECT_EQ(s.expect[1].max, 0.99);
  EXPECT_EQ(s.expect[2].min, 0.5);
  EXPECT_TRUE(std::isinf(s.expect[2].max) && s.expect[2].max > 0);  // no upper bound
  expect_round_trip(s, "values");
}

// ---- refusals ----------------------------------------------------------------------------------------------

namespace {

struct Refusal {
  const char* name;
  std::string yaml;                    ///< the line the error must name is marked "#<-" (0 = no line)
  std::vector<std::string> overrides;  ///< --set values
  std::string key_path;
  std::string message_part;
};

int marked_line(const std::string& yaml) {
  const std::size_t at = yaml.find("#<-");
  if (at == std::string::npos) return 0;
  return 1 + static_cast<int>(std::count(yaml.begin(), yaml.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
}

std::string with_plan(const std::string& top, const std::string& plan_items) {
  return "name: t\n" + top + "plan:\n  - static: {label: dock, duration_s: 600, depth_m: 0, tie: true}\n" + plan_items;
}

const std::vector<Refusal>& refusals() {
  static const std::vector<Refusal> kCases = {
      {"unknown top-level key", with_plan("sensr: {noise_enabled: false}  #<-\n", ""), {}, "sensr",
       "unknown key (did you mean sensor?)"},
      {"unknown key, other unit",
       with_plan("", "  - cruise:\n      heading_deg: 90\n      speed_kn: 3  #<-\n      length_m: 100\n"), {},
       "plan[1].cruise.speed_kn", "unknown key (did you mean speed_mps? units are part of the key name)"},
      {"unit without suffix", with_plan("motion:\n  heave: {amplitude: 0.2}  #<-\n", ""), {}, "motion.heave.amplitude",
       "did you mean amplitude_m? units are part of the key name"},
      {"angle unit on heave", with_plan("motion:\n  heave: {amplitude_deg: 0.2}  #<-\n", ""), {},
       "motion.heave.amplitude_deg", "did you mean amplitude_m? units are part of the key name"},
      {"far-off key lists the known ones", with_plan("ties: {zzz: 1}  #<-\n", ""), {}, "ties.zzz",
       "known keys: sigma_mgal, errors_enabled"},
      {"value with a unit string",
       with_plan("", "  - cruise: {heading_deg: 90, speed_mps: 1.5 m/s, length_m: 100}  #<-\n"), {},
       "plan[1].cruise.speed_mps", "units are part of the key name: write 1.5"},
      {"non-numeric value", with_plan("sensor:\n  log_rate_hz: fast  #<-\n", ""), {}, "sensor.log_rate_hz",
       "expected a number, got \"fast\""},
      {"quoted number", with_plan("sensor:\n  log_rate_hz: \"1\"  #<-\n", ""), {}, "sensor.log_rate_hz",
       "quoted"},
      {"not finite", with_plan("sensor:\n  log_rate_hz: nan  #<-\n", ""), {}, "sensor.log_rate_hz", "finite"},
      {"map instead of number", with_plan("sensor:\n  log_rate_hz: {a: 1}  #<-\n", ""), {}, "sensor.log_rate_hz",
       "expected a number, got a map"},
      {"list instead of section", with_plan("sensor: [1, 2]  #<-\n", ""), {}, "sensor", "expected a map"},
      {"two numbers for three axes", with_plan("sensor:\n  bias_mgal: [1, 2]  #<-\n", ""), {}, "sensor.bias_mgal",
       "expected 3 numbers"},
      {"axis value not a number", with_plan("sensor:\n  bias_mgal: [1, x, 3]  #<-\n", ""), {},
       "sensor.bias_mgal[1]", "expected a number"},
      {"yes is not a boolean", with_plan("sensor:\n  noise_enabled: yes  #<-\n", ""), {}, "sensor.noise_enabled",
       "expected true or false"},
      {"seed not an integer", "name: t\nseed: 1.5  #<-\nplan: [{static: {duration_s: 1}}]\n", {}, "seed",
       "expected an integer"},
      {"seed beyond 64 bits", "name: t\nseed: 18446744073709551616  #<-\nplan: [{static: {duration_s: 1}}]\n", {},
       "seed", "out of range"},
      {"negative seed", "name: t\nseed: -3  #<-\nplan: [{static: {duration_s: 1}}]\n", {}, "seed", ">= 0"},
      {"negative speed", with_plan("", "  - cruise: {heading_deg: 90, speed_mps: -1.5, length_m: 100}  #<-\n"), {},
       "plan[1].cruise.speed_mps", "must be > 0"},
      {"zero speed", with_plan("", "  - cruise: {heading_deg: 90, speed_mps: 0, length_m: 100}  #<-\n"), {},
       "plan[1].cruise.speed_mps", "must be > 0"},
      {"depth above the surface",
       with_plan("", "  - cruise: {heading_deg: 90, speed_mps: 1.5, depth_m: -5, length_m: 100}  #<-\n"), {},
       "plan[1].cruise.depth_m", "above the sea surface"},
      {"static tie below the seafloor",
       with_plan("anomaly: {seafloor_depth_m: 1000}\n", "  - static: {duration_s: 60, depth_m: 1200, tie: true}  #<-\n"),
       {}, "plan[1].static.depth_m", "below the seafloor (anomaly.seafloor_depth_m = 1000 m)"},
      {"lawnmower below the seafloor",
       with_plan("anomaly: {seafloor_depth_m: 100}\n",
                 "  - lawnmower: {lines: 2, line_length_m: 100, line_spacing_m: 10, first_heading_deg: 0,\n"
                 "                speed_mps: 1, depth_m: 150, turn: left}  #<-\n"),
       {}, "plan[1].lawnmower.depth_m", "below the seafloor"},
      {"nav rate zero", with_plan("navigation:\n  rate_hz: 0  #<-\n", ""), {}, "navigation.rate_hz", "must be > 0"},
      // Physical ranges of the schema (config_schema.hpp): each was accepted before, and the simulator then
      // failed (or ran for ever) after writing partial files.
      {"static leg absurdly long", with_plan("", "  - static: {duration_s: 1e15}  #<-\n"), {},
       "plan[1].static.duration_s", "must be in (0, 1e8] s, got 1e+15"},
      {"cruise absurdly fast", with_plan("", "  - cruise: {heading_deg: 90, speed_mps: 1e9, length_m: 100}  #<-\n"), {},
       "plan[1].cruise.speed_mps", "must be in (0, 20] m/s, got 1e+09"},
      {"cruise absurdly long", with_plan("", "  - cruise: {heading_deg: 90, speed_mps: 1.5, length_m: 1e12}  #<-\n"),
       {}, "plan[1].cruise.length_m", "must be in (0, 1e7] m, got 1e+12"},
      {"origin at the pole", with_plan("trajectory: {origin_lat_deg: 90}  #<-\n", ""), {},
       "trajectory.origin_lat_deg", "must be in (-90, 90) deg, got 90"},
      {"nav clock offset absurd", with_plan("navigation:\n  time_offset_s: 1e18  #<-\n", ""), {},
       "navigation.time_offset_s", "must be in [-1e9, 1e9] s, got 1e+18"},
      {"shaking absurdly long", with_plan("shaking:\n  duration_s: 1e15  #<-\n", ""), {}, "shaking.duration_s",
       "must be in (0, 1e8] s"},
      {"lawnmower absurdly fast",
       with_plan("", "  - lawnmower: {lines: 2, line_length_m: 100, line_spacing_m: 10, first_heading_deg: 0,\n"
                     "                speed_mps: 1e9, depth_m: 10, turn: left}  #<-\n"),
       {}, "plan[1].lawnmower.speed_mps", "(0, 20] m/s"},
      {"return absurdly fast",
       with_plan("", "  - cruise: {heading_deg: 90, speed_mps: 1.5, length_m: 100}\n"
                     "  - return: {speed_mps: 1e9, depth_m: 0}  #<-\n"),
       {}, "plan[2].return.speed_mps", "(0, 20] m/s"},
      {"bias absurd on one axis", with_plan("sensor:\n  bias_mgal: [0, 1e9, 0]  #<-\n", ""), {},
       "sensor.bias_mgal[1]", "must be in [-1e6, 1e6] mGal, got 1e+09"},
      {"prism coordinate absurd",
       with_plan("anomaly:\n  prisms:\n    - {west_m: -1e12, east_m: 100, south_m: 0, north_m: 100,  #<-\n"
                 "       top_below_seafloor_m: 0, thickness_m: 10, density_contrast_kgm3: 300}\n", ""),
       {}, "anomaly.prisms[0].west_m", "[-1e7, 1e7] m"},
      {"expectation bound absurd", with_plan("expect:\n  - {metric: rms_error_mgal, max: 1e300}  #<-\n", ""), {},
       "expect[0].max", "(0, 1e12]"},
      {"range reached by an override", kMinimal, {"plan.0.static.duration_s=1e15"}, "plan[0].static.duration_s",
       "must be in (0, 1e8] s"},
      {"log rate negative", with_plan("sensor:\n  log_rate_hz: -1  #<-\n", ""), {}, "sensor.log_rate_hz",
       "must be > 0"},
      {"internal rate not a multiple", with_plan("sensor:\n  log_rate_hz: 3\n  internal_rate_hz: 20  #<-\n", ""), {},
       "sensor.internal_rate_hz", "not an integer multiple of log_rate_hz = 3 Hz"},
      {"internal rate below log rate", with_plan("sensor:\n  log_rate_hz: 40  #<-\n", ""), {}, "sensor.log_rate_hz",
       "not an integer multiple"},
      {"nav rate does not divide the internal rate", with_plan("navigation:\n  rate_hz: 3  #<-\n", ""), {},
       "navigation.rate_hz", "must divide sensor.internal_rate_hz = 20 Hz"},
      {"nav rate above the internal rate", with_plan("navigation: {rate_hz: 40}  #<-\n", ""), {},
       "navigation.rate_hz", "must divide"},
      {"internal step not whole nanoseconds",
       with_plan("sensor: {log_rate_hz: 0.5, internal_rate_hz: 1.5, iir_corner_hz: 0.1}  #<-\n"
                 "navigation: {rate_hz: 0.5}\n", ""),
       {}, "sensor.internal_rate_hz", "not a whole number of nanoseconds"},
      {"iir corner at nyquist", with_plan("sensor:\n  internal_rate_hz: 20\n  iir_corner_hz: 10  #<-\n", ""), {},
       "sensor.iir_corner_hz", "internal Nyquist frequency (internal_rate_hz / 2 = 10 Hz)"},
      {"latitude beyond the pole", with_plan("trajectory:\n  origin_lat_deg: 91  #<-\n", ""), {},
       "trajectory.origin_lat_deg", "(-90, 90) deg"},
      {"longitude out of range", with_plan("trajectory:\n  origin_lon_deg: -181  #<-\n", ""), {},
       "trajectory.origin_lon_deg", "[-180, 180]"},
      {"bad start time", with_plan("trajectory:\n  start_time_utc: 2026-13-01T00:00:00Z  #<-\n", ""), {},
       "trajectory.start_time_utc", "ISO 8601"},
      {"prism west >= east",
       with_plan("anomaly:\n  prisms:\n    - {west_m: 100, south_m: 0, north_m: 1, top_below_seafloor_m: 0,\n"
                 "       east_m: 100, thickness_m: 1, density_contrast_kgm3: 1}  #<-\n",
                 ""),
       {}, "anomaly.prisms[0].east_m", "west_m = 100 must be < east_m = 100"},
      {"prism field missing", with_plan("anomaly:\n  prisms:\n    - {west_m: 0, east_m: 1}  #<-\n", ""), {},
       "anomaly.prisms[0].south_m", "missing required key"},
      {"point mass at the seafloor",
       with_plan("anomaly:\n  point_masses: [{east_m: 0, north_m: 0, depth_below_seafloor_m: 0, mass_kg: 1}]  #<-\n",
                 ""),
       {}, "anomaly.point_masses[0].depth_below_seafloor_m", "must be > 0"},
      {"empty plan", "name: t\nplan: []  #<-\n", {}, "plan", "the plan is empty"},
      {"plan missing", "name: t\n", {}, "plan", "missing required key"},
      {"name missing", "plan: [{static: {duration_s: 1}}]\n", {}, "name", "missing required key"},
      {"tie on a cruise leg",
       with_plan("", "  - cruise: {heading_deg: 0, speed_mps: 1, length_m: 10, tie: true}  #<-\n"), {},
       "plan[1].cruise.tie", "a tie station must be a static leg"},
      {"cruise with length and duration",
       with_plan("", "  - cruise: {heading_deg: 0, speed_mps: 1, length_m: 10, duration_s: 10}  #<-\n"), {},
       "plan[1].cruise.duration_s", "not both"},
      {"cruise with neither length nor duration", with_plan("", "  - cruise: {heading_deg: 0, speed_mps: 1}  #<-\n"),
       {}, "plan[1].cruise", "needs length_m or duration_s"},
      {"heading on a static leg", with_plan("", "  - static: {duration_s: 60, heading_deg: 90}  #<-\n"), {},
       "plan[1].static.heading_deg", "keeps the vehicle's current heading"},
      {"static leg without duration", "name: t\nplan:\n  - static: {depth_m: 0}  #<-\n", {},
       "plan[0].static.duration_s", "missing required key"},
      {"heading 360", with_plan("", "  - cruise: {heading_deg: 360, speed_mps: 1, length_m: 10}  #<-\n"), {},
       "plan[1].cruise.heading_deg", "[0, 360)"},
      {"plan kind misspelt", with_plan("", "  - cruse: {heading_deg: 0, speed_mps: 1, length_m: 10}  #<-\n"), {},
       "plan[1].cruse", "did you mean cruise?"},
      {"plan item with two kinds",
       with_plan("", "  - {static: {duration_s: 1}, cruise: {heading_deg: 0, speed_mps: 1, length_m: 1}}  #<-\n"), {},
       "plan[1]", "exactly one key"},
      {"lawnmower turn", with_plan("", "  - lawnmower: {lines: 2, line_length_m: 100, line_spacing_m: 10,\n"
                                       "      first_heading_deg: 0, speed_mps: 1, depth_m: 10, turn: up}  #<-\n"),
       {}, "plan[1].lawnmower.turn", "expected left or right"},
      {"lawnmower zero lines", with_plan("", "  - lawnmower: {lines: 0, line_length_m: 100, line_spacing_m: 10,  #<-\n"
                                             "      first_heading_deg: 0, speed_mps: 1, depth_m: 10, turn: left}\n"),
       {}, "plan[1].lawnmower.lines", "integer in [1,"},
      {"line id used twice",
       with_plan("", "  - cruise: {heading_deg: 0, speed_mps: 1, length_m: 10, line_id: 3}\n"
                     "  - cruise: {heading_deg: 0, speed_mps: 1, length_m: 10, line_id: 3}  #<-\n"),
       {}, "plan[2].cruise.line_id", "survey line id 3 is already used by plan[1].cruise"},
      {"return with nothing to return", "name: t\nplan:\n  - return: {speed_mps: 1, depth_m: 0}  #<-\n", {},
       "plan[0].return", "already ends at the origin"},
      {"unknown expectation metric",
       with_plan("expect:\n  - {metric: rms_err_mgal, max: 1}  #<-\n", ""), {}, "expect[0].metric",
       "unknown metric \"rms_err_mgal\" (did you mean rms_error_mgal?)"},
      {"expectation metric twice",
       with_plan("expect:\n  - {metric: rms_error_mgal, max: 1}\n  - {metric: rms_error_mgal, max: 2}  #<-\n", ""),
       {}, "expect[1].metric", "given twice"},
      {"expectation bound not positive", with_plan("expect:\n  - {metric: rms_error_mgal, max: 0}  #<-\n", ""), {},
       "expect[0].max", "must be > 0"},
      {"tie leg the ascent uses up",
       with_plan("", "  - cruise: {heading_deg: 0, speed_mps: 1, depth_m: 100, length_m: 1000}\n"
                     "  - static: {label: up, duration_s: 300, depth_m: 0, tie: true}  #<-\n"),
       {}, "plan[2].static.duration_s",
       "static leg \"up\" (leg 2 of the expanded plan): a tie leg needs at least 60 s settled at the station after "
       "its transitions, but they take 375 s (depth 100 m -> 0 m at max_vertical_speed_mps 0.5: 375 s, speed 1 m/s "
       "-> 0 at max_accel_mps2 0.05: 37.5 s) of its duration_s 300 s, leaving 0 s settled"},
      {"tie leg too short after an override",
       with_plan("", "  - cruise: {heading_deg: 0, speed_mps: 1, depth_m: 100, length_m: 1000}\n"
                     "  - static: {label: up, duration_s: 600, depth_m: 0, tie: true}\n"),
       {"plan.2.static.duration_s=100"},
       "plan[2].static.duration_s", "Give duration_s >= 435 s"},
      {"nav stamp jitter of a quarter interval",
       with_plan("navigation:\n  rate_hz: 10\n  time_jitter_s: 0.025  #<-\n", ""), {}, "navigation.time_jitter_s",
       "time_jitter_s = 0.025 s must be below a quarter of the nav interval, 0.025 s at rate_hz = 10 Hz"},
      {"nav rate raised under a jitter", with_plan("navigation:\n  time_jitter_s: 0.02\n", ""), {"navigation.rate_hz=20"},
       "navigation.rate_hz", "must be below a quarter of the nav interval, 0.0125 s at rate_hz = 20 Hz"},
      {"negative nav stamp jitter", with_plan("navigation:\n  time_jitter_s: -0.01  #<-\n", ""), {},
       "navigation.time_jitter_s", ">= 0"},
      {"expectation without a bound", with_plan("expect:\n  - {metric: rms_error_mgal}  #<-\n", ""), {},
       "expect[0]", "needs a bound: max, min or both"},
      {"expectation min not positive",
       with_plan("expect:\n  - {metric: within_2sigma_fraction, min: 0, max: 1}  #<-\n", ""), {}, "expect[0].min",
       "must be > 0, got 0"},
      {"expectation min above max",
       with_plan("expect:\n  - {metric: within_2sigma_fraction, min: 0.99, max: 0.9}  #<-\n", ""), {},
       "expect[0].min", "min = 0.99 is not below max = 0.9"},
      {"unknown expectation metric near a new one",
       with_plan("expect:\n  - {metric: within_2_sigma_fraction, min: 0.9}  #<-\n", ""), {}, "expect[0].metric",
       "(did you mean within_2sigma_fraction?)"},
      {"duplicate key", with_plan("sensor:\n  log_rate_hz: 1\n  log_rate_hz: 2  #<-\n", ""), {},
       "sensor.log_rate_hz", "duplicate key (first given on line 3)"},
      {"band inverted", with_plan("motion:\n  roll: {f_min_hz: 0.5, f_max_hz: 0.1}  #<-\n", ""), {},
       "motion.roll.f_min_hz", "is above f_max_hz"},
      {"legs belong in plan", with_plan("trajectory:\n  legs: []  #<-\n", ""), {}, "trajectory.legs", "plan"},
      {"yaml syntax error", "name: t\nsensor: a: b  #<-\nplan: []\n", {}, "", "YAML syntax error"},
      {"yaml syntax error at the end", "name: t\nplan: [\n#<-", {}, "", "YAML syntax error"},
      {"empty file", "", {}, "", "empty"},
      {"document not a map", "- a  #<-\n- b\n", {}, "", "map of sections"},
      // Overrides: errors name the override instead of a line.
      {"override key does not exist", kMinimal, {"sensor.noise_enabeld=false"}, "sensor.noise_enabeld",
       "unknown key (did you mean noise_enabled?)"},
      {"override section does not exist", kMinimal, {"sensr.noise_enabled=false"}, "sensr",
       "unknown key (did you mean sensor?)"},
      {"override value refused", kMinimal, {"sensor.bias_mgal=[0,0]"}, "sensor.bias_mgal", "expected 3 numbers"},
      {"override value with unit", kMinimal, {"plan.0.static.duration_s=60 s"}, "plan[0].static.duration_s",
       "units are part of the key name"},
      {"override list index out of range", kMinimal, {"plan.3.static.duration_s=1"}, "plan[3]", "has 1 items"},
      {"override into a scalar", kMinimal, {"name.x=1"}, "name", "not a section"},
      {"override breaks a check between two keys",
       "name: t\nsensor: {log_rate_hz: 1, internal_rate_hz: 20}\nplan: [{static: {duration_s: 1}}]\n",
       {"sensor.log_rate_hz=3"}, "sensor.log_rate_hz", "not an integer multiple"},
      {"override without =", kMinimal, {"seed"}, "", "key=value"},
      {"override value bad yaml", kMinimal, {"seed=[1"}, "seed", "not valid YAML"},
  };
  return kCases;
}

}  // namespace

TEST(ScenarioFile, RefusalsNameTheKeyPathAndLine) {
  for (const Refusal& c : refusals()) {
    SCOPED_TRACE(c.name);
    const std::string file = write_temp("refusal.yaml", c.yaml);
    try {
      load_scenario(file, c.overrides);
      ADD_FAILURE() << "accepted:\n" << c.yaml;
    } catch (const ScenarioError& e) {
      EXPECT_EQ(e.file(), file);
      EXPECT_EQ(e.key_path(), c.key_path) << e.what();
      EXPECT_EQ(e.line(), c.overrides.empty() ? marked_line(c.yaml) : 0) << e.what();
      EXPECT_NE(e.message().find(c.message_part), std::string::npos) << e.what();
      EXPECT_EQ(e.override_text().empty(), c.overrides.empty()) << e.what();
      // what() = "FILE:LINE: KEY.PATH: message" (or "FILE: --set K=V: KEY.PATH: message").
      std::string prefix = file;
      if (e.line() > 0) prefix += ":" + std::to_string(e.line());
      prefix += ": ";
      if (!c.overrides.empty()) prefix += "--set " + c.overrides.back() + ": ";
      if (!c.key_path.empty()) prefix += c.key_path + ": ";
      EXPECT_EQ(std::string(e.what()), prefix + e.message());
    }
  }
}

TEST(ScenarioFile, ErrorMessageFormat) {
  const std::string yaml = "name: t\nsensor:\n  bias_mgal: [0, 0]\nplan: [{static: {duration_s: 1}}]\n";
  try {
    parse_scenario(yaml, "survey.yaml");
    FAIL() << "accepted";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()), "survey.yaml:3: sensor.bias_mgal: expected 3 numbers [X, Y, Z], got a list of 2");
  }
}

TEST(ScenarioFile, MissingFile) {
  try {
    load_scenario(::testing::TempDir() + "does/not/exist.yaml");
    FAIL() << "accepted";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos) << e.what();
  }
}

// ---- overrides ---------------------------------------------------------------------------------------------

TEST(ScenarioFile, OverridesSetValuesBeforeValidation) {
  // The file is invalid as written (log rate 3 Hz does not divide 20 Hz); the override fixes it before the
  // checks run, so the file loads.
  const std::string yaml = "name: t\nseed: 3\nsensor:\n  log_rate_hz: 3\n  noise_enabled: true\n"
                           "plan:\n  - static: {duration_s: 60, depth_m: 0}\n"
                           "  - cruise: {heading_deg: 0, speed_mps: 1, length_m: 10}\n";
  const std::string file = write_temp("override.yaml", yaml);
  EXPECT_THROW(load_scenario(file), ScenarioError);
  const Scenario s = load_scenario(file, {"sensor.log_rate_hz=4", "sensor.noise_enabled=false",
                                          "sensor.bias_mgal=[0,0,0]", "seed=7", "navigation.errors_enabled=false",
                                          "motion.heave.enabled=false", "plan.1.cruise.speed_mps=2.5",
                                          "plan[0].static.tie=true", "description=from --set"});
  EXPECT_EQ(s.sensor.log_rate_hz, 4.0);
  EXPECT_FALSE(s.sensor.noise_enabled);
  for (double b : s.sensor.bias_mgal) EXPECT_EQ(b, 0.0);
  EXPECT_EQ(s.seed, 7u);
  EXPECT_FALSE(s.navigation.errors_enabled);  // section created by the override
  EXPECT_FALSE(s.motion.heave.enabled);       // two levels created
  EXPECT_EQ(s.motion.heave.amplitude, 0.3);   // the rest of the created section keeps its defaults
  EXPECT_EQ(s.trajectory.legs.at(1).speed_mps, 2.5);
  EXPECT_TRUE(s.trajectory.legs.at(0).tie);
  EXPECT_EQ(s.description, "from --set");
}

TEST(ScenarioFile, LaterOverridesWin) {
  const std::string file = write_temp("override2.yaml", kMinimal);
  const Scenario s = load_scenario(file, {"seed=5", "seed=9"});
  EXPECT_EQ(s.seed, 9u);
}

TEST(ScenarioFile, OverrideErrorsInAFileSectionStillNameTheirLine) {
  // An override elsewhere in the section must not take the blame for the file's own mistake.
  const std::string yaml = "name: t\nsensor:\n  bias_mgal: [1]\nplan: [{static: {duration_s: 1}}]\n";
  try {
    parse_scenario(yaml, "f.yaml", {"sensor.noise_enabled=false"});
    FAIL() << "accepted";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.line(), 3) << e.what();
    EXPECT_TRUE(e.override_text().empty()) << e.what();
  }
}

// ---- plan expansion through the file -----------------------------------------------------------------------

TEST(ScenarioFile, LawnmowerAndReturnExpandIntoLegs) {
  const std::string yaml = R"(name: t
plan:
  - static: {label: dock, duration_s: 600, tie: true}
  - lawnmower: {lines: 3, line_length_m: 1000, line_spacing_m: 200, first_heading_deg: 90, speed_mps: 1.5,
                depth_m: 100, turn: left, first_line_id: 4}
  - return: {speed_mps: 2, depth_m: 50}
  - static: {label: dock, duration_s: 600, tie: true}
)";
  const Scenario s = parse_scenario(yaml, "t.yaml");
  const std::vector<Leg>& legs = s.trajectory.legs;
  ASSERT_EQ(legs.size(), 1u + 5u + 1u + 1u);
  // Heading east, turn left: cross-track legs head north (0°), lines alternate 90° / 270°.
  EXPECT_EQ(legs[1].line_id, 4);
  EXPECT_EQ(legs[1].heading_deg, 90.0);
  EXPECT_EQ(legs[2].line_id, -1);
  EXPECT_EQ(legs[2].heading_deg, 0.0);
  EXPECT_EQ(legs[3].line_id, 5);
  EXPECT_EQ(legs[3].heading_deg, 270.0);
  EXPECT_EQ(legs[5].line_id, 6);
  // 3 lines (odd): the end is at (1000, 400); the return heads back along atan2(−1000, −400).
  const Leg& back = legs[6];
  EXPECT_EQ(back.label, "return");
  EXPECT_NEAR(back.length_m, std::hypot(1000.0, 400.0), 1e-9);
  EXPECT_NEAR(back.heading_deg, 180.0 + auvgrav::deg_from_rad(std::atan2(1000.0, 400.0)), 1e-9);
  EXPECT_EQ(back.speed_mps, 2.0);
  EXPECT_EQ(back.depth_m, 50.0);
  const Displacement end = dead_reckon(legs);
  EXPECT_NEAR(end.east_m, 0.0, 1e-9);
  EXPECT_NEAR(end.north_m, 0.0, 1e-9);
  EXPECT_EQ(legs[7].kind, Leg::Kind::kStatic);
  expect_round_trip(s, "lawnmower");
}

TEST(ScenarioFile, LawnmowerLineIdsMustNotCollide) {
  const std::string yaml = R"(name: t
plan:
  - lawnmower: {lines: 3, line_length_m: 100, line_spacing_m: 10, first_heading_deg: 0, speed_mps: 1,
                depth_m: 10, turn: right, first_line_id: 0}
  - lawnmower: {lines: 2, line_length_m: 100, line_spacing_m: 10, first_heading_deg: 0, speed_mps: 1,
                depth_m: 10, turn: right, first_line_id: 2}
)";
  try {
    parse_scenario(yaml, "t.yaml");
    FAIL() << "accepted";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.key_path(), "plan[1].lawnmower.first_line_id") << e.what();
    EXPECT_NE(e.message().find("survey line id 2 is already used by plan[0].lawnmower"), std::string::npos)
        << e.what();
  }
}

// ---- resolved file -----------------------------------------------------------------------------------------

TEST(ScenarioFile, ResolvedRoundTripIsExact) {
  // Values that do not print exactly in a few digits, text that needs escaping, and every leg kind.
  Scenario s = parse_scenario(kMinimal, "minimal.yaml");
  s.name = "round \"trip\" \\ test";
  s.description = "line one\nline two: with a colon, # and a hash\ttab";
  s.seed = 18446744073709551615ull;  // the largest seed
  s.trajectory.origin_lat_deg = 1.0 / 3.0;
  s.trajectory.origin_lon_deg = -179.99999999999997;
  s.sensor.log_rate_hz = 1.0 / 60.0;
  s.sensor.internal_rate_hz = 1.0;
  s.navigation.rate_hz = 1.0 / 60.0;
  s.sensor.quantum_mps2 = 3.0e-8;
  s.sensor.bias_mgal[0] = -0.0;
  s.sensor.white_mps2_per_rthz = 1.2345678901234567e-7;
  s.motion.tilt_pitch_deg_per_day = -0.000441264632649;
  s.anomaly.prisms.push_back({-1.5, 2.25, -3.125, 4.0625, 0.1, 0.7, -123.456});
  s.anomaly.point_masses.push_back({0.1, 0.2, 0.3, 6.02214076e14});  // within the range of mass_kg
  Leg cruise;
  cruise.kind = Leg::Kind::kCruise;
  cruise.label = "déjà vu";  // UTF-8 passes through
  cruise.heading_deg = 359.99999999999994;
  cruise.speed_mps = 0.1 + 0.2;
  cruise.depth_m = 12.5;
  cruise.duration_s = 100.0;
  cruise.line_id = 42;
  s.trajectory.legs.push_back(cruise);
  cruise.duration_s = 0.0;
  cruise.length_m = std::sqrt(2.0);
  cruise.line_id = -1;
  s.trajectory.legs.push_back(cruise);
  s.expect = {{"rms_error_mgal", 0.1 * 3}, {"tilt_error_rad", 1e-5}};
  expect_round_trip(s, "exact");
  // -0.0 must come back as -0.0 (the same double), not +0.0.
  const Scenario again = parse_scenario(resolved_text(s), "again.yaml");
  EXPECT_TRUE(std::signbit(again.sensor.bias_mgal[0]));
}

TEST(ScenarioFile, ResolvedFileHasEverySectionAndTheExpandedPlan) {
  const Scenario s = load_scenario(shipped("survey_lawnmower.yaml"));
  const std::string text = resolved_text(s);
  for (const char* key : {"\nname:", "\ndescription:", "\nseed:", "\ntrajectory:", "\nmotion:", "\nshaking:",
                          "\nanomaly:", "\nenvironment:", "\nsensor:", "\nnavigation:", "\nties:", "\nplan:",
                          "\nexpect:", "flicker_mps2_per_rthz_at_1mhz:", "dropout_probability:"}) {
    EXPECT_NE(text.find(key), std::string::npos) << key;
  }
  EXPECT_EQ(text.find("lawnmower:"), std::string::npos);  // expanded
  EXPECT_EQ(text.find("return:"), std::string::npos);
  EXPECT_NE(text.find("line_id: 19"), std::string::npos);
}

// ---- the shipped scenario files ----------------------------------------------------------------------------

namespace {

double duration_s(const Scenario& s) {
  double t = 0.0;
  for (const Leg& leg : s.trajectory.legs) t += leg.length_m > 0.0 ? leg.length_m / leg.speed_mps : leg.duration_s;
  return t;
}

double expected_max(const Scenario& s, const std::string& metric) {
  for (const Expectation& e : s.expect) {
    if (e.metric == metric) return e.max;
  }
  ADD_FAILURE() << s.name << " has no expectation " << metric;
  return 0.0;
}

}  // namespace

TEST(ShippedScenarios, AllLoadAndRoundTrip) {
  for (const char* file : {"bench_calibration.yaml", "survey_lawnmower.yaml", "transit_eotvos.yaml",
                           "seafloor_tilt.yaml", "strong_motion.yaml"}) {
    SCOPED_TRACE(file);
    Scenario s;
    try {
      s = load_scenario(shipped(file));
    } catch (const ScenarioError& e) {
      FAIL() << e.what();
    }
    EXPECT_EQ(s.name + ".yaml", file);
    EXPECT_FALSE(s.description.empty());
    EXPECT_FALSE(s.expect.empty());
    expect_round_trip(s, s.name);
  }
}

TEST(ShippedScenarios, BenchCalibration) {
  const Scenario s = load_scenario(shipped("bench_calibration.yaml"));
  ASSERT_EQ(s.trajectory.legs.size(), 1u);
  EXPECT_EQ(s.trajectory.legs[0].kind, Leg::Kind::kStatic);
  EXPECT_EQ(s.trajectory.legs[0].depth_m, 0.0);
  EXPECT_EQ(duration_s(s), 72.0 * 3600.0);
  EXPECT_EQ(s.sensor.log_rate_hz, 1.0);
  EXPECT_EQ(s.sensor.iir_corner_hz, 0.16);
  EXPECT_EQ(2.0 * s.environment.daily_temp_amplitude_degC, 2.0);  // peak to peak
  EXPECT_FALSE(s.motion.heave.enabled || s.motion.pitch.enabled || s.motion.roll.enabled ||
               s.motion.heading_wander.enabled || s.shaking.enabled);
  EXPECT_EQ(expected_max(s, "drift_mgal_per_day"), 1.0);
  EXPECT_EQ(expected_max(s, "rms_60s_error_mgal"), 0.1);
}

TEST(ShippedScenarios, SurveyLawnmower) {
  const Scenario s = load_scenario(shipped("survey_lawnmower.yaml"));
  const std::vector<Leg>& legs = s.trajectory.legs;
  ASSERT_GE(legs.size(), 4u);
  for (const Leg* tie : {&legs.front(), &legs.back()}) {
    EXPECT_EQ(tie->kind, Leg::Kind::kStatic);
    EXPECT_TRUE(tie->tie);
    EXPECT_EQ(tie->depth_m, 0.0);
  }
  std::set<int> lines;
  for (const Leg& leg : legs) {
    if (leg.line_id < 0) continue;
    lines.insert(leg.line_id);
    EXPECT_EQ(leg.length_m, 5000.0);
    EXPECT_EQ(leg.depth_m, 200.0);
    EXPECT_EQ(leg.speed_mps, 1.5);
  }
  EXPECT_EQ(lines.size(), 20u);
  const Displacement end = dead_reckon(legs);
  EXPECT_NEAR(std::hypot(end.east_m, end.north_m), 0.0, 1e-6);  // back at the dock
  const double hours = duration_s(s) / 3600.0;
  EXPECT_GT(hours, 23.5);  // a 24 h survey (straight legs; turns add a few minutes)
  EXPECT_LT(hours, 24.5);
  EXPECT_EQ(s.anomaly.prisms.size(), 2u);
  EXPECT_EQ(s.anomaly.point_masses.size(), 2u);
  EXPECT_EQ(expected_max(s, "rms_error_mgal"), 1.0);
}

TEST(ShippedScenarios, TransitEotvos) {
  const Scenario s = load_scenario(shipped("transit_eotvos.yaml"));
  std::set<std::pair<double, double>> heading_speed;
  for (const Leg& leg : s.trajectory.legs) {
    if (leg.kind == Leg::Kind::kCruise) heading_speed.insert({leg.heading_deg, leg.speed_mps});
  }
  // Every cardinal heading at both speeds.
  for (double h : {0.0, 90.0, 180.0, 270.0}) {
    for (double v : {1.0, 2.5}) EXPECT_EQ(heading_speed.count({h, v}), 1u) << h << " " << v;
  }
  EXPECT_EQ(heading_speed.size(), 8u);
  EXPECT_EQ(expected_max(s, "heading_correlated_mgal"), 0.2);
  EXPECT_EQ(expected_max(s, "speed_correlated_mgal"), 0.2);
}

TEST(ShippedScenarios, SeafloorTiltReproducesTheSeedExampleInForm) {
  const Scenario s = load_scenario(shipped("seafloor_tilt.yaml"));
  ASSERT_EQ(s.trajectory.legs.size(), 1u);
  const Leg& leg = s.trajectory.legs[0];
  EXPECT_EQ(leg.depth_m, s.anomaly.seafloor_depth_m);
  // 7/1/17 → 4/15/19 [seed].
  EXPECT_EQ(auvgrav::models::parse_iso8601_utc_ns(s.trajectory.start_time_utc),
            auvgrav::models::parse_iso8601_utc_ns("2017-07-01T00:00:00Z"));
  const double days = leg.duration_s / auvgrav::kSecondsPerDay;
  EXPECT_EQ(days, static_cast<double>(auvgrav::models::days_from_civil(2019, 4, 15) -
                                      auvgrav::models::days_from_civil(2017, 7, 1)));
  EXPECT_NEAR(1.0 / s.sensor.log_rate_hz, 60.0, 1e-12);
  EXPECT_EQ(s.sensor.internal_rate_hz, 0.05);  // 20-s internal steps, three per 1-minute output
  EXPECT_LT(s.sensor.iir_corner_hz, 0.5 * s.sensor.internal_rate_hz);

  // Reading of a level frame: f_s = R_mountᵀ·C_b_nᵀ·(0, 0, V) (conventions.hpp), V the seed's.
  const Eigen::Vector3d seed_start(0.50386, -0.49723, 9.77445), seed_end(0.39480, -0.54670, 9.77683);
  const double V = seed_start.norm();
  const Eigen::Matrix3d R_mount = auvgrav::models::alignment_matrix(auvgrav::rad_from_deg(s.sensor.mount_pitch_deg),
                                                                    auvgrav::rad_from_deg(s.sensor.mount_roll_deg),
                                                                    auvgrav::rad_from_deg(s.sensor.mount_yaw_deg));
  const auto reading = [&](double t_day) {
    const Eigen::Matrix3d C_b_n = auvgrav::models::body_to_enu(
        auvgrav::rad_from_deg(leg.heading_deg), auvgrav::rad_from_deg(s.motion.tilt_pitch_deg_per_day * t_day),
        auvgrav::rad_from_deg(s.motion.tilt_roll_deg_per_day * t_day));
    return Eigen::Vector3d(R_mount.transpose() * C_b_n.transpose() * Eigen::Vector3d(0.0, 0.0, V));
  };
  const Eigen::Vector3d start = reading(0.0), end = reading(days);
  // The start reading points along the seed's (mount angles printed to 12 digits: ~1e-13 rad).
  EXPECT_LT((start - seed_start).norm(), 1e-9);
  // The tilts the seed's formulas give from the simulated readings match the seed's printed result.
  const auvgrav::models::TiltChange ours = auvgrav::models::tilt_change(start, end);
  const auvgrav::models::TiltChange seeds = auvgrav::models::tilt_change(seed_start, seed_end);
  EXPECT_NEAR(ours.dtheta_x_rad, -0.01114, 0.5e-5);  // seed: −0.01114 rad
  EXPECT_NEAR(ours.dtheta_y_rad, -0.00505, 0.5e-5);  // seed: −0.00505 rad
  EXPECT_NEAR(ours.dtheta_x_rad, seeds.dtheta_x_rad, 1e-6);
  EXPECT_NEAR(ours.dtheta_y_rad, seeds.dtheta_y_rad, 1e-6);
  EXPECT_NEAR(ours.dtheta_hp_rad, seeds.dtheta_hp_rad, 1e-6);
  EXPECT_FALSE(s.motion.heave.enabled || s.motion.pitch.enabled || s.motion.roll.enabled ||
               s.motion.heading_wander.enabled);
  EXPECT_EQ(expected_max(s, "tilt_error_rad"), 1e-5);
}

TEST(ShippedScenarios, StrongMotion) {
  const Scenario s = load_scenario(shipped("strong_motion.yaml"));
  EXPECT_EQ(duration_s(s), 1800.0);
  EXPECT_EQ(s.sensor.log_rate_hz, 20.0);
  EXPECT_EQ(s.sensor.internal_rate_hz, 100.0);
  EXPECT_GT(s.sensor.iir_corner_hz, 0.16);  // a lower IA than the seed's 13
  EXPECT_TRUE(s.shaking.enabled);
  EXPECT_EQ(s.shaking.duration_s, 120.0);
  EXPECT_EQ(s.shaking.peak_accel_mps2, auvgrav::kStandardGravity_mps2);
  EXPECT_EQ(s.shaking.f_min_hz, 0.5);
  EXPECT_EQ(s.shaking.f_max_hz, 5.0);
  EXPECT_LE(s.shaking.start_s + s.shaking.duration_s, duration_s(s));
  // Peak specific force stays inside full scale on every axis (so nothing should clip).
  const double fs = s.sensor.full_scale_g * auvgrav::kStandardGravity_mps2;
  EXPECT_LT(s.shaking.peak_accel_mps2, fs);
  EXPECT_LT(9.81 + s.shaking.vertical_ratio * s.shaking.peak_accel_mps2, fs);
  EXPECT_EQ(s.sensor.full_scale_g, 3.0);
  EXPECT_EQ(expected_max(s, "gravity_vector_change_mgal"), 0.5);
}

// ---- the process: section ----------------------------------------------------------------------------------

namespace {

/// Every value of a ProcessConfig, as text: write_process_config writes numbers exactly, so equal texts mean
/// equal configurations (keys_set compared separately).
std::string process_text(const ProcessConfig& c) {
  std::ostringstream out;
  write_process_config(c, out);
  return out.str();
}

std::string resolved_text(const ScenarioFile& f) {
  std::ostringstream out;
  write_resolved_scenario(f, out);
  return out.str();
}

/// A folder of its own under the test temp dir (for path resolution).
fs::path fresh_dir(const std::string& name) {
  const fs::path p = fs::absolute(fs::path(::testing::TempDir()) / ("auvgrav_scenario_file_test_" + name));
  fs::remove_all(p);
  fs::create_directories(p);
  return p.lexically_normal();
}

std::string write_at(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out << text;
  return path.string();
}

const std::string kWithTie =
    "name: tied\n"
    "plan:\n"
    "  - static: {label: dock, duration_s: 3600, depth_m: 0, tie: true}\n";

/// Writes, reloads and compares a ScenarioFile: same scenario, same processing (including which
/// installation keys are set), and the same text when written again.
void expect_round_trip(const ScenarioFile& f, const std::string& name) {
  SCOPED_TRACE("resolved round trip of " + name);
  const std::string text = resolved_text(f);
  const std::string path = write_temp(name + ".resolved.yaml", text);
  ScenarioFile again;
  try {
    again = load_scenario_file(path);
  } catch (const ScenarioError& e) {
    FAIL() << "the resolved file does not load: " << e.what() << "\n" << text;
  }
  expect_same(f.scenario, again.scenario);
  EXPECT_EQ(process_text(again.process), process_text(f.process));
  for (const std::string& key : installation_keys()) {
    EXPECT_EQ(again.process.was_set(key), f.process.was_set(key)) << key;
  }
  EXPECT_EQ(resolved_text(again), text);
}

}  // namespace

TEST(ScenarioFileProcess, NoSectionGivesTheDefaults) {
  const std::string file = write_temp("no_process.yaml", kMinimal);
  const ScenarioFile f = load_scenario_file(file);
  EXPECT_EQ(f.path, file);
  expect_same(f.scenario, load_scenario(file));
  EXPECT_EQ(process_text(f.process), process_text(ProcessConfig()));
  EXPECT_TRUE(f.process.keys_set.empty());
}

TEST(ScenarioFileProcess, SectionIsRead) {
  const std::string yaml = kWithTie +
                           "process:\n"
                           "  mode: risg\n"
                           "  mount_pitch_deg: 0.25\n"
                           "  filter: {kind: boxcar, length_s: 60, output_interval_s: 60}\n"
                           "  calibration:\n"
                           "    fit: ties\n"
                           "    settling: true\n";
  const std::string file = write_temp("process.yaml", yaml);
  const ScenarioFile f = load_scenario_file(file);
  EXPECT_EQ(f.process.engine.mode, MotionMode::kRisg);
  EXPECT_EQ(f.process.engine.mount_pitch_deg, 0.25);
  EXPECT_EQ(f.process.engine.filter_kind, FilterKind::kBoxcar);
  EXPECT_EQ(f.process.engine.filter_length_s, 60.0);
  EXPECT_EQ(f.process.engine.output_interval_s, 60.0);
  EXPECT_EQ(f.process.engine.filter_mode, FilterMode::kZeroPhase);  // default
  EXPECT_EQ(f.process.calibration.fit, CalibrationPlan::Fit::kTies);
  EXPECT_TRUE(f.process.calibration.settling);
  // Relative to the section: "filter.length_s", not "process.filter.length_s".
  EXPECT_EQ(f.process.keys_set, (std::vector<std::string>{"mode", "mount_pitch_deg", "filter.kind", "filter.length_s",
                                                          "filter.output_interval_s", "calibration.fit",
                                                          "calibration.settling"}));
  // The scenario part is what load_scenario reads.
  expect_same(f.scenario, load_scenario(file));
  expect_same(parse_scenario_file(yaml, "process.yaml").scenario, f.scenario);
}

TEST(ScenarioFileProcess, LoadScenarioIgnoresTheSection) {
  // load_scenario accepts the section without reading it; load_scenario_file refuses the same mistake.
  const std::string file = write_temp("ignored.yaml", kMinimal + "process:\n  filtr: {kind: boxcar}\n");
  EXPECT_EQ(load_scenario(file).name, "minimal");
  try {
    load_scenario_file(file);
    FAIL() << "accepted";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.key_path(), "process.filtr") << e.what();
    EXPECT_EQ(e.line(), 5) << e.what();
    EXPECT_NE(e.message().find("did you mean filter?"), std::string::npos) << e.what();
  }
}

namespace {

std::vector<Refusal> process_refusals() {
  const std::string self = "auvgrav_scenario_file_test_process_refusal.yaml";  // write_temp's name for the file
  return {
      {"engine rule at its key", kWithTie + "process:\n  filter:\n    length_s: 0  #<-\n", {},
       "process.filter.length_s", "must be in [1, 1e6] s, got 0"},
      {"filter length absurd", kWithTie + "process:\n  filter: {length_s: 1e12}  #<-\n", {},
       "process.filter.length_s", "must be in [1, 1e6] s, got 1e+12"},
      {"filter length tiny", kWithTie + "process:\n  filter: {length_s: 1e-9}  #<-\n", {},
       "process.filter.length_s", "must be in [1, 1e6] s, got 1e-09"},
      {"clock offset absurd", kWithTie + "process:\n  nav_time_offset_s: 1e18  #<-\n", {},
       "process.nav_time_offset_s", "must be in [-1e9, 1e9] s, got 1e+18"},
      {"unknown key", kWithTie + "process:\n  mdoe: risg  #<-\n", {}, "process.mdoe", "did you mean mode?"},
      {"bad choice", kWithTie + "process:\n  calibration: {fit: all}  #<-\n", {}, "process.calibration.fit",
       "unknown value \"all\""},
      {"section not a map", kWithTie + "process: [1]  #<-\n", {}, "process", "expected a map of keys"},
      {"process misspelt", kWithTie + "proces: {}  #<-\n", {}, "proces", "did you mean process?"},
      {"fit ties without a tie leg", kMinimal + "process:\n  calibration:\n    fit: ties  #<-\n", {},
       "process.calibration.fit", "the plan has no tie leg"},
      {"prior scenario missing", kWithTie + "process:\n  calibration: {prior_scenario: no_such_bench.yaml}  #<-\n",
       {}, "process.calibration.prior_scenario", "no such file: "},
      {"prior scenario is the file itself", kWithTie + "process:\n  calibration:\n    prior_scenario: " + self +
                                                "  #<-\n",
       {}, "process.calibration.prior_scenario", "cannot be its own prior"},
      {"prior file missing", kWithTie + "process:\n  calibration:\n    prior_file: no_such_fit.json  #<-\n", {},
       "process.calibration.prior_file", "no such file"},
      // Overrides into the section: errors name the override.
      {"override breaks an engine rule", kWithTie, {"process.filter.length_s=0"}, "process.filter.length_s",
       "must be in [1, 1e6] s, got 0"},
      {"override key does not exist", kWithTie, {"process.filtr.kind=boxcar"}, "process.filtr",
       "did you mean filter?"},
      {"override value of the wrong type", kWithTie + "process:\n  tide: true\n", {"process.tide=yes"},
       "process.tide", "expected true or false"},
      {"override asks for ties without a tie leg", kMinimal, {"process.calibration.fit=ties"},
       "process.calibration.fit", "the plan has no tie leg"},
      {"ties+static without a tie leg", kMinimal + "process:\n  calibration:\n    fit: ties+static  #<-\n", {},
       "process.calibration.fit", "fit: ties+static needs tie windows, but the plan has no tie leg"},
      {"override prior missing", kWithTie, {"process.calibration.prior_scenario=/no/such/bench.yaml"},
       "process.calibration.prior_scenario", "no such file: /no/such/bench.yaml"},
  };
}

}  // namespace

TEST(ScenarioFileProcess, RefusalsNameTheKeyPathAndLine) {
  for (const Refusal& c : process_refusals()) {
    SCOPED_TRACE(c.name);
    const std::string file = write_temp("process_refusal.yaml", c.yaml);
    try {
      load_scenario_file(file, c.overrides);
      ADD_FAILURE() << "accepted:\n" << c.yaml;
    } catch (const ScenarioError& e) {
      EXPECT_EQ(e.file(), file);
      EXPECT_EQ(e.key_path(), c.key_path) << e.what();
      EXPECT_EQ(e.line(), c.overrides.empty() ? marked_line(c.yaml) : 0) << e.what();
      EXPECT_NE(e.message().find(c.message_part), std::string::npos) << e.what();
      EXPECT_EQ(e.override_text(), c.overrides.empty() ? "" : c.overrides.back()) << e.what();
    }
  }
}

TEST(ScenarioFileProcess, OverridesReachTheSection) {
  // Into an existing section and into sections the overrides create.
  const std::string file = write_temp("process_override.yaml", kWithTie + "process:\n  mode: sisg\n");
  const ScenarioFile f = load_scenario_file(
      file, {"process.mode=risg", "process.filter.length_s=120", "process.calibration.fit=none",
             "process.lever_arm_m=[0, 0.5, -0.2]", "seed=9"});
  EXPECT_EQ(f.process.engine.mode, MotionMode::kRisg);
  EXPECT_EQ(f.process.engine.filter_length_s, 120.0);
  EXPECT_EQ(f.process.calibration.fit, CalibrationPlan::Fit::kNone);
  EXPECT_EQ(f.process.engine.lever_arm_m[1], 0.5);
  EXPECT_EQ(f.scenario.seed, 9u);
  EXPECT_EQ(f.process.keys_set,
            (std::vector<std::string>{"mode", "lever_arm_m", "filter.length_s", "calibration.fit"}));
  // A file without a process section: the override creates it.
  const ScenarioFile g = load_scenario_file(write_temp("process_override2.yaml", kMinimal), {"process.mode=risg"});
  EXPECT_EQ(g.process.engine.mode, MotionMode::kRisg);
  EXPECT_EQ(g.process.keys_set, std::vector<std::string>{"mode"});
}

TEST(ScenarioFileProcess, PriorPathsAreResolvedAgainstTheScenarioFolder) {
  const fs::path d = fresh_dir("priors");
  const std::string bench = write_at(d / "bench" / "bench.yaml", kWithTie);
  const std::string fit = write_at(d / "fits" / "bench_fit.json", "{}\n");
  const std::string survey =
      write_at(d / "survey" / "survey.yaml",
               kWithTie + "process:\n  calibration:\n    fit: ties\n    prior_scenario: ../bench/./bench.yaml\n");
  const ScenarioFile f = load_scenario_file(survey);
  EXPECT_EQ(f.process.calibration.prior_scenario, bench);
  EXPECT_TRUE(fs::path(f.process.calibration.prior_scenario).is_absolute());

  const ScenarioFile g = load_scenario_file(
      write_at(d / "survey" / "survey2.yaml", kWithTie + "process:\n  calibration: {prior_file: ../fits/bench_fit.json}\n"));
  EXPECT_EQ(g.process.calibration.prior_file, fit);

  // From an override the path is a command-line path: relative to the current directory. The same relative
  // text in the file is taken from the file's folder, where it does not exist.
  const std::string elsewhere = write_at(d / "elsewhere" / "fit_here.json", "{}\n");
  struct CwdGuard {
    fs::path saved = fs::current_path();
    ~CwdGuard() { fs::current_path(saved); }
  } guard;
  fs::current_path(d / "elsewhere");
  const ScenarioFile h = load_scenario_file(survey, {"process.calibration.prior_scenario=",
                                                     "process.calibration.prior_file=fit_here.json"});
  EXPECT_EQ(h.process.calibration.prior_file, elsewhere);
  EXPECT_TRUE(h.process.calibration.prior_scenario.empty());
  try {
    load_scenario_file(write_at(d / "survey" / "survey3.yaml",
                                kWithTie + "process:\n  calibration:\n    prior_file: fit_here.json\n"));
    FAIL() << "accepted";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.key_path(), "process.calibration.prior_file") << e.what();
    EXPECT_EQ(e.line(), 6) << e.what();
    EXPECT_NE(e.message().find("no such file: " + (d / "survey" / "fit_here.json").string()), std::string::npos)
        << e.what();
  }
}

TEST(ScenarioFileProcess, ResolvedRoundTripIsExact) {
  const fs::path d = fresh_dir("resolved");
  write_at(d / "bench.yaml", kWithTie);
  ScenarioFile f = load_scenario_file(
      write_at(d / "survey.yaml", kWithTie + "process:\n"
                                             "  mode: risg\n"
                                             "  mount_roll_deg: -0.2\n"   // one installation key set
                                             "  lever_arm_m: [0, 0.5, -0.2]\n"
                                             "  filter: {kind: blackman, length_s: 300, mode: causal}\n"
                                             "  calibration: {fit: ties, prior_scenario: bench.yaml}\n"));
  f.process.engine.filter_length_s = 1.0 / 3.0 * 900.0;
  f.process.engine.nav_time_offset_s = 0.1 + 0.2;
  f.process.calibration.average_s = 59.999999999999993;
  expect_round_trip(f, "process");

  const std::string text = resolved_text(f);
  // The scenario part is exactly the old writer's output; the process section follows it.
  std::ostringstream scenario_only;
  write_resolved_scenario(f.scenario, scenario_only);
  EXPECT_EQ(text.compare(0, scenario_only.str().size(), scenario_only.str()), 0);
  EXPECT_NE(text.find("\nprocess:\n  mode: risg\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\n  mount_roll_deg: -0.2\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\n  lever_arm_m: [0, 0.5, -0.2]\n"), std::string::npos) << text;
  // Unset installation keys stay unset: named in a comment, not written as values.
  EXPECT_NE(text.find("# not set here (taken from the sensor's installation): mount_pitch_deg, mount_yaw_deg, "
                      "mount_sigma_deg, iir_corner_hz, full_scale_g\n"),
            std::string::npos)
      << text;
  const std::string process_part = text.substr(text.find("\nprocess:\n"));
  for (const char* key : {"\n  mount_pitch_deg:", "\n  mount_yaw_deg:", "\n  iir_corner_hz:", "\n  full_scale_g:"}) {
    EXPECT_EQ(process_part.find(key), std::string::npos) << key;
  }
  EXPECT_NE(text.find("\n    prior_scenario: \"" + (d / "bench.yaml").string() + "\"\n"), std::string::npos) << text;
}

// ---- the shipped scenario files' process sections ----------------------------------------------------------

TEST(ShippedScenarios, AllLoadWithTheirProcessSection) {
  for (const char* file : {"bench_calibration.yaml", "survey_lawnmower.yaml", "transit_eotvos.yaml",
                           "seafloor_tilt.yaml", "strong_motion.yaml"}) {
    SCOPED_TRACE(file);
    ScenarioFile f;
    try {
      f = load_scenario_file(shipped(file));
    } catch (const ScenarioError& e) {
      FAIL() << e.what();
    }
    expect_same(f.scenario, load_scenario(shipped(file)));
    // Each states its processing, but leaves the installation to the sensor section.
    EXPECT_TRUE(f.process.was_set("filter.kind"));
    EXPECT_TRUE(f.process.was_set("filter.length_s"));
    EXPECT_TRUE(f.process.was_set("calibration.fit"));
    for (const std::string& key : installation_keys()) EXPECT_FALSE(f.process.was_set(key)) << key;
    expect_round_trip(f, f.scenario.name + "_process");
  }
}

TEST(ShippedScenarios, ProcessSectionsAsChosen) {
  const auto fit_is_ties = [](const ScenarioFile& f) {
    return f.process.calibration.fit == CalibrationPlan::Fit::kTies;
  };
  const auto has_tie_leg = [](const ScenarioFile& f) {
    return std::any_of(f.scenario.trajectory.legs.begin(), f.scenario.trajectory.legs.end(),
                       [](const Leg& leg) { return leg.tie; });
  };
  {
    SCOPED_TRACE("bench_calibration");
    const ScenarioFile f = load_scenario_file(shipped("bench_calibration.yaml"));
    const auvgrav::engine::EngineConfig& e = f.process.engine;
    EXPECT_EQ(e.filter_kind, FilterKind::kBoxcar);  // the seed's 60 s averages every minute
    EXPECT_EQ(e.filter_length_s, 60.0);
    EXPECT_EQ(e.output_interval_s, 60.0);
    EXPECT_EQ(e.filter_mode, FilterMode::kZeroPhase);
    EXPECT_TRUE(fit_is_ties(f));
    EXPECT_TRUE(has_tie_leg(f));  // the bench leg is the tie
    EXPECT_TRUE(f.process.calibration.drift_rate);
    EXPECT_TRUE(f.process.calibration.thermal);
    const bool has_settling = std::any_of(std::begin(f.scenario.sensor.settling_mgal),
                                          std::end(f.scenario.sensor.settling_mgal), [](double a) { return a != 0.0; });
    EXPECT_EQ(f.process.calibration.settling, has_settling);
    EXPECT_TRUE(f.process.calibration.prior_scenario.empty());
  }
  {
    SCOPED_TRACE("survey_lawnmower");
    const ScenarioFile f = load_scenario_file(shipped("survey_lawnmower.yaml"));
    const auvgrav::engine::EngineConfig& e = f.process.engine;
    EXPECT_EQ(e.mode, MotionMode::kSisg);
    EXPECT_EQ(e.filter_kind, FilterKind::kBlackman);
    EXPECT_EQ(e.filter_length_s, 300.0);
    EXPECT_EQ(e.output_interval_s, 10.0);
    EXPECT_EQ(e.filter_mode, FilterMode::kZeroPhase);
    EXPECT_TRUE(fit_is_ties(f));
    EXPECT_TRUE(has_tie_leg(f));
    EXPECT_EQ(f.process.calibration.prior_scenario,
              fs::absolute(shipped("bench_calibration.yaml")).lexically_normal().string());
    EXPECT_TRUE(f.process.calibration.drift_rate);
  }
  {
    SCOPED_TRACE("transit_eotvos");
    const ScenarioFile f = load_scenario_file(shipped("transit_eotvos.yaml"));
    const auvgrav::engine::EngineConfig& e = f.process.engine;
    EXPECT_EQ(e.mode, MotionMode::kSisg);
    EXPECT_EQ(e.filter_kind, FilterKind::kBlackman);
    EXPECT_EQ(e.filter_length_s, 300.0);
    EXPECT_EQ(e.output_interval_s, 10.0);
    EXPECT_EQ(fit_is_ties(f), has_tie_leg(f));  // ties when the plan has them
    EXPECT_TRUE(has_tie_leg(f));
  }
  for (const auto& [file, length_s] : {std::pair<const char*, double>{"seafloor_tilt.yaml", 60.0},
                                       {"strong_motion.yaml", 10.0}}) {
    SCOPED_TRACE(file);
    const ScenarioFile f = load_scenario_file(shipped(file));
    EXPECT_EQ(f.process.calibration.fit, CalibrationPlan::Fit::kNone);
    EXPECT_EQ(f.process.engine.filter_kind, FilterKind::kBoxcar);
    EXPECT_EQ(f.process.engine.filter_length_s, length_s);
  }
}
