// Track writers (io/track_writers.hpp): anomaly.csv columns and mGal conversion, GeoJSON validity and
// geometry (parsed with nlohmann::json), MGD77T field layout against the NGDC field list
// (tests/data/reference/mgd77/mgd77t_format_fields.tsv) and values for known points.
#include "auvgrav/io/formats/track_writers.hpp"
#include "auvgrav/models/conventions.hpp"
#include "auvgrav/models/time.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace auvgrav;
using namespace auvgrav::io;
using engine::TrackPoint;

namespace {

class TrackWritersTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("auvgrav_track_" + std::string(info->name()) + "_" + std::to_string(static_cast<long>(::getpid())));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

std::vector<std::string> lines(const std::string& p) {
  std::ifstream f(p);
  std::vector<std::string> v;
  for (std::string l; std::getline(f, l);) v.push_back(l);
  return v;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> v;
  std::size_t b = 0;
  for (;;) {
    const std::size_t e = s.find(sep, b);
    v.push_back(s.substr(b, e == std::string::npos ? std::string::npos : e - b));
    if (e == std::string::npos) return v;
    b = e + 1;
  }
}

Mgd77tOptions survey(const std::string& id) {
  Mgd77tOptions o;
  o.survey_id = id;
  return o;
}

double to_double(const std::string& s) {
  double v = std::numeric_limits<double>::quiet_NaN();
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  EXPECT_TRUE(r.ec == std::errc() && r.ptr == s.data() + s.size()) << "'" << s << "'";
  return v;
}

// A point whose terms satisfy track.hpp's identity.
TrackPoint known_point() {
  TrackPoint p;
  p.t_ns = models::parse_iso8601_utc_ns("2026-03-15T23:59:40Z");  // the spec's "11:59:40 pm = 2359.6667"
  p.lat_deg = 45.123456789;
  p.lon_deg = -63.9876541;
  p.depth_m = 100.0;
  p.line_id = 7;
  p.heading_deg = 90.0;
  p.speed_mps = 1.5;
  p.g_obs_mps2 = 9.80650012;
  p.kinematic_mps2 = 1.2e-5;
  p.eotvos_mps2 = 53.47e-5;
  p.free_water_mps2 = -22.242e-5;
  p.gamma_surface_mps2 = 9.806123456;
  p.tide_mps2 = 0.1e-5;
  p.drift_mps2 = 0.5e-5;
  p.thermal_mps2 = 0.2e-5;
  p.anomaly_mps2 = p.g_obs_mps2 + p.eotvos_mps2 + p.free_water_mps2 - p.gamma_surface_mps2 + p.tide_mps2 -
                   p.drift_mps2 - p.thermal_mps2;
  p.sigma_mps2 = 0.3e-5;
  p.half_wavelength_m = 225.0;
  p.flags = 0;
  return p;
}

std::vector<TrackPoint> track(std::size_t n) {
  std::vector<TrackPoint> v(n, known_point());
  for (std::size_t i = 0; i < n; ++i) {
    const double x = static_cast<double>(i);
    v[i].t_ns += static_cast<std::int64_t>(i) * 10'000'000'000;
    v[i].lat_deg = 45.0 + x * 1e-4;
    v[i].lon_deg = -63.0 + x * 1.37e-4;
    v[i].anomaly_mps2 = x * 1e-6;
    v[i].flags = static_cast<std::uint32_t>(i % 3);
  }
  return v;
}

}  // namespace

