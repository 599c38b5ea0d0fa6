// `process` fails (exit 1) instead of exiting 0 with nothing, names the real cause (also when the tie fit
// is the first to find no data), and leaves no output file (io/input_checks.hpp).
#include "../support/files.hpp"
#include "run_cli.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

using auvgrav::test::run_cli;
using auvgrav::test::TempDir;
namespace fs = std::filesystem;

namespace {

struct Mission {
  TempDir tmp{"process_checks", "mission"};
  Mission() {
    const auto r = run_cli({"simulate", std::string(AUVGRAV_SOURCE_DIR) + "/tests/data/scenarios/short_survey.yaml",
                            "--out", tmp / "sim"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    std::ifstream in(tmp / "sim/triax.csv");
    std::string header, line;
    std::getline(in, header);
    std::vector<std::string> rows;
    while (std::getline(in, line)) rows.push_back(line);
    std::ofstream(tmp / "empty.csv") << header << "\n";
    std::ofstream rev(tmp / "reversed.csv");
    rev << header << "\n";
    for (auto it = rows.rbegin(); it != rows.rend(); ++it) rev << *it << "\n";
    // Local time written as +02:00 while the navigation is in Z: every triax sample 2 h off.
    std::ofstream tz(tmp / "tz.csv");
    tz << header << "\n";
    for (std::string row : rows) tz << row.replace(row.find("Z,"), 1, "+02:00") << "\n";
  }
};
const Mission& mission() {
  static Mission m;
  return m;
}

struct Case {
  const char* triax;
  const char* expect;
};
const Case kCases[] = {
    {"empty.csv", "no triax samples: '"},
    {"reversed.csv", "the triax times run backwards (1728 of 1728 steps go back"},
    {"tz.csv", "all 1729 triax samples are outside the navigation's time span (triax 2026-02-28T22:00:00"},
};

}  // namespace

TEST(CliProcessChecks, UnusableInputsFailWithTheCauseAndLeaveNoFiles) {
  const auto& m = mission();
  for (const Case& c : kCases) {
    for (const char* fit : {"none", "ties"}) {
      const fs::path out = m.tmp.path / (std::string("out_") + c.triax + "_" + fit);
      const auto r = run_cli({"process", "--triax", m.tmp / c.triax, "--nav", m.tmp / "sim/nav.csv", "--ties",
                              m.tmp / "sim/ties.csv", "--fit", fit, "--out", out.string()});
      EXPECT_EQ(r.exit_code, 1) << c.triax << " fit " << fit << ": " << r.out;
      EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.triax << " fit " << fit << ": " << r.err;
      EXPECT_TRUE(r.out.empty()) << r.out;
      std::size_t files = 0;
      if (fs::exists(out)) files = static_cast<std::size_t>(std::distance(fs::directory_iterator(out), {}));
      EXPECT_EQ(files, 0u) << c.triax << " fit " << fit << ": a failed run left files";
    }
  }
}

TEST(CliProcessChecks, ATieFitThatFindsNoDataBlamesTheTimeZoneNotTheTies) {
  const auto& m = mission();
  const auto r = run_cli({"process", "--triax", m.tmp / "tz.csv", "--nav", m.tmp / "sim/nav.csv", "--ties",
                          m.tmp / "sim/ties.csv", "--fit", "ties", "--out", m.tmp / "out_tz_fit"});
  ASSERT_EQ(r.exit_code, 1);
  // The cause first; the fit's own message after it.
  const auto cause = r.err.find("another time zone");
  const auto ties = r.err.find("tie windows");
  ASSERT_NE(cause, std::string::npos) << r.err;
  EXPECT_TRUE(ties == std::string::npos || cause < ties) << r.err;
}

// A calibration without a tie of this mission is carried from its own data (a bench's, days before):
// its level may have changed since (drift::carried_from_bench). Taken as it was, the main job's mission
// without its ties was 4.7 mGal off with a sigma of 0.17 mGal and no flag. Now: a warning, every output
// flagged calibration provisional (256), and the 5-mGal level change in its sigma.
TEST(CliProcessChecks, ACalibrationWithoutTiesIsProvisionalAndSaysSo) {
  const auto& m = mission();
  const auto fitted = run_cli({"process", "--triax", m.tmp / "sim/triax.csv", "--nav", m.tmp / "sim/nav.csv", "--ties",
                               m.tmp / "sim/ties.csv", "--out", m.tmp / "out_tied"});
  ASSERT_EQ(fitted.exit_code, 0) << fitted.err;
  const auto r = run_cli({"process", "--triax", m.tmp / "sim/triax.csv", "--nav", m.tmp / "sim/nav.csv",
                          "--calibration", m.tmp / "out_tied/calibration.json", "--out", m.tmp / "out_untied"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("no ties (--ties): the given calibration is carried to this mission with b0 +- 5 mGal"),
            std::string::npos)
      << r.err;
  const auto split = [](const std::string& line) {
    std::vector<std::string> f;
    for (std::size_t a = 0, b; a <= line.size(); a = b + 1) {
      b = std::min(line.find(',', a), line.size());
      f.push_back(line.substr(a, b - a));
    }
    return f;
  };
  std::ifstream in(m.tmp / "out_untied/anomaly.csv");
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> names = split(line);
  const auto col = [&](const char* n) {
    return static_cast<std::size_t>(std::find(names.begin(), names.end(), n) - names.begin());
  };
  const std::size_t i_sigma = col("sigma_mgal"), i_flags = col("flags");
  ASSERT_LT(i_flags, names.size());
  int rows = 0, provisional = 0, wide = 0;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = split(line);
    ++rows;
    if (std::stoul(f[i_flags]) & 256u) ++provisional;
    if (std::stod(f[i_sigma]) >= 5.0) ++wide;
  }
  ASSERT_GT(rows, 10);
  EXPECT_EQ(provisional, rows);
  EXPECT_EQ(wide, rows);
}
