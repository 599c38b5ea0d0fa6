// Processing configuration: YAML → ProcessConfig and back (io/process_config.hpp documents the keys).
// Read with the scenario loader's strict machinery (yaml_strict.hpp): unknown keys with the closest key
// suggested, strict scalars, file/line/key-path errors; the engine's own rules come from
// EngineConfig::validate(), whose message is turned into an error at the offending key.
#include "auvgrav/io/config/process_config.hpp"

#include "auvgrav/io/formats/csv_reader.hpp"
#include "auvgrav/models/time.hpp"
#include "process_config_internal.hpp"
#include "schema_binding.hpp"
#include "yaml_strict.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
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

// ---------------------------------------------------------------------------------------------------------
// The schema: every key, declared once (config_schema.hpp). Read and written in this order; the defaults
// are the structs' initialisers (engine/config.hpp, CalibrationPlan), read through the bindings.

using schema::above;
using schema::below;
using schema::closed;
using schema::Type;
using PField = schema::Field<ProcessConfig>;

#define AG_REF(expr) +[](ProcessConfig& c) -> auto& { return c.expr; }
#define AG_CHOICE(expr, E) \
  +[](const ProcessConfig& c) { return static_cast<int>(c.expr); }, +[](ProcessConfig& c, int v) { c.expr = static_cast<E>(v); }

PField num(const char* path, const char* unit, schema::Range range, double& (*ref)(ProcessConfig&), const char* doc) {
  PField f{{path, Type::kNumber, unit, range, {}, "", doc}, {}};
  f.bind.num = ref;
  return f;
}
PField vec3(const char* path, const char* unit, schema::Range range, schema::Vec3& (*ref)(ProcessConfig&),
            const char* doc) {
  PField f{{path, Type::kVec3, unit, range, {}, "", doc}, {}};
  f.bind.vec3 = ref;
  return f;
}
PField flag(const char* path, bool& (*ref)(ProcessConfig&), const char* doc) {
  PField f{{path, Type::kBool, "", {}, {}, "", doc}, {}};
  f.bind.flag = ref;
  return f;
}
PField file_path(const char* path, std::string& (*ref)(ProcessConfig&), const char* doc) {
  PField f{{path, Type::kPath, "", {}, {}, "", doc}, {}};
  f.bind.text = ref;
  return f;
}
template <typename E>
PField choice(const char* path, const std::vector<Choice<E>>& choices, int (*get)(const ProcessConfig&),
              void (*set)(ProcessConfig&, int), const char* doc) {
  PField f{{path, Type::kChoice, "", {}, {}, "", doc}, {}};
  for (const Choice<E>& c : choices) {
    f.key.choices.emplace_back(c.text);
    f.bind.choice_values.push_back(static_cast<int>(c.value));
  }
  f.bind.get_choice = get;
  f.bind.set_choice = set;
  return f;
}

void read_windows(const MapView& m, const std::string& key, ProcessConfig& c);
std::string windows_text(const ProcessConfig& c);

constexpr double kMaxDuration = EngineConfig::kMaxDuration_s;  // 1e8 s: calibration durations become int64 ns