TEST_F(TrackWritersTest, AnomalyCsvHasEveryTermInMgal) {
  const TrackPoint p = known_point();
  {
    AnomalyCsvWriter w(path("anomaly.csv"));
    w.write(p);
    TrackPoint q = p;
    q.flags = engine::kFlagNavGap | engine::kFlagTurn;
    q.line_id = -1;
    w.write(q);
    w.close();
  }
  const auto l = lines(path("anomaly.csv"));
  ASSERT_EQ(l.size(), 3u);
  EXPECT_EQ(l[0], kAnomalyHeader);
  const auto head = split(l[0], ',');
  ASSERT_EQ(head.size(), 19u);
  const auto f = split(l[1], ',');
  ASSERT_EQ(f.size(), head.size());
  EXPECT_EQ(f[0], "2026-03-15T23:59:40.000000000Z");
  EXPECT_EQ(to_double(f[1]), p.lat_deg);  // shortest round trip: exact
  EXPECT_EQ(to_double(f[2]), p.lon_deg);
  EXPECT_EQ(f[4], "7");
  const std::vector<std::pair<std::string, double>> mgal = {
      {"g_obs_mgal", p.g_obs_mps2},       {"kinematic_mgal", p.kinematic_mps2},
      {"eotvos_mgal", p.eotvos_mps2},     {"gamma_surface_mgal", p.gamma_surface_mps2},
      {"free_water_mgal", p.free_water_mps2}, {"tide_mgal", p.tide_mps2},
      {"drift_mgal", p.drift_mps2},       {"thermal_mgal", p.thermal_mps2},
      {"anomaly_mgal", p.anomaly_mps2},   {"sigma_mgal", p.sigma_mps2}};
  for (const auto& [name, mps2] : mgal) {
    const auto it = std::find(head.begin(), head.end(), name);
    ASSERT_NE(it, head.end()) << name;
    EXPECT_EQ(to_double(f[static_cast<std::size_t>(it - head.begin())]), mps2 * 1e5) << name;
  }
  EXPECT_NEAR(to_double(f[7]), 980650.012, 1e-6);  // g_obs in mGal
  EXPECT_EQ(f[17], "225");
  EXPECT_EQ(f[18], "0");
  const auto g = split(l[2], ',');
  EXPECT_EQ(g[4], "-1");
  EXPECT_EQ(g[18], std::to_string(engine::kFlagNavGap | engine::kFlagTurn));
}

TEST_F(TrackWritersTest, GeoJsonIsValidWithPointsAndOneLineString) {
  const auto pts = track(5);
  {
    GeoJsonTrackWriter w(path("anomaly.geojson"), {}, path("anomaly_track.geojson"));
    for (const auto& p : pts) w.write(p);
    w.close();
  }
  std::ifstream f(path("anomaly.geojson"));
  const nlohmann::json j = nlohmann::json::parse(f);  // throws (fails the test) if not valid JSON
  EXPECT_EQ(j.at("type"), "FeatureCollection");
  const auto& feats = j.at("features");
  ASSERT_EQ(feats.size(), pts.size());  // points only: the line is its own file (one geometry per GIS layer)
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto& ft = feats[i];
    EXPECT_EQ(ft.at("type"), "Feature");
    EXPECT_EQ(ft.at("geometry").at("type"), "Point");
    const auto& c = ft.at("geometry").at("coordinates");
    ASSERT_EQ(c.size(), 2u);  // [lon, lat]
    EXPECT_EQ(c[0].get<double>(), pts[i].lon_deg);
    EXPECT_EQ(c[1].get<double>(), pts[i].lat_deg);
    const auto& pr = ft.at("properties");
    EXPECT_EQ(pr.at("time"), models::format_iso8601_utc_ns(pts[i].t_ns));
    // The ISO 8601 basic form of the same instant (a text field for GIS tools).
    std::string basic = models::format_iso8601_utc_ns(pts[i].t_ns);
    basic.erase(std::remove_if(basic.begin(), basic.end(), [](char ch) { return ch == '-' || ch == ':'; }), basic.end());
    EXPECT_EQ(pr.at("time_iso"), basic);
    EXPECT_EQ(pr.at("anomaly_mgal").get<double>(), pts[i].anomaly_mps2 * 1e5);
    EXPECT_EQ(pr.at("eotvos_mgal").get<double>(), pts[i].eotvos_mps2 * 1e5);
    EXPECT_EQ(pr.at("flags").get<int>(), static_cast<int>(pts[i].flags));
    EXPECT_EQ(pr.at("line_id").get<int>(), 7);
    EXPECT_EQ(pr.at("depth_m").get<double>(), 100.0);
    for (const char* k : {"g_obs_mgal", "kinematic_mgal", "gamma_surface_mgal", "free_water_mgal", "tide_mgal",
                          "drift_mgal", "thermal_mgal", "sigma_mgal", "half_wavelength_m", "heading_deg",
                          "speed_mps"}) {
      EXPECT_TRUE(pr.contains(k)) << k;
    }
  }
  std::ifstream lf(path("anomaly_track.geojson"));
  const nlohmann::json lj = nlohmann::json::parse(lf);
  ASSERT_EQ(lj.at("features").size(), 1u);
  const auto& line = lj.at("features")[0];
  EXPECT_EQ(line.at("geometry").at("type"), "LineString");
  const auto& lc = line.at("geometry").at("coordinates");
  ASSERT_EQ(lc.size(), pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    EXPECT_EQ(lc[i][0].get<double>(), pts[i].lon_deg);
    EXPECT_EQ(lc[i][1].get<double>(), pts[i].lat_deg);
  }
  EXPECT_EQ(line.at("properties").at("points"), 5);
  EXPECT_EQ(line.at("properties").at("time_end"), models::format_iso8601_utc_ns(pts.back().t_ns));
}

