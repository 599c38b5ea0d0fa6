// Processing configuration files: io/config/include/auvgrav/io/config/process_config.hpp.
// Defaults are those of engine/config.hpp and CalibrationPlan; refusals are checked for the key path and the
// 1-based line, which each case marks in its YAML text with "#<-" (so the expected line is not hand-counted).
#include "auvgrav/io/config/process_config.hpp"

#include "auvgrav/io/config/scenario_file.hpp"  // ScenarioError

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

using auvgrav::engine::EngineConfig;
using auvgrav::engine::FilterKind;
using auvgrav::engine::FilterMode;
using auvgrav::engine::MotionMode;
using auvgrav::io::CalibrationPlan;
using auvgrav::io::installation_keys;
using auvgrav::io::load_process_config;
using auvgrav::io::parse_process_config;
using auvgrav::io::process_config_keys;
using auvgrav::io::ProcessConfig;
using auvgrav::io::ScenarioError;
using auvgrav::io::write_process_config;
namespace fs = std::filesystem;

namespace {

// ---- comparison (exact: the round trip must be bit-identical) ----------------------------------------------

void expect_same(const ProcessConfig& a, const ProcessConfig& b) {
  const EngineConfig& x = a.engine;
  const EngineConfig& y = b.engine;
  EXPECT_EQ(x.mode, y.mode);
  EXPECT_EQ(x.mount_pitch_deg, y.mount_pitch_deg);
  EXPECT_EQ(x.mount_roll_deg, y.mount_roll_deg);
  EXPECT_EQ(x.mount_yaw_deg, y.mount_yaw_deg);
  EXPECT_EQ(x.mount_sigma_deg, y.mount_sigma_deg);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(x.lever_arm_m[i], y.lever_arm_m[i]) << "lever_arm_m[" << i << "]";
  EXPECT_EQ(x.iir_corner_hz, y.iir_corner_hz);
  EXPECT_EQ(x.full_scale_g, y.full_scale_g);
  EXPECT_EQ(x.nav_time_offset_s, y.nav_time_offset_s);
  EXPECT_EQ(x.estimate_time_offset, y.estimate_time_offset);
  EXPECT_EQ(x.max_time_offset_s, y.max_time_offset_s);
  EXPECT_EQ(x.max_nav_gap_s, y.max_nav_gap_s);
  EXPECT_EQ(x.max_triax_gap_s, y.max_triax_gap_s);
  EXPECT_EQ(x.water_density_kgm3, y.water_density_kgm3);
  EXPECT_EQ(x.geoid_height_m, y.geoid_height_m);
  EXPECT_EQ(x.tide, y.tide);
  EXPECT_EQ(x.filter_kind, y.filter_kind);
  EXPECT_EQ(x.filter_length_s, y.filter_length_s);
  EXPECT_EQ(x.filter_mode, y.filter_mode);
  EXPECT_EQ(x.output_interval_s, y.output_interval_s);
  EXPECT_EQ(x.emit_edges, y.emit_edges);
  EXPECT_EQ(x.sensor_white_mps2_per_rthz, y.sensor_white_mps2_per_rthz);
  EXPECT_EQ(x.velocity_noise_mps, y.velocity_noise_mps);
  EXPECT_EQ(x.depth_noise_m, y.depth_noise_m);
  EXPECT_EQ(x.attitude_bias_deg, y.attitude_bias_deg);
  EXPECT_EQ(x.outlier_sigma, y.outlier_sigma);
  EXPECT_EQ(x.horizontal_bias_mps2, y.horizontal_bias_mps2);
  EXPECT_EQ(x.tilt_leak_flag_mps2, y.tilt_leak_flag_mps2);
  EXPECT_EQ(x.calibration_flag_mps2, y.calibration_flag_mps2);
  const CalibrationPlan& p = a.calibration;
  const CalibrationPlan& q = b.calibration;
  EXPECT_EQ(p.fit, q.fit);
  EXPECT_EQ(p.prior_file, q.prior_file);
  EXPECT_EQ(p.prior_scenario, q.prior_scenario);
  EXPECT_EQ(p.drift_rate, q.drift_rate);
  EXPECT_EQ(p.thermal, q.thermal);
  EXPECT_EQ(p.thermal_rate, q.thermal_rate);
  EXPECT_EQ(p.settling, q.settling);
  EXPECT_EQ(p.horizontal_bias, q.horizontal_bias);
  EXPECT_EQ(p.average_s, q.average_s);
  EXPECT_EQ(p.tie_margin_s, q.tie_margin_s);
  const auto& ps = p.static_periods;
  const auto& qs = q.static_periods;
  EXPECT_EQ(ps.detect, qs.detect);
  EXPECT_EQ(ps.detector.block_s, qs.detector.block_s);
  EXPECT_EQ(ps.detector.min_duration_s, qs.detector.min_duration_s);
  EXPECT_EQ(ps.detector.max_speed_mps, qs.detector.max_speed_mps);
  EXPECT_EQ(ps.detector.max_depth_range_m, qs.detector.max_depth_range_m);
  EXPECT_EQ(ps.detector.max_heading_range_deg, qs.detector.max_heading_range_deg);
  EXPECT_EQ(ps.detector.max_gravity_std_mgal, qs.detector.max_gravity_std_mgal);
  EXPECT_EQ(ps.detector.max_position_drift_m, qs.detector.max_position_drift_m);
  EXPECT_EQ(ps.detector.site_radius_m, qs.detector.site_radius_m);
  EXPECT_EQ(ps.detector.site_depth_tolerance_m, qs.detector.site_depth_tolerance_m);
  EXPECT_EQ(ps.margin_s, qs.margin_s);
  EXPECT_EQ(ps.per_site, qs.per_site);
  EXPECT_EQ(ps.windows, qs.windows);
  EXPECT_EQ(ps.windows_file, qs.windows_file);
}

// ---- files -------------------------------------------------------------------------------------------------

/// A fresh folder for this test program's files.
const fs::path& dir() {
  static const fs::path d = [] {
    const fs::path p = fs::path(::testing::TempDir()) / "auvgrav_process_config_test";
    fs::remove_all(p);
    fs::create_directories(p);
    return fs::absolute(p).lexically_normal();
  }();
  return d;
}

std::string write_file(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out << text;
  return path.string();
}
std::string write_temp(const std::string& name, const std::string& text) { return write_file(dir() / name, text); }

std::string written(const ProcessConfig& c, int indent = 0) {
  std::ostringstream out;
  write_process_config(c, out, indent);
  return out.str();
}

/// The 1-based line of the "#<-" marker.
int marked_line(const std::string& yaml) {
  const std::size_t pos = yaml.find("#<-");
  if (pos == std::string::npos) return 0;
  int line = 1;
  for (std::size_t i = 0; i < pos; ++i) line += yaml[i] == '\n' ? 1 : 0;
  return line;
}

/// A value different from the default for every key (dotted key → YAML value text). Paths name files that
/// exist (created by the test that uses them) relative to the configuration's folder.
const std::vector<std::pair<std::string, std::string>>& non_default_values() {
  static const std::vector<std::pair<std::string, std::string>> kValues = {
      {"mode", "risg"},
      {"mount_pitch_deg", "1.25"},
      {"mount_roll_deg", "-0.75"},
      {"mount_yaw_deg", "179.5"},
      {"mount_sigma_deg", "0.05"},
      {"lever_arm_m", "[0.1, -0.2, 0.3]"},
      {"iir_corner_hz", "0"},
      {"full_scale_g", "2"},
      {"outlier_sigma", "12"},
      {"nav_time_offset_s", "-0.35"},
      {"estimate_time_offset", "true"},
      {"max_time_offset_s", "3"},
      {"max_nav_gap_s", "1.5"},
      {"velocity_smoothing_s", "20"},
      {"max_triax_gap_s", "7"},
      {"water_density_kgm3", "1025.5"},
      {"geoid_height_m", "-12.5"},
      {"tide", "false"},
      {"filter.kind", "boxcar"},
      {"filter.length_s", "60"},
      {"filter.mode", "causal"},
      {"filter.output_interval_s", "60"},
      {"filter.emit_edges", "false"},
      {"noise.sensor_white_mps2_per_rthz", "3.5e-7"},
      {"noise.velocity_noise_mps", "0.02"},
      {"noise.depth_noise_m", "0.03"},
      {"noise.attitude_bias_deg", "0.03"},
      {"noise.horizontal_bias_mps2", "5.0e-5"},
      {"noise.tilt_leak_flag_mps2", "2.0e-5"},
      {"noise.calibration_flag_mps2", "3.0e-5"},
      {"calibration.fit", "none"},
      {"calibration.prior_file", "fits/bench.json"},
      {"calibration.prior_scenario", "scenarios/bench.yaml"},
      {"calibration.drift_rate", "false"},
      {"calibration.thermal", "false"},
      {"calibration.thermal_rate", "true"},
      {"calibration.settling", "true"},
      {"calibration.horizontal_bias", "false"},
      {"calibration.average_s", "120"},
      {"calibration.tie_margin_s", "0"},
      {"calibration.prior.b1_sigma_mgal_per_day", "2"},
      {"calibration.prior.b1_change_sigma_mgal_per_day", "0.5"},
      {"calibration.prior.thermal_sigma_mgal_per_K", "3"},
      {"calibration.prior.thermal_rate_sigma_mgal_per_K_per_h", "20"},
      {"calibration.prior.settling_sigma_mgal", "1"},
      {"calibration.prior.settling_tau_day", "2"},
      {"calibration.prior.max_abs_b1_mgal_per_day", "5"},
      {"calibration.prior.max_abs_thermal_mgal_per_K", "10"},
      {"calibration.prior.max_abs_settling_mgal", "15"},
      {"calibration.static.detect", "false"},
      {"calibration.static.block_s", "30"},
      {"calibration.static.min_duration_s", "900"},
      {"calibration.static.max_speed_mps", "0.2"},
      {"calibration.static.max_depth_range_m", "2.5"},
      {"calibration.static.max_heading_range_deg", "7"},
      {"calibration.static.max_gravity_std_mgal", "20"},
      {"calibration.static.max_position_drift_m", "50"},
      {"calibration.static.site_radius_m", "250"},
      {"calibration.static.site_depth_tolerance_m", "10"},
      {"calibration.static.margin_s", "120"},
      {"calibration.static.offsets", "period"},
      {"calibration.static.windows", "[[2026-04-15T10:00:00Z, 2026-04-15T14:00:00Z], [1776261600, 1776268800.5]]"},
      {"calibration.static.windows_file", "fits/windows.txt"},
  };
  return kValues;
}

/// "filter.length_s", "60" → "filter:\n  length_s: 60\n" (and "calibration.static.x" two levels down).
std::string yaml_for(const std::string& key, const std::string& value) {
  const std::size_t dot = key.find('.');
  if (dot == std::string::npos) return key + ": " + value + "\n";
  const std::size_t dot2 = key.find('.', dot + 1);
  if (dot2 == std::string::npos) return key.substr(0, dot) + ":\n  " + key.substr(dot + 1) + ": " + value + "\n";
  return key.substr(0, dot) + ":\n  " + key.substr(dot + 1, dot2 - dot - 1) + ":\n    " + key.substr(dot2 + 1) + ": " +
         value + "\n";
}

/// The keys given, grouped into their sections (each section once, as YAML requires).
std::string yaml_for_all(const std::vector<std::pair<std::string, std::string>>& values) {
  std::string top;
  std::vector<std::pair<std::string, std::string>> sections;  // section → its lines
  for (const auto& [key, value] : values) {
    const std::size_t dot = key.find('.');
    if (dot == std::string::npos) {
      top += key + ": " + value + "\n";
      continue;
    }
    const std::string section = key.substr(0, dot);
    auto it = std::find_if(sections.begin(), sections.end(), [&](const auto& s) { return s.first == section; });
    if (it == sections.end()) it = sections.insert(sections.end(), {section, ""});
    const std::size_t dot2 = key.find('.', dot + 1);
    if (dot2 == std::string::npos) {
      it->second += "  " + key.substr(dot + 1) + ": " + value + "\n";
    } else {  // one sub-section (calibration.static): written once, its keys below it
      const std::string sub = "  " + key.substr(dot + 1, dot2 - dot - 1) + ":\n";
      if (it->second.find(sub) == std::string::npos) it->second += sub;
      it->second += "    " + key.substr(dot2 + 1) + ": " + value + "\n";
    }
  }
  for (const auto& [section, lines] : sections) top += section + ":\n" + lines;
  return top;
}

void make_prior_files() {
  write_temp("fits/bench.json", "{}\n");
  write_temp("fits/windows.txt", "2026-04-16T00:00:00Z,2026-04-16T03:00:00Z\n");
  write_temp("scenarios/bench.yaml", "name: bench\nplan: [{static: {duration_s: 60, tie: true}}]\n");
}

}  // namespace

