// `--json` output (issue 14): counts are JSON integers, other numbers JSON numbers with the unit in the
// key, and no value is a text holding a number with a unit (the CLI's Report, io/cli/report.cpp).
#include "run_cli.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

using auvgrav::test::run_cli;
namespace fs = std::filesystem;

TEST(CliJson, CountsAreIntegersAndNoTextHoldsANumberWithAUnit) {
  const fs::path dir = fs::temp_directory_path() / ("auvgrav_json_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::string scenario = std::string(AUVGRAV_SOURCE_DIR) + "/tests/data/scenarios/short_survey.yaml";
  auto r = run_cli({"simulate", scenario, "--out", (dir / "sim").string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto sim = r.json();
  EXPECT_TRUE(sim.at("triax_samples").is_number_integer()) << sim.dump();
  EXPECT_TRUE(sim.at("nav_samples").is_number_integer()) << sim.dump();
  std::ofstream(dir / "cfg.yaml") << "calibration: {fit: ties, drift_rate: false, thermal: false}\n";
  r = run_cli({"process", "--triax", (dir / "sim/triax.csv").string(), "--nav", (dir / "sim/nav.csv").string(),
               "--ties", (dir / "sim/ties.csv").string(), "--config", (dir / "cfg.yaml").string(), "--out",
               (dir / "track").string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  for (const char* k : {"triax_in", "triax_used", "nav_in", "rejected", "outputs", "outputs_flagged", "n_observations"})
    EXPECT_TRUE(j.at(k).is_number_integer()) << k << " = " << j.at(k).dump();
  EXPECT_EQ(j.at("filter_kind"), "blackman");
  EXPECT_TRUE(j.at("filter_length_s").is_number()) << j.dump();
  EXPECT_EQ(j.at("filter_length_s").get<double>(), 300.0);
  EXPECT_TRUE(j.at("half_wavelength_m").is_number_float());
  const std::regex number_with_unit(R"(^\s*[-+]?[0-9][0-9.eE+-]*\s*(s|m|mGal|Hz|deg|rad|m/s|mGal/day)\s*$)");
  for (const auto& [key, value] : j.items()) {
    if (value.is_string()) {
      EXPECT_FALSE(std::regex_match(value.get<std::string>(), number_with_unit)) << key << " = " << value;
    }
  }
  fs::remove_all(dir);
}