TEST_F(TrackWritersTest, GeoJsonLongTrackStreamsThroughBuffersAndTempFile) {
  const std::size_t n = 60000;  // line coordinates > 1 MiB: the temporary file is flushed and spliced
  {
    GeoJsonTrackWriter w(path("long.geojson"), {}, path("long_track.geojson"));
    TrackPoint p = known_point();
    for (std::size_t i = 0; i < n; ++i) {
      p.lat_deg = -80.0 + static_cast<double>(i) * 1e-3;
      p.lon_deg = 179.0 + static_cast<double>(i) * 1.1e-9;
      w.write(p);
    }
  }  // the destructor closes
  std::ifstream f(path("long.geojson"));
  const nlohmann::json j = nlohmann::json::parse(f);
  ASSERT_EQ(j.at("features").size(), n);
  std::ifstream lf(path("long_track.geojson"));
  const nlohmann::json lj = nlohmann::json::parse(lf);
  const auto& lc = lj.at("features").back().at("geometry").at("coordinates");
  ASSERT_EQ(lc.size(), n);
  EXPECT_EQ(lc[n - 1][1].get<double>(), -80.0 + static_cast<double>(n - 1) * 1e-3);
  EXPECT_EQ(lc[12345][0].get<double>(), 179.0 + 12345.0 * 1.1e-9);
}

TEST_F(TrackWritersTest, GeoJsonEdgeCasesStayValid) {
  {
    GeoJsonTrackWriter w(path("empty.geojson"), {}, path("empty_track.geojson"));
    w.close();
  }
  {
    std::ifstream f(path("empty.geojson"));
    EXPECT_EQ(nlohmann::json::parse(f).at("features").size(), 0u);
    std::ifstream lf(path("empty_track.geojson"));
    const auto j = nlohmann::json::parse(lf);
    ASSERT_EQ(j.at("features").size(), 1u);
    EXPECT_TRUE(j.at("features")[0].at("geometry").is_null());  // no LineString of < 2 positions
  }
  {
    GeoJsonTrackWriter w(path("nan.geojson"), {}, path("nan_track.geojson"));
    TrackPoint a = known_point(), b = known_point(), c = known_point();
    b.lat_deg = std::numeric_limits<double>::quiet_NaN();
    c.sigma_mps2 = std::numeric_limits<double>::infinity();
    w.write(a);
    w.write(b);
    w.write(c);
    w.close();
  }
  std::ifstream f(path("nan.geojson"));
  const auto j = nlohmann::json::parse(f);
  const auto& feats = j.at("features");
  ASSERT_EQ(feats.size(), 3u);
  EXPECT_TRUE(feats[1].at("geometry").is_null());
  EXPECT_TRUE(feats[2].at("properties").at("sigma_mgal").is_null());
  std::ifstream lf(path("nan_track.geojson"));
  const auto lj = nlohmann::json::parse(lf);
  EXPECT_EQ(lj.at("features")[0].at("geometry").at("coordinates").size(), 2u);  // the unpositioned point is left out
}

TEST_F(TrackWritersTest, Mgd77tHeaderMatchesTheNgdcFieldList) {
  std::ifstream ref(std::string(AUVGRAV_REFERENCE_DIR) + "/mgd77/mgd77t_format_fields.tsv");
  ASSERT_TRUE(ref.good());
  std::vector<std::string> ids;
  for (std::string l; std::getline(ref, l);) {
    if (l.empty() || l[0] == '#') continue;
    const auto f = split(l, '\t');
    if (f.size() > 3 && f[0] == "data") {
      EXPECT_EQ(std::stoi(f[1]), static_cast<int>(ids.size()) + 1);
      ids.push_back(f[3]);
    }
  }
  ASSERT_EQ(ids.size(), 26u);
  const auto ours = split(std::string(kMgd77tHeader), '\t');
  EXPECT_EQ(ours, ids);
}

TEST_F(TrackWritersTest, Mgd77tHeaderRecordFieldsMatchTheNgdcFieldList) {
  std::ifstream ref(std::string(AUVGRAV_REFERENCE_DIR) + "/mgd77/mgd77t_format_fields.tsv");
  ASSERT_TRUE(ref.good());
  std::vector<std::string> ids;
  for (std::string l; std::getline(ref, l);) {
    if (l.empty() || l[0] == '#') continue;
    const auto f = split(l, '\t');
    if (f.size() > 3 && f[0] == "header") {
      EXPECT_EQ(std::stoi(f[1]), static_cast<int>(ids.size()) + 1);
      ids.push_back(f[3]);
    }
  }
  ASSERT_EQ(ids.size(), 58u);
  EXPECT_EQ(split(std::string(kMgd77tHeaderFields), '\t'), ids);
}