const std::vector<PField>& fields() {
  static const std::vector<PField> kFields = [] {
    std::vector<PField> f = {
        choice("mode", kModes, AG_CHOICE(engine.mode, MotionMode),
               "sisg: attitude-based; risg: rotation-invariant, uses |f| (no attitude)"),
        num("mount_pitch_deg", "deg", closed(-180, 180), AG_REF(engine.mount_pitch_deg),
            "installation: sensor → body pitch (seed appendix)"),
        num("mount_roll_deg", "deg", closed(-180, 180), AG_REF(engine.mount_roll_deg), "installation: sensor → body roll"),
        num("mount_yaw_deg", "deg", closed(-180, 180), AG_REF(engine.mount_yaw_deg), "installation: sensor → body yaw"),
        num("mount_sigma_deg", "deg", closed(0, 10), AG_REF(engine.mount_sigma_deg),
            "installation: 1σ of the mount pitch and roll (sigma at accelerations); 0.5 = not measured"),
        vec3("lever_arm_m", "m", closed(-100, 100), AG_REF(engine.lever_arm_m), "nav reference → sensor, body RFU"),
        num("iir_corner_hz", "Hz", closed(0, 100), AG_REF(engine.iir_corner_hz),
            "the electronics' 5-stage IIR corner (IA = 13); 0 = not modelled"),
        num("full_scale_g", "g", above(0.5, 10), AG_REF(engine.full_scale_g),
            "samples beyond this (or flagged) are rejected as clipped"),
        num("outlier_sigma", "", closed(0, 1e6), AG_REF(engine.outlier_sigma),
            "triax epochs whose anomaly is this many robust σ off the last 5 minutes' median (and at least 100 mGal) "
            "are rejected as outliers (counted, outputs flagged rejected input); 0 = off, else >= 3"),
        num("nav_time_offset_s", "s", closed(-EngineConfig::kMaxClockOffset_s, EngineConfig::kMaxClockOffset_s),
            AG_REF(engine.nav_time_offset_s), "nav clock − triax clock"),
        flag("estimate_time_offset", AG_REF(engine.estimate_time_offset),
             "estimate the offset by cross-correlation of vertical accelerations"),
        num("max_time_offset_s", "s", above(0, EngineConfig::kMaxOffsetSearch_s), AG_REF(engine.max_time_offset_s),
            "search range of the estimate"),
        num("max_nav_gap_s", "s", above(0, EngineConfig::kMaxDuration_s), AG_REF(engine.max_nav_gap_s),
            "longer nav gaps: triax epochs rejected (counted), outputs flagged"),
        num("velocity_smoothing_s", "s", closed(0, 600), AG_REF(engine.velocity_smoothing_s),
            "SISG horizontal accelerations: least-squares slope of the DVL velocities over this; 0 = 3-point"),
        num("max_triax_gap_s", "s", above(0, EngineConfig::kMaxDuration_s), AG_REF(engine.max_triax_gap_s),
            "longer triax gaps: filter restarted"),
        num("water_density_kgm3", "kg/m3", closed(900, 1100), AG_REF(engine.water_density_kgm3),
            "free-water gradient 0.3086 − 4πGρ_w mGal/m"),
        num("geoid_height_m", "m", closed(-200, 200), AG_REF(engine.geoid_height_m), "sea surface above the ellipsoid"),
        flag("tide", AG_REF(engine.tide), "correct the solid-earth tide (Longman 1959)"),
        choice("filter.kind", kKinds, AG_CHOICE(engine.filter_kind, FilterKind), "output FIR window"),
        num("filter.length_s", "s", closed(1, EngineConfig::kMaxFilterLength_s), AG_REF(engine.filter_length_s),
            "FIR length (the seed's preset: boxcar, 60 s)"),
        choice("filter.mode", kFilterModes, AG_CHOICE(engine.filter_mode, FilterMode),
               "zero_phase: reprocessing, centred; causal: onboard, delayed by length/2"),
        num("filter.output_interval_s", "s", closed(0.01, EngineConfig::kMaxFilterLength_s),
            AG_REF(engine.output_interval_s), "time between outputs"),
        flag("filter.emit_edges", AG_REF(engine.emit_edges), "emit flagged outputs at data edges instead of dropping them"),
        num("noise.sensor_white_mps2_per_rthz", "m/s2/√Hz", closed(0, 1e-2), AG_REF(engine.sensor_white_mps2_per_rthz),
            "sensor white noise assumed for sigma"),
        num("noise.velocity_noise_mps", "m/s", closed(0, 10), AG_REF(engine.velocity_noise_mps),
            "DVL white noise (1σ) until estimated from the data"),
        num("noise.depth_noise_m", "m", closed(0, 100), AG_REF(engine.depth_noise_m),
            "pressure-depth white noise (1σ) until estimated from the data"),
        num("noise.attitude_bias_deg", "deg", closed(0, 10), AG_REF(engine.attitude_bias_deg),
            "1σ of the navigation's pitch/roll bias (its stated attitude accuracy): tilts up as a mount error does, "
            "enters sigma with mount_sigma_deg in quadrature"),
        num("noise.horizontal_bias_mps2", "m/s2", closed(0, 1), AG_REF(engine.horizontal_bias_mps2),
            "1σ of the X/Y biases: their leak at the tilt enters sigma"),
        num("noise.tilt_leak_flag_mps2", "m/s2", above(0, 1), AG_REF(engine.tilt_leak_flag_mps2),
            "outputs whose leak σ exceeds this are flagged tilt leak"),
        num("noise.calibration_flag_mps2", "m/s2", above(0, 1), AG_REF(engine.calibration_flag_mps2),
            "outputs whose calibration σ (drift/thermal covariance) exceeds this are flagged calibration uncertain"),
        choice("calibration.fit", kFits, AG_CHOICE(calibration.fit, CalibrationPlan::Fit),
               "what the sensor-error model is fitted to"),
        file_path("calibration.prior_file", AG_REF(calibration.prior_file),
                  "calibration JSON from `auvgrav fit` (e.g. a bench fit); \"\" = none"),
        file_path("calibration.prior_scenario", AG_REF(calibration.prior_scenario),
                  "`scenario run` only: a scenario whose own fit is the prior; \"\" = none"),
        flag("calibration.drift_rate", AG_REF(calibration.drift_rate), "estimate b1"),
        flag("calibration.thermal", AG_REF(calibration.thermal), "estimate c"),
        flag("calibration.thermal_rate", AG_REF(calibration.thermal_rate),
             "estimate d (the coefficient of dT/dt: the chord slope of the sensor temperature over the 60 s before each sample, at any logging rate)"),
        flag("calibration.settling", AG_REF(calibration.settling), "estimate a, τ"),
        flag("calibration.horizontal_bias", AG_REF(calibration.horizontal_bias),
             "estimate the X/Y biases from the mission's attitude changes and remove their tilt leak"),
        num("calibration.average_s", "s", above(0, kMaxDuration), AG_REF(calibration.average_s),
            "tie observations: averages over this long"),
        num("calibration.tie_margin_s", "s", closed(0, kMaxDuration), AG_REF(calibration.tie_margin_s),
            "skip this much at both ends of a tie window"),
        num("calibration.prior.b1_sigma_mgal_per_day", "mGal/day", closed(1e-6, 1000),
            AG_REF(calibration.prior.b1_sigma_mgal_per_day), "no bench: b1 = 0 ± this"),
        num("calibration.prior.b1_change_sigma_mgal_per_day", "mGal/day", closed(1e-6, 1000),
            AG_REF(calibration.prior.b1_change_sigma_mgal_per_day), "with a bench: change of b1 since the bench"),
        num("calibration.prior.thermal_sigma_mgal_per_K", "mGal/K", closed(1e-6, 1000),
            AG_REF(calibration.prior.thermal_sigma_mgal_per_K), "no bench c: c = 0 ± this"),
        num("calibration.prior.thermal_rate_sigma_mgal_per_K_per_h", "mGal/(K/h)", closed(1e-6, 1e4),
            AG_REF(calibration.prior.thermal_rate_sigma_mgal_per_K_per_h), "no bench d: d = 0 ± this"),
        num("calibration.prior.settling_sigma_mgal", "mGal", closed(0, 1000), AG_REF(calibration.prior.settling_sigma_mgal),
            "settling amplitude a = 0 ± this (0: no settling term)"),
        num("calibration.prior.settling_tau_day", "day", closed(1e-3, 1000), AG_REF(calibration.prior.settling_tau_day),
            "settling time constant τ of the prior"),
        num("calibration.prior.max_abs_b1_mgal_per_day", "mGal/day", closed(1e-3, 1e4),
            AG_REF(calibration.prior.max_abs_b1_mgal_per_day), "larger b1 estimates are not believed"),
        num("calibration.prior.max_abs_thermal_mgal_per_K", "mGal/K", closed(1e-3, 1e4),
            AG_REF(calibration.prior.max_abs_thermal_mgal_per_K), "larger c estimates are not believed"),
        num("calibration.prior.max_abs_settling_mgal", "mGal", closed(1e-3, 1e4),
            AG_REF(calibration.prior.max_abs_settling_mgal), "larger a estimates are not believed"),
        flag("calibration.static.detect", AG_REF(calibration.static_periods.detect), "detect rests in the data"),
        num("calibration.static.block_s", "s", above(0, kMaxDuration), AG_REF(calibration.static_periods.detector.block_s),
            "detection block length"),
        num("calibration.static.min_duration_s", "s", above(0, kMaxDuration),
            AG_REF(calibration.static_periods.detector.min_duration_s), "shortest rest (>= block_s)"),
        num("calibration.static.max_speed_mps", "m/s", above(0, 10), AG_REF(calibration.static_periods.detector.max_speed_mps),
            "rest: speed under this"),
        num("calibration.static.max_depth_range_m", "m", above(0, 1e4),
            AG_REF(calibration.static_periods.detector.max_depth_range_m), "rest: depth range per block under this"),
        num("calibration.static.max_heading_range_deg", "deg", above(0, 360),
            AG_REF(calibration.static_periods.detector.max_heading_range_deg), "rest: heading range per block under this"),
        num("calibration.static.max_gravity_std_mgal", "mGal", above(0, 1e6),
            AG_REF(calibration.static_periods.detector.max_gravity_std_mgal),
            "rest: scatter of motion-corrected gravity under this"),
        num("calibration.static.max_position_drift_m", "m", above(0, 1e6),
            AG_REF(calibration.static_periods.detector.max_position_drift_m), "rest: position drift under this"),
        num("calibration.static.site_radius_m", "m", above(0, 1e7), AG_REF(calibration.static_periods.detector.site_radius_m),
            "rests within this are one site"),
        num("calibration.static.site_depth_tolerance_m", "m", above(0, 1e4),
            AG_REF(calibration.static_periods.detector.site_depth_tolerance_m), "… and within this depth"),
        num("calibration.static.margin_s", "s", closed(0, kMaxDuration), AG_REF(calibration.static_periods.margin_s),
            "skip this much at both ends of a rest"),
        choice("calibration.static.offsets", kOffsets, AG_CHOICE(calibration.static_periods.per_site, bool),
               "one free offset per site or per period"),
    };
    PField windows{{"calibration.static.windows", Type::kWindows, "", {}, {}, "",
                    "declared rests [[start, end], ...] (ISO 8601 UTC or Unix seconds)"},
                   {}};
    windows.bind.read_custom = read_windows;
    windows.bind.write_custom = windows_text;
    f.push_back(windows);
    f.push_back(file_path("calibration.static.windows_file", AG_REF(calibration.static_periods.windows_file),
                          "more declared rests, one \"start,end\" a line; \"\" = none"));
    return f;
  }();
  return kFields;
}

