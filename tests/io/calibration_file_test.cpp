// Calibration file (io/calibration_file.hpp): JSON round trip, mGal at the edge, strict refusal of
// malformed files with a message naming the file and the field.

#include "auvgrav/io/formats/calibration_file.hpp"

#include "auvgrav/models/conventions.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <string>

using namespace auvgrav;
using drift::CalibrationModel;
using drift::Parameter;
using json = nlohmann::ordered_json;

namespace {

constexpr std::int64_t kT0 = 1'709'251'200LL * kNsPerSecond + 123'456'789;  // 2024-03-01T00:00:00.123456789Z

/// A fitted model with b0, b1, c, a, τ estimated (d not) and a warning.
CalibrationModel fitted() {
  std::vector<drift::CalibrationObservation> obs;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0, 0.05);
  for (int i = 0; i < 600; ++i) {
    drift::CalibrationObservation o;
    o.t_ns = kT0 + static_cast<std::int64_t>(i) * 600LL * kNsPerSecond;
    const double dt = static_cast<double>(i) * 600.0 / 86400.0;
    o.temp_degC = 20.0 + std::sin(2 * kPi * dt);
    o.error_mps2 = mps2_from_mgal(2.0 + 0.8 * dt + 1.0 * (o.temp_degC - 20.0) - 3.0 * (1 - std::exp(-dt / 0.7)) + noise(rng));
    o.sigma_mps2 = mps2_from_mgal(0.05);
    obs.push_back(o);
  }
  drift::FitOptions opt;
  opt.settling = true;
  opt.thermal_rate = true;  // dT/dt is 0 in these observations: d is not observable → a warning
  opt.data_used = "synthetic bench";
  return drift::fit_calibration(obs, opt);
}

std::string to_json(const CalibrationModel& m) {
  std::ostringstream s;
  io::write_calibration(m, s);
  return s.str();
}

CalibrationModel from_json(const std::string& text) {
  std::istringstream in(text);
  return io::read_calibration(in, "cal.json");
}

/// Expects reading `text` to fail with a message "cal.json: FIELD: ..." containing `contains`.
void expect_refused(const std::string& text, const std::string& field, const std::string& contains = "") {
  try {
    from_json(text);
    ADD_FAILURE() << "accepted a file with bad " << field << ":\n" << text;
  } catch (const io::CalibrationFileError& e) {
    EXPECT_EQ(e.file(), "cal.json");
    EXPECT_EQ(e.field(), field) << e.what();
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("cal.json: " + (field.empty() ? std::string() : field + ": "), 0), 0u) << what;
    if (!contains.empty()) {
      EXPECT_NE(what.find(contains), std::string::npos) << what;
    }
  }
}

}  // namespace

TEST(CalibrationFile, RoundTrip) {
  const CalibrationModel m = fitted();
  ASSERT_FALSE(m.parameter(Parameter::kD).estimated);
  ASSERT_FALSE(m.warnings().empty());
  const std::string text = to_json(m);
  const CalibrationModel r = from_json(text);
  EXPECT_EQ(r.t0_ns(), m.t0_ns());  // ISO with 9 fractional digits round-trips exactly
  EXPECT_EQ(r.t_ref_degC(), m.t_ref_degC());
  for (Parameter p : drift::kAllParameters) {
    const auto a = m.parameter(p), b = r.parameter(p);
    EXPECT_EQ(a.estimated, b.estimated) << drift::parameter_name(p);
    // Printed with round-trip precision in mGal; the mGal ↔ SI scaling may cost an ulp.
    EXPECT_NEAR(b.value, a.value, 1e-14 * std::abs(a.value)) << drift::parameter_name(p);
    EXPECT_NEAR(b.sigma, a.sigma, 1e-14 * a.sigma) << drift::parameter_name(p);
  }
  for (int i = 0; i < drift::kNumParameters; ++i)
    for (int j = 0; j < drift::kNumParameters; ++j)
      EXPECT_NEAR(r.covariance()(i, j), m.covariance()(i, j), 1e-14 * std::abs(m.covariance()(i, j)) + 1e-300);
  EXPECT_NEAR(r.residual_rms_mps2(), m.residual_rms_mps2(), 1e-14 * m.residual_rms_mps2());
  EXPECT_EQ(r.n_observations(), m.n_observations());
  EXPECT_EQ(r.n_downweighted(), m.n_downweighted());
  EXPECT_EQ(r.data_used(), m.data_used());
  EXPECT_EQ(r.warnings(), m.warnings());
  const std::int64_t t = kT0 + 3LL * 86400LL * kNsPerSecond;
  EXPECT_NEAR(r.error_mps2(t, 21.0, 0.0), m.error_mps2(t, 21.0, 0.0), 1e-18);
  EXPECT_NEAR(r.sigma_mps2(t, 21.0, 0.0), m.sigma_mps2(t, 21.0, 0.0), 1e-12 * m.sigma_mps2(t, 21.0, 0.0));
  // Writing the read model gives the same text.
  EXPECT_EQ(to_json(r), text);

  // mGal at the edge: the file's b0 is the SI value × 1e5, and the layout is as documented.
  const json j = json::parse(text);
  EXPECT_NEAR(j["parameters"]["b0_mgal"]["value"].get<double>(), mgal_from_mps2(m.parameter(Parameter::kB0).value), 1e-12);
  EXPECT_NEAR(j["parameters"]["b0_mgal"]["value"].get<double>(), 2.0 + 0.0, 0.1);
  EXPECT_EQ(j["parameters"]["d_mgal_per_Kps"]["estimated"], false);
  EXPECT_EQ(j["parameters"]["d_mgal_per_Kps"]["sigma"], 0.0);
  EXPECT_EQ(j["covariance_parameters"],
            json::parse(R"(["b0_mgal", "b1_mgal_per_day", "c_mgal_per_K", "a_mgal", "tau_day"])"));
  EXPECT_EQ(j["covariance_mgal2"].size(), 5u);
  EXPECT_EQ(j["t0"], "2024-03-01T00:00:00.123456789Z");
  EXPECT_EQ(j["units"]["c_mgal_per_K"], "mGal/K");

  // Through a file on disk.
  const std::string path = ::testing::TempDir() + "auvgrav_calibration_roundtrip.json";
  io::write_calibration(m, path);
  const CalibrationModel f = io::read_calibration(path);
  EXPECT_EQ(to_json(f), text);
  std::remove(path.c_str());
}

