// The calibration file (see calibration_file.hpp).

#include "auvgrav/io/formats/calibration_file.hpp"

#include "auvgrav/models/conventions.hpp"
#include "auvgrav/models/time.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <fstream>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

namespace auvgrav::io {

namespace {

using drift::CalibrationModel;
using drift::kAllParameters;
using drift::kNumParameters;
using drift::Parameter;
using json = nlohmann::ordered_json;

constexpr const char* kFormat = "auvgrav.calibration";
constexpr int kVersion = 1;
constexpr const char* kModel =
    "g_meas - g_true = b0 + b1*(t - t0)[day] + c*(T - T_ref) + d*dT/dt + a*(1 - exp(-(t - t0)/tau))";

struct ParameterKey {
  const char* key;
  const char* unit;
  double file_per_si;  // value in the file = SI value × file_per_si
  double max_abs;      // physical bound on |value| in the file's unit (calibration_file.hpp)
};
constexpr std::array<ParameterKey, kNumParameters> kKeys = {{
    {"b0_mgal", "mGal", kMgalPerMps2, 1000.0},
    {"b1_mgal_per_day", "mGal/day", kMgalPerMps2, 100.0},
    {"c_mgal_per_K", "mGal/K", kMgalPerMps2, 100.0},
    {"d_mgal_per_Kps", "mGal/(K/s)", kMgalPerMps2, 1e6},
    {"a_mgal", "mGal", kMgalPerMps2, 1000.0},
    {"tau_day", "day", 1.0, 1000.0},
}};

/// Where a JSON text stops parsing: the key path of the value being read (SAX), for the message.
class ErrorLocator : public nlohmann::json_sax<json> {
 public:
  std::string path;
  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override {
    frames_.push_back({false, "", 0});
    return true;
  }
  bool key(string_t& k) override {
    frames_.back().key = k;
    return true;
  }
  bool end_object() override {
    frames_.pop_back();
    return value();
  }
  bool start_array(std::size_t) override {
    frames_.push_back({true, "", 0});
    return true;
  }
  bool end_array() override {
    frames_.pop_back();
    return value();
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override {
    for (const auto& f : frames_) {
      if (f.array) path += "[" + std::to_string(f.index) + "]";
      else if (!f.key.empty()) path += (path.empty() ? "" : ".") + f.key;
    }
    return false;
  }

 private:
  struct Frame {
    bool array;
    std::string key;
    std::size_t index;
  };
  bool value() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
    return true;
  }
  std::vector<Frame> frames_;
};

json units() {
  json u = json::object();
  for (const auto& k : kKeys) u[k.key] = k.unit;
  u["t0"] = "ISO 8601 UTC";
  u["t_ref_degC"] = "degC";
  u["covariance_mgal2"] = "entry (i, j) in unit(i)*unit(j) of covariance_parameters";
  u["residual_rms_mgal"] = "mGal";
  return u;
}

const std::set<std::string>& top_keys() {
  static const std::set<std::string> keys = {"format",        "version",          "model",
                                             "units",         "t0",               "t_ref_degC",
                                             "parameters",    "covariance_parameters", "covariance_mgal2",
                                             "residual_rms_mgal", "n_observations", "n_downweighted",
                                             "data_used",     "warnings"};
  return keys;
}

std::string describe(const json& j) {
  switch (j.type()) {
    case json::value_t::null: return "null";
    case json::value_t::object: return "an object";
    case json::value_t::array: return "an array";
    case json::value_t::string: return "a string";
    case json::value_t::boolean: return "a boolean";
    case json::value_t::number_integer:
    case json::value_t::number_unsigned:
    case json::value_t::number_float: return "a number";
    default: return "an unsupported value";
  }
}

/// Strict accessors: each throws CalibrationFileError naming the file and key path.
class Reader {
 public:
  explicit Reader(std::string name) : name_(std::move(name)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& why) const {
    throw CalibrationFileError(name_, field, why);
  }