#undef AG_REF
#undef AG_CHOICE

/// The keys of the map at `section` (leaves and sub-sections), in table order.
std::vector<std::string> section_keys(const std::string& section) {
  std::vector<std::string> keys;
  for (const PField& f : fields()) {
    const std::string& p = f.key.path;
    if (!section.empty() && !(p.size() > section.size() && p.compare(0, section.size(), section) == 0 &&
                              p[section.size()] == '.'))
      continue;
    const std::string rest = section.empty() ? p : p.substr(section.size() + 1);
    const std::string child = rest.substr(0, rest.find('.'));
    if (std::find(keys.begin(), keys.end(), child) == keys.end()) keys.push_back(child);
  }
  return keys;
}


/// calibration.static.windows: a list of [start, end] (ISO 8601 UTC text or Unix seconds), end after start.
void read_windows(const MapView& m, const std::string& key, ProcessConfig& c) {
  const Ctx& ctx = m.ctx();
  auto& windows = c.calibration.static_periods.windows;
  windows.clear();
  const std::string wpath = m.path(key);
  const auto items = list_items(ctx, m.node(key), wpath);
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
    windows.emplace_back(t[0], t[1]);
  }
}

std::string windows_text(const ProcessConfig& c) {
  const auto& windows = c.calibration.static_periods.windows;
  std::string s = "[";
  for (std::size_t i = 0; i < windows.size(); ++i)
    s += (i ? ", " : "") + std::string("[") + quoted(models::format_iso8601_utc_ns(windows[i].first)) + ", " +
         quoted(models::format_iso8601_utc_ns(windows[i].second)) + "]";
  return s + "]";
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

  // One MapView per section, made when its first key is reached (so unknown keys are refused section by
  // section, in the order of the table); every key read per its schema entry.
  std::map<std::string, std::unique_ptr<MapView>> views;
  const auto view = [&](const std::string& section) -> const MapView& {
    auto it = views.find(section);
    if (it != views.end()) return *it->second;
    std::unique_ptr<MapView> v;
    if (section.empty()) {
      v = std::make_unique<MapView>(ctx, node, path, section_keys(""), kTopHints);
    } else {
      const std::string parent = schema::section_of(section);
      const std::string leaf = schema::leaf_of(section);
      auto pit = views.find(parent);
      assert(pit != views.end() && "sections come after their parent in the table");
      const MapView& pv = *pit->second;
      v = std::make_unique<MapView>(ctx, pv.node(leaf), pv.path(leaf), section_keys(section));
    }
    return *views.emplace(section, std::move(v)).first->second;
  };
  for (const PField& f : fields()) {
    const std::string section = schema::section_of(f.key.path);
    const MapView& m = view(section);
    if (schema::read_field(m, schema::leaf_of(f.key.path), f, c)) c.keys_set.push_back(f.key.path);
  }
  const MapView& top = view("");
  const MapView& filter = view("filter");
  const MapView& noise = view("noise");
  const MapView& cal = view("calibration");
  const MapView& stat = view("calibration.static");

  // Checks beyond a key's own range.
  if (!p.prior_file.empty()) p.prior_file = resolve_existing(cal, "prior_file", p.prior_file, paths);
  if (!p.prior_scenario.empty()) {
    p.prior_scenario = resolve_existing(cal, "prior_scenario", p.prior_scenario, paths);
    std::error_code ec;
    cal.check("prior_scenario", paths.own_file.empty() || !fs::equivalent(p.prior_scenario, paths.own_file, ec),
              "names this file itself: a scenario cannot be its own prior");
  }
  cal.check_pair("prior_scenario", "prior_file", p.prior_file.empty() || p.prior_scenario.empty(),
                 "give prior_file or prior_scenario, not both");
  auto& st = p.static_periods;
  stat.check_pair("min_duration_s", "block_s", st.detector.min_duration_s >= st.detector.block_s,
                  "min_duration_s must be >= block_s");
  if (!st.windows_file.empty()) st.windows_file = resolve_existing(stat, "windows_file", st.windows_file, paths);

  try {
    e.validate();
  } catch (const std::invalid_argument& err) {
    const std::vector<FieldKey> field_keys = {
        {"lever_arm_m", &top, "lever_arm_m", nullptr},
        {"iir_corner_hz", &top, "iir_corner_hz", &EngineConfig::iir_corner_hz},
        {"full_scale_g", &top, "full_scale_g", &EngineConfig::full_scale_g},
        {"outlier_sigma", &top, "outlier_sigma", &EngineConfig::outlier_sigma},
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
        {"attitude_bias_deg", &noise, "attitude_bias_deg", &EngineConfig::attitude_bias_deg},
        {"horizontal_bias_mps2", &noise, "horizontal_bias_mps2", &EngineConfig::horizontal_bias_mps2},
        {"tilt_leak_flag_mps2", &noise, "tilt_leak_flag_mps2", &EngineConfig::tilt_leak_flag_mps2},
        {"calibration_flag_mps2", &noise, "calibration_flag_mps2", &EngineConfig::calibration_flag_mps2},
    };
    fail_validation(err.what(), field_keys, e, top);
  }
  return c;
}