TEST_F(TrackWritersTest, Mgd77tRecordsHave26FieldsAndKnownValues) {
  TrackPoint p = known_point();
  {
    Mgd77tWriter w(path("a.m77t"), survey("AUV042"));
    w.write(p);
    TrackPoint q = p;  // flagged, unnamed line, lon in 0..360, just before midnight
    q.flags = engine::kFlagNavGap;
    q.line_id = -1;
    q.lon_deg = 200.5;
    q.t_ns = models::parse_iso8601_utc_ns("2026-03-15T23:59:59.998Z");
    w.write(q);
    TrackPoint r = p;  // static only: still good; small negative values do not print as -0.000
    r.flags = engine::kFlagStatic;
    r.t_ns = models::parse_iso8601_utc_ns("2026-03-16T00:05:30Z");
    r.eotvos_mps2 = -1e-10;
    r.anomaly_mps2 = std::numeric_limits<double>::quiet_NaN();
    w.write(r);
    w.close();
  }
  const auto all = lines(path("a.m77t"));
  ASSERT_EQ(all.size(), 5u);
  EXPECT_EQ(all[0], kMgd77tHeaderFields);
  // Line 2: the header record (58 fields): survey, format, dates of the first and last point, limits.
  const auto hids = split(all[0], '\t');
  const auto h = split(all[1], '\t');
  ASSERT_EQ(h.size(), 58u) << all[1];
  const auto hcol = [&](const std::string& id) {
    const auto it = std::find(hids.begin(), hids.end(), id);
    EXPECT_NE(it, hids.end()) << id;
    return h.at(static_cast<std::size_t>(it - hids.begin()));
  };
  EXPECT_EQ(hcol("SURVEY_ID"), "AUV042");
  EXPECT_EQ(hcol("FORMAT_77"), "MGD77T");
  EXPECT_EQ(hcol("DATE_DEP"), "20260315");
  EXPECT_EQ(hcol("DATE_ARR"), "20260316");
  EXPECT_EQ(hcol("LAT_TOP"), "+46");  // 45.12° N
  EXPECT_EQ(hcol("LAT_BOTTOM"), "+45");
  EXPECT_EQ(hcol("LON_LEFT"), "-160");  // 200.5° E = 159.5° W
  EXPECT_EQ(hcol("LON_RIGHT"), "-063");
  EXPECT_EQ(hcol("PLAT_TYPCO"), "2");
  EXPECT_EQ(hcol("G_FORMU_CO"), "8");
  EXPECT_EQ(hcol("DATE_CREAT"), "20260316");  // not given: the last record's date
  EXPECT_NE(hcol("ADD_DOC").find("CORR_DEPTH"), std::string::npos);
  const std::vector<std::string> l(all.begin() + 1, all.end());  // l[1..3]: the data records
  const auto ids = split(std::string(kMgd77tHeader), '\t');
  const auto col = [&ids](const std::vector<std::string>& rec, const std::string& id) {
    const auto it = std::find(ids.begin(), ids.end(), id);
    EXPECT_NE(it, ids.end()) << id;
    return rec.at(static_cast<std::size_t>(it - ids.begin()));
  };
  for (std::size_t i = 1; i < l.size(); ++i) ASSERT_EQ(split(l[i], '\t').size(), 26u) << l[i];

  const auto a = split(l[1], '\t');
  EXPECT_EQ(col(a, "SURVEY_ID"), "AUV042");
  EXPECT_EQ(col(a, "TIMEZONE"), "0");
  EXPECT_EQ(col(a, "DATE"), "20260315");
  EXPECT_EQ(col(a, "TIME"), "2359.6667");
  EXPECT_EQ(col(a, "LAT"), "45.123457");
  EXPECT_EQ(col(a, "LON"), "-63.987654");
  EXPECT_EQ(col(a, "POS_TYPE"), "3");
  EXPECT_EQ(col(a, "NAV_QUALCO"), "");
  // GRA_OBS = observed gravity reduced to the sea surface and corrected (Eötvös, drift, thermal, tide).
  const double gra_obs_mgal =
      (p.g_obs_mps2 + p.eotvos_mps2 + p.free_water_mps2 + p.tide_mps2 - p.drift_mps2 - p.thermal_mps2) * 1e5;
  EXPECT_NEAR(to_double(col(a, "GRA_OBS")), gra_obs_mgal, 0.0005 + 1e-9);
  EXPECT_EQ(col(a, "GRA_OBS"), "980680.640");  // 980650.012 + 53.47 − 22.242 + 0.1 − 0.5 − 0.2 (mGal)
  EXPECT_EQ(col(a, "EOTVOS"), "53.470");
  // FREEAIR = GRA_OBS − theoretical (sea surface) = the anomaly.
  EXPECT_NEAR(to_double(col(a, "FREEAIR")), p.anomaly_mps2 * 1e5, 0.0005 + 1e-9);
  EXPECT_NEAR(to_double(col(a, "GRA_OBS")) - to_double(col(a, "FREEAIR")), p.gamma_surface_mps2 * 1e5, 0.001 + 1e-9);
  EXPECT_EQ(col(a, "GRA_QUALCO"), "1");
  EXPECT_EQ(col(a, "LINEID"), "7");
  EXPECT_EQ(col(a, "CORR_DEPTH"), "100.000");  // the vehicle depth
  for (const char* nil : {"BAT_TTIME", "BAT_TYPCO", "MAG_TOT", "MAG_SDEPTH", "POINTID"}) EXPECT_EQ(col(a, nil), "") << nil;

  const auto b = split(l[2], '\t');
  EXPECT_EQ(col(b, "DATE"), "20260316");  // 23:59:59.998 rounds to the next day's 0000.0000
  EXPECT_EQ(col(b, "TIME"), "0.0000");
  EXPECT_EQ(col(b, "LON"), "-159.500000");
  EXPECT_EQ(col(b, "NAV_QUALCO"), "5");
  EXPECT_EQ(col(b, "GRA_QUALCO"), "5");
  EXPECT_EQ(col(b, "LINEID"), "");

  const auto c = split(l[3], '\t');
  EXPECT_EQ(col(c, "TIME"), "5.5000");
  EXPECT_EQ(col(c, "EOTVOS"), "0.000");
  EXPECT_EQ(col(c, "FREEAIR"), "");  // non-finite: nil
  EXPECT_EQ(col(c, "GRA_OBS"), "");
  EXPECT_EQ(col(c, "GRA_QUALCO"), "1");

  EXPECT_THROW(Mgd77tWriter(path("x.m77t"), survey("A\tB")), std::invalid_argument);
  EXPECT_THROW(Mgd77tWriter(path("y.m77t"), survey("")), std::invalid_argument);
  EXPECT_THROW(Mgd77tWriter(path("z.m77t"), survey("TOOLONGID")), std::invalid_argument);
  Mgd77tOptions bad_date;
  bad_date.creation_date = "2026-1-1";
  EXPECT_THROW(Mgd77tWriter(path("w.m77t"), bad_date), std::invalid_argument);
}

