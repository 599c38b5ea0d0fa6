// `auvgrav report` on a small simulated survey (scenario run): the file is self-contained (no external
// script, style or URL loaded; the CSP forbids the network), the sections and counts match the inputs,
// the display decimation keeps at most the cap, and bad input is refused with the reason.
// The rendering itself is checked in a browser by browser_test.py (report_browser_test).

#include "run_cli.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <unistd.h>

using auvgrav::test::run_cli;
namespace fs = std::filesystem;

namespace {

fs::path root() { return fs::temp_directory_path() / ("auvgrav_report_cli_" + std::to_string(::getpid())); }
struct Cleanup {
  ~Cleanup() {
    std::error_code ec;
    fs::remove_all(root(), ec);
  }
} cleanup;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::size_t count_lines(const fs::path& p) {
  std::ifstream in(p);
  std::size_t n = 0;
  for (std::string l; std::getline(in, l);) ++n;
  return n;
}

}  // namespace

TEST(ReportCli, SelfContainedReportOfASurvey) {
  const fs::path mission = root() / "mission";
  auto r = run_cli({"scenario", "run", std::string(AUVGRAV_SOURCE_DIR) + "/scenarios/survey_lawnmower.yaml", "--seed", "3",
                    "--set", "plan.2.lawnmower.lines=2", "--set", "process.calibration.prior_scenario=", "--out", mission.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::size_t outputs = count_lines(mission / "track" / "anomaly.csv") - 1;
  ASSERT_GT(outputs, 1000u);
  const fs::path html = root() / "r.html";
  r = run_cli({"report", mission.string(), "--out", html.string(), "--max-points", "400", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_EQ(j.at("sections").get<std::string>(), "overview map profile corrections calibration psd evaluation run");
  EXPECT_EQ(j.at("track_points").get<std::size_t>(), outputs);
  // 200 buckets × (min, max) of the anomaly and of its band's two edges, plus the ends: the cap holds.
  EXPECT_LE(j.at("displayed_points").get<std::size_t>(), 3u * 400u + 2u);
  EXPECT_GE(j.at("displayed_points").get<std::size_t>(), 200u);
  EXPECT_EQ(j.at("bytes").get<std::uintmax_t>(), fs::file_size(html));
  EXPECT_FALSE(fs::exists(html.string() + ".partial"));
  const std::string s = slurp(html);
  EXPECT_NE(s.find("Content-Security-Policy\" content=\"default-src 'none'"), std::string::npos);
  EXPECT_NE(s.find("Chart.js v3"), std::string::npos);
  EXPECT_NE(s.find("Leaflet"), std::string::npos);
  // Nothing loaded from elsewhere: no src= or CSS url() to a URL, no <link> (Leaflet's minified code has
  // an href to its home page in the attribution text, which the report does not show; a link is not a load).
  EXPECT_FALSE(std::regex_search(s, std::regex(R"(src\s*=\s*["']?(https?:|//))")));
  EXPECT_FALSE(std::regex_search(s, std::regex(R"(url\(\s*["']?(https?:|//))")));
  EXPECT_EQ(s.find("<link"), std::string::npos);
  // No scratch file left beside it (the evaluation's errors go through an unnamed file).
  for (const auto& e : fs::directory_iterator(root())) EXPECT_NE(e.path().filename().string().rfind(".report", 0), 0u) << e.path();
}

TEST(ReportCli, RefusesWithTheReason) {
  fs::create_directories(root() / "empty");
  auto r = run_cli({"report", (root() / "empty").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("has no anomaly.csv"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
  r = run_cli({"report", (root() / "does-not-exist").string()});
  EXPECT_EQ(r.exit_code, 2);
  r = run_cli({"report", (root() / "empty").string(), "--max-points", "5"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(fs::exists(root() / "empty" / "report.html"));
}