TEST(CalibrationFile, NoneRoundTrips) {
  const CalibrationModel r = from_json(to_json(CalibrationModel::none()));
  EXPECT_TRUE(r.is_none());
}

TEST(CalibrationFile, RefusesMalformedFiles) {
  const json good = json::parse(to_json(fitted()));
  const auto edit = [&](const std::function<void(json&)>& f) {
    json j = good;
    f(j);
    return j.dump(2);
  };
  // A text that stops parsing: the key whose value was being read is named.
  expect_refused("{ \"format\": ", "format", "not valid JSON");
  expect_refused("[1, 2]", "", "JSON object");
  expect_refused(edit([](json& j) { j.erase("t_ref_degC"); }), "t_ref_degC", "missing");
  expect_refused(edit([](json& j) { j["t_ref_degC"] = "20.5"; }), "t_ref_degC", "must be a number");
  expect_refused(edit([](json& j) { j["extra"] = 1; }), "extra", "unknown key");
  expect_refused(edit([](json& j) { j["format"] = "something.else"; }), "format");
  expect_refused(edit([](json& j) { j["version"] = 2; }), "version", "not supported");
  expect_refused(edit([](json& j) { j["model"] = "g = b0"; }), "model");
  expect_refused(edit([](json& j) { j["units"]["b0_mgal"] = "m/s^2"; }), "units.b0_mgal", "must be \"mGal\"");
  expect_refused(edit([](json& j) { j["t0"] = "2024-13-01T00:00:00Z"; }), "t0");
  expect_refused(edit([](json& j) { j["parameters"].erase("c_mgal_per_K"); }), "parameters.c_mgal_per_K", "missing");
  expect_refused(edit([](json& j) { j["parameters"]["e_mgal"] = j["parameters"]["b0_mgal"]; }), "parameters.e_mgal",
                 "unknown key");
  expect_refused(edit([](json& j) { j["parameters"]["b1_mgal_per_day"]["value"] = nullptr; }),
                 "parameters.b1_mgal_per_day.value", "must be a number, got null");
  expect_refused(edit([](json& j) { j["parameters"]["b1_mgal_per_day"]["estimated"] = 1; }),
                 "parameters.b1_mgal_per_day.estimated", "true or false");
  expect_refused(edit([](json& j) { j["parameters"]["b1_mgal_per_day"]["sigma"] = -0.1; }),
                 "parameters.b1_mgal_per_day.sigma", ">= 0");
  expect_refused(edit([](json& j) { j["parameters"]["d_mgal_per_Kps"]["sigma"] = 0.1; }),
                 "parameters.d_mgal_per_Kps.sigma", "not estimated");
  expect_refused(edit([](json& j) { j["parameters"]["tau_day"]["value"] = 0.0; }), "parameters.tau_day.value", "> 0");
  expect_refused(edit([](json& j) { j["parameters"]["c_mgal_per_K"]["sigma"] = 123.0; }), "parameters.c_mgal_per_K.sigma",
                 "covariance diagonal");
  expect_refused(edit([](json& j) { j["covariance_parameters"].erase(1); }), "covariance_parameters");
  expect_refused(edit([](json& j) { j["covariance_mgal2"].erase(4); }), "covariance_mgal2", "5 rows");
  expect_refused(edit([](json& j) { j["covariance_mgal2"][2].erase(0); }), "covariance_mgal2[2]", "5 numbers");
  expect_refused(edit([](json& j) { j["covariance_mgal2"][1][0] = "x"; }), "covariance_mgal2[1][0]", "must be a number");
  expect_refused(edit([](json& j) {
                   j["covariance_mgal2"][1][0] = j["covariance_mgal2"][1][0].get<double>() * 2 + 1e-3;
                 }),
                 "covariance_mgal2[1][0]", "not symmetric");
  expect_refused(edit([](json& j) { j["n_observations"] = 1.5; }), "n_observations", "integer");
  expect_refused(edit([](json& j) { j["n_downweighted"] = 100000; }), "n_downweighted");
  expect_refused(edit([](json& j) { j["warnings"] = json::array({1}); }), "warnings[0]", "string");
  expect_refused(edit([](json& j) { j["residual_rms_mgal"] = -1; }), "residual_rms_mgal");

  // Physical bounds (calibration_file.hpp), and a number JSON cannot hold as a double: the key is named.
  expect_refused(edit([](json& j) { j["parameters"]["b0_mgal"]["value"] = 1e308; }), "parameters.b0_mgal.value",
                 "must be <= 1000 mGal");
  expect_refused(edit([](json& j) { j["parameters"]["b0_mgal"]["value"] = -1000.5; }), "parameters.b0_mgal.value");
  expect_refused(edit([](json& j) { j["parameters"]["b1_mgal_per_day"]["value"] = 150.0; }),
                 "parameters.b1_mgal_per_day.value", "100 mGal/day");
  expect_refused(edit([](json& j) { j["parameters"]["c_mgal_per_K"]["value"] = -101.0; }), "parameters.c_mgal_per_K.value",
                 "100 mGal/K");
  expect_refused(edit([](json& j) { j["parameters"]["d_mgal_per_Kps"]["value"] = 2e6; }),
                 "parameters.d_mgal_per_Kps.value");
  expect_refused(edit([](json& j) { j["parameters"]["a_mgal"]["value"] = 1e4; }), "parameters.a_mgal.value");
  expect_refused(edit([](json& j) { j["parameters"]["tau_day"]["value"] = 1e5; }), "parameters.tau_day.value");
  expect_refused(edit([](json& j) { j["t_ref_degC"] = 300.0; }), "t_ref_degC", "[-10, 60]");
  {
    std::string text = good.dump(2);
    const std::string key = "\"b1_mgal_per_day\": {\n      \"value\": ";
    const auto at = text.find(key);
    ASSERT_NE(at, std::string::npos) << text;
    const auto end = text.find(',', at + key.size());
    text.replace(at + key.size(), end - at - key.size(), "1e999");
    expect_refused(text, "parameters.b1_mgal_per_day.value", "number overflow");
    text = good.dump(2);
    const auto cov = text.find("\"covariance_mgal2\"");
    const auto second_row = text.find('[', text.find('[', cov) + 1);  // [[row 0 ...
    const auto row1 = text.find('[', text.find(']', second_row) + 1);
    text.insert(row1 + 1, "1e999, ");
    expect_refused(text, "covariance_mgal2[1][0]", "number overflow");
  }
  // Values at the bounds are accepted.
  EXPECT_NO_THROW(from_json(edit([](json& j) {
    j["parameters"]["d_mgal_per_Kps"]["value"] = -1e6;
    j["t_ref_degC"] = 60.0;
  })));

  // From a path: the message names the path.
  const std::string path = ::testing::TempDir() + "auvgrav_calibration_bad.json";
  {
    std::ofstream out(path);
    out << edit([](json& j) { j.erase("data_used"); });
  }
  try {
    io::read_calibration(path);
    ADD_FAILURE() << "accepted a file without data_used";
  } catch (const io::CalibrationFileError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": data_used: missing (required)");
  }
  std::remove(path.c_str());
  EXPECT_THROW(io::read_calibration(::testing::TempDir() + "no_such_calibration.json"), io::CalibrationFileError);
}