TEST_F(TrackWritersTest, WriterSetWritesAllThreeIntoANewFolder) {
  const std::string out = path("out/run1");
  const auto pts = track(3);
  TrackWriterOptions opt;
  opt.mgd77t.survey_id = "S1";
  TrackWriterSet set(out, opt);
  for (const auto& p : pts) set.write(p);
  set.close();
  EXPECT_EQ(set.points(), 3u);
  EXPECT_EQ(lines(out + "/anomaly.csv").size(), 4u);
  const auto m = lines(out + "/anomaly.m77t");
  ASSERT_EQ(m.size(), 5u);
  EXPECT_EQ(m[1].rfind("S1\tMGD77T\t", 0), 0u) << m[1];
  EXPECT_EQ(m[2].rfind("S1\t0\t20260315\t", 0), 0u) << m[2];
  std::ifstream f(out + "/anomaly.geojson");
  EXPECT_EQ(nlohmann::json::parse(f).at("features").size(), 3u);
  std::ifstream lf(out + "/anomaly_track.geojson");
  EXPECT_EQ(nlohmann::json::parse(lf).at("features").at(0).at("geometry").at("coordinates").size(), 3u);
  std::ofstream(path("a_file")) << "x";
  EXPECT_THROW(TrackWriterSet(path("a_file/x")), std::runtime_error);
}

// --- append / repair (an engine restarting mid-mission) -----------------------------------------------

namespace {

std::string slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void append_bytes(const std::string& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary | std::ios::app) << bytes;
}