// ---- defaults ----------------------------------------------------------------------------------------------

TEST(ProcessConfig, EmptyFileTakesEveryDefault) {
  const ProcessConfig expected;
  for (const char* text : {"", "# only a comment\n", "{}\n", "filter:\nnoise: {}\ncalibration:\n"}) {
    SCOPED_TRACE(text);
    const ProcessConfig c = load_process_config(write_temp("empty.yaml", text));
    expect_same(c, expected);
    EXPECT_TRUE(c.keys_set.empty());
  }
  // The defaults are the documented ones.
  const ProcessConfig c = load_process_config(write_temp("empty.yaml", ""));
  EXPECT_EQ(c.engine.mode, MotionMode::kSisg);
  EXPECT_EQ(c.engine.filter_kind, FilterKind::kBlackman);
  EXPECT_EQ(c.engine.filter_length_s, 300.0);
  EXPECT_EQ(c.engine.filter_mode, FilterMode::kZeroPhase);
  EXPECT_EQ(c.engine.output_interval_s, 10.0);
  EXPECT_EQ(c.engine.iir_corner_hz, 0.16);
  EXPECT_EQ(c.calibration.fit, CalibrationPlan::Fit::kTies);
  EXPECT_TRUE(c.calibration.prior_file.empty());
  EXPECT_TRUE(c.calibration.prior_scenario.empty());
  EXPECT_EQ(c.calibration.average_s, 60.0);
  EXPECT_EQ(c.calibration.tie_margin_s, 60.0);
}

