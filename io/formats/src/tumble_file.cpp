// The tumble calibration file (tumble_file.hpp).

#include "auvgrav/io/formats/tumble_file.hpp"

#include "auvgrav/io/formats/staged_file.hpp"
#include "auvgrav/models/conventions.hpp"
#include "auvgrav/models/time.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace auvgrav::io {
namespace {

using nlohmann::json;
constexpr const char* kFormat = "auvgrav-tumble-calibration";

template <typename A>
json arr(const A& a) {
  json j = json::array();
  for (double v : a) j.push_back(v);
  return j;
}

}  // namespace

void write_tumble_calibration(const tumble::TumbleCalibration& c, std::ostream& out) {
  json j;
  j["format"] = kFormat;
  j["version"] = 1;
  j["t0"] = models::format_iso8601_utc_ns(c.t0_ns);
  j["t_ref_degC"] = c.t_ref_degC;
  j["site"] = {{"lat_deg", c.lat_deg}, {"lon_deg", c.lon_deg}, {"height_m", c.height_m},
               {"g_reference_mps2", c.g_reference_mps2}, {"g_source", c.g_source}};
  j["bias_mps2"] = arr(c.model.bias_mps2);
  j["scale"] = arr(c.model.scale);
  j["alpha"] = arr(c.model.alpha);
  j["thermal_mps2_per_K"] = arr(c.thermal_mps2_per_K);
  j["drift_mps2_per_day"] = arr(c.drift_mps2_per_day);
  json names = json::array(), cov = json::array(), src = json::object();
  for (int a = 0; a < tumble::kTumbleParameters; ++a) {
    names.push_back(tumble::tumble_parameter_name(a));
    json row = json::array();
    for (int b = 0; b < tumble::kTumbleParameters; ++b) row.push_back(c.covariance(a, b));
    cov.push_back(row);
    src[tumble::tumble_parameter_name(a)] = c.source[static_cast<std::size_t>(a)];
  }
  j["parameter_order"] = names;
  j["covariance_si"] = cov;
  j["source"] = src;
  const Eigen::Matrix3d am = c.alignment_matrix();
  json A = json::array();
  for (int r = 0; r < 3; ++r) A.push_back({am(r, 0), am(r, 1), am(r, 2)});
  j["alignment_matrix"] = A;
  j["residual_rms_mps2"] = c.residual_rms_mps2;
  j["chi2_per_dof"] = c.chi2_per_dof;
  j["n_positions"] = c.n_positions;
  j["n_directions"] = c.n_directions;
  j["n_downweighted"] = c.n_downweighted;
  j["warnings"] = c.warnings;
  json pos = json::array();
  for (std::size_t k = 0; k < c.positions.size(); ++k) {
    const auto& p = c.positions[k];
    pos.push_back({{"t_start", models::format_iso8601_utc_ns(p.t_start_ns)},
                   {"t_end", models::format_iso8601_utc_ns(p.t_end_ns)},
                   {"t_mean", models::format_iso8601_utc_ns(p.t_mean_ns)},
                   {"mean_mps2", {p.mean_mps2.x(), p.mean_mps2.y(), p.mean_mps2.z()}},
                   {"sigma_mps2", {p.sigma_mps2.x(), p.sigma_mps2.y(), p.sigma_mps2.z()}},
                   {"temp_degC", p.temp_degC},
                   {"n_samples", p.n_samples},
                   {"residual_mgal", k < c.residuals_mps2.size() ? mgal_from_mps2(c.residuals_mps2[k]) : 0.0}});
  }
  j["positions"] = pos;
  out << j.dump(2) << "\n";
}

void write_tumble_calibration(const tumble::TumbleCalibration& cal, const std::string& path) {
  StagedFile staged(path);
  {
    std::ofstream f(staged.path());
    if (!f) throw std::runtime_error(staged.path() + ": cannot be written");
    write_tumble_calibration(cal, f);
    f.flush();
    if (!f) throw std::runtime_error(staged.path() + ": write failed");
  }
  staged.commit();
}

