// `auvgrav crossovers` from the command line: the readers (MGD77T with and without the GMT header, delimited,
// anomaly.csv), refusals naming file and line, and outputs that appear only when complete.

#include "run_cli.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

using auvgrav::test::run_cli;
namespace fs = std::filesystem;

namespace {

struct Tmp {
  fs::path dir = fs::temp_directory_path() / ("auvgrav_crossovers_cli_" + std::to_string(::getpid()));
  Tmp() { fs::create_directories(dir); }
  ~Tmp() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

// An MGD77T record: 26 TAB-separated fields; lat, lon, time (minutes after 06:00), faa, line id.
std::string m77t_record(double lat, double lon, double minutes, double faa, int line) {
  char t[32], la[32], lo[32], fa[32];
  std::snprintf(t, sizeof t, "%.4f", 600.0 + minutes);
  std::snprintf(la, sizeof la, "%.6f", lat);
  std::snprintf(lo, sizeof lo, "%.6f", lon);
  std::snprintf(fa, sizeof fa, "%.3f", faa);
  std::string r = std::string("S1\t0\t20260601\t") + t + "\t" + la + "\t" + lo + "\t3\t";
  for (int i = 7; i <= 21; ++i) r += "\t";  // fields 8..22 (NAV_QUALCO … EOTVOS) nil
  r += std::string(fa) + "\t1\t" + std::to_string(line) + "\t";  // FREEAIR, GRA_QUALCO, LINEID, POINTID nil
  return r;
}

// Two crossing lines (ids 1 east, 2 north) in one MGD77T, faa = 10 + 100·(lon − 5) on line 1, 3 on line 2.
void write_m77t(const fs::path& p, const std::string& head) {
  std::ofstream o(p);
  o << head;
  for (int i = 0; i < 40; ++i) o << m77t_record(63.5, 5.0 + i * 1e-4, i * 0.5, 10 + 100 * (i * 1e-4), 1) << "\n";
  for (int i = 0; i < 40; ++i) o << m77t_record(63.49805 + i * 1e-4, 5.00205, 30 + i * 0.5, 3.0, 2) << "\n";
}

}  // namespace

TEST(CrossoversCli, Mgd77tWithAndWithoutHeaderAgree) {
  Tmp t;
  // GMT/NCEI layout: a line of header field names, the header record, then data.
  write_m77t(t.dir / "gmt.m77t", "SURVEY_ID\tFORMAT_77\tCENTER_ID\nS1\tMGD77T\t\n");
  write_m77t(t.dir / "bare.m77t", "");
  write_m77t(t.dir / "ids.m77t",
             "SURVEY_ID\tTIMEZONE\tDATE\tTIME\tLAT\tLON\tPOS_TYPE\tNAV_QUALCO\tBAT_TTIME\tCORR_DEPTH\tBAT_CPCO\tBAT_TYPCO\t"
             "BAT_QUALCO\tMAG_TOT\tMAG_TOT2\tMAG_RES\tMAG_RESSEN\tMAG_DICORR\tMAG_SDEPTH\tMAG_QUALCO\tGRA_OBS\tEOTVOS\t"
             "FREEAIR\tGRA_QUALCO\tLINEID\tPOINTID\n");
  for (const char* f : {"gmt.m77t", "bare.m77t", "ids.m77t"}) {
    const auto r = run_cli({"crossovers", (t.dir / f).string(), "--kind", "internal", "--out", (t.dir / (std::string("o_") + f)).string(), "--json"});
    ASSERT_EQ(r.exit_code, 0) << f << ": " << r.err;
    const auto j = r.json();
    EXPECT_EQ(j["records"].get<double>(), 80) << f;  // no data record lost to a header
    ASSERT_EQ(j["crossovers"].get<double>(), 1) << f;
    // At lon 5.00205: faa 10 + 0.205 on line 1 (a record every 1e-4°: linear is exact) − 3 on line 2. The
    // internal order (x2sys -Qi): track 1 is the segment reaching further south, the north-going line.
    EXPECT_NEAR(j["coe_mean_mgal"].get<double>(), 3.0 - 10.205, 1e-9) << f;
  }
}

TEST(CrossoversCli, AdjustmentWritesCorrectedTracks) {
  Tmp t;
  write_m77t(t.dir / "a.m77t", "");
  const auto r = run_cli({"crossovers", (t.dir / "a.m77t").string(), "--adjust", "bias", "--huber-k", "0", "--out",
                          (t.dir / "o").string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_NEAR(j["coe_rms_after_mgal"].get<double>(), 0.0, 1e-9);
  std::ifstream s(t.dir / "o" / "summary.json");
  std::stringstream ss;
  ss << s.rdbuf();
  const auto sj = nlohmann::json::parse(ss.str());
  ASSERT_EQ(sj["corrections"].size(), 2u);
  // Σ = 0 datum: corrections ±(10.205 − 3)/2.
  EXPECT_NEAR(std::fabs(sj["corrections"][0]["bias_mgal"].get<double>()), 7.205 / 2, 1e-9);
  EXPECT_NEAR(sj["corrections"][0]["bias_mgal"].get<double>() + sj["corrections"][1]["bias_mgal"].get<double>(), 0.0, 1e-9);
  EXPECT_TRUE(fs::exists(t.dir / "o" / "adjusted" / "a_adjusted.csv"));
  EXPECT_TRUE(fs::exists(t.dir / "o" / "crossovers.csv"));
  for (const auto& e : fs::recursive_directory_iterator(t.dir / "o")) EXPECT_NE(e.path().extension(), ".partial") << e.path();
}

TEST(CrossoversCli, RefusesBadLinesWithFileAndLine) {
  Tmp t;
  {
    std::ofstream o(t.dir / "bad.xyg");
    o << "5.0 63.5 1.0\n5.001 63.5 2.0\n5.002 95.0 3.0\n";
  }
  const auto r = run_cli({"crossovers", (t.dir / "bad.xyg").string(), "--out", (t.dir / "o").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("bad.xyg:3: lat: latitude outside [-90, 90]"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(t.dir / "o" / "summary.json"));
  EXPECT_FALSE(fs::exists(t.dir / "o" / "crossovers.csv"));
  {
    std::ofstream o(t.dir / "bad2.xyg");
    o << "5.0 63.5 1.0\n5.001 63.5 1e\n";
  }
  const auto r2 = run_cli({"crossovers", (t.dir / "bad2.xyg").string(), "--out", (t.dir / "o").string()});
  EXPECT_EQ(r2.exit_code, 1);
  EXPECT_NE(r2.err.find("bad2.xyg:2: value: not a number: '1e'"), std::string::npos) << r2.err;
  const auto r3 = run_cli({"crossovers", (t.dir / "bad2.xyg").string(), "--out", (t.dir / "o").string(), "--kind", "sideways"});
  EXPECT_EQ(r3.exit_code, 2);
}