TEST(ProcessConfig, NullNodeTakesEveryDefault) {
  const ProcessConfig c = parse_process_config(YAML::Node(), "none.yaml");
  expect_same(c, ProcessConfig());
  EXPECT_TRUE(c.keys_set.empty());
}

// ---- every key ---------------------------------------------------------------------------------------------

TEST(ProcessConfig, KeyListsMatchTheDocumentedKeys) {
  std::vector<std::string> documented;
  for (const auto& kv : non_default_values()) documented.push_back(kv.first);
  EXPECT_EQ(process_config_keys(), documented);
  EXPECT_EQ(installation_keys(),
            (std::vector<std::string>{"mount_pitch_deg", "mount_roll_deg", "mount_yaw_deg", "mount_sigma_deg",
                                      "lever_arm_m", "iir_corner_hz", "full_scale_g"}));
}

TEST(ProcessConfig, EachKeyAloneIsReadAndRecorded) {
  make_prior_files();
  const std::string defaults = written(ProcessConfig());
  for (const auto& [key, value] : non_default_values()) {
    SCOPED_TRACE(key);
    const ProcessConfig c = load_process_config(write_temp("one.yaml", yaml_for(key, value)));
    EXPECT_EQ(c.keys_set, std::vector<std::string>{key});
    EXPECT_TRUE(c.was_set(key));
    // The value went somewhere: the configuration differs from the defaults.
    EXPECT_NE(written(c), defaults);
  }
}