void write_process_keys(const ProcessConfig& c, std::ostream& out, int indent,
                        const std::vector<std::string>& omit_if_unset,
                        const std::vector<std::pair<std::string, std::string>>& omit_with_reason) {
  assert(indent >= 0);
  const std::string pad(static_cast<std::size_t>(indent), ' ');
  const auto written = [&](const std::string& key) {
    return std::find(omit_if_unset.begin(), omit_if_unset.end(), key) == omit_if_unset.end() || c.was_set(key);
  };
  std::string omitted;
  for (const std::string& key : omit_if_unset) {
    if (!c.was_set(key)) omitted += (omitted.empty() ? "" : ", ") + key;
  }
  bool comment_written = false;
  std::string section;  // of the key written last
  for (const PField& f : fields()) {
    // Headers of the sections entered ("calibration:", "  prior:"), as deep as the key.
    const std::string s = schema::section_of(f.key.path);
    if (s != section) {
      std::size_t common = 0;  // components shared with the previous section
      const auto parts = [](const std::string& p) {
        std::vector<std::string> v;
        std::size_t i = 0;
        while (!p.empty()) {
          const std::size_t dot = p.find('.', i);
          v.push_back(p.substr(i, dot - i));
          if (dot == std::string::npos) break;
          i = dot + 1;
        }
        return v;
      };
      const std::vector<std::string> now = parts(s), before = parts(section);
      while (common < now.size() && common < before.size() && now[common] == before[common]) ++common;
      for (std::size_t d = common; d < now.size(); ++d) out << pad << std::string(2 * d, ' ') << now[d] << ":\n";
      section = s;
    }
    const bool omittable =
        std::find(omit_if_unset.begin(), omit_if_unset.end(), f.key.path) != omit_if_unset.end();
    if (omittable && !comment_written) {
      if (!omitted.empty()) out << pad << "# not set here (taken from the sensor's installation): " << omitted << "\n";
      comment_written = true;
    }
    if (!written(f.key.path)) continue;
    const auto reason = std::find_if(omit_with_reason.begin(), omit_with_reason.end(),
                                     [&](const auto& r) { return r.first == f.key.path; });
    const std::size_t depth = s.empty() ? 0 : 1 + static_cast<std::size_t>(std::count(s.begin(), s.end(), '.'));
    if (reason != omit_with_reason.end() && !c.was_set(f.key.path)) {
      out << pad << std::string(2 * depth, ' ') << "# " << schema::leaf_of(f.key.path) << " not set here: " << reason->second
          << "\n";
      continue;
    }
    out << pad << std::string(2 * depth, ' ') << schema::leaf_of(f.key.path) << ": " << schema::value_text(f, c) << "\n";
  }
}

}  // namespace yaml_strict

// -------------------------------------------------------------------------------------------------------------

bool ProcessConfig::was_set(const std::string& key) const {
  return std::find(keys_set.begin(), keys_set.end(), key) != keys_set.end();
}

std::string to_string(CalibrationPlan::Fit fit) { return choice_text(kFits, fit); }

const std::vector<std::string>& process_config_keys() {
  static const std::vector<std::string> kKeys = [] {
    std::vector<std::string> keys;
    for (const PField& f : fields()) keys.push_back(f.key.path);
    return keys;
  }();
  return kKeys;
}

namespace schema {
const std::vector<Key>& process_keys() {
  static const std::vector<Key> kKeys = keys_with_defaults(fields());
  return kKeys;
}
}  // namespace schema

const std::vector<std::string>& installation_keys() {
  static const std::vector<std::string> kKeys = {"mount_pitch_deg", "mount_roll_deg", "mount_yaw_deg", "mount_sigma_deg",
                                                 "lever_arm_m",     "iir_corner_hz",  "full_scale_g"};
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