  const json& member(const json& obj, const std::string& key, const std::string& path) const {
    const auto it = obj.find(key);
    if (it == obj.end()) fail(path, "missing (required)");
    return *it;
  }
  void only_keys(const json& obj, const std::set<std::string>& allowed, const std::string& prefix) const {
    for (const auto& [key, value] : obj.items())
      if (allowed.count(key) == 0) fail(prefix + key, "unknown key");
  }
  double number(const json& obj, const std::string& key, const std::string& path) const {
    const json& v = member(obj, key, path);
    if (!v.is_number()) fail(path, "must be a number, got " + describe(v));
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(path, "not finite");
    return d;
  }
  long long integer(const json& obj, const std::string& key, const std::string& path) const {
    const json& v = member(obj, key, path);
    if (!v.is_number_integer()) fail(path, "must be an integer, got " + describe(v));
    return v.get<long long>();
  }
  std::string string(const json& obj, const std::string& key, const std::string& path) const {
    const json& v = member(obj, key, path);
    if (!v.is_string()) fail(path, "must be a string, got " + describe(v));
    return v.get<std::string>();
  }
  bool boolean(const json& obj, const std::string& key, const std::string& path) const {
    const json& v = member(obj, key, path);
    if (!v.is_boolean()) fail(path, "must be true or false, got " + describe(v));
    return v.get<bool>();
  }
  const json& object(const json& obj, const std::string& key, const std::string& path) const {
    const json& v = member(obj, key, path);
    if (!v.is_object()) fail(path, "must be an object, got " + describe(v));
    return v;
  }
  const json& array(const json& obj, const std::string& key, const std::string& path) const {
    const json& v = member(obj, key, path);
    if (!v.is_array()) fail(path, "must be an array, got " + describe(v));
    return v;
  }