tumble::TumbleCalibration read_tumble_calibration(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot be read");
  std::stringstream ss;
  ss << f.rdbuf();
  json j;
  try {
    j = json::parse(ss.str());
  } catch (const json::parse_error& e) {
    throw std::invalid_argument(path + ": not JSON: " + e.what());
  }
  auto bad = [&](const std::string& field, const std::string& why) -> std::invalid_argument {
    return std::invalid_argument(path + ": " + field + ": " + why);
  };
  if (!j.is_object() || !j.contains("format") || j["format"] != kFormat)
    throw bad("format", std::string("must be \"") + kFormat + "\" (is this a drift calibration? use --calibration)");
  if (!j.contains("version") || j["version"] != 1) throw bad("version", "must be 1");
  auto number = [&](const json& o, const std::string& key, const std::string& field) {
    if (!o.contains(key) || !o[key].is_number()) throw bad(field, "missing or not a number");
    const double v = o[key].get<double>();
    if (!std::isfinite(v)) throw bad(field, "not finite");
    return v;
  };
  auto vec3 = [&](const std::string& key, double limit) {
    if (!j.contains(key) || !j[key].is_array() || j[key].size() != 3) throw bad(key, "must be an array of 3 numbers");
    std::array<double, 3> a{};
    for (std::size_t i = 0; i < 3; ++i) {
      if (!j[key][i].is_number()) throw bad(key, "must be an array of 3 numbers");
      a[i] = j[key][i].get<double>();
      if (!std::isfinite(a[i]) || std::abs(a[i]) > limit)
        throw bad(key + "[" + std::to_string(i) + "]", "not finite or beyond " + std::to_string(limit));
    }
    return a;
  };
  tumble::TumbleCalibration c;
  if (!j.contains("t0") || !j["t0"].is_string()) throw bad("t0", "missing (ISO 8601 UTC)");
  try {
    c.t0_ns = models::parse_iso8601_utc_ns(j["t0"].get<std::string>());
  } catch (const std::exception& e) {
    throw bad("t0", e.what());
  }
  c.t_ref_degC = number(j, "t_ref_degC", "t_ref_degC");
  if (!j.contains("site") || !j["site"].is_object()) throw bad("site", "missing");
  c.lat_deg = number(j["site"], "lat_deg", "site.lat_deg");
  c.lon_deg = number(j["site"], "lon_deg", "site.lon_deg");
  c.height_m = number(j["site"], "height_m", "site.height_m");
  c.g_reference_mps2 = number(j["site"], "g_reference_mps2", "site.g_reference_mps2");
  if (j["site"].contains("g_source") && j["site"]["g_source"].is_string()) c.g_source = j["site"]["g_source"];
  c.model.bias_mps2 = vec3("bias_mps2", 0.1);
  c.model.scale = vec3("scale", 1e-2);
  c.model.alpha = vec3("alpha", 0.05);
  c.thermal_mps2_per_K = vec3("thermal_mps2_per_K", 1e-3);
  c.drift_mps2_per_day = vec3("drift_mps2_per_day", 1e-2);
  const int n = tumble::kTumbleParameters;
  if (!j.contains("covariance_si") || !j["covariance_si"].is_array() || j["covariance_si"].size() != static_cast<std::size_t>(n))
    throw bad("covariance_si", "must be 15 rows of 15 numbers");
  for (int a = 0; a < n; ++a) {
    const json& row = j["covariance_si"][static_cast<std::size_t>(a)];
    if (!row.is_array() || row.size() != static_cast<std::size_t>(n)) throw bad("covariance_si", "must be 15 rows of 15 numbers");
    for (int b = 0; b < n; ++b) {
      if (!row[static_cast<std::size_t>(b)].is_number()) throw bad("covariance_si", "must be 15 rows of 15 numbers");
      c.covariance(a, b) = row[static_cast<std::size_t>(b)].get<double>();
    }
  }
  if (!c.covariance.allFinite()) throw bad("covariance_si", "not finite");
  for (int a = 0; a < n; ++a) {
    if (c.covariance(a, a) < 0) throw bad("covariance_si", std::string("negative variance of ") + tumble::tumble_parameter_name(a));
    for (int b = 0; b < a; ++b) {
      const double s = std::max(std::abs(c.covariance(a, b)), std::abs(c.covariance(b, a)));
      if (std::abs(c.covariance(a, b) - c.covariance(b, a)) > 1e-9 * s)
        throw bad("covariance_si", "not symmetric");
    }
  }
  for (int a = 0; a < n; ++a) {
    const std::string name = tumble::tumble_parameter_name(a);
    if (j.contains("source") && j["source"].contains(name) && j["source"][name].is_string())
      c.source[static_cast<std::size_t>(a)] = j["source"][name];
  }
  if (j.contains("residual_rms_mps2")) c.residual_rms_mps2 = number(j, "residual_rms_mps2", "residual_rms_mps2");
  if (j.contains("chi2_per_dof")) c.chi2_per_dof = number(j, "chi2_per_dof", "chi2_per_dof");
  if (j.contains("n_positions")) c.n_positions = static_cast<int>(number(j, "n_positions", "n_positions"));
  if (j.contains("n_directions")) c.n_directions = static_cast<int>(number(j, "n_directions", "n_directions"));
  if (j.contains("warnings") && j["warnings"].is_array())
    for (const auto& w : j["warnings"])
      if (w.is_string()) c.warnings.push_back(w);
  return c;
}

}  // namespace auvgrav::io

#include "auvgrav/engine/config.hpp"

namespace auvgrav::io {

void apply_tumble_calibration(engine::EngineConfig& config, const tumble::TumbleCalibration& cal, double change_mps2) {
  if (!(change_mps2 >= 0) || !std::isfinite(change_mps2))
    throw std::invalid_argument("apply_tumble_calibration: the bias change sigma must be >= 0");
  const Eigen::Matrix3d a = cal.alignment_matrix();
  config.sensor_correction = true;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) config.sensor_alignment[3 * r + c] = a(r, c);
  for (int i = 0; i < 3; ++i) {
    config.sensor_bias_mps2[i] = cal.model.bias_mps2[i];
    config.sensor_thermal_mps2_per_K[i] = cal.thermal_mps2_per_K[i];
  }
  config.sensor_t_ref_degC = cal.t_ref_degC;
  double s2 = 0;
  for (int axis = 0; axis < 2; ++axis)
    for (double dt : {-15.0, 0.0, 15.0}) {
      const double s = cal.bias_sigma_mps2(axis, cal.t0_ns, cal.t_ref_degC + dt);
      s2 = std::max(s2, s * s);
    }
  config.horizontal_bias_mps2 = std::sqrt(s2 + change_mps2 * change_mps2);
  // The scale factors are removed too: what is left is the tumble's own σ (parameters 3..5).
  double scale_var = 0;
  for (int k = 3; k < 6; ++k) scale_var = std::max(scale_var, cal.covariance(k, k));
  config.scale_sigma = std::sqrt(scale_var);
  config.validate();
}

}  // namespace auvgrav::io
