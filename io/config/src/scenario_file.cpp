// Scenario files: YAML → auvgrav::scenarios::Scenario and back (io/scenario_file.hpp documents the schema).
//
// Reading is schema-driven and strict: every map is read through a MapView that knows its keys, refuses
// unknown and duplicate keys before anything else is read (so a misspelt key is reported as such, not as a
// missing one), and every error carries the full key path and the YAML line. Overrides (`--set`) are
// applied to the parsed document before any of that, so they go through exactly the same checks; errors in
// a value that came from an override name the override instead of a line. The machinery for all of this is
// shared with the processing configuration (yaml_strict.hpp), and so is the reader of the `process:` section
// (process_config_internal.hpp).
#include "auvgrav/io/config/scenario_file.hpp"
#include "auvgrav/io/config/config_schema.hpp"

#include "auvgrav/models/time.hpp"
#include "auvgrav/scenarios/plan.hpp"

#include "process_config_internal.hpp"
#include "schema_binding.hpp"
#include "yaml_strict.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>
#include <type_traits>
#include <utility>

namespace auvgrav::io {

using scenarios::Leg;
using scenarios::Scenario;

namespace {

std::string format_error(const std::string& file, int line, const std::string& key_path,
                         const std::string& override_text, const std::string& message) {
  std::string s = file;
  if (line > 0) s += ":" + std::to_string(line);
  s += ": ";
  if (!override_text.empty()) s += "--set " + override_text + ": ";
  if (!key_path.empty()) s += key_path + ": ";
  return s + message;
}

}  // namespace

ScenarioError::ScenarioError(std::string file, int line, std::string key_path, std::string override_text,
                             std::string message)
    : std::runtime_error(format_error(file, line, key_path, override_text, message)),
      file_(std::move(file)),
      line_(line),
      key_path_(std::move(key_path)),
      override_text_(std::move(override_text)),
      message_(std::move(message)) {}

const std::vector<std::string>& expectation_metrics() {
  static const std::vector<std::string> kMetrics = {
      "rms_error_mgal",          "max_abs_error_mgal",    "mean_error_mgal",
      "drift_mgal_per_day",      "rms_60s_error_mgal",    "heading_correlated_mgal",
      "speed_correlated_mgal",   "tilt_error_rad",        "gravity_vector_change_mgal",
      "noise_floor_ratio",       "drift_sigma_mgal_per_day", "within_1sigma_fraction",
      "within_2sigma_fraction",  "sigma_ratio_rms"};
  return kMetrics;
}

namespace {

using namespace yaml_strict;

// Scenario-specific value checks (the generic ones are in yaml_strict.hpp).
void band(const MapView& m, const std::string& lo_key, double lo, const std::string& hi_key, double hi) {
  positive(m, lo_key, lo);
  positive(m, hi_key, hi);
  m.check_pair(lo_key, hi_key, lo <= hi,
               lo_key + " = " + number_text(lo) + " Hz is above " + hi_key + " = " + number_text(hi) + " Hz");
}

/// The schema path of a concrete key path: list indices dropped ("plan[2].cruise.speed_mps" →
/// "plan[].cruise.speed_mps").
std::string schema_path(const std::string& path) {
  std::string out;
  for (std::size_t i = 0; i < path.size(); ++i) {
    out += path[i];
    if (path[i] == '[') {
      while (i + 1 < path.size() && path[i + 1] != ']') ++i;
    }
  }
  return out;
}

/// The keys of the map at `section` ("" for the top, "plan[].cruise", "anomaly.prisms[]"), from the schema,
/// in its order: what a MapView there accepts.
std::vector<std::string> keys_of(const std::string& section) {
  std::vector<std::string> keys;
  for (const schema::Key& k : schema::scenario_keys()) {
    const std::string& p = k.path;
    std::string rest;
    if (section.empty()) {
      rest = p;
    } else if (p.size() > section.size() && p.compare(0, section.size(), section) == 0 && p[section.size()] == '.') {
      rest = p.substr(section.size() + 1);
    } else {
      continue;
    }
    const std::string child = rest.substr(0, rest.find_first_of(".["));
    if (std::find(keys.begin(), keys.end(), child) == keys.end()) keys.push_back(child);
  }
  return keys;
}

/// Reads a number or [x, y, z] (when given) and checks it against the schema's range of its key.
template <typename V>
bool checked(const MapView& m, const std::string& key, V& v) {
  if (!m.read(key, v)) return false;
  const schema::Key& spec = schema::scenario_key(schema_path(m.path(key)));
  if constexpr (std::is_same_v<V, double>) {
    if (!spec.range.contains(v)) m.fail(key, spec.refusal(v));
  } else {
    for (std::size_t i = 0; i < 3; ++i) {
      if (!spec.range.contains(v[i])) m.ctx().fail(index_path(m.path(key), i), m.node(key)[i].Mark(), spec.refusal(v[i]));
    }
  }
  return true;
}
/// The range check alone, for a value read (and checked more specifically) before.
void in_schema_range(const MapView& m, const std::string& key, double v) {
  if (!m.has(key)) return;
  const schema::Key& spec = schema::scenario_key(schema_path(m.path(key)));
  if (!spec.range.contains(v)) m.fail(key, spec.refusal(v));
}

// ---------------------------------------------------------------------------------------------------------
// Sections

void read_trajectory(const MapView& m, scenarios::Trajectory& t) {
  checked(m, "origin_lat_deg", t.origin_lat_deg);
  checked(m, "origin_lon_deg", t.origin_lon_deg);
  if (m.read("start_time_utc", t.start_time_utc)) {
    try {
      (void)models::parse_iso8601_utc_ns(t.start_time_utc);
    } catch (const std::invalid_argument& e) {
      m.fail("start_time_utc", std::string("not an ISO 8601 UTC time (YYYY-MM-DDThh:mm:ssZ): ") + e.what());
    }
  }
  checked(m, "turn_radius_m", t.turn_radius_m);
  checked(m, "max_accel_mps2", t.max_accel_mps2);
  checked(m, "max_vertical_speed_mps", t.max_vertical_speed_mps);
}

void read_oscillation(const Ctx& ctx, const YAML::Node& n, const std::string& path, const std::string& amplitude_key,
                      scenarios::Oscillation& o) {
  const MapView m(ctx, n, path, keys_of(path));
  m.read("enabled", o.enabled);
  checked(m, amplitude_key, o.amplitude);
  checked(m, "f_min_hz", o.f_min_hz);
  checked(m, "f_max_hz", o.f_max_hz);
  band(m, "f_min_hz", o.f_min_hz, "f_max_hz", o.f_max_hz);
}

void read_motion(const MapView& m, scenarios::Motion& motion) {
  read_oscillation(m.ctx(), m.node("heave"), m.path("heave"), "amplitude_m", motion.heave);
  read_oscillation(m.ctx(), m.node("pitch"), m.path("pitch"), "amplitude_deg", motion.pitch);
  read_oscillation(m.ctx(), m.node("roll"), m.path("roll"), "amplitude_deg", motion.roll);
  read_oscillation(m.ctx(), m.node("heading_wander"), m.path("heading_wander"), "amplitude_deg",
                   motion.heading_wander);
  checked(m, "tilt_pitch_deg_per_day", motion.tilt_pitch_deg_per_day);
  checked(m, "tilt_roll_deg_per_day", motion.tilt_roll_deg_per_day);
}

void read_shaking(const MapView& m, scenarios::Shaking& s) {
  m.read("enabled", s.enabled);
  checked(m, "start_s", s.start_s);
  checked(m, "duration_s", s.duration_s);
  checked(m, "peak_accel_mps2", s.peak_accel_mps2);
  checked(m, "vertical_ratio", s.vertical_ratio);
  checked(m, "f_min_hz", s.f_min_hz);
  checked(m, "f_max_hz", s.f_max_hz);
  band(m, "f_min_hz", s.f_min_hz, "f_max_hz", s.f_max_hz);
}

void read_anomaly(const MapView& m, scenarios::AnomalyField& a) {
  checked(m, "seafloor_depth_m", a.seafloor_depth_m);
  checked(m, "gradient_east_mgal_per_km", a.gradient_east_mgal_per_km);
  checked(m, "gradient_north_mgal_per_km", a.gradient_north_mgal_per_km);

  const std::vector<YAML::Node> prisms = list_items(m.ctx(), m.node("prisms"), m.path("prisms"));
  a.prisms.clear();
  for (std::size_t i = 0; i < prisms.size(); ++i) {
    static const std::vector<std::string> kKeys = keys_of("anomaly.prisms[]");
    const MapView p(m.ctx(), prisms[i], index_path(m.path("prisms"), i), kKeys);
    for (const std::string& k : kKeys) p.require(k);
    scenarios::Prism prism{};
    checked(p, "west_m", prism.west_m);
    checked(p, "east_m", prism.east_m);
    checked(p, "south_m", prism.south_m);
    checked(p, "north_m", prism.north_m);
    checked(p, "top_below_seafloor_m", prism.top_below_seafloor_m);
    checked(p, "thickness_m", prism.thickness_m);
    checked(p, "density_contrast_kgm3", prism.density_contrast_kgm3);
    p.check_pair("east_m", "west_m", prism.west_m < prism.east_m,
                 "west_m = " + number_text(prism.west_m) + " must be < east_m = " + number_text(prism.east_m));
    p.check_pair("north_m", "south_m", prism.south_m < prism.north_m,
                 "south_m = " + number_text(prism.south_m) + " must be < north_m = " + number_text(prism.north_m));
    a.prisms.push_back(prism);
  }

  const std::vector<YAML::Node> masses = list_items(m.ctx(), m.node("point_masses"), m.path("point_masses"));
  a.point_masses.clear();
  for (std::size_t i = 0; i < masses.size(); ++i) {
    static const std::vector<std::string> kKeys = keys_of("anomaly.point_masses[]");
    const MapView p(m.ctx(), masses[i], index_path(m.path("point_masses"), i), kKeys);
    for (const std::string& k : kKeys) p.require(k);
    scenarios::PointMass pm{};
    checked(p, "east_m", pm.east_m);
    checked(p, "north_m", pm.north_m);
    checked(p, "depth_below_seafloor_m", pm.depth_below_seafloor_m);
    checked(p, "mass_kg", pm.mass_kg);
    a.point_masses.push_back(pm);
  }
}

void read_environment(const MapView& m, scenarios::Environment& env) {
  checked(m, "water_density_kgm3", env.water_density_kgm3);
  checked(m, "geoid_height_m", env.geoid_height_m);
  m.read("tide_enabled", env.tide_enabled);
  checked(m, "surface_temp_degC", env.surface_temp_degC);
  checked(m, "temp_gradient_degC_per_m", env.temp_gradient_degC_per_m);
  checked(m, "deep_temp_degC", env.deep_temp_degC);
  checked(m, "daily_temp_amplitude_degC", env.daily_temp_amplitude_degC);
}

void read_sensor(const MapView& m, scenarios::Sensor& s) {
  checked(m, "log_rate_hz", s.log_rate_hz);
  checked(m, "internal_rate_hz", s.internal_rate_hz);
  {
    const double ratio = s.internal_rate_hz / s.log_rate_hz;
    const double n = std::round(ratio);
    m.check_pair("internal_rate_hz", "log_rate_hz", n >= 1.0 && std::abs(ratio - n) <= 1e-9 * n,
            "internal_rate_hz = " + number_text(s.internal_rate_hz) +
                " Hz is not an integer multiple of log_rate_hz = " + number_text(s.log_rate_hz) + " Hz");
  }
  {
    // Time stamps are integer nanoseconds (conventions.hpp): the internal step must be a whole number of them.
    const double step_ns = 1e9 / s.internal_rate_hz;
    m.check("internal_rate_hz", std::abs(step_ns - std::round(step_ns)) <= 1e-6,
            "internal_rate_hz = " + number_text(s.internal_rate_hz) + " Hz gives a step of " + number_text(step_ns) +
                " ns, not a whole number of nanoseconds");
  }
  checked(m, "iir_corner_hz", s.iir_corner_hz);
  m.check_pair("iir_corner_hz", "internal_rate_hz", s.iir_corner_hz < 0.5 * s.internal_rate_hz,
               "iir_corner_hz = " + number_text(s.iir_corner_hz) +
                   " Hz is at or above the internal Nyquist frequency (internal_rate_hz / 2 = " +
                   number_text(0.5 * s.internal_rate_hz) + " Hz)");
  m.read("iir_enabled", s.iir_enabled);
  checked(m, "full_scale_g", s.full_scale_g);
  m.read("clipping_enabled", s.clipping_enabled);
  checked(m, "quantum_mps2", s.quantum_mps2);

  m.read("bias_enabled", s.bias_enabled);
  checked(m, "bias_mgal", s.bias_mgal);
  m.read("scale_enabled", s.scale_enabled);
  checked(m, "scale_ppm", s.scale_ppm);
  m.read("misalignment_enabled", s.misalignment_enabled);
  checked(m, "misalignment_urad", s.misalignment_urad);
  checked(m, "nonorthogonality_urad", s.nonorthogonality_urad);
  m.read("mount_enabled", s.mount_enabled);
  for (const auto& [key, value] : {std::pair<const char*, double*>{"mount_pitch_deg", &s.mount_pitch_deg},
                                    {"mount_roll_deg", &s.mount_roll_deg},
                                    {"mount_yaw_deg", &s.mount_yaw_deg}}) {
    checked(m, key, *value);
  }
  checked(m, "lever_arm_m", s.lever_arm_m);

  m.read("drift_enabled", s.drift_enabled);
  checked(m, "drift_mgal_per_day", s.drift_mgal_per_day);
  checked(m, "settling_mgal", s.settling_mgal);
  checked(m, "settling_tau_day", s.settling_tau_day);

  m.read("thermal_enabled", s.thermal_enabled);
  checked(m, "thermal_mgal_per_degC", s.thermal_mgal_per_degC);
  checked(m, "t_ref_degC", s.t_ref_degC);
  checked(m, "housing_time_constant_s", s.housing_time_constant_s);

  m.read("noise_enabled", s.noise_enabled);
  checked(m, "white_mps2_per_rthz", s.white_mps2_per_rthz);
  checked(m, "flicker_mps2_per_rthz_at_1mhz", s.flicker_mps2_per_rthz_at_1mhz);
}

void read_navigation(const MapView& m, scenarios::Navigation& n, double internal_rate_hz) {
  checked(m, "rate_hz", n.rate_hz);
  {
    // The simulator steps at the sensor's internal rate and samples the navigation on that grid.
    const double ratio = internal_rate_hz / n.rate_hz;
    const double k = std::round(ratio);
    m.check("rate_hz", k >= 1.0 && std::abs(ratio - k) <= 1e-9 * k,
            "rate_hz = " + number_text(n.rate_hz) +
                " Hz must divide sensor.internal_rate_hz = " + number_text(internal_rate_hz) +
                " Hz by a whole number (navigation samples lie on the internal time grid)");
  }
  checked(m, "time_offset_s", n.time_offset_s);
  checked(m, "time_jitter_s", n.time_jitter_s);
  // Uniform in ±J: two consecutive stamps move by less than 2J < interval/2, so they stay increasing.
  m.check_pair("time_jitter_s", "rate_hz", n.time_jitter_s < 0.25 / n.rate_hz,
               "time_jitter_s = " + number_text(n.time_jitter_s) + " s must be below a quarter of the nav interval, " +
                   number_text(0.25 / n.rate_hz) + " s at rate_hz = " + number_text(n.rate_hz) +
                   " Hz (so that jittered stamps stay strictly increasing)");
  m.read("errors_enabled", n.errors_enabled);
  checked(m, "position_drift_fraction", n.position_drift_fraction);
  checked(m, "fix_interval_s", n.fix_interval_s);
  checked(m, "fix_sigma_m", n.fix_sigma_m);
  checked(m, "velocity_noise_mps", n.velocity_noise_mps);
  checked(m, "velocity_bias_mps", n.velocity_bias_mps);
  checked(m, "heading_noise_deg", n.heading_noise_deg);
  checked(m, "heading_bias_deg", n.heading_bias_deg);
  checked(m, "pitch_roll_noise_deg", n.pitch_roll_noise_deg);
  checked(m, "pitch_roll_bias_deg", n.pitch_roll_bias_deg);
  checked(m, "depth_noise_m", n.depth_noise_m);
  checked(m, "dropout_probability", n.dropout_probability);
}

void read_ties(const MapView& m, scenarios::Ties& t) {
  checked(m, "sigma_mgal", t.sigma_mgal);
  m.read("errors_enabled", t.errors_enabled);
}

void read_tumble(const MapView& m, scenarios::Tumble& t) {
  m.read("enabled", t.enabled);
  checked(m, "start_s", t.start_s);
  checked(m, "dwell_s", t.dwell_s);
  checked(m, "rotation_rate_deg_per_s", t.rotation_rate_deg_per_s);
  if (m.has("repeats")) m.read("repeats", t.repeats, 1, 100);
  checked(m, "soak_s", t.soak_s);
  m.read("chamber_enabled", t.chamber_enabled);
  checked(m, "chamber_temp_degC", t.chamber_temp_degC);
  checked(m, "chamber_temp_step_degC", t.chamber_temp_step_degC);
}

// ---------------------------------------------------------------------------------------------------------
// Plan

class PlanReader {
 public:
  PlanReader(const Ctx& ctx, double seafloor_depth_m) : ctx_(ctx), seafloor_depth_m_(seafloor_depth_m) {}

