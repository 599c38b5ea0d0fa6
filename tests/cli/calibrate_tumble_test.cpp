// `auvgrav calibrate tumble` end to end on the simulated tumble (the CSV path), the file it writes read
// back, and its refusals; `process --tumble` refuses a file that is not a tumble calibration.

#include "auvgrav/io/formats/tumble_file.hpp"
#include "run_cli.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace {

namespace fs = std::filesystem;
using auvgrav::test::run_cli;

class CalibrateTumble : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("auvgrav-tumble-cli-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    const auto r = run_cli({"simulate", std::string(AUVGRAV_SOURCE_DIR) + "/scenarios/tumble_calibration.yaml",
                            "--out", (dir_ / "sim").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static fs::path dir_;
};
fs::path CalibrateTumble::dir_;

TEST_F(CalibrateTumble, WritesACalibrationThatReadsBack) {
  const std::string out = (dir_ / "tumble.json").string();
  const auto r = run_cli({"calibrate", "tumble", "--triax", (dir_ / "sim" / "triax.csv").string(), "--lat-deg", "47.674",
                          "--lon-deg", "-122.121", "--out", out, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_EQ(j["n_directions"].get<double>(), 18);
  // The scenario's truth (bias 20 mGal on X at 10 °C, 0.5 mGal/K → at T_ref, plus the drift to t0).
  const double tref = j["t_ref_degC"].get<double>();
  EXPECT_NEAR(j["bias_x_mgal"].get<double>(), 20.0 + 0.5 * (tref - 10.0), 0.2);
  EXPECT_NEAR(j["scale_y_ppm"].get<double>(), -3.0, 0.5);
  const auto cal = auvgrav::io::read_tumble_calibration(out);
  EXPECT_NEAR(cal.model.bias_mps2[0] * 1e5, j["bias_x_mgal"].get<double>(), 1e-9);
  EXPECT_GT(cal.covariance(0, 0), 0.0);
  EXPECT_EQ(cal.n_positions, static_cast<int>(j["n_positions"].get<double>()));
}

TEST_F(CalibrateTumble, RefusesWhenNoPositionIsLongEnough) {
  const auto r = run_cli({"calibrate", "tumble", "--triax", (dir_ / "sim" / "triax.csv").string(), "--lat-deg", "47.674",
                          "--lon-deg", "-122.121", "--min-dwell-s", "20000", "--out", (dir_ / "none.json").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("static positions; at least 9"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "none.json"));
}

TEST_F(CalibrateTumble, ReaderRefusesOtherFiles) {
  const fs::path bad = dir_ / "not_tumble.json";
  std::ofstream(bad) << "{\"format\": \"something else\"}";
  EXPECT_THROW(auvgrav::io::read_tumble_calibration(bad.string()), std::invalid_argument);
  const auto r = run_cli({"process", "--triax", (dir_ / "sim" / "triax.csv").string(), "--nav",
                          (dir_ / "sim" / "nav.csv").string(), "--tumble", bad.string(), "--out", (dir_ / "p").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("format"), std::string::npos) << r.err;
}

}  // namespace
