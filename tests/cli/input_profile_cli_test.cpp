// `auvgrav process` on real loggers' layouts through the shipped input profiles (README "Real loggers' files"): the
// simulated mission's nav.csv is rewritten as VectorNav $VNINS sentences (GPS week + seconds of week,
// NED velocities, altitude, NMEA checksums) and its triax.csv as the whitespace FRD micro-g / kelvin logger
// layout of io/formats/profiles/triax_logger_frd.yaml; processing those must give the anomaly of the native
// CSV within 0.001 mGal, row for row. The rewriting here uses its own arithmetic (GPS − UTC = 18 s in
// 2026, the NMEA XOR), not the reader's code.
#include "run_cli.hpp"

#include "auvgrav/models/time.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using auvgrav::test::run_cli;
namespace fs = std::filesystem;

namespace {

const std::string kSrc = AUVGRAV_SOURCE_DIR;
const char* kInstallation = "mount_pitch_deg: 0.3\nmount_roll_deg: -0.2\nmount_yaw_deg: 0.5\nlever_arm_m: [0.0, 0.5, -0.2]\n";

std::vector<std::string> split(const std::string& s, char c) {
  std::vector<std::string> v;
  std::stringstream in(s);
  std::string f;
  while (std::getline(in, f, c)) v.push_back(f);
  return v;
}

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int col(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
};
Table read_csv(const fs::path& p) {
  Table t;
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  t.header = split(line, ',');
  while (std::getline(in, line))
    if (!line.empty()) t.rows.push_back(split(line, ','));
  return t;
}

std::string g17(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

// nav.csv → $VNINS lines (and one other sentence between them, which the profile passes over).
void write_vnins(const fs::path& nav_csv, const fs::path& out) {
  const Table t = read_csv(nav_csv);
  std::ofstream o(out);
  const int it = t.col("time"), la = t.col("lat_deg"), lo = t.col("lon_deg"), de = t.col("depth_m"),
            ve = t.col("v_east_mps"), vn = t.col("v_north_mps"), vu = t.col("v_up_mps"), hd = t.col("heading_deg"),
            pi = t.col("pitch_deg"), ro = t.col("roll_deg");
  for (std::size_t k = 0; k < t.rows.size(); ++k) {
    const auto& r = t.rows[k];
    const std::int64_t unix_ns = auvgrav::models::parse_iso8601_utc_ns(r[it]);
    const std::int64_t gps_ns = unix_ns - 315964800LL * 1000000000LL + 18LL * 1000000000LL;  // GPS − UTC = 18 s
    const std::int64_t week_ns = 604800LL * 1000000000LL;
    const std::int64_t week = gps_ns / week_ns, sow_ns = gps_ns % week_ns;
    char tow[40];
    std::snprintf(tow, sizeof tow, "%lld.%09lld", static_cast<long long>(sow_ns / 1000000000),
                  static_cast<long long>(sow_ns % 1000000000));
    std::string body = "VNINS," + std::string(tow) + "," + std::to_string(week) + ",0206," + r[hd] + "," + r[pi] + "," +
                       r[ro] + "," + r[la] + "," + r[lo] + "," + g17(-std::stod(r[de])) + "," + r[vn] + "," + r[ve] +
                       "," + g17(-std::stod(r[vu])) + ",0.1,0.5,0.05";
    unsigned x = 0;
    for (const char c : body) x ^= static_cast<unsigned char>(c);
    char cs[8];
    std::snprintf(cs, sizeof cs, "*%02X", x);
    o << "$" << body << cs << "\r\n";
    if (k == 1) o << "$VNYMR,+010.071,-002.152,+000.879,+0.2159,-0.0316,+0.4975,-00.345,+00.157,-09.801,0,0,0*00\r\n";
  }
}

// triax.csv → the FRD micro-g logger layout: forward = our Y, right = our X, down = −our Z; K; V, SEQ, STATUS.
void write_frd_log(const fs::path& triax_csv, const fs::path& out) {
  const Table t = read_csv(triax_csv);
  std::ofstream o(out);
  o << "# triax logger export\nUTC AX_F AY_R AZ_D V T_K SEQ STATUS\n";
  const double ug = 9.80665e-6;
  const int it = t.col("time"), ax = t.col("ax_mps2"), ay = t.col("ay_mps2"), az = t.col("az_mps2"), v = t.col("v_mps2"),
            te = t.col("temp_degC"), sq = t.col("seq"), st = t.col("status");
  for (const auto& r : t.rows) {
    std::string time = r[it];
    time[10] = '_';
    if (time.back() == 'Z') time.pop_back();
    o << time << "  " << g17(std::stod(r[ay]) / ug) << " " << g17(std::stod(r[ax]) / ug) << "\t"
      << g17(-std::stod(r[az]) / ug) << " " << g17(std::stod(r[v]) / ug) << " " << g17(std::stod(r[te]) + 273.15) << " "
      << r[sq] << " " << r[st] << "\n";
  }
}

}  // namespace

TEST(CliInputProfile, ShippedProfilesGiveTheNativeAnomaly) {
  const fs::path dir = fs::temp_directory_path() / ("auvgrav_input_profile_cli_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  auto r = run_cli({"simulate", kSrc + "/tests/data/scenarios/short_survey.yaml", "--out", (dir / "sim").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ofstream(dir / "cfg.yaml") << kInstallation << "calibration: {fit: ties, drift_rate: false, thermal: false}\n"
                                  << "filter: {length_s: 300, output_interval_s: 10}\n";
  write_vnins(dir / "sim" / "nav.csv", dir / "nav_vnins.txt");
  write_frd_log(dir / "sim" / "triax.csv", dir / "triax_frd.txt");
  const std::vector<std::string> common = {"--ties", (dir / "sim" / "ties.csv").string(), "--config",
                                           (dir / "cfg.yaml").string(), "--json"};
  auto native = common;
  native.insert(native.begin(), {"process", "--triax", (dir / "sim" / "triax.csv").string(), "--nav",
                                 (dir / "sim" / "nav.csv").string(), "--out", (dir / "native").string()});
  r = run_cli(native);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto jn = r.json();
  auto prof = common;
  prof.insert(prof.begin(), {"process", "--triax", (dir / "triax_frd.txt").string(), "--nav",
                             (dir / "nav_vnins.txt").string(), "--input-profile",
                             kSrc + "/io/formats/profiles/vectornav_vnins.yaml", "--input-profile",
                             kSrc + "/io/formats/profiles/triax_logger_frd.yaml", "--column", "v_mps2=V[ug]",
                             "--column", "seq=SEQ", "--column", "status=STATUS", "--out", (dir / "profiled").string()});
  r = run_cli(prof);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto jp = r.json();
  EXPECT_EQ(jp["triax_in"], jn["triax_in"]);
  EXPECT_EQ(jp["nav_in"], jn["nav_in"]);
  EXPECT_GT(jn["outputs"].get<double>(), 50);

  const Table a = read_csv(dir / "native" / "anomaly.csv"), b = read_csv(dir / "profiled" / "anomaly.csv");
  ASSERT_EQ(a.header, b.header);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  const int ti = a.col("time"), an = a.col("anomaly_mgal"), go = a.col("g_obs_mgal"), fl = a.col("flags");
  double max_diff = 0;
  for (std::size_t i = 0; i < a.rows.size(); ++i) {
    ASSERT_EQ(a.rows[i][ti], b.rows[i][ti]) << "row " << i;
    EXPECT_EQ(a.rows[i][fl], b.rows[i][fl]) << "row " << i;
    for (const int c : {an, go}) {
      const double d = std::fabs(std::stod(a.rows[i][c]) - std::stod(b.rows[i][c]));
      max_diff = std::max(max_diff, d);
      EXPECT_LE(d, 0.001) << a.header[c] << " row " << i << ": " << a.rows[i][c] << " vs " << b.rows[i][c];
    }
  }
  std::cout << "max |native - profiled| = " << max_diff << " mGal over " << a.rows.size() << " rows\n";

  // The same file without the FRD switch is read, but wrongly: Z down taken as up puts the anomaly off by ~2 g.
  auto wrong = prof;
  for (auto& s : wrong)
    if (s.find("triax_logger_frd.yaml") != std::string::npos) {
      std::ofstream(dir / "rfu.yaml") << "stream: triax\ndelimiter: whitespace\ncomment: \"#\"\n"
                                      << "time: {format: strftime, column: UTC, pattern: \"%Y-%m-%d_%H:%M:%S\"}\n"
                                      << "columns: {ax_mps2: \"AX_F[ug]\", ay_mps2: \"AY_R[ug]\", az_mps2: \"AZ_D[ug]\","
                                      << " temp_degC: {column: T_K, unit: K}}\n";
      s = (dir / "rfu.yaml").string();
    }
  for (auto& s : wrong)
    if (s == (dir / "profiled").string()) s = (dir / "wrong").string();
  r = run_cli(wrong);
  ASSERT_EQ(r.exit_code, 0) << r.err;  // read without complaint: the switch is the profile's to state
  const Table w = read_csv(dir / "wrong" / "anomaly.csv");
  ASSERT_FALSE(w.rows.empty());
  // (The tie's b0 takes the level; the motion terms, projected on the wrong axis, stay: hundreds of mGal,
  // and the epochs where they swing furthest are rejected as outliers.)
  EXPECT_GT(std::fabs(std::stod(w.rows[w.rows.size() / 2][an]) - std::stod(a.rows[a.rows.size() / 2][an])), 300.0);
  EXPECT_GT(r.json()["rejected"].get<double>(), 10.0) << r.out;

  // `convert` takes the same profiles and columns: the AUVGRAV1 files it writes give process exactly the
  // samples the profiled read gave (the same anomaly.csv, every field as text), and it says which profile.
  r = run_cli({"convert", "--nav", (dir / "nav_vnins.txt").string(), "--input-profile",
               kSrc + "/io/formats/profiles/vectornav_vnins.yaml", "--out", (dir / "nav.bin").string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.json()["samples_written"], jp["nav_in"]);
  EXPECT_EQ(r.json()["input_profile"], kSrc + "/io/formats/profiles/vectornav_vnins.yaml");
  r = run_cli({"convert", "--triax", (dir / "triax_frd.txt").string(), "--input-profile",
               kSrc + "/io/formats/profiles/triax_logger_frd.yaml", "--column", "v_mps2=V[ug]", "--column", "seq=SEQ",
               "--column", "status=STATUS", "--out", (dir / "triax.bin").string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.json()["samples_written"], jp["triax_in"]);
  auto bin = common;
  bin.insert(bin.begin(), {"process", "--triax", (dir / "triax.bin").string(), "--nav", (dir / "nav.bin").string(),
                           "--out", (dir / "from_bin").string()});
  r = run_cli(bin);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Table c = read_csv(dir / "from_bin" / "anomaly.csv");
  EXPECT_EQ(c.header, b.header);
  EXPECT_EQ(c.rows, b.rows);
  // A profile of the other stream, or a column of the other stream, is refused with the reason.
  r = run_cli({"convert", "--triax", (dir / "triax_frd.txt").string(), "--input-profile",
               kSrc + "/io/formats/profiles/vectornav_vnins.yaml", "--out", (dir / "x.bin").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("is a nav profile"), std::string::npos) << r.err;
  r = run_cli({"convert", "--triax", (dir / "triax_frd.txt").string(), "--input-profile",
               kSrc + "/io/formats/profiles/triax_logger_frd.yaml", "--column", "nav:depth_m=Z*-1", "--out",
               (dir / "x.bin").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("a nav column"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "x.bin"));
  fs::remove_all(dir);
}

TEST(CliInputProfile, BadOptionsAreRefusedWithTheReason) {
  const std::string t = kSrc + "/tests/data/inputs/vnins_sample.txt";
  auto r = run_cli({"process", "--triax", t, "--nav", t, "--column", "time=T", "--out", "/nonexistent/x"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("time"), std::string::npos) << r.err;
  const fs::path bad = fs::temp_directory_path() / ("auvgrav_bad_profile_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(bad) << "stream: nav\nvelocity_fram: ned\n";
  r = run_cli({"process", "--triax", t, "--nav", t, "--input-profile", bad.string(), "--out", "/nonexistent/x"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find(":2"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("velocity_frame"), std::string::npos) << r.err;
  fs::remove(bad);
}