TEST(ProcessConfig, EveryKeyIsReadIntoItsField) {
  make_prior_files();
  const std::string yaml = R"(# every key, none at its default (prior_scenario: see PriorPathsAreResolved)
mode: risg
mount_pitch_deg: 1.25
mount_roll_deg: -0.75
mount_yaw_deg: 179.5
mount_sigma_deg: 0.05
lever_arm_m: [0.1, -0.2, 0.3]
iir_corner_hz: 0
full_scale_g: 2
outlier_sigma: 12
nav_time_offset_s: -0.35
estimate_time_offset: true
max_time_offset_s: 3
max_nav_gap_s: 1.5
velocity_smoothing_s: 20
max_triax_gap_s: 7
water_density_kgm3: 1025.5
geoid_height_m: -12.5
tide: false
filter: {kind: boxcar, length_s: 60, mode: causal, output_interval_s: 60, emit_edges: false}
noise:
  sensor_white_mps2_per_rthz: 3.5e-7
  velocity_noise_mps: 0.02
  depth_noise_m: 0.03
  attitude_bias_deg: 0.03
  horizontal_bias_mps2: 5.0e-5
  tilt_leak_flag_mps2: 2.0e-5
  calibration_flag_mps2: 3.0e-5
calibration:
  fit: none
  prior_file: fits/bench.json
  drift_rate: false
  thermal: false
  thermal_rate: true
  settling: true
  horizontal_bias: false
  average_s: 120
  tie_margin_s: 0
  prior:
    b1_sigma_mgal_per_day: 2
    b1_change_sigma_mgal_per_day: 0.5
    thermal_sigma_mgal_per_K: 3
    thermal_rate_sigma_mgal_per_K_per_h: 20
    settling_sigma_mgal: 1
    settling_tau_day: 2
    max_abs_b1_mgal_per_day: 5
    max_abs_thermal_mgal_per_K: 10
    max_abs_settling_mgal: 15
  static:
    detect: false
    block_s: 30
    min_duration_s: 900
    max_speed_mps: 0.2
    max_depth_range_m: 2.5
    max_heading_range_deg: 7
    max_gravity_std_mgal: 20
    max_position_drift_m: 50
    site_radius_m: 250
    site_depth_tolerance_m: 10
    margin_s: 120
    offsets: period
    windows: [[2026-04-15T10:00:00Z, 2026-04-15T14:00:00Z], [1776261600, 1776268800.5]]
    windows_file: fits/windows.txt
)";
  const ProcessConfig c = load_process_config(write_temp("all.yaml", yaml));
  const EngineConfig& e = c.engine;
  EXPECT_EQ(e.mode, MotionMode::kRisg);
  EXPECT_EQ(e.mount_pitch_deg, 1.25);
  EXPECT_EQ(e.mount_roll_deg, -0.75);
  EXPECT_EQ(e.mount_yaw_deg, 179.5);
  EXPECT_EQ(e.mount_sigma_deg, 0.05);
  EXPECT_EQ(e.lever_arm_m[0], 0.1);
  EXPECT_EQ(e.lever_arm_m[1], -0.2);
  EXPECT_EQ(e.lever_arm_m[2], 0.3);
  EXPECT_EQ(e.iir_corner_hz, 0.0);
  EXPECT_EQ(e.full_scale_g, 2.0);
  EXPECT_EQ(e.nav_time_offset_s, -0.35);
  EXPECT_TRUE(e.estimate_time_offset);
  EXPECT_EQ(e.max_time_offset_s, 3.0);
  EXPECT_EQ(e.max_nav_gap_s, 1.5);
  EXPECT_EQ(e.max_triax_gap_s, 7.0);
  EXPECT_EQ(e.water_density_kgm3, 1025.5);
  EXPECT_EQ(e.geoid_height_m, -12.5);
  EXPECT_FALSE(e.tide);
  EXPECT_EQ(e.filter_kind, FilterKind::kBoxcar);
  EXPECT_EQ(e.filter_length_s, 60.0);
  EXPECT_EQ(e.filter_mode, FilterMode::kCausal);
  EXPECT_EQ(e.output_interval_s, 60.0);
  EXPECT_FALSE(e.emit_edges);
  EXPECT_EQ(e.sensor_white_mps2_per_rthz, 3.5e-7);
  EXPECT_EQ(e.velocity_noise_mps, 0.02);
  EXPECT_EQ(e.attitude_bias_deg, 0.03);
  EXPECT_EQ(e.outlier_sigma, 12.0);
  EXPECT_EQ(e.horizontal_bias_mps2, 5.0e-5);
  EXPECT_EQ(e.tilt_leak_flag_mps2, 2.0e-5);
  EXPECT_EQ(e.calibration_flag_mps2, 3.0e-5);
  const CalibrationPlan& p = c.calibration;
  EXPECT_EQ(p.fit, CalibrationPlan::Fit::kNone);
  EXPECT_EQ(p.prior_file, (dir() / "fits/bench.json").string());
  EXPECT_TRUE(p.prior_scenario.empty());
  EXPECT_FALSE(p.drift_rate);
  EXPECT_FALSE(p.thermal);
  EXPECT_TRUE(p.thermal_rate);
  EXPECT_TRUE(p.settling);
  EXPECT_FALSE(p.horizontal_bias);
  EXPECT_EQ(p.average_s, 120.0);
  EXPECT_EQ(p.tie_margin_s, 0.0);
  const auto& st = p.static_periods;
  EXPECT_FALSE(st.detect);
  EXPECT_EQ(st.detector.block_s, 30.0);
  EXPECT_EQ(st.detector.min_duration_s, 900.0);
  EXPECT_EQ(st.detector.max_speed_mps, 0.2);
  EXPECT_EQ(st.detector.max_depth_range_m, 2.5);
  EXPECT_EQ(st.detector.max_heading_range_deg, 7.0);
  EXPECT_EQ(st.detector.max_gravity_std_mgal, 20.0);
  EXPECT_EQ(st.detector.max_position_drift_m, 50.0);
  EXPECT_EQ(st.detector.site_radius_m, 250.0);
  EXPECT_EQ(st.detector.site_depth_tolerance_m, 10.0);
  EXPECT_EQ(st.margin_s, 120.0);
  EXPECT_FALSE(st.per_site);
  // ISO 8601 and Unix seconds (2026-04-15T14:00:00Z = 1776261600 s).
  ASSERT_EQ(st.windows.size(), 2u);
  EXPECT_EQ(st.windows[0].first, 1776247200LL * 1000000000LL);
  EXPECT_EQ(st.windows[0].second, 1776261600LL * 1000000000LL);
  EXPECT_EQ(st.windows[1].first, 1776261600LL * 1000000000LL);
  EXPECT_EQ(st.windows[1].second, 1776268800LL * 1000000000LL + 500000000LL);
  EXPECT_EQ(st.windows_file, (dir() / "fits/windows.txt").string());

  // keys_set: every key but prior_scenario, in schema order.
  std::vector<std::string> expected = process_config_keys();
  expected.erase(std::find(expected.begin(), expected.end(), "calibration.prior_scenario"));
  EXPECT_EQ(c.keys_set, expected);
  EXPECT_FALSE(c.was_set("calibration.prior_scenario"));
  EXPECT_FALSE(c.was_set("filter"));  // leaves only
}