// One uninterrupted run over the points: the oracle.
void write_uninterrupted(const std::string& out, const std::vector<TrackPoint>& pts) {
  TrackWriterSet set(out);
  for (const auto& p : pts) set.write(p);
  set.close();
}

void expect_same_files(const std::string& a, const std::string& b) {
  for (const char* f : {"anomaly.csv", "anomaly.geojson", "anomaly.m77t", "anomaly_track.geojson"}) {
    EXPECT_EQ(slurp(a + "/" + f), slurp(b + "/" + f)) << f << " differs from the uninterrupted run";
  }
}

}  // namespace

// A crash: the first 15 points reached the files, then a torn write left a partial last record in each
// (the GeoJSON without its LineString tail and brackets). Appending repairs the tails, skips the 15 points
// and the files end up byte for byte as one uninterrupted run's.
TEST_F(TrackWritersTest, AppendAfterACrashRepairsTheTailsAndEqualsOneUninterruptedRun) {
  const auto pts = track(20);
  write_uninterrupted(path("ref"), pts);
  const std::string out = path("crashed");
  const pid_t pid = fork();
  if (pid == 0) {
    auto* set = new TrackWriterSet(out);  // never destroyed: the process dies
    for (std::size_t i = 0; i < 15; ++i) set->write(pts[i]);
    const auto at = set->flush();
    std::_Exit(at.csv.points == 15 && at.geojson.points == 15 && at.m77t.points == 15 ? 0 : 3);
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0);
  // Torn writes of the 16th record.
  const std::string csv_part = "2026-03-16T00:02:10.000000000Z,45.0015,-63.002";
  const std::string geo_part = ",\n{\"type\":\"Feature\",\"geometry\":{\"type\":\"Point\",\"coordin";
  const std::string m77_part = "AUVGRAV\t0\t20260316\t0002.1";
  append_bytes(out + "/anomaly.csv", csv_part);
  append_bytes(out + "/anomaly.geojson", geo_part);
  append_bytes(out + "/anomaly.m77t", m77_part);
  EXPECT_FALSE(nlohmann::json::accept(slurp(out + "/anomaly.geojson")));
  {
    TrackWriterOptions opt;
    opt.append = true;
    TrackWriterSet set(out, opt);
    EXPECT_EQ(set.csv_repair().points, 15u);
    EXPECT_EQ(set.geojson_repair().points, 15u);
    EXPECT_EQ(set.mgd77t_repair().points, 15u);
    EXPECT_EQ(set.csv_repair().dropped_bytes, csv_part.size());
    EXPECT_EQ(set.geojson_repair().dropped_bytes, geo_part.size());
    EXPECT_EQ(set.mgd77t_repair().dropped_bytes, m77_part.size());
    EXPECT_EQ(set.csv_repair().cut_bytes, 0u);
    for (const auto& p : pts) set.write(p);  // the whole sequence again, as the replay gives it
    set.close();
    EXPECT_EQ(set.points(), 20u);
  }
  expect_same_files(path("ref"), out);
  std::ifstream f(out + "/anomaly.geojson");
  ASSERT_EQ(nlohmann::json::parse(f).at("features").size(), 20u);
  std::ifstream lf(out + "/anomaly_track.geojson");  // rebuilt from the kept points and the new ones
  const auto j = nlohmann::json::parse(lf);
  EXPECT_EQ(j["features"][0]["properties"]["points"], 20);
  EXPECT_EQ(j["features"][0]["geometry"]["coordinates"].size(), 20u);
}

