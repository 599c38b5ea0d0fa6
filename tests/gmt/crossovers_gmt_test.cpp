// `auvgrav crossovers` against GMT's own x2sys_cross (GMT 6 from Debian: tools/install-deps.sh installs
// gmt), on the same tracks: MGD77T written by auvgrav's track writers, MGD77T written by GMT
// (mgd77convert), lon/lat/z text tracks (x2sys geoz, external and internal), and tracks across ±180°.
// Counts must be equal and every COE within 0.01 mGal, with linear and with Akima interpolation.
// x2sys_cross runs with -D (crossings in lon/lat, no polar projection), as auvgrav does.

#include "auvgrav/engine/track.hpp"
#include "auvgrav/io/formats/track_writers.hpp"
#include "run_cli.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

using auvgrav::test::run_cli;
namespace fs = std::filesystem;

namespace {

struct Tmp {
  fs::path dir = fs::temp_directory_path() / ("auvgrav_crossovers_gmt_" + std::to_string(::getpid()));
  Tmp() { fs::create_directories(dir); }
  ~Tmp() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

int sh(const std::string& cmd) { return std::system(cmd.c_str()); }

struct Xover {
  double lon, lat, coe;
};

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> f;
  std::stringstream ss(s);
  for (std::string x; std::getline(ss, x, sep);) f.push_back(x);
  return f;
}

// x2sys_cross text output: the "# lon lat ... <field>_X" header, then data records.
std::vector<Xover> read_gmt(const fs::path& p, const std::string& field) {
  std::ifstream in(p);
  std::vector<Xover> out;
  int ilon = -1, ilat = -1, ix = -1;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("# lon", 0) == 0) {
      auto f = split(line.substr(2), '\t');
      for (int i = 0; i < static_cast<int>(f.size()); ++i) {
        if (f[i] == "lon") ilon = i;
        if (f[i] == "lat") ilat = i;
        if (f[i] == field + "_X") ix = i;
      }
      continue;
    }
    if (line.empty() || line[0] == '#' || line[0] == '>') continue;
    auto f = split(line, '\t');
    if (ilon < 0 || ix < 0) ADD_FAILURE() << "no header in " << p;
    out.push_back({std::stod(f[ilon]), std::stod(f[ilat]), std::stod(f[ix])});
  }
  return out;
}

std::vector<Xover> read_ours(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  auto h = split(line, ',');
  int ilon = -1, ilat = -1, ic = -1;
  for (int i = 0; i < static_cast<int>(h.size()); ++i) {
    if (h[i] == "lon_deg") ilon = i;
    if (h[i] == "lat_deg") ilat = i;
    if (h[i] == "coe_mgal") ic = i;
  }
  std::vector<Xover> out;
  while (std::getline(in, line)) {
    auto f = split(line, ',');
    out.push_back({std::stod(f[ilon]), std::stod(f[ilat]), std::stod(f[ic])});
  }
  return out;
}

// Equal counts; each GMT crossing matched by position (1e-6°) with COE within 0.01 mGal.
void compare(const std::vector<Xover>& gmt, const std::vector<Xover>& ours, const std::string& what) {
  ASSERT_GT(gmt.size(), 0u) << what;
  EXPECT_EQ(ours.size(), gmt.size()) << what;
  double max_d = 0;
  for (const auto& g : gmt) {
    const Xover* best = nullptr;
    double bd = 1e9;
    for (const auto& o : ours) {
      const double dl = std::remainder(o.lon - g.lon, 360.0), d = std::hypot(dl, o.lat - g.lat);
      if (d < bd) {
        bd = d;
        best = &o;
      }
    }
    ASSERT_NE(best, nullptr);
    EXPECT_LT(bd, 1e-6) << what << ": GMT crossing at " << g.lon << ", " << g.lat << " not found";
    EXPECT_NEAR(best->coe, g.coe, 0.01) << what << " at " << g.lon << ", " << g.lat;
    max_d = std::max(max_d, std::fabs(best->coe - g.coe));
  }
  std::printf("%s: %zu crossings (GMT %zu), max |COE auvgrav - COE GMT| = %.2e mGal\n", what.c_str(), ours.size(),
              gmt.size(), max_d);
}