  std::vector<Leg> read(const YAML::Node& plan) {
    const std::string path = "plan";
    const std::vector<YAML::Node> items = list_items(ctx_, plan, path);
    if (items.empty()) ctx_.fail(path, plan.Mark(), "the plan is empty: give at least one leg");
    for (std::size_t i = 0; i < items.size(); ++i) {
      const std::string item_path = index_path(path, i);
      const MapView item(ctx_, items[i], item_path, keys_of("plan[]"));
      if (item.size() != 1) {
        ctx_.fail(item_path, items[i].Mark(),
                  "each plan item is a map with exactly one key (static, cruise, lawnmower or return), got " +
                      std::to_string(item.size()) + " keys");
      }
      const std::string kind = item.first_key();
      const YAML::Node body = item.node(kind);
      const std::string body_path = item.path(kind);
      if (kind == "static") {
        // No heading: a static leg keeps the heading the vehicle has (the first leg's heading, 0 here,
        // sets the initial heading).
        read_static(MapView(ctx_, body, body_path, keys_of("plan[].static"),
                            {{"heading_deg", "a static leg keeps the vehicle's current heading; it has no heading_deg"},
                             {"speed_mps", "a static leg does not move; use a cruise leg"}}));
      } else if (kind == "cruise") {
        read_cruise(MapView(ctx_, body, body_path, keys_of("plan[].cruise"),
                            {{"tie", "a tie station must be a static leg (the vehicle cannot tie while moving)"}}));
      } else if (kind == "lawnmower") {
        read_lawnmower(MapView(ctx_, body, body_path, keys_of("plan[].lawnmower"),
                               {{"tie", "a tie station must be a static leg (the vehicle cannot tie while moving)"}}));
      } else {
        read_return(MapView(ctx_, body, body_path, keys_of("plan[].return")));
      }
    }
    return std::move(legs_);
  }