TEST(ProcessConfig, KeysSetListsOnlyWhatTheFileGives) {
  const ProcessConfig c = load_process_config(
      write_temp("some.yaml", "tide: true\nfilter:\n  length_s: 300\ncalibration: {fit: ties, settling: false}\n"));
  // Given at their default values: still "set" (the file said so explicitly).
  EXPECT_EQ(c.keys_set, (std::vector<std::string>{"tide", "filter.length_s", "calibration.fit",
                                                  "calibration.settling"}));
  for (const std::string& key : installation_keys()) EXPECT_FALSE(c.was_set(key)) << key;
  EXPECT_FALSE(c.was_set("length_s"));
  EXPECT_FALSE(c.was_set("fit"));
}

// ---- paths -------------------------------------------------------------------------------------------------

TEST(ProcessConfig, PriorPathsAreResolvedAgainstTheConfigFolder) {
  make_prior_files();
  // Config in <dir>/configs/deep/; the priors two folders up.
  const std::string cfg = write_temp("configs/deep/process.yaml",
                                     "calibration:\n  prior_file: ../../fits/./bench.json\n");
  const ProcessConfig c = load_process_config(cfg);
  EXPECT_EQ(c.calibration.prior_file, (dir() / "fits" / "bench.json").string());
  EXPECT_TRUE(fs::path(c.calibration.prior_file).is_absolute());

  const ProcessConfig s = load_process_config(
      write_temp("configs/scenario_prior.yaml", "calibration:\n  prior_scenario: ../scenarios/bench.yaml\n"));
  EXPECT_EQ(s.calibration.prior_scenario, (dir() / "scenarios" / "bench.yaml").string());

  // An absolute path is kept (normalised).
  const std::string abs = (dir() / "fits" / "bench.json").string();
  const ProcessConfig a = load_process_config(
      write_temp("configs/abs.yaml", "calibration:\n  prior_file: " + dir().string() + "/fits/../fits/bench.json\n"));
  EXPECT_EQ(a.calibration.prior_file, abs);

  // Empty text: no prior.
  const ProcessConfig none = load_process_config(write_temp("configs/none.yaml", "calibration:\n  prior_file: \"\"\n"));
  EXPECT_TRUE(none.calibration.prior_file.empty());
  EXPECT_TRUE(none.was_set("calibration.prior_file"));
  const ProcessConfig null = load_process_config(write_temp("configs/null.yaml", "calibration:\n  prior_scenario:\n"));
  EXPECT_TRUE(null.calibration.prior_scenario.empty());
  EXPECT_TRUE(null.was_set("calibration.prior_scenario"));

  // parse_process_config takes the folder of the name it is given.
  const YAML::Node node = YAML::Load("calibration: {prior_file: bench.json}");
  const ProcessConfig p = parse_process_config(node, (dir() / "fits" / "cfg.yaml").string());
  EXPECT_EQ(p.calibration.prior_file, abs);
}

// ---- refusals ----------------------------------------------------------------------------------------------

