// `auvgrav psd` against scipy.signal.welch: the one-sided cases of scipy's own TestWelch
// (tests/data/reference/scipy_welch_reference.json, copied from shared/reference/test-vectors; tolerance
// from the file: atol 1e-7, rtol 1e-7, plus scipy 1.10.1's own printed values to 1e-11), written as triax
// files at 1 Hz and read back through the CLI's CSV and JSON outputs. The two-sided case is not a CLI
// option (the command is one-sided, as physics.md §6 says) and is checked in tests/engine/psd_test.cpp.

#include "run_cli.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

using auvgrav::test::run_cli;
namespace fs = std::filesystem;

namespace {

fs::path scratch_root() { return fs::temp_directory_path() / ("auvgrav_psd_cli_" + std::to_string(::getpid())); }
struct RemoveScratch {
  ~RemoveScratch() {
    std::error_code ec;
    fs::remove_all(scratch_root(), ec);
  }
} remove_scratch;

fs::path scratch(const std::string& name) {
  const fs::path d = scratch_root() / name;
  fs::create_directories(d);
  return d;
}

// A triax file at 1 Hz from t = 1.78e9 s: ax = x, ay = 2x (PSD ×4), az = x + 9.8 (the mean is removed per
// segment), v = x. Optional gap: the samples from index gap_at on are shifted by gap_s.
std::string write_triax(const fs::path& dir, const std::vector<double>& x, std::size_t gap_at = 0, double gap_s = 0) {
  const fs::path p = dir / "triax.csv";
  std::ofstream o(p);
  o << "time,ax_mps2,ay_mps2,az_mps2,v_mps2,temp_degC,seq,status\n";
  char buf[256];
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double t = 1.78e9 + static_cast<double>(i) + (gap_at > 0 && i >= gap_at ? gap_s : 0.0);
    std::snprintf(buf, sizeof buf, "%.1f,%.17g,%.17g,%.17g,%.17g,20,%zu,0\n", t, x[i], 2 * x[i], x[i] + 9.8, x[i], i);
    o << buf;
  }
  return p.string();
}

std::vector<std::vector<std::string>> read_csv(const std::string& path, std::string& header) {
  std::ifstream in(path);
  std::getline(in, header);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) f.push_back(c);
    if (!line.empty() && line.back() == ',') f.emplace_back();
    rows.push_back(f);
  }
  return rows;
}

nlohmann::json reference() {
  std::ifstream in(std::string(AUVGRAV_REFERENCE_DIR) + "/scipy_welch_reference.json");
  EXPECT_TRUE(in);
  return nlohmann::json::parse(in);
}

}  // namespace