  /// Where leg i of the expanded plan came from: the key to name in an error about it (a static leg's
  /// duration_s, else the plan item) and its line.
  struct Origin {
    std::string path;
    YAML::Mark mark;
  };
  const Origin& origin(std::size_t leg_index) const { return origins_.at(leg_index); }

 private:
  void depth(const MapView& m, double depth_m) const {
    m.check("depth_m", depth_m >= 0.0,
            "depth " + number_text(depth_m) + " m is above the sea surface (depth is positive down)");
    m.check("depth_m", depth_m <= seafloor_depth_m_,
            "depth " + number_text(depth_m) + " m is below the seafloor (anomaly.seafloor_depth_m = " +
                number_text(seafloor_depth_m_) + " m)");
  }
  void speed(const MapView& m, const std::string& key, double speed_mps) const {
    m.check(key, speed_mps > 0.0,
            "must be > 0 on a moving leg, got " + number_text(speed_mps) + " (use a static leg to stop)");
  }
  void claim_line_id(const MapView& m, const std::string& key, int line_id) {
    if (line_id < 0) return;
    const auto it = line_ids_.find(line_id);
    if (it != line_ids_.end()) {
      m.fail(key, "survey line id " + std::to_string(line_id) + " is already used by " + it->second);
    }
    line_ids_.emplace(line_id, m.path());
  }

  void read_static(const MapView& m) {
    Leg leg;
    leg.kind = Leg::Kind::kStatic;
    m.read("label", leg.label);
    m.require("duration_s");
    checked(m, "duration_s", leg.duration_s);
    m.read("depth_m", leg.depth_m);
    depth(m, leg.depth_m);
    in_schema_range(m, "depth_m", leg.depth_m);
    m.read("tie", leg.tie);
    legs_.push_back(leg);
    origins_.push_back({m.path("duration_s"), m.mark("duration_s")});
  }

  void read_cruise(const MapView& m) {
    Leg leg;
    leg.kind = Leg::Kind::kCruise;
    m.read("label", leg.label);
    m.require("heading_deg");
    checked(m, "heading_deg", leg.heading_deg);
    m.require("speed_mps");
    m.read("speed_mps", leg.speed_mps);
    speed(m, "speed_mps", leg.speed_mps);
    in_schema_range(m, "speed_mps", leg.speed_mps);
    m.read("depth_m", leg.depth_m);
    depth(m, leg.depth_m);
    in_schema_range(m, "depth_m", leg.depth_m);
    const bool has_length = checked(m, "length_m", leg.length_m);
    const bool has_duration = checked(m, "duration_s", leg.duration_s);
    if (has_length && has_duration) m.fail("duration_s", "give length_m or duration_s, not both");
    if (!has_length && !has_duration) {
      ctx_.fail(m.path(), m.mark(), "a cruise leg needs length_m or duration_s");
    }
    m.read("line_id", leg.line_id, -1, std::numeric_limits<int>::max());
    claim_line_id(m, "line_id", leg.line_id);
    legs_.push_back(leg);
    origins_.push_back({m.path(), m.mark()});
  }