namespace {

struct Refusal {
  const char* name;
  std::string yaml;
  std::string key_path;
  std::string message_part;
};

std::vector<Refusal> refusals() {
  make_prior_files();
  return {
      {"unknown key", "filtr: {kind: boxcar}  #<-\n", "filtr", "unknown key (did you mean filter?)"},
      {"unknown nested key", "filter:\n  lenght_s: 60  #<-\n", "filter.lenght_s",
       "unknown key (did you mean length_s?)"},
      {"other unit", "filter:\n  length_min: 5  #<-\n", "filter.length_min",
       "did you mean length_s? units are part of the key name"},
      {"far-off key lists the known ones", "noise: {zzz: 1}  #<-\n", "noise.zzz",
       "known keys: sensor_white_mps2_per_rthz, velocity_noise_mps, depth_noise_m, attitude_bias_deg, horizontal_bias_mps2, tilt_leak_flag_mps2, calibration_flag_mps2"},
      {"engine field name instead of the section", "mode: sisg\nfilter_length_s: 60  #<-\n", "filter_length_s",
       "filter: {length_s: ...}"},
      {"output interval at the top", "output_interval_s: 60  #<-\n", "output_interval_s",
       "filter: {output_interval_s: ...}"},
      {"calibration key at the top", "fit: none  #<-\n", "fit", "calibration: {fit: ...}"},
      {"duplicate key", "tide: true\ntide: false  #<-\n", "tide", "duplicate key (first given on line 1)"},
      {"yes is not a boolean", "tide: yes  #<-\n", "tide", "expected true or false"},
      {"boolean for a number", "calibration:\n  average_s: true  #<-\n", "calibration.average_s",
       "expected a number"},
      {"number with a unit", "filter:\n  length_s: 300 s  #<-\n", "filter.length_s",
       "units are part of the key name: write 300"},
      {"quoted number", "geoid_height_m: \"3\"  #<-\n", "geoid_height_m", "quoted"},
      {"not finite", "geoid_height_m: nan  #<-\n", "geoid_height_m", "expected a finite number"},
      {"out of range", "max_nav_gap_s: 1e999  #<-\n", "max_nav_gap_s", "number out of range"},
      {"list for a number", "nav_time_offset_s: [1]  #<-\n", "nav_time_offset_s", "expected a number"},
      {"lever arm of two", "lever_arm_m: [1, 2]  #<-\n", "lever_arm_m", "expected 3 numbers"},
      {"lever arm item", "lever_arm_m: [1, x, 2]  #<-\n", "lever_arm_m[1]", "expected a number"},
      {"section not a map", "filter: 60  #<-\n", "filter", "expected a map of keys"},
      {"mode misspelt", "mode: sisgg  #<-\n", "mode", "unknown value \"sisgg\" (did you mean sisg?)"},
      {"filter kind unknown", "filter: {kind: hann}  #<-\n", "filter.kind",
       "unknown value \"hann\" (known values: blackman, boxcar)"},
      {"filter mode misspelt", "filter:\n  mode: zerophase  #<-\n", "filter.mode", "did you mean zero_phase?"},
      {"fit as a boolean", "calibration:\n  fit: false  #<-\n", "calibration.fit", "unknown value \"false\""},
      {"fit not a text", "calibration:\n  fit: [ties]  #<-\n", "calibration.fit", "expected a text"},
      {"mount angle out of range", "mount_yaw_deg: 270  #<-\n", "mount_yaw_deg", "[-180, 180] deg, got 270"},
      // EngineConfig::validate(), reported at the key.
      {"filter length zero", "filter:\n  kind: boxcar\n  length_s: 0  #<-\n", "filter.length_s",
       "must be in [1, 1e6] s, got 0"},
      {"output interval negative", "filter: {output_interval_s: -10}  #<-\n", "filter.output_interval_s",
       "must be in [0.01, 1e6] s, got -10"},
      {"full scale too large", "full_scale_g: 20  #<-\n", "full_scale_g", "must be in (0.5, 10] g, got 20"},
      {"outlier test too tight", "outlier_sigma: 2  #<-\n", "outlier_sigma", "must be 0 (off) or in [3, 1e6]"},
      {"water density", "water_density_kgm3: 800  #<-\n", "water_density_kgm3", "must be in [900, 1100] kg/m3, got 800"},
      {"geoid height", "geoid_height_m: -250  #<-\n", "geoid_height_m", "must be in [-200, 200] m, got -250"},
      {"iir corner negative", "iir_corner_hz: -0.1  #<-\n", "iir_corner_hz", "must be >= 0"},
      {"nav gap zero", "max_nav_gap_s: 0  #<-\n", "max_nav_gap_s", "must be > 0, got 0"},
      {"triax gap negative", "max_triax_gap_s: -1  #<-\n", "max_triax_gap_s", "must be > 0"},
      {"time offset range zero", "max_time_offset_s: 0  #<-\n", "max_time_offset_s", "must be > 0"},
      {"velocity noise negative", "noise:\n  velocity_noise_mps: -0.1  #<-\n", "noise.velocity_noise_mps",
       "must be >= 0, got -0.1"},
      {"sensor noise negative", "noise: {sensor_white_mps2_per_rthz: -1e-7}  #<-\n",
       "noise.sensor_white_mps2_per_rthz", "must be >= 0"},
      // Upper bounds: times are int64 ns; 1e18 s of offset or 1e12 s of filter overflowed the s → ns
      // conversions (undefined behaviour) before these were refused.
      {"clock offset absurd", "nav_time_offset_s: 1e18  #<-\n", "nav_time_offset_s", "must be in [-1e9, 1e9] s"},
      {"clock offset absurd negative", "nav_time_offset_s: -2e9  #<-\n", "nav_time_offset_s", "[-1e9, 1e9]"},
      {"filter length absurd", "filter:\n  length_s: 1e12  #<-\n", "filter.length_s", "must be in [1, 1e6] s"},
      {"output interval absurd", "filter: {output_interval_s: 2e6}  #<-\n", "filter.output_interval_s", "[0.01, 1e6]"},
      {"offset search absurd", "max_time_offset_s: 1e7  #<-\n", "max_time_offset_s", "must be in (0, 86400] s"},
      {"nav gap absurd", "max_nav_gap_s: 1e10  #<-\n", "max_nav_gap_s", "must be in (0, 1e8] s"},
      {"triax gap absurd", "max_triax_gap_s: 1e10  #<-\n", "max_triax_gap_s", "(0, 1e8]"},
      {"average absurd", "calibration:\n  average_s: 1e12  #<-\n", "calibration.average_s", "must be in (0, 1e8] s"},
      {"tie margin absurd", "calibration:\n  tie_margin_s: 1e12  #<-\n", "calibration.tie_margin_s", "[0, 1e8] s"},
      {"static margin absurd", "calibration:\n  static:\n    margin_s: 1e12  #<-\n", "calibration.static.margin_s",
       "[0, 1e8] s"},
      {"static block absurd", "calibration:\n  static:\n    block_s: 1e12  #<-\n    min_duration_s: 1e13\n",
       "calibration.static.block_s", "(0, 1e8] s"},
      // The schema's physical ranges (config_schema.hpp): accepted before, then refused by the engine or not at all.
      {"filter length tiny", "filter:\n  length_s: 1e-9  #<-\n", "filter.length_s", "must be in [1, 1e6] s, got 1e-09"},
      {"output interval tiny", "filter: {output_interval_s: 1e-9}  #<-\n", "filter.output_interval_s", "[0.01, 1e6] s"},
      {"lever arm absurd", "lever_arm_m: [0, 1e6, 0]  #<-\n", "lever_arm_m[1]", "must be in [-100, 100] m, got 1e+06"},
      {"iir corner absurd", "iir_corner_hz: 1e9  #<-\n", "iir_corner_hz", "must be in [0, 100] Hz"},
      {"velocity noise absurd", "noise: {velocity_noise_mps: 1e9}  #<-\n", "noise.velocity_noise_mps", "[0, 10] m/s"},
      {"static speed absurd", "calibration:\n  static: {max_speed_mps: 1e9}  #<-\n",
       "calibration.static.max_speed_mps", "must be in (0, 10] m/s"},
      // Calibration plan.
      {"average zero", "calibration:\n  average_s: 0  #<-\n", "calibration.average_s", "must be > 0, got 0"},
      {"tie margin negative", "calibration:\n  tie_margin_s: -5  #<-\n", "calibration.tie_margin_s",
       "must be >= 0, got -5"},
      {"prior file missing", "calibration:\n  prior_file: fits/nope.json  #<-\n", "calibration.prior_file",
       "no such file: " + (dir() / "fits" / "nope.json").string() + " (relative to the folder of "},
      {"prior file is a folder", "calibration:\n  prior_file: fits  #<-\n", "calibration.prior_file",
       "not a regular file"},
      {"prior scenario missing", "calibration:\n  prior_scenario: nope.yaml  #<-\n", "calibration.prior_scenario",
       "no such file"},
      {"both priors", "calibration:\n  prior_file: fits/bench.json\n  prior_scenario: scenarios/bench.yaml  #<-\n",
       "calibration.prior_scenario", "give prior_file or prior_scenario, not both"},
      // The document.
      {"yaml syntax error", "filter: a: b  #<-\n", "", "YAML syntax error"},
      {"document not a map", "- a  #<-\n- b\n", "", "a processing configuration is a map of keys"},
  };
}

}  // namespace