TEST(PsdCli, MatchesScipyWelchOneSidedCases) {
  const auto ref = reference();
  std::vector<std::string> checked;
  for (const auto& c : ref.at("cases")) {
    const auto& kw = c.at("kwargs");
    if (kw.contains("return_onesided") && !kw.at("return_onesided").get<bool>()) continue;  // see the file comment
    const std::string name = c.at("name");
    SCOPED_TRACE(name);
    checked.push_back(name);
    const auto x = c.at("x").get<std::vector<double>>();
    const fs::path dir = scratch(name);
    const std::string triax = write_triax(dir, x);
    std::vector<std::string> args = {"psd", "--triax", triax, "--axis", "all", "--nperseg",
                                     std::to_string(kw.at("nperseg").get<int>()), "--out", (dir / "psd.csv").string(), "--json"};
    if (kw.contains("noverlap")) args.insert(args.end(), {"--noverlap", std::to_string(kw.at("noverlap").get<int>())});
    const bool spectrum = kw.value("scaling", std::string("density")) == "spectrum";
    if (spectrum) args.insert(args.end(), {"--scaling", "spectrum"});
    const auto r = run_cli(args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = r.json();
    EXPECT_EQ(j.at("fs_hz").get<double>(), 1.0);
    EXPECT_EQ(j.at("window").get<std::string>(), "hann (periodic)");
    EXPECT_EQ(j.at("unit").get<std::string>(), spectrum ? "m2/s4" : "m2/s4/Hz");
    EXPECT_EQ(j.at("nperseg").get<int>(), kw.at("nperseg").get<int>());
    EXPECT_EQ(j.at("noverlap").get<int>(), kw.contains("noverlap") ? kw.at("noverlap").get<int>() : kw.at("nperseg").get<int>() / 2);

    std::string header;
    const auto rows = read_csv((dir / "psd.csv").string(), header);
    const std::string u = spectrum ? "_m2_per_s4" : "_m2_per_s4_per_hz";
    EXPECT_EQ(header, "f_hz,psd_x" + u + ",psd_x_db,psd_y" + u + ",psd_y_db,psd_z" + u + ",psd_z_db,psd_v" + u + ",psd_v_db");
    const auto ef = c.at("expected_f").get<std::vector<double>>();
    const auto ep = c.at("expected_psd").get<std::vector<double>>();
    const auto sp = c.at("scipy_1_10_1_psd").get<std::vector<double>>();
    ASSERT_EQ(rows.size(), ef.size());
    double atol = 1e-7;
    if (c.value("note", std::string()).find("atol=1e-12") != std::string::npos) atol = 1e-12;
    for (std::size_t k = 0; k < rows.size(); ++k) {
      ASSERT_EQ(rows[k].size(), 9u) << "row " << k;
      EXPECT_NEAR(std::stod(rows[k][0]), ef[k], 1e-15) << "bin " << k;
      // Axis x, z (offset 9.8 removed with the mean) and v carry x itself; y = 2x has 4× the PSD.
      for (std::size_t col : {1u, 5u, 7u}) {
        const double p = std::stod(rows[k][col]);
        EXPECT_NEAR(p, ep[k], atol + 1e-7 * std::fabs(ep[k])) << "bin " << k << " col " << col;
        EXPECT_NEAR(p, sp[k], 1e-11 + 1e-11 * std::fabs(sp[k])) << "bin " << k << " col " << col;
        if (sp[k] > 0) EXPECT_NEAR(std::stod(rows[k][col + 1]), 10 * std::log10(sp[k]), 1e-9) << "dB, bin " << k;
        else EXPECT_TRUE(rows[k][col + 1].empty()) << "a PSD of 0 has no dB value";
      }
      EXPECT_NEAR(std::stod(rows[k][3]), 4 * ep[k], 4 * (atol + 1e-7 * std::fabs(ep[k]))) << "bin " << k;
    }
  }
  EXPECT_EQ(checked, (std::vector<std::string>{"real_onesided_even", "real_onesided_odd", "real_spectrum_scaling", "nondefault_noverlap"}));
}

// A gap in the time stamps ends the segment: two copies of scipy's 16-sample case, 10 s apart, give the
// PSD of one copy (each yields the same 3 segments of 8 with 4 overlapping) and one break.
TEST(PsdCli, SegmentsNeverSpanAGap) {
  const auto ref = reference();
  const auto& c = ref.at("cases").at(0);
  ASSERT_EQ(c.at("name").get<std::string>(), "real_onesided_even");
  auto x = c.at("x").get<std::vector<double>>();
  const std::size_t n = x.size();
  x.insert(x.end(), x.begin(), x.begin() + static_cast<std::ptrdiff_t>(n));
  const fs::path dir = scratch("gap");
  const std::string triax = write_triax(dir, x, n, 10.0);
  const auto r = run_cli({"psd", "--triax", triax, "--nperseg", "8", "--out", (dir / "psd.json").string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.json().at("breaks_gap").get<int>(), 1);
  EXPECT_EQ(r.json().at("segments").get<int>(), 6);
  std::ifstream in(dir / "psd.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j.at("db_reference").get<std::string>(), "dB re 1 (m/s2)^2/Hz");
  EXPECT_EQ(j.at("overlap_fraction").get<double>(), 0.5);
  const auto p = j.at("axes").at("v").at("psd").get<std::vector<double>>();
  const auto sp = c.at("scipy_1_10_1_psd").get<std::vector<double>>();
  ASSERT_EQ(p.size(), sp.size());
  for (std::size_t k = 0; k < p.size(); ++k) EXPECT_NEAR(p[k], sp[k], 1e-11 + 1e-11 * sp[k]) << "bin " << k;
}

TEST(PsdCli, RefusesBadInputWithTheReason) {
  const fs::path dir = scratch("bad");
  const std::string triax = write_triax(dir, std::vector<double>(40, 1.0));
  auto r = run_cli({"psd", "--triax", triax, "--axis", "w"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("axis 'w'"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
  r = run_cli({"psd", "--triax", triax, "--noverlap", "4"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  r = run_cli({"psd", "--triax", triax, "--out", (dir / "psd.txt").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(".csv or .json"), std::string::npos) << r.err;
  r = run_cli({"psd", "--triax", triax, "--nperseg", "64"});  // 40 samples: no complete segment
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("longest run without a gap: 40 samples"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "psd.txt"));
}