  void read_lawnmower(const MapView& m) {
    scenarios::Lawnmower p;
    for (const char* key : {"lines", "line_length_m", "line_spacing_m", "first_heading_deg", "speed_mps", "depth_m",
                            "turn"}) {
      m.require(key);
    }
    m.read("lines", p.lines, 1, 100000);
    checked(m, "line_length_m", p.line_length_m);
    checked(m, "line_spacing_m", p.line_spacing_m);
    checked(m, "first_heading_deg", p.first_heading_deg);
    m.read("speed_mps", p.speed_mps);
    speed(m, "speed_mps", p.speed_mps);
    in_schema_range(m, "speed_mps", p.speed_mps);
    m.read("depth_m", p.depth_m);
    depth(m, p.depth_m);
    in_schema_range(m, "depth_m", p.depth_m);
    std::string turn;
    m.read("turn", turn);
    if (turn == "left") {
      p.turn = scenarios::Lawnmower::Turn::kLeft;
    } else if (turn == "right") {
      p.turn = scenarios::Lawnmower::Turn::kRight;
    } else {
      m.fail("turn", "expected left or right, got \"" + turn + "\"");
    }
    m.read("first_line_id", p.first_line_id, 0, std::numeric_limits<int>::max() - p.lines);
    std::vector<Leg> legs;
    try {
      legs = scenarios::expand_lawnmower(p);
    } catch (const std::invalid_argument& e) {  // not reached: every field was checked above
      ctx_.fail(m.path(), m.mark(), e.what());
    }
    for (const Leg& leg : legs) claim_line_id(m, "first_line_id", leg.line_id);
    legs_.insert(legs_.end(), legs.begin(), legs.end());
    origins_.insert(origins_.end(), legs.size(), Origin{m.path(), m.mark()});
  }

  void read_return(const MapView& m) {
    m.require("speed_mps");
    m.require("depth_m");
    double speed_mps = 0.0, depth_m = 0.0;
    m.read("speed_mps", speed_mps);
    speed(m, "speed_mps", speed_mps);
    in_schema_range(m, "speed_mps", speed_mps);
    m.read("depth_m", depth_m);
    depth(m, depth_m);
    in_schema_range(m, "depth_m", depth_m);
    try {
      legs_.push_back(scenarios::return_leg(legs_, speed_mps, depth_m));
    } catch (const std::invalid_argument& e) {
      ctx_.fail(m.path(), m.mark(), e.what());
    }
    origins_.push_back({m.path(), m.mark()});
  }

  const Ctx& ctx_;
  double seafloor_depth_m_;
  std::vector<Leg> legs_;
  std::map<int, std::string> line_ids_;  ///< survey line id → path of the item that uses it
  std::vector<Origin> origins_;          ///< per leg of legs_
};

void read_expectations(const Ctx& ctx, const YAML::Node& n, std::vector<scenarios::Expectation>& out) {
  const std::vector<YAML::Node> items = list_items(ctx, n, "expect");
  out.clear();
  const std::vector<std::string>& metrics = expectation_metrics();
  for (std::size_t i = 0; i < items.size(); ++i) {
    const MapView m(ctx, items[i], index_path("expect", i), keys_of("expect[]"));
    m.require("metric");
    if (!m.has("min") && !m.has("max")) {
      ctx.fail(m.path(), m.mark(), "an expectation needs a bound: max, min or both");
    }
    scenarios::Expectation e;
    m.read("metric", e.metric);
    if (std::find(metrics.begin(), metrics.end(), e.metric) == metrics.end()) {
      m.fail("metric", "unknown metric \"" + e.metric + "\"" + suggestion(e.metric, metrics, "metrics"));
    }
    for (const scenarios::Expectation& prev : out) {
      m.check("metric", prev.metric != e.metric, "metric \"" + e.metric + "\" is given twice");
    }
    checked(m, "max", e.max);
    if (m.read("min", e.min)) {
      m.check("min", e.min > 0.0,
              "must be > 0, got " + number_text(e.min) + " (every metric is >= 0: min 0 bounds nothing)");
      in_schema_range(m, "min", e.min);
      if (m.has("max")) {
        m.check_pair("min", "max", e.min < e.max,
                     "min = " + number_text(e.min) + " is not below max = " + number_text(e.max));
      }
    }
    out.push_back(e);
  }
}

// ---------------------------------------------------------------------------------------------------------
// Writer

void write_oscillation(std::ostream& out, const char* key, const char* amplitude_key, const scenarios::Oscillation& o) {
  out << "  " << key << ": {enabled: " << (o.enabled ? "true" : "false") << ", " << amplitude_key << ": "
      << number_text(o.amplitude) << ", f_min_hz: " << number_text(o.f_min_hz)
      << ", f_max_hz: " << number_text(o.f_max_hz) << "}\n";
}

}  // namespace

// -------------------------------------------------------------------------------------------------------------

namespace {

/// Reads the whole document; the `process:` section only when `with_process` (else it is accepted unread).
ScenarioFile parse_document(const std::string& yaml_text, const std::string& name,
                            const std::vector<std::string>& overrides, bool with_process) {
  YAML::Node root = load_document(yaml_text, name);
  if (!root.IsDefined() || root.IsNull()) throw ScenarioError(name, 0, "", "", "the scenario file is empty");
  if (!root.IsMap()) {
    throw ScenarioError(name, root.Mark().line + 1, "", "", "a scenario file is a map of sections, got " + describe(root));
  }
  std::vector<Override> applied;
  for (const std::string& text : overrides) applied.push_back(apply_override(root, text, name));
  const Ctx ctx(name, applied);

  std::vector<std::string> top_keys = keys_of("");
  top_keys.push_back("process");  // the processing configuration's keys (process_config.cpp's schema)
  const MapView top(ctx, root, "", top_keys);
  ScenarioFile file;
  file.path = name;
  Scenario& s = file.scenario;
  top.require("name");
  top.read("name", s.name);
  top.check("name", !s.name.empty(), "must not be empty");
  top.read("description", s.description);
  if (top.has("seed")) s.seed = read_unsigned(ctx, top.node("seed"), "seed");
  const auto section = [&](const std::string& key, const std::map<std::string, std::string>& hints = {}) {
    return MapView(ctx, top.node(key), key, keys_of(key), hints);
  };
  read_trajectory(section("trajectory", {{"legs", "the legs are given by the top-level plan: list"}}), s.trajectory);
  read_motion(section("motion"), s.motion);
  read_shaking(section("shaking"), s.shaking);
  read_anomaly(section("anomaly"), s.anomaly);
  read_environment(section("environment"), s.environment);
  read_sensor(section("sensor"), s.sensor);
  read_navigation(section("navigation"), s.navigation, s.sensor.internal_rate_hz);
  read_ties(section("ties"), s.ties);
  read_tumble(section("tumble"), s.tumble);
  {
    const MapView m = section("since_bench");
    checked(m, "b1_sigma_mgal_per_day", s.since_bench.b1_sigma_mgal_per_day);
    checked(m, "settling_sigma_mgal", s.since_bench.settling_sigma_mgal);
  }
  PlanReader plan(ctx, s.anomaly.seafloor_depth_m);
  top.require("plan");
  s.trajectory.legs = plan.read(top.node("plan"));
  // What only the timeline shows (tie legs the transitions use up), with the trajectory's rates.
  try {
    scenarios::check_timeline(s.trajectory);
  } catch (const scenarios::LegError& e) {
    const std::size_t i = e.leg_index();
    const Leg& leg = s.trajectory.legs[i];
    const PlanReader::Origin& o = plan.origin(i);
    ctx.fail(o.path, o.mark,
             (leg.kind == Leg::Kind::kStatic ? "static leg \"" : "leg \"") + leg.label + "\" (leg " +
                 std::to_string(i) + " of the expanded plan): " + e.reason());
  }
  read_expectations(ctx, top.node("expect"), s.expect);
  if (!with_process) return file;

  const std::filesystem::path own(name);
  file.process = read_process_config(ctx, top.node("process"), "process", {own.parent_path().string(), name});
  const auto fit = file.process.calibration.fit;
  if (file.process.was_set("calibration.fit") &&
      (fit == CalibrationPlan::Fit::kTies || fit == CalibrationPlan::Fit::kTiesStatic)) {
    const bool has_tie = std::any_of(s.trajectory.legs.begin(), s.trajectory.legs.end(),
                                     [](const Leg& leg) { return leg.tie; });
    if (!has_tie) {
      const YAML::Node& const_root = root;  // const: look up without inserting
      ctx.fail("process.calibration.fit", const_root["process"]["calibration"]["fit"].Mark(),
               std::string("fit: ") + (fit == CalibrationPlan::Fit::kTies ? "ties" : "ties+static") +
                   " needs tie windows, but the plan has no tie leg (a static leg with tie: true)");
    }
  }
  return file;
}

}  // namespace

Scenario parse_scenario(const std::string& yaml_text, const std::string& name,
                        const std::vector<std::string>& overrides) {
  return parse_document(yaml_text, name, overrides, false).scenario;
}

Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides) {
  return parse_document(read_file_text(path, "scenario file"), path, overrides, false).scenario;
}