TEST(ProcessConfig, RefusalsNameTheFileLineAndKey) {
  for (const Refusal& c : refusals()) {
    SCOPED_TRACE(c.name);
    const std::string file = write_temp("refusal.yaml", c.yaml);
    try {
      load_process_config(file);
      ADD_FAILURE() << "accepted:\n" << c.yaml;
    } catch (const ScenarioError& e) {
      EXPECT_EQ(e.file(), file);
      EXPECT_EQ(e.key_path(), c.key_path) << e.what();
      EXPECT_EQ(e.line(), marked_line(c.yaml)) << e.what();
      EXPECT_NE(e.message().find(c.message_part), std::string::npos) << e.what();
      EXPECT_TRUE(e.override_text().empty());
      std::string prefix = file + ":" + std::to_string(e.line()) + ": ";
      if (!c.key_path.empty()) prefix += c.key_path + ": ";
      EXPECT_EQ(std::string(e.what()), prefix + e.message());
    }
  }
}

TEST(ProcessConfig, DurationsAtTheirBoundsAreAccepted) {
  const ProcessConfig c = load_process_config(write_temp(
      "bounds.yaml", "nav_time_offset_s: -1e9\nmax_time_offset_s: 86400\nmax_nav_gap_s: 1e8\nfilter: {length_s: 1e6}\n"
                     "calibration: {average_s: 1e8, static: {block_s: 1e8, min_duration_s: 1e8}}\n"));
  EXPECT_EQ(c.engine.nav_time_offset_s, -1e9);
  EXPECT_EQ(c.engine.filter_length_s, 1e6);
  EXPECT_EQ(c.calibration.static_periods.detector.min_duration_s, 1e8);
}

TEST(ProcessConfig, ErrorMessageFormat) {
  try {
    load_process_config(write_temp("format.yaml", "mode: sisg\nfilter:\n  length_s: -60\n"));
    FAIL() << "accepted";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()), (dir() / "format.yaml").string() + ":3: filter.length_s: must be in [1, 1e6] s, got -60");
  }
}

