// `auvgrav report` on a folder that holds anomaly.nc but not anomaly.csv (netcdf_track.hpp): the same
// sections and points as the same folder with anomaly.csv, and the same evaluation against the truth.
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

  // With the truth: the evaluation section is there, and the same, from either file (the statistics in
  // the page are those of the CSV's evaluation).
  const std::string truth = (dir / "sim" / "truth.csv").string();
  r = run_cli({"report", (dir / "csv_only").string(), "--truth", truth, "--max-points", "400", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto tc = r.json();
  r = run_cli({"report", (dir / "nc_only").string(), "--truth", truth, "--max-points", "400", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto tn = r.json();
  EXPECT_EQ(tc.at("sections"), tn.at("sections"));
  EXPECT_NE(tc.at("sections").get<std::string>().find("evaluation"), std::string::npos) << tc.at("sections");
  EXPECT_EQ(jc.at("sections").get<std::string>().find("evaluation"), std::string::npos) << jc.at("sections");
  const std::string ea = page("csv_only"), eb = page("nc_only");
  EXPECT_NE(ea.find("\"rms_mgal\":"), std::string::npos);
  EXPECT_TRUE(ea == eb) << "the reports with the evaluation differ";
  fs::remove_all(dir);
}