ScenarioFile parse_scenario_file(const std::string& yaml_text, const std::string& name,
                                 const std::vector<std::string>& overrides) {
  return parse_document(yaml_text, name, overrides, true);
}

ScenarioFile load_scenario_file(const std::string& path, const std::vector<std::string>& overrides) {
  return parse_document(read_file_text(path, "scenario file"), path, overrides, true);
}

void write_resolved_scenario(const Scenario& s, std::ostream& out) {
  out << "# Resolved scenario (auvgrav): every default filled in, the plan expanded into static and cruise legs.\n"
         "# Units are in the key names (conventions.hpp); reading this file back gives the same scenario.\n";
  out << "name: " << quoted(s.name) << "\n";
  out << "description: " << quoted(s.description) << "\n";
  out << "seed: " << int_text(s.seed) << "\n";

  const scenarios::Trajectory& t = s.trajectory;
  out << "trajectory:\n";
  write_num(out, "  ", "origin_lat_deg", t.origin_lat_deg);
  write_num(out, "  ", "origin_lon_deg", t.origin_lon_deg);
  out << "  start_time_utc: " << quoted(t.start_time_utc) << "\n";
  write_num(out, "  ", "turn_radius_m", t.turn_radius_m);
  write_num(out, "  ", "max_accel_mps2", t.max_accel_mps2);
  write_num(out, "  ", "max_vertical_speed_mps", t.max_vertical_speed_mps);

  out << "motion:\n";
  write_oscillation(out, "heave", "amplitude_m", s.motion.heave);
  write_oscillation(out, "pitch", "amplitude_deg", s.motion.pitch);
  write_oscillation(out, "roll", "amplitude_deg", s.motion.roll);
  write_oscillation(out, "heading_wander", "amplitude_deg", s.motion.heading_wander);
  write_num(out, "  ", "tilt_pitch_deg_per_day", s.motion.tilt_pitch_deg_per_day);
  write_num(out, "  ", "tilt_roll_deg_per_day", s.motion.tilt_roll_deg_per_day);

  const scenarios::Shaking& sh = s.shaking;
  out << "shaking:\n";
  write_bool(out, "  ", "enabled", sh.enabled);
  write_num(out, "  ", "start_s", sh.start_s);
  write_num(out, "  ", "duration_s", sh.duration_s);
  write_num(out, "  ", "peak_accel_mps2", sh.peak_accel_mps2);
  write_num(out, "  ", "vertical_ratio", sh.vertical_ratio);
  write_num(out, "  ", "f_min_hz", sh.f_min_hz);
  write_num(out, "  ", "f_max_hz", sh.f_max_hz);

  const scenarios::AnomalyField& a = s.anomaly;
  out << "anomaly:\n";
  write_num(out, "  ", "seafloor_depth_m", a.seafloor_depth_m);
  write_num(out, "  ", "gradient_east_mgal_per_km", a.gradient_east_mgal_per_km);
  write_num(out, "  ", "gradient_north_mgal_per_km", a.gradient_north_mgal_per_km);
  out << "  prisms:" << (a.prisms.empty() ? " []" : "") << "\n";
  for (const scenarios::Prism& p : a.prisms) {
    out << "    - {west_m: " << number_text(p.west_m) << ", east_m: " << number_text(p.east_m)
        << ", south_m: " << number_text(p.south_m) << ", north_m: " << number_text(p.north_m)
        << ", top_below_seafloor_m: " << number_text(p.top_below_seafloor_m)
        << ", thickness_m: " << number_text(p.thickness_m)
        << ", density_contrast_kgm3: " << number_text(p.density_contrast_kgm3) << "}\n";
  }
  out << "  point_masses:" << (a.point_masses.empty() ? " []" : "") << "\n";
  for (const scenarios::PointMass& p : a.point_masses) {
    out << "    - {east_m: " << number_text(p.east_m) << ", north_m: " << number_text(p.north_m)
        << ", depth_below_seafloor_m: " << number_text(p.depth_below_seafloor_m)
        << ", mass_kg: " << number_text(p.mass_kg) << "}\n";
  }

  const scenarios::Environment& env = s.environment;
  out << "environment:\n";
  write_num(out, "  ", "water_density_kgm3", env.water_density_kgm3);
  write_num(out, "  ", "geoid_height_m", env.geoid_height_m);
  write_bool(out, "  ", "tide_enabled", env.tide_enabled);
  write_num(out, "  ", "surface_temp_degC", env.surface_temp_degC);
  write_num(out, "  ", "temp_gradient_degC_per_m", env.temp_gradient_degC_per_m);
  write_num(out, "  ", "deep_temp_degC", env.deep_temp_degC);
  write_num(out, "  ", "daily_temp_amplitude_degC", env.daily_temp_amplitude_degC);

  const scenarios::Sensor& se = s.sensor;
  out << "sensor:\n";
  write_num(out, "  ", "log_rate_hz", se.log_rate_hz);
  write_num(out, "  ", "internal_rate_hz", se.internal_rate_hz);
  write_num(out, "  ", "iir_corner_hz", se.iir_corner_hz);
  write_bool(out, "  ", "iir_enabled", se.iir_enabled);
  write_num(out, "  ", "full_scale_g", se.full_scale_g);
  write_bool(out, "  ", "clipping_enabled", se.clipping_enabled);
  write_num(out, "  ", "quantum_mps2", se.quantum_mps2);
  write_bool(out, "  ", "bias_enabled", se.bias_enabled);
  write_vec3(out, "  ", "bias_mgal", se.bias_mgal);
  write_bool(out, "  ", "scale_enabled", se.scale_enabled);
  write_vec3(out, "  ", "scale_ppm", se.scale_ppm);
  write_bool(out, "  ", "misalignment_enabled", se.misalignment_enabled);
  write_vec3(out, "  ", "misalignment_urad", se.misalignment_urad);
  write_vec3(out, "  ", "nonorthogonality_urad", se.nonorthogonality_urad);
  write_bool(out, "  ", "mount_enabled", se.mount_enabled);
  write_num(out, "  ", "mount_pitch_deg", se.mount_pitch_deg);
  write_num(out, "  ", "mount_roll_deg", se.mount_roll_deg);
  write_num(out, "  ", "mount_yaw_deg", se.mount_yaw_deg);
  write_vec3(out, "  ", "lever_arm_m", se.lever_arm_m);
  write_bool(out, "  ", "drift_enabled", se.drift_enabled);
  write_vec3(out, "  ", "drift_mgal_per_day", se.drift_mgal_per_day);
  write_vec3(out, "  ", "settling_mgal", se.settling_mgal);
  write_num(out, "  ", "settling_tau_day", se.settling_tau_day);
  write_bool(out, "  ", "thermal_enabled", se.thermal_enabled);
  write_vec3(out, "  ", "thermal_mgal_per_degC", se.thermal_mgal_per_degC);
  write_num(out, "  ", "t_ref_degC", se.t_ref_degC);
  write_num(out, "  ", "housing_time_constant_s", se.housing_time_constant_s);
  write_bool(out, "  ", "noise_enabled", se.noise_enabled);
  write_num(out, "  ", "white_mps2_per_rthz", se.white_mps2_per_rthz);
  write_num(out, "  ", "flicker_mps2_per_rthz_at_1mhz", se.flicker_mps2_per_rthz_at_1mhz);

  const scenarios::Navigation& n = s.navigation;
  out << "navigation:\n";
  write_num(out, "  ", "rate_hz", n.rate_hz);
  write_num(out, "  ", "time_offset_s", n.time_offset_s);
  write_num(out, "  ", "time_jitter_s", n.time_jitter_s);
  write_bool(out, "  ", "errors_enabled", n.errors_enabled);
  write_num(out, "  ", "position_drift_fraction", n.position_drift_fraction);
  write_num(out, "  ", "fix_interval_s", n.fix_interval_s);
  write_num(out, "  ", "fix_sigma_m", n.fix_sigma_m);
  write_num(out, "  ", "velocity_noise_mps", n.velocity_noise_mps);
  write_num(out, "  ", "velocity_bias_mps", n.velocity_bias_mps);
  write_num(out, "  ", "heading_noise_deg", n.heading_noise_deg);
  write_num(out, "  ", "heading_bias_deg", n.heading_bias_deg);
  write_num(out, "  ", "pitch_roll_noise_deg", n.pitch_roll_noise_deg);
  write_num(out, "  ", "pitch_roll_bias_deg", n.pitch_roll_bias_deg);
  write_num(out, "  ", "depth_noise_m", n.depth_noise_m);
  write_num(out, "  ", "dropout_probability", n.dropout_probability);

  out << "ties:\n";
  write_num(out, "  ", "sigma_mgal", s.ties.sigma_mgal);
  write_bool(out, "  ", "errors_enabled", s.ties.errors_enabled);

  const scenarios::Tumble& tb = s.tumble;
  out << "tumble:\n";
  write_bool(out, "  ", "enabled", tb.enabled);
  write_num(out, "  ", "start_s", tb.start_s);
  write_num(out, "  ", "dwell_s", tb.dwell_s);
  write_num(out, "  ", "rotation_rate_deg_per_s", tb.rotation_rate_deg_per_s);
  out << "  repeats: " << tb.repeats << "\n";
  write_num(out, "  ", "soak_s", tb.soak_s);
  write_bool(out, "  ", "chamber_enabled", tb.chamber_enabled);
  write_num(out, "  ", "chamber_temp_degC", tb.chamber_temp_degC);
  write_num(out, "  ", "chamber_temp_step_degC", tb.chamber_temp_step_degC);

  out << "since_bench:\n";
  write_num(out, "  ", "b1_sigma_mgal_per_day", s.since_bench.b1_sigma_mgal_per_day);
  write_num(out, "  ", "settling_sigma_mgal", s.since_bench.settling_sigma_mgal);

  out << "plan:\n";
  for (const Leg& leg : t.legs) {
    if (leg.kind == Leg::Kind::kStatic) {
      out << "  - static: {label: " << quoted(leg.label) << ", duration_s: " << number_text(leg.duration_s) << ", depth_m: " << number_text(leg.depth_m)
          << ", tie: " << (leg.tie ? "true" : "false") << "}\n";
    } else {
      out << "  - cruise: {label: " << quoted(leg.label) << ", heading_deg: " << number_text(leg.heading_deg)
          << ", speed_mps: " << number_text(leg.speed_mps) << ", depth_m: " << number_text(leg.depth_m) << ", "
          << (leg.length_m > 0.0 ? "length_m: " + number_text(leg.length_m)
                                 : "duration_s: " + number_text(leg.duration_s))
          << ", line_id: " << leg.line_id << "}\n";
    }
  }
  out << "expect:" << (s.expect.empty() ? " []" : "") << "\n";
  for (const scenarios::Expectation& e : s.expect) {
    out << "  - {metric: " << quoted(e.metric);
    if (std::isfinite(e.min)) out << ", min: " << number_text(e.min);
    if (std::isfinite(e.max)) out << ", max: " << number_text(e.max);
    out << "}\n";
  }
}

