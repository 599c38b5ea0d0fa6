// `auvgrav calc tilt | level | rotation` end to end: runs the binary, checks exit codes, messages and JSON.
// Reference: seed paper (shared/reference/seed-paroscientific-triaxial-accelerometers.txt): main text,
// "Calculation of Horizontal Tilts" worked example; Appendix pitch example and alignment matrices.
#include "run_cli.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

using auvgrav::test::run_cli;

namespace {

constexpr double kHalfUlp5 = 0.5e-5;  // the seed prints 5 decimals

// Row-major 3×3 determinant, computed here from the printed numbers.
double det3(const std::vector<double>& m) {
  return m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) + m[2] * (m[3] * m[7] - m[4] * m[6]);
}

}  // namespace

TEST(CliTilt, SeedWorkedExample) {
  auto r =
      run_cli({"calc", "tilt", "--start", "0.50386,-0.49723,9.77445", "--end", "0.39480,-0.54670,9.77683", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = r.json();
  // Seed summary table (7/1/17 → 4/15/19); Δθz is −0.00336 as in the table and the formula (the worked
  // line's +0.00336 drops the sign); θ_HP is within the half unit by 6e-8 (see tests/models/tilt_test.cpp).
  const std::vector<std::pair<std::string, double>> expected = {
      {"theta_x_rad", 0.05144},   {"theta_y_rad", -0.05076},  {"theta_z_rad", 0.07230},   {"theta_hp_rad", 0.07227},
      {"dtheta_x_rad", -0.01114}, {"dtheta_y_rad", -0.00505}, {"dtheta_z_rad", -0.00336}, {"dtheta_hp_rad", -0.00343},
  };
  for (const auto& [key, value] : expected) {
    ASSERT_TRUE(j.contains(key)) << key;
    EXPECT_NEAR(j[key].get<double>(), value, kHalfUlp5) << key;
  }
  // V is the start reading's own RSS, 9.800050 — not the seed's printed 9.80006.
  EXPECT_NEAR(j["v_start_mps2"].get<double>(), 9.800050, 0.5e-6);
}

TEST(CliTilt, TextOutputHasUnits) {
  auto r = run_cli({"calc", "tilt", "--start", "0.50386,-0.49723,9.77445", "--end", "0.39480,-0.54670,9.77683"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("dtheta_z_rad"), std::string::npos);
  EXPECT_NE(r.out.find(" rad\n"), std::string::npos);
  EXPECT_NE(r.out.find("m/s^2"), std::string::npos);
}

TEST(CliLevel, SeedPitchExample) {
  // Seed appendix: az = 9.7965, ay = −0.1234 m/s² → θ = −0.7217°.
  auto r = run_cli({"calc", "level", "--ax", "0", "--ay", "-0.1234", "--az", "9.7965", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = r.json();
  EXPECT_NEAR(j["pitch_deg"].get<double>(), -0.7217, 0.5e-4);
  EXPECT_NEAR(j["pitch_rad"].get<double>(), -0.7217 * 3.14159265358979 / 180, 1e-6);
  EXPECT_NEAR(j["roll_deg"].get<double>(), 0.0, 1e-12);
}

TEST(CliLevel, LevelsTheReading) {
  auto r = run_cli({"calc", "level", "--ax", "0.50386", "--ay", "-0.49723", "--az", "9.77445", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = r.json();
  const auto lev = j["levelled_mps2"].get<std::vector<double>>();
  const auto m = j["matrix"].get<std::vector<double>>();
  ASSERT_EQ(lev.size(), 3u);
  ASSERT_EQ(m.size(), 9u);
  const double v = std::sqrt(0.50386 * 0.50386 + 0.49723 * 0.49723 + 9.77445 * 9.77445);
  EXPECT_NEAR(lev[0], 0.0, 1e-12 * v);
  EXPECT_NEAR(lev[1], 0.0, 1e-12 * v);
  EXPECT_NEAR(lev[2], v, 1e-12 * v);
  EXPECT_NEAR(det3(m), 1.0, 1e-14);
  // The printed matrix applied to the reading gives the printed levelled vector (row-major order).
  const double a[3] = {0.50386, -0.49723, 9.77445};
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(m[3 * i] * a[0] + m[3 * i + 1] * a[1] + m[3 * i + 2] * a[2], lev[i], 1e-12) << i;
  }
  // Positive ax (east side up) gives positive roll, negative ay negative pitch (seed appendix).
  EXPECT_GT(j["roll_rad"].get<double>(), 0.0);
  EXPECT_LT(j["pitch_rad"].get<double>(), 0.0);
  EXPECT_NEAR(j["roll_deg"].get<double>(), j["roll_rad"].get<double>() * 180 / 3.14159265358979, 1e-9);
}

TEST(CliRotation, MatrixIsRowMajorProperRotation) {
  // Pitch only: seed pitch matrix [1 0 0; 0 C1 −S1; 0 S1 C1] — element (2,3) = −sin θ at row-major index 5.
  auto r = run_cli({"calc", "rotation", "--pitch-rad", "0.3", "--roll-rad", "0", "--yaw-rad", "0", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto m = r.json()["matrix"].get<std::vector<double>>();
  ASSERT_EQ(m.size(), 9u);
  EXPECT_NEAR(m[5], -std::sin(0.3), 1e-15);
  EXPECT_NEAR(m[7], std::sin(0.3), 1e-15);
  EXPECT_NEAR(m[0], 1.0, 1e-15);
  // Yaw 90°: [C3 −S3 0; S3 C3 0; 0 0 1] maps x to y.
  r = run_cli({"calc", "rotation", "--pitch-rad", "0", "--roll-rad", "0", "--yaw-rad", "1.5707963267948966", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  m = r.json()["matrix"].get<std::vector<double>>();
  EXPECT_NEAR(m[3], 1.0, 1e-15);
  EXPECT_NEAR(m[1], -1.0, 1e-15);
}

TEST(CliRotation, GenericAnglesDetOneAndCorrectedElement23) {
  const double t = 0.3, p = 0.4, a = 1.0;
  auto r = run_cli({"calc", "rotation", "--pitch-rad", "0.3", "--roll-rad", "0.4", "--yaw-rad", "1.0", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = r.json();
  const auto m = j["matrix"].get<std::vector<double>>();
  ASSERT_EQ(m.size(), 9u);
  EXPECT_NEAR(j["det"].get<double>(), 1.0, 1e-14);
  EXPECT_NEAR(det3(m), 1.0, 1e-14);
  // Seed appendix table, with element (2,3) corrected from −S1C3 − C1S2C3 to −S1C3 − C1S2S3.
  const double C1 = std::cos(t), S1 = std::sin(t), C2 = std::cos(p), S2 = std::sin(p), C3 = std::cos(a),
               S3 = std::sin(a);
  const std::vector<double> seed = {C2 * C3,
                                    -C1 * S3 - S1 * S2 * C3,
                                    -C1 * S2 * C3 + S1 * S3,
                                    C2 * S3,
                                    C1 * C3 - S1 * S2 * S3,
                                    -S1 * C3 - C1 * S2 * S3,
                                    S2,
                                    S1 * C2,
                                    C1 * C2};
  for (std::size_t i = 0; i < 9; ++i) EXPECT_NEAR(m[i], seed[i], 1e-15) << i;
  EXPECT_GT(std::abs(m[5] - (-S1 * C3 - C1 * S2 * C3)), 0.1);  // not the misprint
}

TEST(CliOrientation, BadArgumentsExit2NamingTheArgument) {
  struct Case {
    std::vector<std::string> args;
    std::string must_mention;
  };
  const std::string s = "0.50386,-0.49723,9.77445";
  const std::vector<Case> cases = {
      {{"calc", "tilt", "--end", s}, "--start"},
      {{"calc", "tilt", "--start", s}, "--end"},
      {{"calc", "tilt", "--start", "0.5,-0.5", "--end", s}, "--start"},
      {{"calc", "tilt", "--start", "0.5,-0.5,9.7,1", "--end", s}, "--start"},
      {{"calc", "tilt", "--start", s, "--end", "0.4,abc,9.7"}, "--end"},
      {{"calc", "tilt", "--start", s, "--end", "0.4,nan,9.7"}, "--end"},
      {{"calc", "tilt", "--start", "inf,0,9.7", "--end", s}, "--start"},
      {{"calc", "tilt", "--start", "0,0,0", "--end", s}, "--start"},
      {{"calc", "tilt", "--start", s, "--end", "0,0,0"}, "--end"},
      {{"calc", "tilt", "--start", "0,0,9.8", "--end", s}, "--start"},  // level start: Δθz undefined
      {{"calc", "level", "--ay", "0", "--az", "9.8"}, "--ax"},
      {{"calc", "level", "--ax", "0", "--az", "9.8"}, "--ay"},
      {{"calc", "level", "--ax", "0", "--ay", "0"}, "--az"},
      {{"calc", "level", "--ax", "x", "--ay", "0", "--az", "9.8"}, "--ax"},
      {{"calc", "level", "--ax", "0", "--ay", "inf", "--az", "9.8"}, "--ay"},
      {{"calc", "level", "--ax", "0", "--ay", "0", "--az", "nan"}, "--az"},
      {{"calc", "level", "--ax", "0", "--ay", "0", "--az", "0"}, "--ax"},
      {{"calc", "rotation", "--roll-rad", "0", "--yaw-rad", "0"}, "--pitch-rad"},
      {{"calc", "rotation", "--pitch-rad", "0", "--yaw-rad", "0"}, "--roll-rad"},
      {{"calc", "rotation", "--pitch-rad", "0", "--roll-rad", "0"}, "--yaw-rad"},
      {{"calc", "rotation", "--pitch-rad", "nan", "--roll-rad", "0", "--yaw-rad", "0"}, "--pitch-rad"},
      {{"calc", "rotation", "--pitch-rad", "0", "--roll-rad", "1e999", "--yaw-rad", "0"}, "--roll-rad"},
      {{"calc", "rotation", "--pitch-rad", "0", "--roll-rad", "0", "--yaw-rad", "ten"}, "--yaw-rad"},
  };
  for (const auto& c : cases) {
    auto r = run_cli(c.args);
    std::string joined;
    for (const auto& a : c.args) joined += a + " ";
    EXPECT_EQ(r.exit_code, 2) << joined;
    EXPECT_NE(r.err.find(c.must_mention), std::string::npos) << joined << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << "printed a number it did not compute: " << r.out;
  }
}
