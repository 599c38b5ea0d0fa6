// `auvgrav report` on a folder that holds anomaly.nc but not anomaly.csv (netcdf_track.hpp): the same
// sections and points as the same folder with anomaly.csv; the evaluation, which reads the CSV, is said to
// be missing rather than run.
#include "run_cli.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

using auvgrav::test::run_cli;
namespace fs = std::filesystem;

TEST(ReportNetcdf, AFolderWithAnomalyNcOnlyGivesTheSameReport) {
  const fs::path dir = fs::temp_directory_path() / ("auvgrav_report_nc_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::string src = AUVGRAV_SOURCE_DIR;
  auto r = run_cli({"simulate", src + "/tests/data/scenarios/short_survey.yaml", "--out", (dir / "sim").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_cli({"process", "--triax", (dir / "sim" / "triax.csv").string(), "--nav", (dir / "sim" / "nav.csv").string(),
               "--ties", (dir / "sim" / "ties.csv").string(), "--out", (dir / "track").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Two copies away from the simulation (no truth found): one with the CSV only, one with the NetCDF only.
  for (const char* d : {"csv_only", "nc_only"}) fs::create_directories(dir / d);
  for (const auto& e : fs::directory_iterator(dir / "track")) {
    const std::string n = e.path().filename().string();
    if (n != "anomaly.nc") fs::copy_file(e.path(), dir / "csv_only" / n);
    if (n != "anomaly.csv") fs::copy_file(e.path(), dir / "nc_only" / n);
  }
  r = run_cli({"report", (dir / "csv_only").string(), "--max-points", "400", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto jc = r.json();
  r = run_cli({"report", (dir / "nc_only").string(), "--max-points", "400", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto jn = r.json();
  EXPECT_GT(jc.at("track_points").get<std::size_t>(), 50u);
  for (const char* k : {"sections", "track_points", "displayed_points"}) EXPECT_EQ(jc.at(k), jn.at(k)) << k;
  // The page itself: byte for byte the same once the folder names and the generation time are set aside
  // (the chart data, the corrections, the calibration: all read from anomaly.nc instead of anomaly.csv).
  const auto page = [&](const char* d) {
    std::ifstream in(dir / d / "report.html");
    std::string s((std::istreambuf_iterator<char>(in)), {});
    for (std::size_t p; (p = s.find(d)) != std::string::npos;) s.replace(p, std::strlen(d), "DIR");
    return std::regex_replace(s, std::regex(R"("generated":"[^"]*")"), "");
  };
  const std::string pa = page("csv_only"), pb = page("nc_only");
  EXPECT_GT(pa.size(), 10000u);
  EXPECT_TRUE(pa == pb) << "the reports differ";
  fs::remove_all(dir);
}