double field_mgal(double lon, double lat) {
  return 12 * std::sin((lon - 5.0) * 400) * std::cos((lat - 63.5) * 900) + 5 * std::cos((lon - 5.0) * 150);
}

// A mission of boustrophedon lines: ew = east-west lines (else north-south), 1.5 m/s, a record every
// 10 s (15 m), each line with its own bias and the whole with noise: COEs of a few mGal.
std::vector<auvgrav::engine::TrackPoint> mission(bool ew, std::int64_t t0_ns, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.05);
  std::vector<auvgrav::engine::TrackPoint> pts;
  const double m_per_deg_lat = 111412.0, m_per_deg_lon = 111412.0 * std::cos(63.5 * M_PI / 180);
  std::int64_t t = t0_ns;
  const int lines = ew ? 7 : 6;
  for (int l = 0; l < lines; ++l) {
    const double bias = (ew ? 1.0 : -1.0) * 0.7 * (l % 3) + (ew ? 2.0 : 0.0);
    for (int i = 0; i <= 140; ++i) {  // 2100 m lines
      const double along = (l % 2 == 0 ? i : 140 - i) * 15.0 - 50.0;
      const double across = 300.0 * l + 100.0;
      const double east = ew ? along : across, north = ew ? across : along;
      auvgrav::engine::TrackPoint p;
      p.t_ns = t;
      p.lat_deg = 63.5 + north / m_per_deg_lat;
      p.lon_deg = 5.0 + east / m_per_deg_lon;
      p.depth_m = 200;
      p.line_id = (ew ? 0 : 100) + l;
      p.heading_deg = 0;
      p.speed_mps = 1.5;
      const double a = field_mgal(p.lon_deg, p.lat_deg) + bias + noise(rng);
      p.anomaly_mps2 = a * 1e-5;
      p.g_obs_mps2 = (982000 + a) * 1e-5;
      p.gamma_surface_mps2 = 982000e-5;
      pts.push_back(p);
      t += 10'000'000'000LL;
    }
    t += 120'000'000'000LL;
  }
  return pts;
}

void write_set(const fs::path& dir, const std::vector<auvgrav::engine::TrackPoint>& pts, const std::string& id) {
  auvgrav::io::TrackWriterOptions o;
  o.mgd77t.survey_id = id;
  auvgrav::io::TrackWriterSet w(dir.string(), o);
  for (const auto& p : pts) w.write(p);
  w.commit();
}

void write_xyg(const fs::path& p, const std::vector<std::array<double, 3>>& rec) {
  std::ofstream o(p);
  o << "# lon\tlat\tz\n";  // x2sys geoz skips one header record
  char buf[128];
  for (const auto& r : rec) {
    std::snprintf(buf, sizeof buf, "%.8f\t%.8f\t%.6f\n", r[0], r[1], r[2]);
    o << buf;
  }
}

std::vector<std::array<double, 3>> xyz_of(const std::vector<auvgrav::engine::TrackPoint>& pts) {
  std::vector<std::array<double, 3>> r;
  for (const auto& p : pts) r.push_back({p.lon_deg, p.lat_deg, p.anomaly_mps2 * 1e5});
  return r;
}

