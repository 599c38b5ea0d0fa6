// Input profiles (io/formats/input_profile.hpp, io/config/input_profile_file.hpp): the strict YAML parser,
// column expressions and units, every transform (scale, rad → deg, NED → ENU, FRD → our sensor axes, GPS
// week + seconds → UTC with the leap seconds, strptime), checksums, and the shipped profiles on their test
// files (tests/data/inputs, public sample lines). Expected values are worked by hand from the definitions
// (the GPS dates checked with Python's datetime: 1980-01-06 + weeks + seconds − leap), not from our output.
#include "auvgrav/io/config/input_profile_file.hpp"
#include "auvgrav/io/config/scenario_file.hpp"
#include "auvgrav/io/formats/input_profile.hpp"
#include "auvgrav/models/conventions.hpp"
#include "auvgrav/models/time.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

namespace fs = std::filesystem;
using namespace auvgrav;
using namespace auvgrav::io;

namespace {

const std::string kSrc = AUVGRAV_SOURCE_DIR;
const std::string kProfiles = kSrc + "/io/formats/profiles/";
const std::string kInputs = kSrc + "/tests/data/inputs/";

std::int64_t iso(const char* s) { return models::parse_iso8601_utc_ns(s); }

class InputProfileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("auvgrav_input_profile_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) const {
    const std::string p = (dir_ / name).string();
    std::ofstream(p) << text;
    return p;
  }
  fs::path dir_;
};

