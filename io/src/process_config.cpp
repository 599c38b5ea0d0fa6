// Processing configuration: YAML → ProcessConfig and back (io/process_config.hpp documents the keys).
// Read with the scenario loader's strict machinery (yaml_strict.hpp): unknown keys with the closest key
// suggested, strict scalars, file/line/key-path errors; the engine's own rules come from
// EngineConfig::validate(), whose message is turned into an error at the offending key.
#include "auvgrav/io/process_config.hpp"

#include "auvgrav/io/csv_reader.hpp"
#include "auvgrav/models/time.hpp"
#include "process_config_internal.hpp"
#include "yaml_strict.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <system_error>
#include <utility>

namespace auvgrav::io {

namespace fs = std::filesystem;
using engine::EngineConfig;
using engine::FilterKind;
using engine::FilterMode;
using engine::MotionMode;

namespace {

using namespace yaml_strict;

const std::vector<std::string> kTopKeys = {
    "mode",           "mount_pitch_deg",      "mount_roll_deg",    "mount_yaw_deg",   "lever_arm_m",
    "iir_corner_hz",  "full_scale_g",         "nav_time_offset_s", "estimate_time_offset",
    "max_time_offset_s", "max_nav_gap_s",     "velocity_smoothing_s", "max_triax_gap_s",   "water_density_kgm3", "geoid_height_m",
    "tide",           "filter",               "noise",             "calibration"};
const std::vector<std::string> kFilterKeys = {"kind", "length_s", "mode", "output_interval_s", "emit_edges"};
const std::vector<std::string> kNoiseKeys = {"sensor_white_mps2_per_rthz", "velocity_noise_mps", "depth_noise_m", "horizontal_bias_mps2",
                                             "tilt_leak_flag_mps2"};
const std::vector<std::string> kCalibrationKeys = {"fit",          "prior_file", "prior_scenario", "drift_rate",
                                                   "thermal",      "thermal_rate", "settling",     "average_s",
                                                   "tie_margin_s", "prior",        "static"};
const std::vector<std::string> kPriorKeys = {"b1_sigma_mgal_per_day",
                                             "b1_change_sigma_mgal_per_day",
                                             "thermal_sigma_mgal_per_K",
                                             "thermal_rate_sigma_mgal_per_K_per_h",
                                             "settling_sigma_mgal",
                                             "settling_tau_day",
                                             "max_abs_b1_mgal_per_day",
                                             "max_abs_thermal_mgal_per_K",
                                             "max_abs_settling_mgal"};
const std::vector<std::string> kStaticKeys = {"detect",
                                              "block_s",
                                              "min_duration_s",
                                              "max_speed_mps",
                                              "max_depth_range_m",
                                              "max_heading_range_deg",
                                              "max_gravity_std_mgal",
                                              "max_position_drift_m",
                                              "site_radius_m",
                                              "site_depth_tolerance_m",
                                              "margin_s",
                                              "offsets",
                                              "windows",
                                              "windows_file"};

/// EngineConfig field names that are not key names here: refused with the key to write instead.
const std::map<std::string, std::string> kTopHints = {
    {"filter_kind", "the filter kind is filter: {kind: ...}"},
    {"filter_length_s", "the filter length is filter: {length_s: ...}"},
    {"filter_mode", "the filter mode is filter: {mode: ...}"},
    {"output_interval_s", "the output interval is filter: {output_interval_s: ...}"},
    {"emit_edges", "emit_edges belongs in filter: {emit_edges: ...}"},
    {"sensor_white_mps2_per_rthz", "the sensor noise is noise: {sensor_white_mps2_per_rthz: ...}"},
    {"velocity_noise_mps", "the velocity noise is noise: {velocity_noise_mps: ...}"},
    {"horizontal_bias_mps2", "the horizontal-bias σ is noise: {horizontal_bias_mps2: ...}"},
    {"tilt_leak_flag_mps2", "the tilt-leak flag level is noise: {tilt_leak_flag_mps2: ...}"},
    {"fit", "the calibration plan is calibration: {fit: ...}"},
    {"prior_file", "the prior is calibration: {prior_file: ...}"},
    {"prior_scenario", "the prior is calibration: {prior_scenario: ...}"},
};

template <typename E>
struct Choice {
  const char* text;
  E value;
};

const std::vector<Choice<MotionMode>> kModes = {{"sisg", MotionMode::kSisg}, {"risg", MotionMode::kRisg}};
const std::vector<Choice<FilterKind>> kKinds = {{"blackman", FilterKind::kBlackman}, {"boxcar", FilterKind::kBoxcar}};
const std::vector<Choice<FilterMode>> kFilterModes = {{"zero_phase", FilterMode::kZeroPhase},
                                                      {"causal", FilterMode::kCausal}};
const std::vector<Choice<CalibrationPlan::Fit>> kFits = {{"none", CalibrationPlan::Fit::kNone},
                                                         {"ties", CalibrationPlan::Fit::kTies},
                                                         {"static", CalibrationPlan::Fit::kStatic},
                                                         {"ties+static", CalibrationPlan::Fit::kTiesStatic}};
const std::vector<Choice<bool>> kOffsets = {{"site", true}, {"period", false}};

template <typename E>
std::string choice_text(const std::vector<Choice<E>>& choices, E value) {
  for (const Choice<E>& c : choices) {
    if (c.value == value) return c.text;
  }
  assert(false && "value without a text");
  return "";
}

/// Reads one section's keys into a ProcessConfig and records which were given (keys_set, relative to the
/// configuration's root path).
class Reader {
 public:
  Reader(const std::string& root, ProcessConfig& config) : root_(root), config_(config) {}