void write_resolved_scenario(const ScenarioFile& file, std::ostream& out) {
  write_resolved_scenario(file.scenario, out);
  out << "# How `auvgrav scenario run` processes it (io/process_config.hpp), every value filled in.\n";
  out << "process:\n";
  // The default fit (ties) of a plan without a tie leg stays unset: written, it is refused on reading
  // (parse_scenario_file), and `scenario run` only needs it when it makes a track.
  const bool has_tie = std::any_of(file.scenario.trajectory.legs.begin(), file.scenario.trajectory.legs.end(),
                                   [](const Leg& leg) { return leg.tie; });
  std::vector<std::pair<std::string, std::string>> omit;
  if (!has_tie)
    omit.emplace_back("calibration.fit", "the plan has no tie leg, so its default (ties) would not load back");
  // Unset, `scenario run` takes it from the navigation section (fill_installation); written, it would not.
  omit.emplace_back("noise.attitude_bias_deg",
                    "taken from navigation.pitch_roll_bias_deg (0 when navigation.errors_enabled is false)");
  write_process_keys(file.process, out, 2, installation_keys(), omit);
}

}  // namespace auvgrav::io

// ---------------------------------------------------------------------------------------------------------
// The schema of the scenario file (config_schema.hpp): every key once, with its physical range. The readers
// above take each number's range from here (checked()); the defaults of the sections are the structs'
// initialisers (scenarios/scenario.hpp), taken from a resolved default scenario; a list item's fields carry
// theirs here.

