// `auvgrav convert` (CSV → AUVGRAV1 binary) end to end: `process` on the converted files gives the
// same track, byte for byte, as on the CSV files; bad lines are skipped, counted and named; refusals.
#include "run_cli.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

using auvgrav::test::run_cli;
namespace fs = std::filesystem;

namespace {
const std::string kScenario = std::string(AUVGRAV_SOURCE_DIR) + "/tests/data/scenarios/short_survey.yaml";
const char* kInstallation = "mount_pitch_deg: 0.3\nmount_roll_deg: -0.2\nmount_yaw_deg: 0.5\nlever_arm_m: [0.0, 0.5, -0.2]\n";

struct Dir {
  fs::path dir = fs::temp_directory_path() / ("auvgrav_convert_test_" + std::to_string(::getpid()));
  Dir() {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Dir() { fs::remove_all(dir); }
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

TEST(CliConvert, ProcessOnConvertedFilesGivesTheSameTrack) {
  Dir d;
  auto r = run_cli({"simulate", kScenario, "--out", (d.dir / "sim").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path sim = d.dir / "sim";
  r = run_cli({"convert", "--triax", (sim / "triax.csv").string(), "--out", (d.dir / "triax.bin").string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto jt = r.json();
  EXPECT_GT(jt["samples_written"].get<double>(), 1000);
  EXPECT_EQ(jt["samples_written"].get<double>(), jt["lines_read"].get<double>());
  EXPECT_EQ(jt["bad_lines"].get<double>(), 0);
  // 16-byte header + 56 bytes per triax record.
  EXPECT_EQ(fs::file_size(d.dir / "triax.bin"), 16 + 56 * jt["samples_written"].get<std::uintmax_t>());
  r = run_cli({"convert", "--nav", (sim / "nav.csv").string(), "--out", (d.dir / "nav.bin").string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(fs::file_size(d.dir / "nav.bin"), 16 + 84 * r.json()["samples_written"].get<std::uintmax_t>());
  EXPECT_FALSE(fs::exists(d.dir / "nav.bin.partial"));

  std::ofstream(d.dir / "cfg.yaml") << kInstallation << "calibration: {fit: ties, drift_rate: false, thermal: false}\n"
                                    << "filter: {length_s: 300, output_interval_s: 10}\n";
  const std::string cfg = (d.dir / "cfg.yaml").string(), ties = (sim / "ties.csv").string();
  r = run_cli({"process", "--triax", (sim / "triax.csv").string(), "--nav", (sim / "nav.csv").string(), "--ties", ties,
               "--config", cfg, "--out", (d.dir / "csv").string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto jc = r.json();
  r = run_cli({"process", "--triax", (d.dir / "triax.bin").string(), "--nav", (d.dir / "nav.bin").string(), "--ties",
               ties, "--config", cfg, "--out", (d.dir / "bin").string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto jb = r.json();
  EXPECT_EQ(jc["triax_in"], jb["triax_in"]);
  EXPECT_EQ(jc["outputs"], jb["outputs"]);
  for (const char* f : {"anomaly.csv", "anomaly.geojson", "anomaly.m77t", "calibration.json"}) {
    const std::string a = slurp(d.dir / "csv" / f), b = slurp(d.dir / "bin" / f);
    EXPECT_FALSE(a.empty()) << f;
    EXPECT_TRUE(a == b) << f << " differs between CSV and binary input";
  }
  // The pass-1 navigation copy is gone after the run.
  for (const auto& e : fs::directory_iterator(d.dir / "csv"))
    EXPECT_EQ(e.path().filename().string().rfind(".nav_pass1", 0), std::string::npos) << e.path();
}

TEST(CliConvert, BadLinesSkippedCountedAndNamedRefusals) {
  Dir d;
  const fs::path csv = d.dir / "triax.csv";
  std::ofstream(csv) << "time,ax_mps2,ay_mps2,az_mps2,v_mps2,temp_degC\n"
                     << "2026-01-01T00:00:00Z,0.1,0.2,9.8,9.80255,4.5\n"
                     << "2026-01-01T00:00:01Z,0.1,0.2 m/s2,9.8,9.80255,4.5\n"
                     << "2026-01-01T00:00:02Z,0.1,0.2,9.8,9.80255,4.5\n";
  const std::string out = (d.dir / "triax.bin").string();
  auto r = run_cli({"convert", "--triax", csv.string(), "--out", out, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_EQ(j["lines_read"].get<double>(), 3);
  EXPECT_EQ(j["samples_written"].get<double>(), 2);
  EXPECT_EQ(j["bad_trailing_text"].get<double>(), 1);
  EXPECT_NE(j["bad_line_1"].get<std::string>().find(csv.string() + ":3:"), std::string::npos) << j.dump();
  EXPECT_EQ(fs::file_size(out), 16u + 2u * 56u);
  // A binary input, a nav header given as triax, a bad --column, neither stream.
  EXPECT_EQ(run_cli({"convert", "--triax", out, "--out", (d.dir / "x.bin").string()}).exit_code, 2);
  r = run_cli({"convert", "--nav", csv.string(), "--out", (d.dir / "x.bin").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("missing nav column"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d.dir / "x.bin"));
  EXPECT_FALSE(fs::exists(d.dir / "x.bin.partial"));
  EXPECT_EQ(run_cli({"convert", "--triax", csv.string(), "--column", "time", "--out", (d.dir / "x.bin").string()}).exit_code, 2);
  EXPECT_EQ(run_cli({"convert", "--out", (d.dir / "x.bin").string()}).exit_code, 2);
  // A column map: the same file with a foreign time column name.
  const fs::path foreign = d.dir / "foreign.csv";
  std::ofstream(foreign) << "stamp,ax_mps2,ay_mps2,az_mps2,v_mps2,temp_degC\n"
                         << "2026-01-01T00:00:00Z,0.1,0.2,9.8,9.80255,4.5\n";
  r = run_cli({"convert", "--triax", foreign.string(), "--column", "time=stamp", "--out", (d.dir / "f.bin").string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.json()["samples_written"].get<double>(), 1);
}