  template <typename T>
  bool get(const MapView& m, const std::string& key, T& out) {
    if (!m.read(key, out)) return false;
    note(m, key);
    return true;
  }

  /// A path: a text, or nothing (`prior_file:`, `--set calibration.prior_file=`) for none.
  bool path(const MapView& m, const std::string& key, std::string& out) {
    if (!m.has(key)) return false;
    const YAML::Node n = m.node(key);
    if (n.IsNull()) {
      out.clear();
      note(m, key);
      return true;
    }
    return get(m, key, out);
  }

  void note_key(const MapView& m, const std::string& key) { note(m, key); }

  template <typename E>
  bool choice(const MapView& m, const std::string& key, E& out, const std::vector<Choice<E>>& choices) {
    std::string text;
    if (!m.read(key, text)) return false;
    std::vector<std::string> names;
    for (const Choice<E>& c : choices) {
      names.emplace_back(c.text);
      if (text == c.text) {
        out = c.value;
        note(m, key);
        return true;
      }
    }
    m.fail(key, "unknown value \"" + text + "\"" + suggestion(text, names, "values"));
  }

 private:
  void note(const MapView& m, const std::string& key) {
    const std::string full = m.path(key);
    config_.keys_set.push_back(root_.empty() ? full : full.substr(root_.size() + 1));
  }