TEST(ProcessConfig, MissingFile) {
  try {
    load_process_config((dir() / "does" / "not" / "exist.yaml").string());
    FAIL() << "accepted";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open the processing configuration"), std::string::npos) << e.what();
  }
}

// ---- writer ------------------------------------------------------------------------------------------------

TEST(ProcessConfig, RoundTripIsExact) {
  make_prior_files();
  // Every key away from its default, and values that do not print exactly in a few digits.
  std::vector<std::pair<std::string, std::string>> values = non_default_values();
  values.erase(std::find_if(values.begin(), values.end(),
                            [](const auto& kv) { return kv.first == "calibration.prior_scenario"; }));
  ProcessConfig x = load_process_config(write_temp("rt_source.yaml", yaml_for_all(values)));
  ASSERT_EQ(x.keys_set.size(), process_config_keys().size() - 1);
  x.engine.mount_pitch_deg = 1.0 / 3.0;
  x.engine.lever_arm_m[0] = -0.0;
  x.engine.lever_arm_m[2] = 0.1 + 0.2;
  x.engine.nav_time_offset_s = -1.2345678901234567e-300;
  x.engine.sensor_white_mps2_per_rthz = 1.2345678901234567e-7;
  x.calibration.average_s = 59.999999999999993;
  const std::string text = written(x);

  const std::string path = write_temp("rt.yaml", text);
  const ProcessConfig again = load_process_config(path);
  {
    SCOPED_TRACE("parse(write(x)) == x");
    expect_same(again, x);
  }
  EXPECT_TRUE(std::signbit(again.engine.lever_arm_m[0]));  // -0.0 stays -0.0
  EXPECT_EQ(again.keys_set, process_config_keys());        // every key is written
  EXPECT_EQ(written(again), text);                          // and writing again gives the same text

  // The other prior, and the defaults, round-trip as well.
  ProcessConfig y;
  y.calibration.prior_scenario = (dir() / "scenarios" / "bench.yaml").string();
  expect_same(load_process_config(write_temp("rt2.yaml", written(y))), y);
  expect_same(load_process_config(write_temp("rt3.yaml", written(ProcessConfig()))), ProcessConfig());
}

TEST(ProcessConfig, WrittenAtAnIndentItIsASection) {
  ProcessConfig x;
  x.engine.mode = MotionMode::kRisg;
  x.engine.filter_kind = FilterKind::kBoxcar;
  x.calibration.fit = CalibrationPlan::Fit::kNone;
  std::ostringstream out;
  out << "process:\n";
  write_process_config(x, out, 4);
  const std::string text = out.str();
  EXPECT_NE(text.find("\n    mode: risg\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\n    filter:\n      kind: boxcar\n"), std::string::npos) << text;
  const YAML::Node root = YAML::Load(text);
  expect_same(parse_process_config(root["process"], "section.yaml"), x);
}

TEST(ProcessConfig, WriterSpellsTheChoicesAsTheReaderDoes) {
  ProcessConfig x;
  const std::string text = written(x);
  for (const char* line : {"mode: sisg\n", "  kind: blackman\n", "  mode: zero_phase\n", "  fit: ties\n",
                           "  prior_file: \"\"\n", "iir_corner_hz: 0.16\n", "lever_arm_m: [0, 0, 0]\n"}) {
    EXPECT_NE(text.find(line), std::string::npos) << line << "\n" << text;
  }
  x.engine.filter_mode = FilterMode::kCausal;
  EXPECT_NE(written(x).find("  mode: causal\n"), std::string::npos);
}

TEST(ProcessConfig, StaticSectionRefusesBadValuesAtTheKey) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"calibration: {static: {max_speed_mps: 0}}\n", "calibration.static.max_speed_mps"},
      {"calibration: {static: {block_s: 120, min_duration_s: 60}}\n", "calibration.static.min_duration_s"},
      {"calibration: {static: {offsets: sites}}\n", "calibration.static.offsets"},
      {"calibration: {static: {windows: [[2026-04-15T10:00:00Z]]}}\n", "calibration.static.windows[0]"},
      {"calibration: {static: {windows: [[2026-04-15T10:00:00Z, 2026-04-15T09:00:00Z]]}}\n",
       "calibration.static.windows[0]"},
      {"calibration: {static: {windows: [[yesterday, 2026-04-15T09:00:00Z]]}}\n", "calibration.static.windows[0][0]"},
      {"calibration: {static: {windows_file: no/such/file.txt}}\n", "calibration.static.windows_file"},
      {"calibration: {static: {max_sped_mps: 1}}\n", "max_sped_mps"},
      {"calibration: {fit: statics}\n", "calibration.fit"},
  };
  for (const auto& [yaml, key] : cases) {
    SCOPED_TRACE(yaml);
    try {
      load_process_config(write_temp("bad_static.yaml", yaml));
      ADD_FAILURE() << "accepted";
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("bad_static.yaml:1"), std::string::npos) << e.what();
    }
  }
  // The two new fit names.
  EXPECT_EQ(load_process_config(write_temp("f1.yaml", "calibration: {fit: static}\n")).calibration.fit,
            CalibrationPlan::Fit::kStatic);
  EXPECT_EQ(load_process_config(write_temp("f2.yaml", "calibration: {fit: ties+static}\n")).calibration.fit,
            CalibrationPlan::Fit::kTiesStatic);
}