 private:
  std::string name_;
};

std::string format_field(const std::string& file, const std::string& field, const std::string& message) {
  return field.empty() ? file + ": " + message : file + ": " + field + ": " + message;
}

}  // namespace

CalibrationFileError::CalibrationFileError(std::string file, std::string field, std::string message)
    : std::runtime_error(format_field(file, field, message)),
      file_(std::move(file)),
      field_(std::move(field)),
      message_(std::move(message)) {}

void write_calibration(const CalibrationModel& model, std::ostream& out) {
  json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["model"] = kModel;
  j["units"] = units();
  j["t0"] = models::format_iso8601_utc_ns(model.t0_ns());
  j["t_ref_degC"] = model.t_ref_degC();
  json params = json::object();
  json cov_names = json::array();
  std::vector<int> est;
  for (Parameter p : kAllParameters) {
    const auto k = static_cast<std::size_t>(p);
    const auto e = model.parameter(p);
    params[kKeys[k].key] = {{"value", e.value * kKeys[k].file_per_si},
                            {"sigma", e.sigma * kKeys[k].file_per_si},
                            {"estimated", e.estimated}};
    if (e.estimated) {
      cov_names.push_back(kKeys[k].key);
      est.push_back(static_cast<int>(p));
    }
  }
  j["parameters"] = params;
  j["covariance_parameters"] = cov_names;
  json cov = json::array();
  for (int u : est) {
    json row = json::array();
    for (int v : est)
      row.push_back(model.covariance()(u, v) * kKeys[static_cast<std::size_t>(u)].file_per_si *
                    kKeys[static_cast<std::size_t>(v)].file_per_si);
    cov.push_back(row);
  }
  j["covariance_mgal2"] = cov;
  j["residual_rms_mgal"] = mgal_from_mps2(model.residual_rms_mps2());
  j["n_observations"] = model.n_observations();
  j["n_downweighted"] = model.n_downweighted();
  j["data_used"] = model.data_used();
  j["warnings"] = model.warnings();
  out << j.dump(2) << '\n';
}

void write_calibration(const CalibrationModel& model, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open the calibration file for writing");
  write_calibration(model, out);
  out.close();
  if (!out) throw std::runtime_error(path + ": cannot write the calibration file");
}

CalibrationModel read_calibration(std::istream& in, const std::string& name) {
  const Reader r(name);
  json root;
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  try {
    root = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, or out_of_range 406 (a number beyond double)
    // Name the key being read (a number such as 1e999 that is no double fails inside the parser).
    ErrorLocator where;
    json::sax_parse(text, &where);
    r.fail(where.path, std::string("not valid JSON: ") + e.what());
  }
  if (!root.is_object()) r.fail("", "a calibration file is a JSON object, got " + describe(root));
  r.only_keys(root, top_keys(), "");

  if (r.string(root, "format", "format") != kFormat) r.fail("format", std::string("must be \"") + kFormat + "\"");
  const long long version = r.integer(root, "version", "version");
  if (version != kVersion)
    r.fail("version", "version " + std::to_string(version) + " is not supported (this build reads " +
                          std::to_string(kVersion) + ")");
  if (r.string(root, "model", "model") != kModel)
    r.fail("model", std::string("not the model this version applies (expected \"") + kModel + "\")");
  const json& u = r.object(root, "units", "units");
  const json expected_units = units();
  std::set<std::string> unit_keys;
  for (const auto& [key, value] : expected_units.items()) unit_keys.insert(key);
  r.only_keys(u, unit_keys, "units.");
  for (const auto& [key, value] : expected_units.items()) {
    const std::string got = r.string(u, key, "units." + key);
    if (got != value.get<std::string>())
      r.fail("units." + key, "must be \"" + value.get<std::string>() + "\", got \"" + got + "\"");
  }

  CalibrationModel::Contents c;
  const std::string t0 = r.string(root, "t0", "t0");
  try {
    c.t0_ns = models::parse_iso8601_utc_ns(t0);
  } catch (const std::invalid_argument& e) {
    r.fail("t0", e.what());
  }
  c.t_ref_degC = r.number(root, "t_ref_degC", "t_ref_degC");
  if (c.t_ref_degC < -10 || c.t_ref_degC > 60)
    r.fail("t_ref_degC", "must be in [-10, 60] degC (the engine's triax temperature range)");

  const json& params = r.object(root, "parameters", "parameters");
  std::set<std::string> param_keys;
  for (const auto& k : kKeys) param_keys.insert(k.key);
  r.only_keys(params, param_keys, "parameters.");
  std::array<double, kNumParameters> sigma_file{};
  std::vector<int> est;
  for (Parameter p : kAllParameters) {
    const auto k = static_cast<std::size_t>(p);
    const std::string path = std::string("parameters.") + kKeys[k].key;
    const json& e = r.object(params, kKeys[k].key, path);
    r.only_keys(e, {"value", "sigma", "estimated"}, path + ".");
    const double value = r.number(e, "value", path + ".value");
    const double sigma = r.number(e, "sigma", path + ".sigma");
    const bool estimated = r.boolean(e, "estimated", path + ".estimated");
    if (sigma < 0) r.fail(path + ".sigma", "must be >= 0");
    if (!estimated && sigma != 0) r.fail(path + ".sigma", "must be 0 for a parameter that is not estimated");
    if (p == Parameter::kTau && !(value > 0)) r.fail(path + ".value", "must be > 0 day");
    if (std::abs(value) > kKeys[k].max_abs) {
      char bound[128];
      std::snprintf(bound, sizeof bound, "|value| must be <= %g %s (physical bound, calibration_file.hpp), got %g",
                    kKeys[k].max_abs, kKeys[k].unit, value);
      r.fail(path + ".value", bound);
    }
    c.parameters[k].value = value / kKeys[k].file_per_si;
    c.parameters[k].estimated = estimated;
    sigma_file[k] = sigma;
    if (estimated) est.push_back(static_cast<int>(p));
  }

  const json& names = r.array(root, "covariance_parameters", "covariance_parameters");
  json expected_names = json::array();
  for (int k : est) expected_names.push_back(kKeys[static_cast<std::size_t>(k)].key);
  if (names != expected_names)
    r.fail("covariance_parameters", "must list the estimated parameters in order: " + expected_names.dump());
  const json& cov = r.array(root, "covariance_mgal2", "covariance_mgal2");
  const std::size_t m = est.size();
  if (cov.size() != m) r.fail("covariance_mgal2", "must have " + std::to_string(m) + " rows (one per estimated parameter)");
  for (std::size_t a = 0; a < m; ++a) {
    const std::string row_path = "covariance_mgal2[" + std::to_string(a) + "]";
    if (!cov[a].is_array() || cov[a].size() != m)
      r.fail(row_path, "must be an array of " + std::to_string(m) + " numbers");
    for (std::size_t b = 0; b < m; ++b) {
      const json& v = cov[a][b];
      const std::string path = row_path + "[" + std::to_string(b) + "]";
      if (!v.is_number()) r.fail(path, "must be a number, got " + describe(v));
      const auto ka = static_cast<std::size_t>(est[a]), kb = static_cast<std::size_t>(est[b]);
      c.covariance(est[a], est[b]) = v.get<double>() / (kKeys[ka].file_per_si * kKeys[kb].file_per_si);
    }
  }
  for (std::size_t a = 0; a < m; ++a) {
    const auto ka = static_cast<std::size_t>(est[a]);
    const double var_file = cov[a][a].get<double>();
    const std::string path = "covariance_mgal2[" + std::to_string(a) + "][" + std::to_string(a) + "]";
    if (!(var_file >= 0)) r.fail(path, "a variance must be >= 0");
    const double s = std::sqrt(var_file);
    if (std::abs(s - sigma_file[ka]) > 1e-6 * std::max(s, sigma_file[ka]))
      r.fail(std::string("parameters.") + kKeys[ka].key + ".sigma",
             "does not match the covariance diagonal (sqrt = " + std::to_string(s) + ")");
    for (std::size_t b = 0; b < a; ++b) {
      const double x = cov[a][b].get<double>(), y = cov[b][a].get<double>();
      const double scale = std::sqrt(var_file * cov[b][b].get<double>());
      if (std::abs(x - y) > 1e-9 * scale)
        r.fail("covariance_mgal2[" + std::to_string(a) + "][" + std::to_string(b) + "]", "the covariance is not symmetric");
    }
  }

  const double rms = r.number(root, "residual_rms_mgal", "residual_rms_mgal");
  if (rms < 0) r.fail("residual_rms_mgal", "must be >= 0");
  c.residual_rms_mps2 = mps2_from_mgal(rms);
  const long long n_obs = r.integer(root, "n_observations", "n_observations");
  if (n_obs < 0 || n_obs > 2'000'000'000LL) r.fail("n_observations", "must be in [0, 2e9]");
  const long long n_down = r.integer(root, "n_downweighted", "n_downweighted");
  if (n_down < 0 || n_down > n_obs) r.fail("n_downweighted", "must be in [0, n_observations]");
  c.n_observations = static_cast<int>(n_obs);
  c.n_downweighted = static_cast<int>(n_down);
  c.data_used = r.string(root, "data_used", "data_used");
  const json& w = r.array(root, "warnings", "warnings");
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (!w[i].is_string()) r.fail("warnings[" + std::to_string(i) + "]", "must be a string, got " + describe(w[i]));
    c.warnings.push_back(w[i].get<std::string>());
  }
  try {
    return CalibrationModel(std::move(c));
  } catch (const std::invalid_argument& e) {  // not expected: every field was checked above
    r.fail("", e.what());
  }
}

CalibrationModel read_calibration(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw CalibrationFileError(path, "", "cannot open the calibration file");
  return read_calibration(in, path);
}

}  // namespace auvgrav::io