  std::string root_;
  ProcessConfig& config_;
};

/// A duration the calibration passes turn into int64 ns: at most EngineConfig::kMaxDuration_s (1e8 s).
void at_most_duration(const MapView& m, const std::string& key, double v) {
  m.check(key, v <= EngineConfig::kMaxDuration_s,
          "must be <= 1e8 s (3.2 years; times are int64 ns), got " + number_text(v));
}

/// Resolves a path given in the configuration and checks that it names an existing file.
std::string resolve_existing(const MapView& m, const std::string& key, const std::string& value,
                             const PathContext& paths) {
  if (value.empty()) return value;  // none
  const bool from_override = m.ctx().overridden(m.path(key));
  fs::path p(value);
  std::string relative_to;
  if (p.is_relative()) {
    if (from_override) {
      relative_to = "the current directory (the value came from --set)";
    } else {
      p = fs::path(paths.base_dir.empty() ? "." : paths.base_dir) / p;
      relative_to = "the folder of " + m.ctx().file();
    }
  }
  std::error_code ec;
  fs::path abs = fs::absolute(p, ec);
  if (ec) m.fail(key, "cannot resolve the path \"" + value + "\": " + ec.message());
  abs = abs.lexically_normal();
  const std::string shown = abs.string() + (relative_to.empty() ? "" : " (relative to " + relative_to + ")");
  const fs::file_status st = fs::status(abs, ec);
  if (!fs::exists(st)) m.fail(key, "no such file: " + shown);
  if (!fs::is_regular_file(st)) m.fail(key, "not a regular file: " + shown);
  return abs.string();
}

/// EngineConfig::validate() names EngineConfig fields; these are the keys they are read from.
struct FieldKey {
  const char* field;
  const MapView* map;
  const char* key;
  double EngineConfig::*value;  ///< for the message; nullptr when not a single double
};

[[noreturn]] void fail_validation(const std::string& what, const std::vector<FieldKey>& fields,
                                  const EngineConfig& engine, const MapView& top) {
  // what() is "FIELD = VALUE: RULE" (engine/src/config.cpp).
  const std::size_t eq = what.find(" = ");
  const std::size_t colon = eq == std::string::npos ? std::string::npos : what.find(": ", eq);
  if (colon != std::string::npos) {
    const std::string field = what.substr(0, eq);
    const std::string rule = what.substr(colon + 2);
    std::vector<const FieldKey*> matches;
    for (const FieldKey& f : fields) {
      if (field == f.field) matches.push_back(&f);
    }
    if (field == "mount_*_deg") {  // one message for the three angles: blame the one that is not finite
      const double angles[3] = {engine.mount_pitch_deg, engine.mount_roll_deg, engine.mount_yaw_deg};
      const char* keys[3] = {"mount_pitch_deg", "mount_roll_deg", "mount_yaw_deg"};
      for (int i = 0; i < 3; ++i) {
        if (!std::isfinite(angles[i])) top.fail(keys[i], rule + ", got " + number_text(angles[i]));
      }
    }
    if (!matches.empty()) {
      const FieldKey& f = *matches.front();
      f.map->fail(f.key, rule + (f.value ? ", got " + number_text(engine.*(f.value)) : std::string()));
    }
  }
  // A rule this reader does not know the key of: report it at the configuration as a whole.
  top.ctx().fail(top.path(), top.mark(), "the engine refuses the configuration: " + what);
}

}  // namespace

namespace yaml_strict {

ProcessConfig read_process_config(const Ctx& ctx, const YAML::Node& node, const std::string& path,
                                  const PathContext& paths) {
  ProcessConfig c;
  EngineConfig& e = c.engine;
  CalibrationPlan& p = c.calibration;
  Reader r(path, c);

  const MapView top(ctx, node, path, kTopKeys, kTopHints);
  r.choice(top, "mode", e.mode, kModes);
  for (const auto& [key, value] : {std::pair<const char*, double*>{"mount_pitch_deg", &e.mount_pitch_deg},
                                    {"mount_roll_deg", &e.mount_roll_deg},
                                    {"mount_yaw_deg", &e.mount_yaw_deg}}) {
    r.get(top, key, *value);
    // As the scenario's sensor: outside this is a unit slip (radians would be inside, but degrees is in the name).
    in_range(top, key, *value, -180.0, 180.0, "deg");
  }
  r.get(top, "lever_arm_m", e.lever_arm_m);
  r.get(top, "iir_corner_hz", e.iir_corner_hz);
  r.get(top, "full_scale_g", e.full_scale_g);
  r.get(top, "nav_time_offset_s", e.nav_time_offset_s);
  r.get(top, "estimate_time_offset", e.estimate_time_offset);
  r.get(top, "max_time_offset_s", e.max_time_offset_s);
  r.get(top, "max_nav_gap_s", e.max_nav_gap_s);
  r.get(top, "velocity_smoothing_s", e.velocity_smoothing_s);
  r.get(top, "max_triax_gap_s", e.max_triax_gap_s);
  r.get(top, "water_density_kgm3", e.water_density_kgm3);
  r.get(top, "geoid_height_m", e.geoid_height_m);
  r.get(top, "tide", e.tide);

  const MapView filter(ctx, top.node("filter"), top.path("filter"), kFilterKeys);
  r.choice(filter, "kind", e.filter_kind, kKinds);
  r.get(filter, "length_s", e.filter_length_s);
  r.choice(filter, "mode", e.filter_mode, kFilterModes);
  r.get(filter, "output_interval_s", e.output_interval_s);
  r.get(filter, "emit_edges", e.emit_edges);

  const MapView noise(ctx, top.node("noise"), top.path("noise"), kNoiseKeys);
  r.get(noise, "sensor_white_mps2_per_rthz", e.sensor_white_mps2_per_rthz);
  r.get(noise, "velocity_noise_mps", e.velocity_noise_mps);
  r.get(noise, "depth_noise_m", e.depth_noise_m);
  r.get(noise, "horizontal_bias_mps2", e.horizontal_bias_mps2);
  r.get(noise, "tilt_leak_flag_mps2", e.tilt_leak_flag_mps2);

  const MapView cal(ctx, top.node("calibration"), top.path("calibration"), kCalibrationKeys);
  r.choice(cal, "fit", p.fit, kFits);
  if (r.path(cal, "prior_file", p.prior_file)) p.prior_file = resolve_existing(cal, "prior_file", p.prior_file, paths);
  if (r.path(cal, "prior_scenario", p.prior_scenario)) {
    p.prior_scenario = resolve_existing(cal, "prior_scenario", p.prior_scenario, paths);
    std::error_code ec;
    cal.check("prior_scenario",
              p.prior_scenario.empty() || paths.own_file.empty() || !fs::equivalent(p.prior_scenario, paths.own_file, ec),
              "names this file itself: a scenario cannot be its own prior");
  }
  cal.check_pair("prior_scenario", "prior_file", p.prior_file.empty() || p.prior_scenario.empty(),
                 "give prior_file or prior_scenario, not both");
  r.get(cal, "drift_rate", p.drift_rate);
  r.get(cal, "thermal", p.thermal);
  r.get(cal, "thermal_rate", p.thermal_rate);
  r.get(cal, "settling", p.settling);
  r.get(cal, "average_s", p.average_s);
  positive(cal, "average_s", p.average_s);
  at_most_duration(cal, "average_s", p.average_s);
  r.get(cal, "tie_margin_s", p.tie_margin_s);
  non_negative(cal, "tie_margin_s", p.tie_margin_s);
  at_most_duration(cal, "tie_margin_s", p.tie_margin_s);

  {
    auto& pr = p.prior;
    const MapView prior(ctx, cal.node("prior"), cal.path("prior"), kPriorKeys);
    for (const auto& [key, value, lo, hi] :
         {std::tuple<const char*, double*, double, double>{"b1_sigma_mgal_per_day", &pr.b1_sigma_mgal_per_day, 1e-6, 1000},
          {"b1_change_sigma_mgal_per_day", &pr.b1_change_sigma_mgal_per_day, 1e-6, 1000},
          {"thermal_sigma_mgal_per_K", &pr.thermal_sigma_mgal_per_K, 1e-6, 1000},
          {"thermal_rate_sigma_mgal_per_K_per_h", &pr.thermal_rate_sigma_mgal_per_K_per_h, 1e-6, 1e4},
          {"settling_sigma_mgal", &pr.settling_sigma_mgal, 0, 1000},
          {"settling_tau_day", &pr.settling_tau_day, 1e-3, 1000},
          {"max_abs_b1_mgal_per_day", &pr.max_abs_b1_mgal_per_day, 1e-3, 1e4},
          {"max_abs_thermal_mgal_per_K", &pr.max_abs_thermal_mgal_per_K, 1e-3, 1e4},
          {"max_abs_settling_mgal", &pr.max_abs_settling_mgal, 1e-3, 1e4}}) {
      r.get(prior, key, *value);
      prior.check(key, std::isfinite(*value) && *value >= lo && *value <= hi,
                  "must be in [" + number_text(lo) + ", " + number_text(hi) + "]");
    }
  }

  auto& st = p.static_periods;
  const MapView stat(ctx, cal.node("static"), cal.path("static"), kStaticKeys);
  r.get(stat, "detect", st.detect);
  auto& d = st.detector;
  for (const auto& [key, value] : {std::pair<const char*, double*>{"block_s", &d.block_s},
                                    {"min_duration_s", &d.min_duration_s},
                                    {"max_speed_mps", &d.max_speed_mps},
                                    {"max_depth_range_m", &d.max_depth_range_m},
                                    {"max_heading_range_deg", &d.max_heading_range_deg},
                                    {"max_gravity_std_mgal", &d.max_gravity_std_mgal},
                                    {"max_position_drift_m", &d.max_position_drift_m},
                                    {"site_radius_m", &d.site_radius_m},
                                    {"site_depth_tolerance_m", &d.site_depth_tolerance_m}}) {
    r.get(stat, key, *value);
    positive(stat, key, *value);
  }
  at_most_duration(stat, "block_s", d.block_s);
  at_most_duration(stat, "min_duration_s", d.min_duration_s);
  stat.check_pair("min_duration_s", "block_s", d.min_duration_s >= d.block_s, "min_duration_s must be >= block_s");
  r.get(stat, "margin_s", st.margin_s);
  non_negative(stat, "margin_s", st.margin_s);
  at_most_duration(stat, "margin_s", st.margin_s);
  r.choice(stat, "offsets", st.per_site, kOffsets);
  if (stat.has("windows")) {
    st.windows.clear();
    const std::string wpath = stat.path("windows");
    const auto items = list_items(ctx, stat.node("windows"), wpath);
    for (std::size_t i = 0; i < items.size(); ++i) {
      const std::string ip = index_path(wpath, i);
      if (!items[i].IsSequence() || items[i].size() != 2)
        ctx.fail(ip, items[i].Mark(), "a window is [start, end] (ISO 8601 UTC text or Unix seconds), got " + describe(items[i]));
      std::int64_t t[2];
      for (std::size_t k = 0; k < 2; ++k) {
        const YAML::Node n = items[i][k];
        const std::string kp = index_path(ip, k);
        const std::string text = read_text(ctx, n, kp);
        try {
          t[k] = parse_time_field(text);
        } catch (const std::invalid_argument& bad_time) {
          ctx.fail(kp, n.Mark(), std::string("not a time: ") + bad_time.what());
        }
      }
      if (t[1] <= t[0]) ctx.fail(ip, items[i].Mark(), "the window's end must be after its start");
      st.windows.emplace_back(t[0], t[1]);
    }
    r.note_key(stat, "windows");
  }
  if (r.path(stat, "windows_file", st.windows_file))
    st.windows_file = resolve_existing(stat, "windows_file", st.windows_file, paths);

  try {
    e.validate();
  } catch (const std::invalid_argument& err) {
    const std::vector<FieldKey> fields = {
        {"lever_arm_m", &top, "lever_arm_m", nullptr},
        {"iir_corner_hz", &top, "iir_corner_hz", &EngineConfig::iir_corner_hz},
        {"full_scale_g", &top, "full_scale_g", &EngineConfig::full_scale_g},
        {"nav_time_offset_s", &top, "nav_time_offset_s", &EngineConfig::nav_time_offset_s},
        {"max_time_offset_s", &top, "max_time_offset_s", &EngineConfig::max_time_offset_s},
        {"max_nav_gap_s", &top, "max_nav_gap_s", &EngineConfig::max_nav_gap_s},
        {"velocity_smoothing_s", &top, "velocity_smoothing_s", &EngineConfig::velocity_smoothing_s},
        {"max_triax_gap_s", &top, "max_triax_gap_s", &EngineConfig::max_triax_gap_s},
        {"water_density_kgm3", &top, "water_density_kgm3", &EngineConfig::water_density_kgm3},
        {"geoid_height_m", &top, "geoid_height_m", &EngineConfig::geoid_height_m},
        {"filter_length_s", &filter, "length_s", &EngineConfig::filter_length_s},
        {"output_interval_s", &filter, "output_interval_s", &EngineConfig::output_interval_s},
        {"sensor_white_mps2_per_rthz", &noise, "sensor_white_mps2_per_rthz",
         &EngineConfig::sensor_white_mps2_per_rthz},
        {"velocity_noise_mps", &noise, "velocity_noise_mps", &EngineConfig::velocity_noise_mps},
        {"depth_noise_m", &noise, "depth_noise_m", &EngineConfig::depth_noise_m},
        {"horizontal_bias_mps2", &noise, "horizontal_bias_mps2", &EngineConfig::horizontal_bias_mps2},
        {"tilt_leak_flag_mps2", &noise, "tilt_leak_flag_mps2", &EngineConfig::tilt_leak_flag_mps2},
    };
    fail_validation(err.what(), fields, e, top);
  }
  return c;
}

void write_process_keys(const ProcessConfig& c, std::ostream& out, int indent,
                        const std::vector<std::string>& omit_if_unset) {
  assert(indent >= 0);
  const std::string pad(static_cast<std::size_t>(indent), ' ');
  const std::string sub = pad + "  ";
  const EngineConfig& e = c.engine;
  const CalibrationPlan& p = c.calibration;
  const auto written = [&](const char* key) {
    return std::find(omit_if_unset.begin(), omit_if_unset.end(), key) == omit_if_unset.end() || c.was_set(key);
  };
  std::string omitted;
  for (const std::string& key : omit_if_unset) {
    if (!c.was_set(key)) omitted += (omitted.empty() ? "" : ", ") + key;
  }

  out << pad << "mode: " << choice_text(kModes, e.mode) << "\n";
  if (!omitted.empty()) out << pad << "# not set here (taken from the sensor's installation): " << omitted << "\n";
  if (written("mount_pitch_deg")) write_num(out, pad, "mount_pitch_deg", e.mount_pitch_deg);
  if (written("mount_roll_deg")) write_num(out, pad, "mount_roll_deg", e.mount_roll_deg);
  if (written("mount_yaw_deg")) write_num(out, pad, "mount_yaw_deg", e.mount_yaw_deg);
  if (written("lever_arm_m")) write_vec3(out, pad, "lever_arm_m", e.lever_arm_m);
  if (written("iir_corner_hz")) write_num(out, pad, "iir_corner_hz", e.iir_corner_hz);
  if (written("full_scale_g")) write_num(out, pad, "full_scale_g", e.full_scale_g);
  write_num(out, pad, "nav_time_offset_s", e.nav_time_offset_s);
  write_bool(out, pad, "estimate_time_offset", e.estimate_time_offset);
  write_num(out, pad, "max_time_offset_s", e.max_time_offset_s);
  write_num(out, pad, "max_nav_gap_s", e.max_nav_gap_s);
  write_num(out, pad, "velocity_smoothing_s", e.velocity_smoothing_s);
  write_num(out, pad, "max_triax_gap_s", e.max_triax_gap_s);
  write_num(out, pad, "water_density_kgm3", e.water_density_kgm3);
  write_num(out, pad, "geoid_height_m", e.geoid_height_m);
  write_bool(out, pad, "tide", e.tide);
  out << pad << "filter:\n";
  out << sub << "kind: " << choice_text(kKinds, e.filter_kind) << "\n";
  write_num(out, sub, "length_s", e.filter_length_s);
  out << sub << "mode: " << choice_text(kFilterModes, e.filter_mode) << "\n";
  write_num(out, sub, "output_interval_s", e.output_interval_s);
  write_bool(out, sub, "emit_edges", e.emit_edges);
  out << pad << "noise:\n";
  write_num(out, sub, "sensor_white_mps2_per_rthz", e.sensor_white_mps2_per_rthz);
  write_num(out, sub, "velocity_noise_mps", e.velocity_noise_mps);
  write_num(out, sub, "depth_noise_m", e.depth_noise_m);
  write_num(out, sub, "horizontal_bias_mps2", e.horizontal_bias_mps2);
  write_num(out, sub, "tilt_leak_flag_mps2", e.tilt_leak_flag_mps2);
  out << pad << "calibration:\n";
  out << sub << "fit: " << choice_text(kFits, p.fit) << "\n";
  write_text(out, sub, "prior_file", p.prior_file);
  write_text(out, sub, "prior_scenario", p.prior_scenario);
  write_bool(out, sub, "drift_rate", p.drift_rate);
  write_bool(out, sub, "thermal", p.thermal);
  write_bool(out, sub, "thermal_rate", p.thermal_rate);
  write_bool(out, sub, "settling", p.settling);
  write_num(out, sub, "average_s", p.average_s);
  write_num(out, sub, "tie_margin_s", p.tie_margin_s);
  {
    const std::string sub2 = sub + "  ";
    const auto& pr = p.prior;
    out << sub << "prior:\n";
    write_num(out, sub2, "b1_sigma_mgal_per_day", pr.b1_sigma_mgal_per_day);
    write_num(out, sub2, "b1_change_sigma_mgal_per_day", pr.b1_change_sigma_mgal_per_day);
    write_num(out, sub2, "thermal_sigma_mgal_per_K", pr.thermal_sigma_mgal_per_K);
    write_num(out, sub2, "thermal_rate_sigma_mgal_per_K_per_h", pr.thermal_rate_sigma_mgal_per_K_per_h);
    write_num(out, sub2, "settling_sigma_mgal", pr.settling_sigma_mgal);
    write_num(out, sub2, "settling_tau_day", pr.settling_tau_day);
    write_num(out, sub2, "max_abs_b1_mgal_per_day", pr.max_abs_b1_mgal_per_day);
    write_num(out, sub2, "max_abs_thermal_mgal_per_K", pr.max_abs_thermal_mgal_per_K);
    write_num(out, sub2, "max_abs_settling_mgal", pr.max_abs_settling_mgal);
  }
  const auto& st = p.static_periods;
  const std::string sub2 = sub + "  ";
  out << sub << "static:\n";
  write_bool(out, sub2, "detect", st.detect);
  write_num(out, sub2, "block_s", st.detector.block_s);
  write_num(out, sub2, "min_duration_s", st.detector.min_duration_s);
  write_num(out, sub2, "max_speed_mps", st.detector.max_speed_mps);
  write_num(out, sub2, "max_depth_range_m", st.detector.max_depth_range_m);
  write_num(out, sub2, "max_heading_range_deg", st.detector.max_heading_range_deg);
  write_num(out, sub2, "max_gravity_std_mgal", st.detector.max_gravity_std_mgal);
  write_num(out, sub2, "max_position_drift_m", st.detector.max_position_drift_m);
  write_num(out, sub2, "site_radius_m", st.detector.site_radius_m);
  write_num(out, sub2, "site_depth_tolerance_m", st.detector.site_depth_tolerance_m);
  write_num(out, sub2, "margin_s", st.margin_s);
  out << sub2 << "offsets: " << choice_text(kOffsets, st.per_site) << "\n";
  out << sub2 << "windows: [";
  for (std::size_t i = 0; i < st.windows.size(); ++i)
    out << (i ? ", " : "") << "[" << quoted(models::format_iso8601_utc_ns(st.windows[i].first)) << ", "
        << quoted(models::format_iso8601_utc_ns(st.windows[i].second)) << "]";
  out << "]\n";
  write_text(out, sub2, "windows_file", st.windows_file);
}

}  // namespace yaml_strict

// -------------------------------------------------------------------------------------------------------------

bool ProcessConfig::was_set(const std::string& key) const {
  return std::find(keys_set.begin(), keys_set.end(), key) != keys_set.end();
}

std::string to_string(CalibrationPlan::Fit fit) { return choice_text(kFits, fit); }

const std::vector<std::string>& process_config_keys() {
  static const std::vector<std::string> kCalibrationKeysFlat = [] {
    std::vector<std::string> keys;
    for (const std::string& k : kCalibrationKeys) {
      if (k == "static") {
        for (const std::string& s : kStaticKeys) keys.push_back("static." + s);
      } else if (k == "prior") {
        for (const std::string& s : kPriorKeys) keys.push_back("prior." + s);
      } else {
        keys.push_back(k);
      }
    }
    return keys;
  }();
  static const std::vector<std::string> kKeys = [] {
    std::vector<std::string> keys;
    for (const std::string& k : kTopKeys) {
      const std::vector<std::string>* sub = k == "filter"        ? &kFilterKeys
                                            : k == "noise"       ? &kNoiseKeys
                                            : k == "calibration" ? &kCalibrationKeysFlat
                                                                 : nullptr;
      if (sub == nullptr) {
        keys.push_back(k);
      } else {
        for (const std::string& s : *sub) keys.push_back(k + "." + s);
      }
    }
    return keys;
  }();
  return kKeys;
}

const std::vector<std::string>& installation_keys() {
  static const std::vector<std::string> kKeys = {"mount_pitch_deg", "mount_roll_deg", "mount_yaw_deg", "lever_arm_m",
                                                 "iir_corner_hz",   "full_scale_g"};
  return kKeys;
}

ProcessConfig parse_process_config(const YAML::Node& node, const std::string& file) {
  const Ctx ctx(file, {});
  if (node.IsDefined() && !node.IsNull() && !node.IsMap()) {
    ctx.fail("", node.Mark(), "a processing configuration is a map of keys, got " + describe(node));
  }
  return yaml_strict::read_process_config(ctx, node, "", {fs::path(file).parent_path().string(), ""});
}

ProcessConfig load_process_config(const std::string& path) {
  const YAML::Node root = load_document(read_file_text(path, "processing configuration"), path);
  return parse_process_config(root, path);
}

void write_process_config(const ProcessConfig& config, std::ostream& out, int indent) {
  yaml_strict::write_process_keys(config, out, indent, {});
}

}  // namespace auvgrav::io