std::string error_of(const std::string& yaml) {
  try {
    parse_input_profile(yaml, "p.yaml");
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// ---------------------------------------------------------------------------------------------------------
// Column expressions and units

TEST(ColumnExpression, ScaleOffsetDivisionAndUnits) {
  auto s = parse_column_expression("ax_mps2", "ACCX*1e-5");
  EXPECT_EQ(s.column, "ACCX");
  EXPECT_DOUBLE_EQ(s.scale, 1e-5);
  EXPECT_DOUBLE_EQ(s.offset, 0.0);
  s = parse_column_expression("temp_degC", " T * 0.5 - 2.5e1 ");
  EXPECT_EQ(s.column, "T");
  EXPECT_DOUBLE_EQ(s.scale, 0.5);
  EXPECT_DOUBLE_EQ(s.offset, -25.0);
  s = parse_column_expression("depth_m", "Z*-1");
  EXPECT_DOUBLE_EQ(s.scale, -1.0);
  EXPECT_DOUBLE_EQ(s.offset, 0.0);
  s = parse_column_expression("v_east_mps", "VE/100");
  EXPECT_DOUBLE_EQ(s.scale, 0.01);
  s = parse_column_expression("ax_mps2", "AX[ug]");  // micro-g of standard gravity 9.80665 m/s² (CGPM 1901)
  EXPECT_EQ(s.column, "AX");
  EXPECT_DOUBLE_EQ(s.scale, 9.80665e-6);
  s = parse_column_expression("temp_degC", "T[K]");  // 0 °C = 273.15 K
  EXPECT_DOUBLE_EQ(s.scale, 1.0);
  EXPECT_DOUBLE_EQ(s.offset, -273.15);
  s = parse_column_expression("v_north_mps", "SOG[knot]");  // 1 kn = 1852 m / 3600 s
  EXPECT_NEAR(s.scale, 0.514444, 1e-6);
  s = parse_column_expression("depth_m", "D[ft]");
  EXPECT_DOUBLE_EQ(s.scale, 0.3048);
}

TEST(ColumnExpression, RefusesWhatItCannotRead) {
  EXPECT_THROW(parse_column_expression("ax_mps2", "ACCX*"), std::invalid_argument);
  EXPECT_THROW(parse_column_expression("ax_mps2", "ACCX*abc"), std::invalid_argument);
  EXPECT_THROW(parse_column_expression("ax_mps2", "ACCX*0"), std::invalid_argument);
  EXPECT_THROW(parse_column_expression("ax_mps2", "ACCX/0"), std::invalid_argument);
  EXPECT_THROW(parse_column_expression("ax_mps2", "*2"), std::invalid_argument);
  EXPECT_THROW(parse_column_expression("ax_mps2", ""), std::invalid_argument);
  // a unit of another quantity, and an unknown unit: the message lists the known ones
  try {
    parse_column_expression("lat_deg", "LAT[ug]");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("angle"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("rad"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_column_expression("depth_m", "D[furlong]"), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------------------
// Time

TEST(GpsTime, LeapSecondTableAndConversion) {
  // GPS − UTC (IERS): 0 before 1981-07-01, 13 in 1999–2005, 18 from 2017-01-01.
  EXPECT_EQ(gps_minus_utc_s(0), 0);
  // Public NovAtel sample (week 1264, 2004): 1980-01-06 + 1264 weeks + 144088.002284950 s − 13 s.
  EXPECT_EQ(utc_ns_from_gps(1264, 144088'002284950, std::nullopt), iso("2004-03-29T16:01:15.002284950Z"));
  EXPECT_EQ(utc_ns_from_gps(2048, 224159'474991000, std::nullopt), iso("2019-04-09T14:15:41.474991Z"));
  // Around the leap second at the end of 2016 (week 1930 starts 2017-01-01 00:00:00 GPS):
  EXPECT_EQ(utc_ns_from_gps(1930, 18'000000000, std::nullopt), iso("2017-01-01T00:00:00Z"));
  EXPECT_EQ(utc_ns_from_gps(1930, 16'000000000, std::nullopt), iso("2016-12-31T23:59:59Z"));
  // A fixed offset overrides the table.
  EXPECT_EQ(utc_ns_from_gps(1930, 18'000000000, 0), iso("2017-01-01T00:00:18Z"));
}

TEST(StrftimeTime, PatternFractionAndRefusals) {
  std::int64_t t = 0;
  std::string why;
  ASSERT_TRUE(parse_strftime_utc_ns("2026/03/01 12:34:56.123456789", "%Y/%m/%d %H:%M:%S", t, &why)) << why;
  EXPECT_EQ(t, iso("2026-03-01T12:34:56.123456789Z"));
  ASSERT_TRUE(parse_strftime_utc_ns("01.03.2026-12:34:56Z", "%d.%m.%Y-%H:%M:%S", t, &why)) << why;
  EXPECT_EQ(t, iso("2026-03-01T12:34:56Z"));
  EXPECT_FALSE(parse_strftime_utc_ns("2026-03-01 12:34", "%Y/%m/%d %H:%M:%S", t, &why));
  EXPECT_NE(why.find("does not match"), std::string::npos) << why;
  EXPECT_FALSE(parse_strftime_utc_ns("2026/03/01 12:34:56 UTC", "%Y/%m/%d %H:%M:%S", t, &why));
  EXPECT_FALSE(parse_strftime_utc_ns("2026/03/01 12:34:56.1234567890", "%Y/%m/%d %H:%M:%S", t, &why));
}

// ---------------------------------------------------------------------------------------------------------
// The strict YAML parser

TEST(ProfileYaml, ReadsEveryKey) {
  const auto p = parse_input_profile(
      "stream: nav\ndescription: x\ndelimiter: \";\"\nskip_lines: 2\ncomment: \"%\"\n"
      "time: {format: strftime, column: T, pattern: \"%Y %j\"}\nvelocity_frame: ned\nangles: rad\n"
      "columns:\n  lat_deg: LAT\n  depth_m: {column: Z, unit: ft}\n  v_down_mps: \"VD*0.01\"\n",
      "p.yaml");
  EXPECT_EQ(p.stream, "nav");
  EXPECT_EQ(p.delimiters, ";");
  EXPECT_EQ(p.skip_lines, 2u);
  EXPECT_EQ(p.comment, "%");
  EXPECT_EQ(p.time_format, TimeFormat::kStrftime);
  EXPECT_EQ(p.time_column, "T");
  EXPECT_EQ(p.time_pattern, "%Y %j");
  EXPECT_TRUE(p.nav_ned);
  EXPECT_TRUE(p.radians);
  EXPECT_DOUBLE_EQ(p.columns.at("depth_m").scale, 0.3048);
  EXPECT_DOUBLE_EQ(p.columns.at("v_down_mps").scale, 0.01);
  EXPECT_EQ(p.source("lon_deg").column, "lon_deg");  // unmapped: our own name
}

TEST(ProfileYaml, StrictRefusals) {
  // unknown keys, at every level, with the line
  auto e = error_of("stream: nav\ndelimter: \";\"\n");
  EXPECT_NE(e.find("p.yaml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("delimiter"), std::string::npos) << e;  // the suggestion
  e = error_of("stream: triax\ncolumns:\n  ax_mps2: {column: A, scael: 2}\n");
  EXPECT_NE(e.find("p.yaml:3"), std::string::npos) << e;
  e = error_of("stream: triax\ncolumns:\n  lat_deg: LAT\n");  // a nav column in a triax profile
  EXPECT_NE(e.find("lat_deg"), std::string::npos) << e;
  EXPECT_NE(error_of("stream: triax\ncolumns:\n  time: T\n").find("time:"), std::string::npos);
  // values
  EXPECT_NE(error_of("stream: sonar\n").find("not one of"), std::string::npos);
  EXPECT_NE(error_of("delimiter: \",\"\n").find("stream"), std::string::npos);  // required
  EXPECT_NE(error_of("stream: nav\nangles: yes\n").find("not one of"), std::string::npos);
  EXPECT_NE(error_of("stream: nav\nskip_lines: \"2\"\n"), "");  // a quoted number is text
  EXPECT_NE(error_of("stream: triax\ncolumns:\n  ax_mps2: {column: A, unit: ug, scale: 2}\n"), "");
  // consistency
  EXPECT_NE(error_of("stream: nav\nvelocity_frame: ned\ncolumns:\n  v_up_mps: U\n").find("v_down_mps"), std::string::npos);
  EXPECT_NE(error_of("stream: nav\ncolumns:\n  v_down_mps: D\n").find("ned"), std::string::npos);
  EXPECT_NE(error_of("stream: nav\ntime: {format: gps_week_seconds}\n").find("week_column"), std::string::npos);
  EXPECT_NE(error_of("stream: nav\ntime: {format: strftime}\n").find("pattern"), std::string::npos);
  EXPECT_NE(error_of("stream: nav\ntime: {format: iso, pattern: \"%Y\"}\n"), "");
  EXPECT_NE(error_of("stream: triax\nangles: rad\n"), "");
  EXPECT_NE(error_of("stream: nav\nsensor_frame: frd\n"), "");
  EXPECT_NE(error_of("stream: nav\nchecksum: nmea\n").find("sentence"), std::string::npos);
  EXPECT_NE(error_of("stream: nav\nnames: [a, b]\ncolumns:\n  lat_deg: c\n").find("not among names"), std::string::npos);
  EXPECT_NE(error_of("stream: nav\ntime: {format: gps_week_seconds, week_column: w, leap_seconds: -1}\n"), "");
}

TEST(ProfileYaml, ColumnOptionPicksTheStream) {
  InputProfile t, n;
  t.stream = "triax";
  n.stream = "nav";
  apply_column_option("ax_mps2=ACCX*1e-5", t, n);
  EXPECT_DOUBLE_EQ(t.columns.at("ax_mps2").scale, 1e-5);
  apply_column_option("depth_m=Z[ft]", t, n);
  EXPECT_EQ(n.columns.at("depth_m").column, "Z");
  apply_column_option("nav:heading_deg=HDG", t, n);
  EXPECT_EQ(n.columns.at("heading_deg").column, "HDG");
  EXPECT_THROW(apply_column_option("time=T", t, n), std::invalid_argument);
  EXPECT_THROW(apply_column_option("sonar:x=T", t, n), std::invalid_argument);
  EXPECT_THROW(apply_column_option("bogus_m=T", t, n), std::invalid_argument);
  EXPECT_THROW(apply_column_option("ax_mps2", t, n), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------------------
// Transforms, through the readers

TEST_F(InputProfileTest, TriaxFrdMicroGKelvinWhitespaceStrftime) {
  // The shipped template profile: forward 1e6 ug, right 2e6 ug, down -1e6 ug (an upside-up sensor at
  // rest reads -1 g on a down axis) → ours X (starboard) = right, Y (forward) = forward, Z (up) = -down.
  const std::string f = write("t.txt",
                              "# a logger's comment line\n"
                              "UTC  AX_F  AY_R  AZ_D  T_K\n"
                              "2026-03-01_00:00:00.5  1000000  2000000  -1000000  293.15\n"
                              "2026-03-01_00:00:01.5  1000000  2000000  -1000000\n"   // too few fields
                              "2026-03-01_00:00:02.5  1000000  2e6x  -1000000  293.15\n");  // not a number
  auto r = open_profiled_triax({f}, load_input_profile(kProfiles + "triax_logger_frd.yaml"));
  TriaxSample s;
  ASSERT_TRUE(r->next(s));
  const double g6 = 9.80665;  // 1e6 ug of standard gravity
  EXPECT_EQ(s.t_ns, iso("2026-03-01T00:00:00.5Z"));
  EXPECT_NEAR(s.ax_mps2, 2 * g6, 1e-12);
  EXPECT_NEAR(s.ay_mps2, 1 * g6, 1e-12);
  EXPECT_NEAR(s.az_mps2, 1 * g6, 1e-12);
  EXPECT_NEAR(s.v_mps2, std::sqrt(6.0) * g6, 1e-12);  // no V column: the norm
  EXPECT_NEAR(s.temp_degC, 20.0, 1e-12);
  EXPECT_EQ(s.seq, 0u);
  EXPECT_FALSE(r->next(s));
  const auto& st = r->stats();
  EXPECT_EQ(st.lines_read, 3u);  // the comment and header are not data
  EXPECT_EQ(st.bad_count(BadLine::kFieldCount), 1u);
  EXPECT_EQ(st.bad_count(BadLine::kTrailingText), 1u);
  ASSERT_EQ(st.messages.size(), 2u);
  EXPECT_NE(st.messages[0].find(f + ":4:"), std::string::npos) << st.messages[0];
  EXPECT_NE(st.messages[1].find(f + ":5:"), std::string::npos) << st.messages[1];
  EXPECT_NE(st.messages[1].find("'AY_R' (ay_mps2)"), std::string::npos) << st.messages[1];
}

TEST_F(InputProfileTest, NavRadiansScaleAndHeaderlessSemicolons) {
  InputProfile p = parse_input_profile(
      "stream: nav\ndelimiter: \";\"\nnames: [t, la, lo, z, ve, vn, vu, h, p, r]\ntime: {column: t, format: unix}\n"
      "angles: rad\ncolumns: {lat_deg: la, lon_deg: lo, depth_m: \"z*0.01\", v_east_mps: ve, v_north_mps: vn,\n"
      "  v_up_mps: vu, heading_deg: h, pitch_deg: p, roll_deg: r}\n",
      "p.yaml");
  const std::string f = write("n.txt", "1767225600.25;0.5;-1;1234;1;2;3;3.141592653589793;0.1;-0.2\n"
                                       "2026-01-01T00:00:01Z;0.5;-1;1234;1;2;3;3.14;0.1;-0.2\n"   // ISO, not Unix
                                       "1767225602;2;-1;1234;1;2;3;3.14;0.1;-0.2\n");               // |lat| > 90°
  auto r = open_profiled_nav({f}, p);
  NavSample s;
  ASSERT_TRUE(r->next(s));
  EXPECT_EQ(s.t_ns, 1767225600'250000000);
  EXPECT_NEAR(s.lat_deg, 28.64788975654116, 1e-12);  // 0.5 rad
  EXPECT_NEAR(s.lon_deg, -57.29577951308232, 1e-12);
  EXPECT_NEAR(s.heading_deg, 180.0, 1e-12);
  EXPECT_NEAR(s.depth_m, 12.34, 1e-12);
  EXPECT_DOUBLE_EQ(s.v_east_mps, 1.0);
  EXPECT_DOUBLE_EQ(s.v_north_mps, 2.0);
  EXPECT_DOUBLE_EQ(s.v_up_mps, 3.0);
  EXPECT_FALSE(r->next(s));
  EXPECT_EQ(r->stats().bad_count(BadLine::kBadTime), 1u);
  EXPECT_EQ(r->stats().bad_count(BadLine::kOutOfRange), 1u);
  EXPECT_NE(r->stats().messages.at(0).find(f + ":2: bad time in column 't' (time)"), std::string::npos)
      << r->stats().messages.at(0);
}

TEST(ShippedProfiles, VectorNavVninsNedGpsTimeAndChecksum) {
  const std::string f = kInputs + "vnins_sample.txt";
  auto r = open_profiled_nav({f}, load_input_profile(kProfiles + "vectornav_vnins.yaml"));
  NavSample s;
  ASSERT_TRUE(r->next(s));  // line 1 (public sample, week 2048)
  EXPECT_EQ(s.t_ns, iso("2019-04-09T14:15:41.474991Z"));
  EXPECT_DOUBLE_EQ(s.heading_deg, -149.042);
  EXPECT_DOUBLE_EQ(s.pitch_deg, 13.639);
  EXPECT_DOUBLE_EQ(s.roll_deg, 10.915);
  EXPECT_DOUBLE_EQ(s.lat_deg, 40.09623362);
  EXPECT_DOUBLE_EQ(s.lon_deg, -88.20139124);
  EXPECT_DOUBLE_EQ(s.depth_m, -204.179);      // altitude up → depth down
  EXPECT_DOUBLE_EQ(s.v_north_mps, 0.023);     // NED (0.023, 0.007, -0.248) → ENU (0.007, 0.023, 0.248)
  EXPECT_DOUBLE_EQ(s.v_east_mps, 0.007);
  EXPECT_DOUBLE_EQ(s.v_up_mps, 0.248);
  ASSERT_TRUE(r->next(s));  // line 4 (line 2 another sentence, line 3 a bad checksum)
  EXPECT_EQ(s.t_ns, iso("2024-09-16T10:45:58.941097Z"));
  EXPECT_DOUBLE_EQ(s.v_up_mps, 0.125);
  EXPECT_FALSE(r->next(s));
  const auto& st = r->stats();
  EXPECT_EQ(st.samples, 2u);
  EXPECT_EQ(st.lines_read, 3u);
  EXPECT_EQ(st.bad_total(), 1u);
  ASSERT_EQ(st.messages.size(), 1u);
  EXPECT_NE(st.messages[0].find(f + ":3: checksum"), std::string::npos) << st.messages[0];
}

TEST(ShippedProfiles, NovatelInspvaaCrc32AndGpsTime) {
  const std::string f = kInputs + "inspvaa_sample.txt";
  auto r = open_profiled_nav({f}, load_input_profile(kProfiles + "novatel_inspvaa.yaml"));
  NavSample s;
  ASSERT_TRUE(r->next(s));
  EXPECT_EQ(s.t_ns, iso("2004-03-29T16:01:15.002284950Z"));  // GPS − UTC = 13 s in 2004
  EXPECT_DOUBLE_EQ(s.lat_deg, 51.116827527);
  EXPECT_DOUBLE_EQ(s.lon_deg, -114.037738908);
  EXPECT_DOUBLE_EQ(s.depth_m, -401.191547167);
  EXPECT_DOUBLE_EQ(s.v_north_mps, 354.846489850);
  EXPECT_DOUBLE_EQ(s.v_east_mps, 108.429407241);
  EXPECT_DOUBLE_EQ(s.v_up_mps, -10.837482850);
  EXPECT_DOUBLE_EQ(s.roll_deg, 1.116219952);
  EXPECT_DOUBLE_EQ(s.pitch_deg, -3.476059035);
  EXPECT_DOUBLE_EQ(s.heading_deg, 7.372686190);
  ASSERT_TRUE(r->next(s));  // line 3: line 2 has a wrong CRC
  EXPECT_DOUBLE_EQ(s.heading_deg, 148.083596481);
  // 1980-01-06 + 1702 weeks + 221725.999755 s − 16 s (2012-07-01 … 2015-06-30)
  EXPECT_EQ(s.t_ns, iso("2012-08-21T13:35:09.999755Z"));
  EXPECT_FALSE(r->next(s));
  ASSERT_EQ(r->stats().messages.size(), 1u);
  EXPECT_NE(r->stats().messages[0].find(f + ":2: checksum"), std::string::npos) << r->stats().messages[0];
}

TEST_F(InputProfileTest, MissingColumnNamesBothNames) {
  const std::string f = write("t.csv", "time,AX,ay_mps2,az_mps2,temp_degC\n2026-01-01T00:00:00Z,1,2,3,4\n");
  InputProfile p = parse_input_profile("stream: triax\ncolumns: {ax_mps2: \"ACCX*1e-5\"}\n", "p.yaml");
  try {
    open_profiled_triax({f}, p);
    FAIL() << "a missing column was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'ACCX' (mapped from ax_mps2)"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what();
  }
  // Without a v_mps2 column the total is computed; here every other column is present: it reads.
  p = parse_input_profile("stream: triax\ncolumns: {ax_mps2: \"AX*0.5\"}\n", "p.yaml");
  auto r = open_profiled_triax({f}, p);
  TriaxSample s;
  ASSERT_TRUE(r->next(s));
  EXPECT_DOUBLE_EQ(s.ax_mps2, 0.5);
  EXPECT_DOUBLE_EQ(s.v_mps2, std::sqrt(0.25 + 4 + 9));
}

TEST(ShippedProfiles, WrongStreamIsRefused) {
  EXPECT_THROW(open_profiled_triax({kInputs + "vnins_sample.txt"}, load_input_profile(kProfiles + "vectornav_vnins.yaml")),
               std::invalid_argument);
}