// A clean stop wrote the filter tail (4 more points) and closed the GeoJSON after the checkpoint at 8
// points; resuming cuts every file back to the checkpoint, drops the LineString tail, and continues.
TEST_F(TrackWritersTest, AppendCutsBackToTheCheckpointAndRedoesTheGeoJsonTail) {
  const auto pts = track(20);
  write_uninterrupted(path("ref"), pts);
  const std::string out = path("stopped");
  TrackSetPosition at;
  {
    TrackWriterSet set(out);
    for (std::size_t i = 0; i < 8; ++i) set.write(pts[i]);
    at = set.flush(true);
    auto tail = track(12);  // different values at the next epochs, as a filter edge gives
    for (std::size_t i = 8; i < 12; ++i) {
      tail[i].anomaly_mps2 += 1e-4;
      set.write(tail[i]);
    }
    set.close();
  }
  EXPECT_EQ(at.csv.points, 8u);
  EXPECT_EQ(at.geojson.points, 8u);
  EXPECT_EQ(at.m77t.points, 8u);
  std::uint64_t ref_bytes = 0;  // header + 8 rows of the uninterrupted run
  const auto ref_lines = lines(path("ref/anomaly.csv"));
  for (std::size_t i = 0; i < 9; ++i) ref_bytes += ref_lines[i].size() + 1;
  EXPECT_EQ(at.csv.bytes, ref_bytes);
  {
    TrackWriterOptions opt;
    opt.append = true;
    opt.cut_to = at;
    TrackWriterSet set(out, opt);
    EXPECT_EQ(set.csv_repair().points, 8u);
    EXPECT_EQ(set.geojson_repair().points, 8u);
    EXPECT_GT(set.csv_repair().cut_bytes, 0u);
    EXPECT_GT(set.geojson_repair().cut_bytes, 0u);
    EXPECT_GT(set.mgd77t_repair().cut_bytes, 0u);
    EXPECT_EQ(set.geojson_repair().dropped_bytes, 0u);
    for (std::size_t i = 0; i < 13; ++i) set.write(pts[i]);
    const auto mid = set.flush();
    EXPECT_EQ(mid.csv.points, 13u);
    EXPECT_EQ(mid.geojson.points, 13u);
    for (std::size_t i = 13; i < pts.size(); ++i) set.write(pts[i]);
    set.close();
  }
  expect_same_files(path("ref"), out);
}

// A crash before the first flush leaves empty files (or none): appending starts them afresh.
TEST_F(TrackWritersTest, AppendToEmptyOrMissingFilesStartsAfresh) {
  const auto pts = track(5);
  write_uninterrupted(path("ref"), pts);
  const std::string out = path("empty");
  fs::create_directories(out);
  std::ofstream(out + "/anomaly.csv").close();
  std::ofstream(out + "/anomaly.geojson") << "{\"type\":\"Feature";  // a prefix of the first line
  // anomaly.m77t missing
  TrackWriterOptions opt;
  opt.append = true;
  {
    TrackWriterSet set(out, opt);
    EXPECT_TRUE(set.csv_repair().existed);
    EXPECT_FALSE(set.mgd77t_repair().existed);
    EXPECT_EQ(set.geojson_repair().points, 0u);
    for (const auto& p : pts) set.write(p);
    set.close();
  }
  expect_same_files(path("ref"), out);
}

// What cannot be continued is refused, naming the file, and left as it was.
TEST_F(TrackWritersTest, AppendRefusesFilesItCannotContinue) {
  const auto pts = track(6);
  const std::string out = path("bad");
  TrackSetPosition at;
  {
    TrackWriterSet set(out);
    for (const auto& p : pts) set.write(p);
    at = set.flush();
    set.close();
  }
  const auto expect_refused = [&](const TrackWriterOptions& opt, const std::string& what) {
    try {
      TrackWriterSet set(out, opt);
      ADD_FAILURE() << what << ": not refused";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(out), std::string::npos) << what << ": " << e.what();
    }
  };
  TrackWriterOptions opt;
  opt.append = true;
  auto longer = at;
  longer.csv.bytes += 1000;
  opt.cut_to = longer;
  expect_refused(opt, "checkpoint longer than the file");
  auto mid = at;
  mid.m77t.bytes -= 3;  // inside the last record
  opt.cut_to = mid;
  expect_refused(opt, "checkpoint inside a record");
  auto fewer = at;
  fewer.geojson.points = 5;  // the bytes hold 6 points
  opt.cut_to = fewer;
  expect_refused(opt, "checkpoint point count wrong");
  opt.cut_to.reset();
  const std::string csv = slurp(out + "/anomaly.csv");
  std::ofstream(out + "/anomaly.csv", std::ios::binary) << "time,something_else\n1,2\n";
  expect_refused(opt, "another CSV");
  std::ofstream(out + "/anomaly.csv", std::ios::binary) << csv;
  std::ofstream(out + "/anomaly.geojson", std::ios::binary) << "{\"type\":\"Topology\"}\n";
  expect_refused(opt, "another GeoJSON");
  EXPECT_EQ(slurp(out + "/anomaly.geojson"), "{\"type\":\"Topology\"}\n");  // not overwritten
  fs::remove(out + "/anomaly.geojson");
  opt.cut_to = at;
  expect_refused(opt, "file missing but the checkpoint has points");
}