namespace auvgrav::io::schema {

namespace {

Key num(const char* path, const char* unit, Range r, const char* doc, const char* dflt = "") {
  return {path, Type::kNumber, unit, r, {}, dflt, doc};
}
Key vec(const char* path, const char* unit, Range r, const char* doc) { return {path, Type::kVec3, unit, r, {}, "", doc}; }
Key flag(const char* path, const char* doc, const char* dflt = "") { return {path, Type::kBool, "", {}, {}, dflt, doc}; }
Key text(const char* path, const char* doc, const char* dflt = "") { return {path, Type::kText, "", {}, {}, dflt, doc}; }
Key integer(const char* path, Range r, const char* doc, const char* dflt = "") {
  return {path, Type::kInteger, "", r, {}, dflt, doc};
}

constexpr double kMaxLegS = 1e8;     // 3.2 years (times are int64 ns); seafloor_tilt rests 653 days
constexpr double kMaxLengthM = 1e7;  // 10 000 km
constexpr double kMaxSpeedMps = 20;  // AUVs make 1-3 m/s; 20 is a fast surface vessel
constexpr double kMaxDepthM = 11000; // the Challenger Deep
constexpr double kMaxHorizM = 1e7;   // prism / mass coordinates from the origin
constexpr const char* kReq = "(required)";

std::vector<Key> table() {
  const Range deg180 = closed(-180, 180);
  const Range temp = closed(-5, 50);  // sea water and a lab bench: outside is a kelvin or Fahrenheit slip
  const Range band = above(0, 1000);
  std::vector<Key> k = {
      text("name", "scenario name (not empty)", kReq),
      text("description", "one line"),
      {"seed", Type::kUnsigned, "", {}, {}, "", "random seed of every noise and error"},
      num("trajectory.origin_lat_deg", "deg", open(-90, 90), "start (dock) latitude; the poles are refused (local ENU)"),
      num("trajectory.origin_lon_deg", "deg", deg180, "start (dock) longitude"),
      {"trajectory.start_time_utc", Type::kTime, "", {}, {}, "", "mission start, YYYY-MM-DDThh:mm:ssZ"},
      num("trajectory.turn_radius_m", "m", above(0, 1e5), "mean radius of heading changes"),
      num("trajectory.max_accel_mps2", "m/s2", above(0, 10), "horizontal speed changes"),
      num("trajectory.max_vertical_speed_mps", "m/s", above(0, 10), "descent / ascent rate"),
  };
  for (const char* osc : {"heave", "pitch", "roll", "heading_wander"}) {
    const std::string p = std::string("motion.") + osc + ".";
    const bool heave = std::string(osc) == "heave";
    k.push_back(flag((p + "enabled").c_str(), "oscillation on"));
    k.push_back(heave ? num((p + "amplitude_m").c_str(), "m", closed(0, 100), "peak heave")
                      : num((p + "amplitude_deg").c_str(), "deg", closed(0, 90), "peak angle"));
    k.push_back(num((p + "f_min_hz").c_str(), "Hz", band, "lowest frequency (<= f_max_hz)"));
    k.push_back(num((p + "f_max_hz").c_str(), "Hz", band, "highest frequency"));
  }
  const std::vector<Key> rest = {
      num("motion.tilt_pitch_deg_per_day", "deg/day", closed(-100, 100), "slow pitch creep (seafloor sensors)"),
      num("motion.tilt_roll_deg_per_day", "deg/day", closed(-100, 100), "slow roll creep"),
      flag("shaking.enabled", "an episode of strong shaking"),
      num("shaking.start_s", "s", closed(0, kMaxLegS), "from the mission start"),
      num("shaking.duration_s", "s", above(0, kMaxLegS), "how long"),
      num("shaking.peak_accel_mps2", "m/s2", closed(0, 100), "peak acceleration"),
      num("shaking.vertical_ratio", "", closed(0, 10), "vertical / horizontal amplitude"),
      num("shaking.f_min_hz", "Hz", band, "lowest frequency (<= f_max_hz)"),
      num("shaking.f_max_hz", "Hz", band, "highest frequency"),
      num("anomaly.seafloor_depth_m", "m", above(0, kMaxDepthM), "flat seafloor below the sea surface"),
      num("anomaly.gradient_east_mgal_per_km", "mGal/km", closed(-1000, 1000), "regional gradient, east"),
      num("anomaly.gradient_north_mgal_per_km", "mGal/km", closed(-1000, 1000), "regional gradient, north"),
      num("anomaly.prisms[].west_m", "m", closed(-kMaxHorizM, kMaxHorizM), "west edge, east of the origin (< east_m)", kReq),
      num("anomaly.prisms[].east_m", "m", closed(-kMaxHorizM, kMaxHorizM), "east edge", kReq),
      num("anomaly.prisms[].south_m", "m", closed(-kMaxHorizM, kMaxHorizM), "south edge (< north_m)", kReq),
      num("anomaly.prisms[].north_m", "m", closed(-kMaxHorizM, kMaxHorizM), "north edge", kReq),
      num("anomaly.prisms[].top_below_seafloor_m", "m", closed(0, 1e5), "top of the prism below the seafloor", kReq),
      num("anomaly.prisms[].thickness_m", "m", above(0, 1e5), "vertical extent", kReq),
      num("anomaly.prisms[].density_contrast_kgm3", "kg/m3", closed(-5000, 5000), "density contrast", kReq),
      num("anomaly.point_masses[].east_m", "m", closed(-kMaxHorizM, kMaxHorizM), "east of the origin", kReq),
      num("anomaly.point_masses[].north_m", "m", closed(-kMaxHorizM, kMaxHorizM), "north of the origin", kReq),
      num("anomaly.point_masses[].depth_below_seafloor_m", "m", above(0, 1e5), "depth below the seafloor", kReq),
      num("anomaly.point_masses[].mass_kg", "kg", closed(-1e16, 1e16), "mass (anomaly; may be negative)", kReq),
      num("environment.water_density_kgm3", "kg/m3", closed(900, 1100), "free-water gradient (models::WaterColumn)"),
      num("environment.geoid_height_m", "m", closed(-200, 200), "sea surface above the ellipsoid"),
      flag("environment.tide_enabled", "solid-earth tide (Longman 1959) in the truth"),
      num("environment.surface_temp_degC", "degC", temp, "water temperature at the surface"),
      num("environment.temp_gradient_degC_per_m", "degC/m", closed(-1, 1), "temperature change with depth"),
      num("environment.deep_temp_degC", "degC", temp, "deep water temperature"),
      num("environment.daily_temp_amplitude_degC", "degC", closed(0, 20), "daily temperature cycle"),
      num("sensor.log_rate_hz", "Hz", above(0, 1000), "output (logging) rate"),
      num("sensor.internal_rate_hz", "Hz", above(0, 1e4), "the electronics' rate: an integer multiple of log_rate_hz"),
      num("sensor.iir_corner_hz", "Hz", above(0, 100), "the IIR corner (below internal_rate_hz / 2)"),
      flag("sensor.iir_enabled", "model the IIR"),
      num("sensor.full_scale_g", "g", above(0, 10), "clipping at ± this"),
      flag("sensor.clipping_enabled", "clip beyond full scale"),
      num("sensor.quantum_mps2", "m/s2", closed(0, 1e-2), "output resolution; 0 disables"),
      flag("sensor.bias_enabled", "per-axis bias on"),
      vec("sensor.bias_mgal", "mGal", closed(-1e6, 1e6), "per-axis bias"),
      flag("sensor.scale_enabled", "scale factor errors on"),
      vec("sensor.scale_ppm", "ppm", closed(-1e5, 1e5), "per-axis scale factor error"),
      flag("sensor.misalignment_enabled", "axis misalignment on"),
      vec("sensor.misalignment_urad", "urad", closed(-1e5, 1e5), "residual after the factory alignment"),
      vec("sensor.nonorthogonality_urad", "urad", closed(-1e5, 1e5),
          "half the deviation from 90 deg of the Y-Z, X-Z, X-Y axis angles (with misalignment_enabled)"),
      flag("sensor.mount_enabled", "installation angles on"),
      num("sensor.mount_pitch_deg", "deg", deg180, "installation: sensor → body pitch"),
      num("sensor.mount_roll_deg", "deg", deg180, "installation: sensor → body roll"),
      num("sensor.mount_yaw_deg", "deg", deg180, "installation: sensor → body yaw"),
      vec("sensor.lever_arm_m", "m", closed(-100, 100), "nav reference → sensor, body RFU"),
      flag("sensor.drift_enabled", "drift and settling on"),
      vec("sensor.drift_mgal_per_day", "mGal/day", closed(-1e4, 1e4), "per-axis linear drift"),
      vec("sensor.settling_mgal", "mGal", closed(-1e4, 1e4), "a in a·(1 − e^(−t/τ))"),
      num("sensor.settling_tau_day", "day", above(0, 1000), "τ of the settling"),
      flag("sensor.thermal_enabled", "temperature sensitivity on"),
      vec("sensor.thermal_mgal_per_degC", "mGal/degC", closed(-1e4, 1e4), "per-axis temperature sensitivity"),
      num("sensor.t_ref_degC", "degC", temp, "temperature of zero thermal error"),
      num("sensor.housing_time_constant_s", "s", closed(0, 1e6), "the sensor follows the water with this lag"),
      flag("sensor.noise_enabled", "sensor noise on"),
      num("sensor.white_mps2_per_rthz", "m/s2/√Hz", closed(0, 1e-2), "one-sided white noise density"),
      num("sensor.flicker_mps2_per_rthz_at_1mhz", "m/s2/√Hz", closed(0, 1e-2), "1/f noise density at 1 mHz; 0 disables"),
      num("navigation.rate_hz", "Hz", above(0, 1000), "divides sensor.internal_rate_hz by a whole number"),
      num("navigation.time_offset_s", "s", closed(-1e9, 1e9), "nav clock − triax clock"),
      num("navigation.time_jitter_s", "s", closed(0, 1), "uniform stamp jitter ± this (< a quarter of the interval)"),
      flag("navigation.errors_enabled", "navigation errors on"),
      num("navigation.position_drift_fraction", "", closed(0, 1), "random walk, fraction of the distance travelled"),
      num("navigation.fix_interval_s", "s", closed(0, kMaxLegS), "USBL-like fixes reset the position error; 0 = none"),
      num("navigation.fix_sigma_m", "m", closed(0, 1e4), "1σ of a fix"),
      num("navigation.velocity_noise_mps", "m/s", closed(0, 10), "DVL white noise (1σ)"),
      num("navigation.velocity_bias_mps", "m/s", closed(-10, 10), "DVL bias"),
      num("navigation.heading_noise_deg", "deg", closed(0, 180), "1σ heading noise"),
      num("navigation.heading_bias_deg", "deg", deg180, "heading bias"),
      num("navigation.pitch_roll_noise_deg", "deg", closed(0, 90), "1σ pitch / roll noise"),
      num("navigation.pitch_roll_bias_deg", "deg", closed(-90, 90), "pitch / roll bias"),
      num("navigation.depth_noise_m", "m", closed(0, 100), "1σ pressure-depth noise"),
      num("navigation.dropout_probability", "", below(0, 1), "per-sample probability that a nav sample is missing"),
      num("ties.sigma_mgal", "mGal", closed(0, 1000), "uncertainty of the tie station values"),
      flag("ties.errors_enabled", "add a random error of sigma_mgal to each tie value"),
      flag("tumble.enabled", "a multi-position calibration on a rotation table (scenarios/scenario.hpp Tumble)"),
      num("tumble.start_s", "s", closed(0, kMaxLegS), "first soak starts, from the mission start"),
      num("tumble.dwell_s", "s", above(0, 1e6), "time at rest in each position"),
      num("tumble.rotation_rate_deg_per_s", "deg/s", above(0, 1000), "peak rotation rate between positions"),
      integer("tumble.repeats", closed(1, 100), "the design is run this many times"),
      num("tumble.soak_s", "s", closed(0, 1e7), "before each repeat, at its chamber temperature"),
      flag("tumble.chamber_enabled", "a thermal chamber sets the temperature (else the water's)"),
      num("tumble.chamber_temp_degC", "degC", closed(-5, 50), "chamber temperature of the first repeat"),
      num("tumble.chamber_temp_step_degC", "degC", closed(-50, 50), "added for each further repeat"),
      num("since_bench.b1_sigma_mgal_per_day", "mGal/day", closed(0, 1000),
          "per seed, Z drift rate += this · N(0,1): the change since the bench (not given to the prior scenario)"),
      num("since_bench.settling_sigma_mgal", "mGal", closed(0, 1000),
          "per seed, Z settling amplitude += this · N(0,1) (not given to the prior scenario)"),
      text("plan[].static.label", "name in summaries", "\"\""),
      num("plan[].static.duration_s", "s", above(0, kMaxLegS), "time at rest", kReq),
      num("plan[].static.depth_m", "m", closed(0, kMaxDepthM), "depth (<= anomaly.seafloor_depth_m)", "0"),
      flag("plan[].static.tie", "a gravity tie station (ties.csv)", "false"),
      text("plan[].cruise.label", "name in summaries", "\"\""),
      num("plan[].cruise.heading_deg", "deg", below(0, 360), "course, clockwise from true north", kReq),
      num("plan[].cruise.speed_mps", "m/s", above(0, kMaxSpeedMps), "horizontal speed", kReq),
      num("plan[].cruise.depth_m", "m", closed(0, kMaxDepthM), "depth (<= anomaly.seafloor_depth_m)", "0"),
      num("plan[].cruise.length_m", "m", above(0, kMaxLengthM), "horizontal length (this or duration_s)"),
      num("plan[].cruise.duration_s", "s", above(0, kMaxLegS), "duration (this or length_m)"),
      integer("plan[].cruise.line_id", closed(-1, 2147483647), "survey line id (unique; -1 = none)", "-1"),
      integer("plan[].lawnmower.lines", closed(1, 100000), "number of survey lines", kReq),
      num("plan[].lawnmower.line_length_m", "m", above(0, kMaxLengthM), "length of each line", kReq),
      num("plan[].lawnmower.line_spacing_m", "m", above(0, 1e6), "distance between lines", kReq),
      num("plan[].lawnmower.first_heading_deg", "deg", below(0, 360), "heading of the first line", kReq),
      num("plan[].lawnmower.speed_mps", "m/s", above(0, kMaxSpeedMps), "speed on the lines and turns", kReq),
      num("plan[].lawnmower.depth_m", "m", closed(0, kMaxDepthM), "depth", kReq),
      {"plan[].lawnmower.turn", Type::kChoice, "", {}, {"left", "right"}, kReq, "side of the first turn"},
      integer("plan[].lawnmower.first_line_id", closed(0, 2147483647), "id of the first line (then +1 each)", "0"),
      num("plan[].return.speed_mps", "m/s", above(0, kMaxSpeedMps), "speed back to the origin", kReq),
      num("plan[].return.depth_m", "m", closed(0, kMaxDepthM), "depth", kReq),
      {"expect[].metric", Type::kChoice, "", {}, expectation_metrics(), kReq, "what `scenario run` evaluates"},
      num("expect[].min", "", above(0, 1e12), "passes when min <= value (metric's unit)"),
      num("expect[].max", "", above(0, 1e12), "passes when value <= max (metric's unit)"),
  };
  k.insert(k.end(), rest.begin(), rest.end());
  return k;
}

}  // namespace

const std::vector<Key>& scenario_keys() {
  static const std::vector<Key> kKeys = [] {
    std::vector<Key> keys = table();
    // The defaults of the sections: a resolved default scenario (every value written by the writer).
    scenarios::Scenario s;
    std::ostringstream text;
    write_resolved_scenario(s, text);
    const YAML::Node root = YAML::Load(text.str());
    for (Key& k : keys) {
      if (!k.default_text.empty() || k.path.find('[') != std::string::npos) continue;
      YAML::Node n = YAML::Clone(root);
      std::size_t i = 0;
      while (true) {
        const std::size_t dot = k.path.find('.', i);
        const YAML::Node next = n[k.path.substr(i, dot == std::string::npos ? std::string::npos : dot - i)];
        n.reset(next);
        if (dot == std::string::npos) break;
        i = dot + 1;
      }
      YAML::Emitter e;
      e.SetSeqFormat(YAML::Flow);
      e << n;
      k.default_text = k.type == Type::kText || k.type == Type::kTime ? yaml_strict::quoted(n.Scalar()) : e.c_str();
    }
    return keys;
  }();
  return kKeys;
}

}  // namespace auvgrav::io::schema