class CrossoversGmt : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(sh("command -v gmt >/dev/null 2>&1"), 0)
        << "GMT is not installed (Debian package gmt; tools/install-deps.sh installs it)";
    env_ = "cd '" + tmp_.dir.string() + "' && export X2SYS_HOME='" + (tmp_.dir / "x2sys").string() + "' MGD77_HOME='" +
           tmp_.dir.string() + "' && ";
    fs::create_directories(tmp_.dir / "x2sys");
    std::ofstream(tmp_.dir / "mgd77_paths.txt") << tmp_.dir.string() << "\n" << (tmp_.dir / "gmtwritten").string() << "\n";
    ASSERT_EQ(sh(env_ + "gmt x2sys_init M77 -Dmgd77 -Em77t -Gd -F 2>/dev/null && gmt x2sys_init XYG -Dgeoz -Exyg -Gd -F 2>/dev/null"), 0);
  }
  // GMT's crossings (x2sys_cross -T<tag> -Q<q> -I<interp> -D) of `files`, as (lon, lat, COE of field).
  std::vector<Xover> gmt(const std::string& tag, const std::string& files, const std::string& q, const std::string& interp,
                         const std::string& field, const std::string& sub = "") {
    const fs::path out = tmp_.dir / ("gmt_" + tag + q + interp + ".txt");
    const std::string cd = sub.empty() ? "" : "cd '" + sub + "' && ";
    EXPECT_EQ(sh(env_ + cd + "gmt x2sys_cross -T" + tag + " " + files + " -Q" + q + " -I" + interp + " -D > '" + out.string() +
                 "' 2>/dev/null"),
              0);
    return read_gmt(out, field);
  }
  std::vector<Xover> ours(std::vector<std::string> args, const std::string& name) {
    const fs::path out = tmp_.dir / ("ours_" + name);
    args.insert(args.begin(), "crossovers");
    args.push_back("--out");
    args.push_back(out.string());
    args.push_back("--json");
    const auto r = run_cli(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return read_ours(out / "crossovers.csv");
  }
  Tmp tmp_;
  std::string env_;
};

}  // namespace