// The writers format each double through a per-thread memo of the last values' text (track_writers.cpp,
// ShortestMemo: 64 slots by the bits). Values drawn from a pool of 300 (hits, misses, two values in one
// slot) and fresh random ones: every number in the CSV and in the GeoJSON coordinates must be
// std::to_chars's shortest text of the value written, as without the memo.
TEST_F(TrackWritersTest, NumbersAreTheShortestTextOfTheirValueThroughTheMemo) {
  std::mt19937_64 gen(1225);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> pool(300);
  for (auto& v : pool) v = u(gen) * std::pow(10.0, static_cast<double>(gen() % 12) - 4.0);
  pool[0] = -0.0;
  pool[1] = 0.0;
  pool[2] = 1e-300;
  const auto pick = [&]() { return gen() % 4 == 0 ? u(gen) * 1e3 : pool[gen() % pool.size()]; };
  std::vector<TrackPoint> pts(4000, known_point());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    pts[i].t_ns += static_cast<std::int64_t>(i) * 10'000'000'000;
    pts[i].lat_deg = std::fmod(pick(), 90.0);
    pts[i].lon_deg = std::fmod(pick(), 180.0);
    pts[i].depth_m = pick();
    pts[i].heading_deg = pick();
    pts[i].speed_mps = pick();
    pts[i].half_wavelength_m = pick();
  }
  const std::string out = path("memo");
  {
    TrackWriterSet set(out);
    for (const auto& p : pts) set.write(p);
    set.close();
  }
  const auto shortest = [](double v) {
    char b[64];
    const auto r = std::to_chars(b, b + sizeof b, v);
    return std::string(b, r.ptr);
  };
  const auto csv = lines(out + "/anomaly.csv");
  ASSERT_EQ(csv.size(), pts.size() + 1);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto f = split(csv[i + 1], ',');
    ASSERT_GE(f.size(), 8u);
    ASSERT_EQ(f[1], shortest(pts[i].lat_deg)) << i;
    ASSERT_EQ(f[2], shortest(pts[i].lon_deg)) << i;
    ASSERT_EQ(f[3], shortest(pts[i].depth_m)) << i;
    ASSERT_EQ(f[5], shortest(pts[i].heading_deg)) << i;
    ASSERT_EQ(f[6], shortest(pts[i].speed_mps)) << i;
    ASSERT_EQ(f[f.size() - 2], shortest(pts[i].half_wavelength_m)) << i;
  }
  // The GeoJSON points' coordinates, in order: "coordinates":[lon,lat]
  const std::string g = slurp(out + "/anomaly.geojson");
  const std::string key = "\"coordinates\":[";
  std::size_t at = 0, n = 0;
  for (; (at = g.find(key, at)) != std::string::npos; ++n) {
    at += key.size();
    const std::size_t end = g.find(']', at);
    ASSERT_LT(n, pts.size());
    ASSERT_EQ(g.substr(at, end - at), shortest(pts[n].lon_deg) + "," + shortest(pts[n].lat_deg)) << n;
  }
  EXPECT_EQ(n, pts.size());
}

// MGD77T rounds the time to its 1e-4-min tick and splits it into a date and a time of day. At both ends of
// the int64 ns range (1677-09-21 and 2262-04-11) that must stay in range: the start of the first day is
// before −2⁶³ ns, and rounding up the last 3 ms would pass 2⁶³ − 1 (the sanitizer pass runs this under
// UBSan; format_time had the first overflow, fuzz_time found it).
TEST_F(TrackWritersTest, Mgd77tDatesAtBothEndsOfTheTimeRange) {
  TrackPoint lo = known_point(), hi = known_point();
  lo.t_ns = std::numeric_limits<std::int64_t>::min();
  hi.t_ns = std::numeric_limits<std::int64_t>::max();
  {
    Mgd77tWriter w(path("ends.m77t"), survey("END"));
    w.write(lo);
    w.write(hi);
    w.close();
  }
  const auto all = lines(path("ends.m77t"));
  ASSERT_EQ(all.size(), 4u);
  const auto a = split(all[2], '\t'), b = split(all[3], '\t');
  ASSERT_GE(a.size(), 4u);
  ASSERT_GE(b.size(), 4u);
  // −2⁶³ ns is 1677-09-21T00:12:43.145224192Z: 00 h 12.7191 min, rounded to the tick (TIME is the number
  // hhmm.mmmm, so without leading zeros, as tab-separated MGD77T writes it).
  EXPECT_EQ(a[2], "16770921");
  EXPECT_EQ(a[3], "12.7191");
  // 2⁶³ − 1 ns is 2262-04-11T23:47:16.854775807Z (the last 3 ms saturate: the tick before).
  EXPECT_EQ(b[2], "22620411");
  EXPECT_EQ(b[3], "2347.2809");
}