TEST_F(CrossoversGmt, AuvgravWrittenMgd77t) {
  write_set(tmp_.dir / "a", mission(true, 1780293600'000000000LL, 1), "MA");
  write_set(tmp_.dir / "b", mission(false, 1780293600'000000000LL + 5 * 3600'000000000LL, 2), "MB");
  fs::copy_file(tmp_.dir / "a" / "anomaly.m77t", tmp_.dir / "MA.m77t");
  fs::copy_file(tmp_.dir / "b" / "anomaly.m77t", tmp_.dir / "MB.m77t");
  const std::string a = (tmp_.dir / "MA.m77t").string(), b = (tmp_.dir / "MB.m77t").string();
  compare(gmt("M77", "MA.m77t MB.m77t", "e", "l", "faa"), ours({a, b, "--kind", "external"}, "m77t_l"),
          "auvgrav MGD77T, linear");
  compare(gmt("M77", "MA.m77t MB.m77t", "e", "a", "faa"), ours({a, b, "--kind", "external", "--interp", "akima"}, "m77t_a"),
          "auvgrav MGD77T, Akima");
  // The auvgrav anomaly.csv of the same tracks gives the same crossings as the MGD77T (3-decimal mGal).
  compare(gmt("M77", "MA.m77t MB.m77t", "e", "l", "faa"),
          ours({(tmp_.dir / "a" / "anomaly.csv").string(), (tmp_.dir / "b" / "anomaly.csv").string(), "--kind", "external"}, "csv_l"),
          "auvgrav anomaly.csv vs GMT on the MGD77T, linear");
}

TEST_F(CrossoversGmt, GmtWrittenMgd77t) {
  // GMT writes the MGD77T: ours → MGD77 (mgd77convert -Fm -Ta) → MGD77T (-Fa -Tm) in gmtwritten/.
  write_set(tmp_.dir / "a", mission(true, 1780293600'000000000LL, 3), "GA");
  write_set(tmp_.dir / "b", mission(false, 1780293600'000000000LL + 5 * 3600'000000000LL, 4), "GB");
  fs::copy_file(tmp_.dir / "a" / "anomaly.m77t", tmp_.dir / "GA.m77t");
  fs::copy_file(tmp_.dir / "b" / "anomaly.m77t", tmp_.dir / "GB.m77t");
  fs::create_directories(tmp_.dir / "mgd77");
  fs::create_directories(tmp_.dir / "gmtwritten");
  ASSERT_EQ(sh(env_ + "cd mgd77 && gmt mgd77convert GA GB -Fm -Ta 2>/dev/null"), 0);
  fs::remove(tmp_.dir / "GA.m77t");
  fs::remove(tmp_.dir / "GB.m77t");
  std::ofstream(tmp_.dir / "mgd77_paths.txt") << (tmp_.dir / "mgd77").string() << "\n";
  ASSERT_EQ(sh(env_ + "cd gmtwritten && gmt mgd77convert GA GB -Fa -Tm 2>/dev/null"), 0);
  std::ofstream(tmp_.dir / "mgd77_paths.txt") << (tmp_.dir / "gmtwritten").string() << "\n";
  const fs::path ga = tmp_.dir / "gmtwritten" / "GA.m77t", gb = tmp_.dir / "gmtwritten" / "GB.m77t";
  ASSERT_TRUE(fs::exists(ga) && fs::exists(gb));
  const std::string sub = (tmp_.dir / "gmtwritten").string();
  compare(gmt("M77", "GA.m77t GB.m77t", "e", "l", "faa", sub), ours({ga.string(), gb.string(), "--kind", "external"}, "g_l"),
          "GMT-written MGD77T, linear");
  compare(gmt("M77", "GA.m77t GB.m77t", "e", "a", "faa", sub),
          ours({ga.string(), gb.string(), "--kind", "external", "--interp", "akima"}, "g_a"), "GMT-written MGD77T, Akima");
}

TEST_F(CrossoversGmt, DelimitedExternalInternalAndDateline) {
  const auto a = mission(true, 0, 5), b = mission(false, 0, 6);
  write_xyg(tmp_.dir / "ta.xyg", xyz_of(a));
  write_xyg(tmp_.dir / "tb.xyg", xyz_of(b));
  auto both = xyz_of(a);
  const auto xb = xyz_of(b);
  both.insert(both.end(), xb.begin(), xb.end());
  write_xyg(tmp_.dir / "tab.xyg", both);
  const std::string ta = (tmp_.dir / "ta.xyg").string(), tb = (tmp_.dir / "tb.xyg").string(), tab = (tmp_.dir / "tab.xyg").string();
  compare(gmt("XYG", "ta.xyg tb.xyg", "e", "l", "z"), ours({ta, tb, "--kind", "external", "--columns", "lon,lat,value"}, "x_l"),
          "lon/lat/z, external, linear");
  compare(gmt("XYG", "ta.xyg tb.xyg", "e", "a", "z"),
          ours({ta, tb, "--kind", "external", "--interp", "akima", "--columns", "lon,lat,value"}, "x_a"),
          "lon/lat/z, external, Akima");
  compare(gmt("XYG", "tab.xyg", "i", "l", "z"), ours({tab, "--kind", "internal"}, "xi_l"), "lon/lat/z, internal, linear");
  compare(gmt("XYG", "tab.xyg", "i", "a", "z"), ours({tab, "--kind", "internal", "--interp", "akima"}, "xi_a"),
          "lon/lat/z, internal, Akima");
  // Across ±180°: the same grid moved to 179.99° E (longitudes written in [−180, 180]).
  auto shift = [](std::vector<std::array<double, 3>> r) {
    for (auto& x : r) {
      x[0] = x[0] - 5.0 + 179.99;
      if (x[0] > 180.0) x[0] -= 360.0;
    }
    return r;
  };
  write_xyg(tmp_.dir / "da.xyg", shift(xyz_of(a)));
  write_xyg(tmp_.dir / "db.xyg", shift(xyz_of(b)));
  const auto g = gmt("XYG", "da.xyg db.xyg", "e", "l", "z");
  const auto o = ours({(tmp_.dir / "da.xyg").string(), (tmp_.dir / "db.xyg").string(), "--kind", "external"}, "d_l");
  compare(g, o, "lon/lat/z across the dateline, linear");
  EXPECT_EQ(o.size(), 42u);  // 7 × 6 lines
}
