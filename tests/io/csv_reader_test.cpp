// Streaming CSV readers (io/csv_reader.hpp): round trips with CsvWriter, column mapping, time forms,
// bad-line accounting by reason and line, refusals (missing column, overlapping files, missing file).
#include "auvgrav/io/formats/csv.hpp"
#include "auvgrav/io/formats/csv_reader.hpp"
#include "auvgrav/models/conventions.hpp"
#include "auvgrav/models/time.hpp"

#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

namespace fs = std::filesystem;
using namespace auvgrav;
using namespace auvgrav::io;

namespace {

// A fresh folder per test, removed afterwards.
class CsvReaderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("auvgrav_csv_reader_" + std::string(info->name()) + "_" +
                                        std::to_string(static_cast<long>(::getpid())));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(path(name), std::ios::binary) << text;
    return path(name);
  }
  fs::path dir_;
};

constexpr std::int64_t kT0 = 1'767'225'600'000'000'000;  // 2026-01-01T00:00:00Z

std::vector<TriaxSample> random_triax(std::size_t n, std::uint32_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 1e-3);
  std::uniform_real_distribution<double> any(-1e3, 1e3);
  std::vector<TriaxSample> v(n);
  std::int64_t t = kT0 + 86'400'000'000'000 - 50'000'000'000;  // crosses midnight after 50 s
  for (std::size_t i = 0; i < n; ++i) {
    TriaxSample& s = v[i];
    t += 50'000'000 + static_cast<std::int64_t>(rng() % 1000);  // 20 Hz with odd ns
    s.t_ns = t;
    s.ax_mps2 = noise(rng);
    s.ay_mps2 = any(rng);
    s.az_mps2 = 9.8 + noise(rng);
    s.v_mps2 = std::sqrt(s.ax_mps2 * s.ax_mps2 + s.ay_mps2 * s.ay_mps2 + s.az_mps2 * s.az_mps2);
    s.temp_degC = 4.0 + noise(rng) * 1e3;
    s.seq = static_cast<std::uint32_t>(rng());
    s.status = static_cast<std::uint32_t>(rng() % 4);
  }
  // Edge values that shortest round-trip printing must get right.
  v[0].ax_mps2 = 5e-324;  // smallest subnormal
  v[1].ay_mps2 = std::numeric_limits<double>::max();
  v[2].az_mps2 = -0.0;
  v[3].temp_degC = 0.1;
  v[4].seq = 0xFFFFFFFFu;
  return v;
}

void write_triax(const std::string& p, const std::vector<TriaxSample>& v) {
  CsvWriter w(p, kTriaxHeader);
  for (const auto& s : v) {
    w.time(s.t_ns).num(s.ax_mps2).num(s.ay_mps2).num(s.az_mps2).num(s.v_mps2).num(s.temp_degC).integer(s.seq).integer(
        s.status);
    w.end_row();
  }
  w.close();
}

std::vector<TriaxSample> read_all(TriaxSource& r) {
  std::vector<TriaxSample> v;
  TriaxSample s;
  while (r.next(s)) v.push_back(s);
  return v;
}

void expect_same(const TriaxSample& a, const TriaxSample& b, std::size_t i) {
  EXPECT_EQ(a.t_ns, b.t_ns) << "sample " << i;
  // Bit-exact: shortest round-trip printing + from_chars must give back the same double (and -0.0).
  EXPECT_EQ(std::signbit(a.ax_mps2), std::signbit(b.ax_mps2)) << i;
  EXPECT_EQ(a.ax_mps2, b.ax_mps2) << i;
  EXPECT_EQ(a.ay_mps2, b.ay_mps2) << i;
  EXPECT_EQ(std::signbit(a.az_mps2), std::signbit(b.az_mps2)) << i;
  EXPECT_EQ(a.az_mps2, b.az_mps2) << i;
  EXPECT_EQ(a.v_mps2, b.v_mps2) << i;
  EXPECT_EQ(a.temp_degC, b.temp_degC) << i;
  EXPECT_EQ(a.seq, b.seq) << i;
  EXPECT_EQ(a.status, b.status) << i;
}

const std::string kTriaxHead = std::string(kTriaxHeader) + "\n";
const std::string kGood = "2026-01-01T00:00:00.000000000Z,0.1,0.2,9.8,9.80255,4.5,7,0\n";

}  // namespace

TEST_F(CsvReaderTest, TriaxRoundTripIsBitExact) {
  const auto in = random_triax(20000, 1);
  write_triax(path("triax.csv"), in);
  TriaxReader r({path("triax.csv")});
  const auto out = read_all(r);
  ASSERT_EQ(out.size(), in.size());
  for (std::size_t i = 0; i < in.size(); ++i) expect_same(in[i], out[i], i);
  EXPECT_EQ(r.stats().samples, in.size());
  EXPECT_EQ(r.stats().lines_read, in.size());
  EXPECT_EQ(r.stats().bad_total(), 0u);
  EXPECT_TRUE(r.stats().messages.empty());
}

TEST_F(CsvReaderTest, NavRoundTripIsBitExactAndOptionalColumnsDefault) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<NavSample> in(5000);
  for (std::size_t i = 0; i < in.size(); ++i) {
    NavSample& s = in[i];
    s.t_ns = kT0 + static_cast<std::int64_t>(i) * 100'000'001;
    s.lat_deg = 45.0 + u(rng) * 1e-2;
    s.lon_deg = -179.999 + u(rng) * 1e-3;
    s.depth_m = 100 + u(rng);
    s.v_east_mps = u(rng);
    s.v_north_mps = 1.5 + u(rng);
    s.v_up_mps = u(rng) * 1e-2;
    s.heading_deg = 180 + 180 * u(rng);
    s.pitch_deg = u(rng);
    s.roll_deg = u(rng);
  }
  {
    CsvWriter w(path("nav.csv"), kNavHeader);
    for (const auto& s : in) {
      w.time(s.t_ns).num(s.lat_deg).num(s.lon_deg).num(s.depth_m).num(s.v_east_mps).num(s.v_north_mps).num(s.v_up_mps);
      w.num(s.heading_deg).num(s.pitch_deg).num(s.roll_deg);
      w.end_row();
    }
  }
  NavReader r({path("nav.csv")});
  NavSample s;
  std::size_t i = 0;
  while (r.next(s)) {
    ASSERT_LT(i, in.size());
    EXPECT_EQ(s.t_ns, in[i].t_ns);
    EXPECT_EQ(s.lat_deg, in[i].lat_deg);
    EXPECT_EQ(s.lon_deg, in[i].lon_deg);
    EXPECT_EQ(s.depth_m, in[i].depth_m);
    EXPECT_EQ(s.v_east_mps, in[i].v_east_mps);
    EXPECT_EQ(s.v_north_mps, in[i].v_north_mps);
    EXPECT_EQ(s.v_up_mps, in[i].v_up_mps);
    EXPECT_EQ(s.heading_deg, in[i].heading_deg);
    EXPECT_EQ(s.pitch_deg, in[i].pitch_deg);
    EXPECT_EQ(s.roll_deg, in[i].roll_deg);
    EXPECT_EQ(s.quality, 0u);  // nav.csv has no quality column
    ++i;
  }
  EXPECT_EQ(i, in.size());

  // v_up_mps is optional (0 when absent); quality is read when present.
  write("nav2.csv",
        "time,lat_deg,lon_deg,depth_m,v_east_mps,v_north_mps,heading_deg,pitch_deg,roll_deg,quality\n"
        "2026-01-01T00:00:00Z,45,7,10,0.5,1.5,90,1,2,3\n");
  NavReader r2({path("nav2.csv")});
  ASSERT_TRUE(r2.next(s));
  EXPECT_EQ(s.v_up_mps, 0.0);
  EXPECT_EQ(s.quality, 3u);
  EXPECT_EQ(s.heading_deg, 90.0);
  EXPECT_FALSE(r2.next(s));
}

TEST_F(CsvReaderTest, ForeignHeaderWithColumnMap) {
  // A logger's own names, another order, extra columns, CRLF, a BOM and spaces around fields.
  write("logger.csv",
        "\xEF\xBB\xBFTemp , Timestamp,AX,junk,AY,AZ,VT\r\n"
        "4.25, 2026-01-01T00:00:00.5Z ,0.001,x,-0.002,+9.80,9.800000255\r\n"
        "4.5,2026-01-01T00:00:01Z,0.003,y,0.004,9.81,9.810001\r\n");
  const ColumnMap map = {{"time", "Timestamp"}, {"ax_mps2", "AX"}, {"ay_mps2", "AY"},
                         {"az_mps2", "AZ"},     {"v_mps2", "VT"},  {"temp_degC", "Temp"}};
  TriaxReader r({path("logger.csv")}, map);
  const auto v = read_all(r);
  ASSERT_EQ(v.size(), 2u) << (r.stats().messages.empty() ? "" : r.stats().messages[0]);
  EXPECT_EQ(v[0].t_ns, kT0 + 500'000'000);
  EXPECT_EQ(v[0].ax_mps2, 0.001);
  EXPECT_EQ(v[0].ay_mps2, -0.002);
  EXPECT_EQ(v[0].az_mps2, 9.80);
  EXPECT_EQ(v[0].v_mps2, 9.800000255);
  EXPECT_EQ(v[0].temp_degC, 4.25);
  EXPECT_EQ(v[1].t_ns, kT0 + 1'000'000'000);
  // Absent seq: numbered in order; absent status: 0.
  EXPECT_EQ(v[0].seq, 0u);
  EXPECT_EQ(v[1].seq, 1u);
  EXPECT_EQ(v[0].status, 0u);
}

TEST_F(CsvReaderTest, UnixSecondsTimes) {
  write("unix.csv", "time,ax_mps2,ay_mps2,az_mps2,v_mps2,temp_degC\n"
                    "1767225600,0,0,9.8,9.8,4\n"
                    "1767225600.05,0,0,9.8,9.8,4\n"
                    "1767225600.123456789,0,0,9.8,9.8,4\n"
                    "1767225600.1234567894,0,0,9.8,9.8,4\n"
                    "1767225600.1234567895,0,0,9.8,9.8,4\n"
                    "-1.5,0,0,9.8,9.8,4\n"
                    "1.7672256e9,0,0,9.8,9.8,4\n"
                    ".25,0,0,9.8,9.8,4\n");
  TriaxReader r({path("unix.csv")});
  const auto v = read_all(r);
  ASSERT_EQ(v.size(), 8u);
  EXPECT_EQ(v[0].t_ns, kT0);
  EXPECT_EQ(v[1].t_ns, kT0 + 50'000'000);
  EXPECT_EQ(v[2].t_ns, kT0 + 123'456'789);
  EXPECT_EQ(v[3].t_ns, kT0 + 123'456'789);  // 10th digit 4: rounds down
  EXPECT_EQ(v[4].t_ns, kT0 + 123'456'790);  // 10th digit 5: rounds up
  EXPECT_EQ(v[5].t_ns, -1'500'000'000);
  EXPECT_EQ(v[6].t_ns, kT0);
  EXPECT_EQ(v[7].t_ns, 250'000'000);
  EXPECT_EQ(parse_time_field("1767225600.05"), kT0 + 50'000'000);
  EXPECT_THROW(parse_time_field("12:00"), std::invalid_argument);
  EXPECT_THROW(parse_time_field(""), std::invalid_argument);
}

// The fast ISO path must accept exactly what models::parse_iso8601_utc_ns accepts, with the same value.
TEST_F(CsvReaderTest, IsoParserMatchesModels) {
  const std::vector<std::string> cases = {
      "2026-01-01T00:00:00Z", "2026-01-01T00:00:00.000000001Z", "2026-01-01 12:34:56.5", "2024-02-29T23:59:59.999999999Z",
      "2023-02-29T00:00:00Z", "2026-13-01T00:00:00Z", "2026-00-10T00:00:00Z", "2026-04-31T00:00:00Z",
      "2026-01-01T24:00:00Z", "2026-01-01T23:60:00Z", "2026-01-01T23:59:60Z", "2026-01-01T00:00:00.Z",
      "2026-01-01T00:00:00.1234567890Z", "2026-01-01T00:00:00+01:00", "2026-01-01T00:00:00.25-02:30",
      "2026-01-01T00:00:00z", "2026-01-01T00:00:00ZZ", "2026-01-01X00:00:00Z", "2026-1-01T00:00:00Z",
      "1970-01-01T00:00:00Z", "1969-12-31T23:59:59.9Z", "2262-04-11T23:47:16Z", "2300-01-01T00:00:00Z",
      "0000-01-01T00:00:00Z", "2026-01-01T00:00", "2026-01-01T0a:00:00Z", "2026-01-01T00:00:00 Z"};
  for (const auto& c : cases) {
    bool models_ok = true;
    std::int64_t want = 0;
    try {
      want = models::parse_iso8601_utc_ns(c);
    } catch (const std::invalid_argument&) {
      models_ok = false;
    }
    if (models_ok) {
      EXPECT_EQ(parse_time_field(c), want) << c;
    } else {
      EXPECT_THROW(parse_time_field(c), std::invalid_argument) << c;
    }
  }
  // Random instants formatted by models round-trip through the reader's parser.
  std::mt19937_64 rng(3);
  for (int i = 0; i < 20000; ++i) {
    const std::int64_t t = static_cast<std::int64_t>(rng() % 8'000'000'000'000'000'000ULL) - 1'000'000'000'000'000'000;
    ASSERT_EQ(parse_time_field(models::format_iso8601_utc_ns(t)), t);
  }
}

TEST_F(CsvReaderTest, BadLinesCountedByReasonWithLineNumbers) {
  const std::string p = write("bad.csv", kTriaxHead +                                              // 1
                                             kGood +                                               // 2
                                             "2026-01-01T00:00:01Z,0.1,0.2,9.8,9.8,4.5,7\n" +      // 3 field count
                                             "2026-01-01T00:00:02Z,abc,0.2,9.8,9.8,4.5,7,0\n" +    // 4 not a number
                                             "2026-01-01T00:00:03Z,9.8 m/s2,0.2,9.8,9.8,4.5,7,0\n" +  // 5 trailing text
                                             "2026-01-01T00:00:04Z,0.1,nan,9.8,9.8,4.5,7,0\n" +    // 6 non-finite
                                             "2026-01-01T00:00:05Z,0.1,0.2,inf,9.8,4.5,7,0\n" +    // 7 non-finite
                                             "2026-13-01T00:00:06Z,0.1,0.2,9.8,9.8,4.5,7,0\n" +    // 8 bad time
                                             "2026-01-01T00:00:07Z,,0.2,9.8,9.8,4.5,7,0\n" +       // 9 empty field
                                             "2026-01-01T00:00:08Z,0.1,0.2,9.8,9.8,4.5,-1,0\n" +   // 10 seq negative
                                             "\n" +                                                // 11 blank: ignored
                                             "2026-01-01T00:00:09Z,0.1,0.2,9.8,9.8,4.5,8,0\r\n" +  // 12 good (CRLF)
                                             "noon,0.1,0.2,9.8,9.8,4.5,9,0\n" +                    // 13 bad time
                                             "2026-01-01T00:00:10Z,0.1,0.2,1e999,9.8,4.5,7,0\n" +  // 14 out of range
                                             "2026-01-01T00:00:11Z,0.1,0.2,9.8,9.8,4.5,7,0,\n" +   // 15 trailing comma
                                             "2026-01-01T00:00:12Z,0.1,0.2,9.8,9.8,4.5,7,1");       // 16 good, no final LF
  TriaxReader r({p});
  const auto v = read_all(r);
  ASSERT_EQ(v.size(), 3u);
  EXPECT_EQ(v[1].t_ns, kT0 + 9'000'000'000);
  EXPECT_EQ(v[2].status, 1u);
  const ReaderStats& s = r.stats();
  EXPECT_EQ(s.lines_read, 14u);  // 16 lines − header − blank
  EXPECT_EQ(s.samples, 3u);
  EXPECT_EQ(s.bad_count(BadLine::kFieldCount), 2u);
  EXPECT_EQ(s.bad_count(BadLine::kNotANumber), 3u);
  EXPECT_EQ(s.bad_count(BadLine::kTrailingText), 1u);
  EXPECT_EQ(s.bad_count(BadLine::kNonFinite), 3u);
  EXPECT_EQ(s.bad_count(BadLine::kBadTime), 2u);
  EXPECT_EQ(s.bad_total(), 11u);
  ASSERT_EQ(s.messages.size(), 11u);
  const std::vector<std::pair<int, std::string>> expect = {
      {3, "7 fields, the header has 8"},
      {4, "not a number in column 'ax_mps2': 'abc'"},
      {5, "text after the number (units belong in the header) in column 'ax_mps2': '9.8 m/s2'"},
      {6, "non-finite"},
      {7, "column 'az_mps2'"},
      {8, "month out of range"},
      {9, "not a number in column 'ax_mps2': ''"},
      {10, "column 'seq'"},
      {13, "neither ISO 8601 UTC nor Unix seconds: 'noon'"},
      {14, "out of double range"},
      {15, "9 fields"}};
  for (std::size_t i = 0; i < expect.size(); ++i) {
    const std::string prefix = p + ":" + std::to_string(expect[i].first) + ": ";
    EXPECT_EQ(s.messages[i].rfind(prefix, 0), 0u) << s.messages[i] << " should start with " << prefix;
    EXPECT_NE(s.messages[i].find(expect[i].second), std::string::npos) << s.messages[i];
  }
  EXPECT_STREQ(to_string(BadLine::kTrailingText), "trailing_text");
}

TEST_F(CsvReaderTest, MessagesCappedCountsNot) {
  std::string text = kTriaxHead;
  for (int i = 0; i < 50; ++i) text += "2026-01-01T00:00:00Z,x,0,0,0,0,0,0\n";
  text += kGood;
  TriaxReader r({write("many.csv", text)});
  const auto v = read_all(r);
  EXPECT_EQ(v.size(), 1u);
  EXPECT_EQ(r.stats().bad_count(BadLine::kNotANumber), 50u);
  EXPECT_EQ(r.stats().messages.size(), ReaderStats::kMaxMessages);
  EXPECT_NE(r.stats().messages.back().find(":21: "), std::string::npos) << r.stats().messages.back();
}

TEST_F(CsvReaderTest, OverlongLineSkippedAndCounted) {
  std::string text = kTriaxHead + kGood + std::string(1'500'000, '1') + "\n" + kGood;
  TriaxReader r({write("long.csv", text)});
  const auto v = read_all(r);
  EXPECT_EQ(v.size(), 2u);
  EXPECT_EQ(r.stats().bad_count(BadLine::kLineTooLong), 1u);
  ASSERT_EQ(r.stats().messages.size(), 1u);
  EXPECT_NE(r.stats().messages[0].find("long.csv:3: "), std::string::npos) << r.stats().messages[0];
}

TEST_F(CsvReaderTest, MissingRequiredColumnRefusedAtOpen) {
  const std::string p = write("notemp.csv", "time,ax_mps2,ay_mps2,az_mps2,v_mps2\n2026-01-01T00:00:00Z,0,0,9.8,9.8\n");
  try {
    TriaxReader r({p});
    FAIL() << "expected a throw";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(p), std::string::npos) << m;
    EXPECT_NE(m.find("'temp_degC'"), std::string::npos) << m;
    EXPECT_NE(m.find("time, ax_mps2, ay_mps2, az_mps2, v_mps2"), std::string::npos) << m;  // the header found
  }
  // A mapped name that is not there is named as such.
  const std::string q = write("ok.csv", kTriaxHead + kGood);
  try {
    TriaxReader r({q}, {{"ax_mps2", "AX"}});
    FAIL() << "expected a throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'AX' (mapped from ax_mps2)"), std::string::npos) << e.what();
  }
  // The second file of a stream is checked at construction too, before anything is read.
  EXPECT_THROW(TriaxReader({q, p}), std::runtime_error);
  // Configuration errors in the map itself.
  EXPECT_THROW(TriaxReader({q}, {{"accel_x", "AX"}}), std::invalid_argument);
  EXPECT_THROW(TriaxReader({q}, {{"ax_mps2", "ay_mps2"}}), std::invalid_argument);  // ay_mps2 read twice
  // An ambiguous header.
  EXPECT_THROW(TriaxReader({write("dup.csv", "time,ax_mps2,ax_mps2,ay_mps2,az_mps2,v_mps2,temp_degC\n")}),
               std::runtime_error);
}

TEST_F(CsvReaderTest, MissingFileRefusedEmptyFilesGiveNothing) {
  const std::string missing = path("nope.csv");
  try {
    TriaxReader r({missing});
    FAIL() << "expected a throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
  TriaxReader empty({write("empty.csv", "")});
  TriaxSample s;
  EXPECT_FALSE(empty.next(s));
  EXPECT_EQ(empty.stats().bad_total(), 0u);
  TriaxReader head({write("head.csv", kTriaxHead)});
  EXPECT_FALSE(head.next(s));
  EXPECT_EQ(head.stats().lines_read, 0u);
  NavReader nav({write("nav_empty.csv", "\n\n")});
  NavSample n;
  EXPECT_FALSE(nav.next(n));
}

TEST_F(CsvReaderTest, MultipleFilesInOrderAndTimeDisorderWithinAFilePassesThrough) {
  const std::string a = write("a.csv", kTriaxHead + "2026-01-01T00:00:02Z,1,0,0,0,0,0,0\n" +
                                           "2026-01-01T00:00:01Z,2,0,0,0,0,1,0\n" +  // backwards: passed through
                                           "2026-01-01T00:00:03Z,3,0,0,0,0,2,0\n");
  const std::string e = write("e.csv", kTriaxHead);
  const std::string b = write("b.csv", kTriaxHead + "2026-01-01T00:00:03Z,4,0,0,0,0,3,0\n" +  // = a's end: allowed
                                           "2026-01-01T00:00:04Z,5,0,0,0,0,4,0\n");
  TriaxReader r({a, e, b});
  const auto v = read_all(r);
  ASSERT_EQ(v.size(), 5u);
  for (std::size_t i = 0; i < v.size(); ++i) EXPECT_EQ(v[i].ax_mps2, static_cast<double>(i + 1));
  EXPECT_EQ(v[1].t_ns, kT0 + 1'000'000'000);
  EXPECT_EQ(r.stats().files_opened, 3u);
  EXPECT_EQ(r.stats().samples, 5u);
}

TEST_F(CsvReaderTest, OverlappingFilesRefusedNamingBoth) {
  const std::string a = write("a.csv", kTriaxHead + "2026-01-01T00:00:00Z,1,0,0,0,0,0,0\n" +
                                           "2026-01-01T00:00:10Z,2,0,0,0,0,1,0\n");
  const std::string e = write("e.csv", kTriaxHead);
  const std::string b = write("b.csv", kTriaxHead + "bad\n" + "2026-01-01T00:00:05Z,3,0,0,0,0,2,0\n");
  TriaxReader r({a, e, b});
  TriaxSample s;
  ASSERT_TRUE(r.next(s));
  ASSERT_TRUE(r.next(s));  // everything before the overlap is delivered
  try {
    r.next(s);
    FAIL() << "expected a throw";
  } catch (const std::runtime_error& ex) {
    const std::string m = ex.what();
    EXPECT_NE(m.find("'" + a + "'"), std::string::npos) << m;
    EXPECT_NE(m.find("'" + b + "'"), std::string::npos) << m;
    EXPECT_NE(m.find("overlap"), std::string::npos) << m;
    EXPECT_NE(m.find("line 3"), std::string::npos) << m;
  }
}

TEST_F(CsvReaderTest, TiesConvertMgalAndRefuseBadLines) {
  const std::string p = write("ties.csv", std::string(kTiesHeader) + "\n" +
                                              "2026-01-01T00:00:00Z,2026-01-01T01:00:00Z,45.5,-63.5,0,980612.345,0.01\n");
  const auto ties = read_ties(p);
  ASSERT_EQ(ties.size(), 1u);
  EXPECT_EQ(ties[0].t_start_ns, kT0);
  EXPECT_EQ(ties[0].t_end_ns, kT0 + 3'600'000'000'000);
  EXPECT_DOUBLE_EQ(ties[0].g_mps2, 9.80612345);
  EXPECT_DOUBLE_EQ(ties[0].sigma_mps2, 1e-7);
  EXPECT_EQ(ties[0].lon_deg, -63.5);
  EXPECT_TRUE(read_ties(write("none.csv", std::string(kTiesHeader) + "\n")).empty());
  const std::string bad = write("tbad.csv", std::string(kTiesHeader) + "\n" +
                                                "2026-01-01T00:00:00Z,2026-01-01T01:00:00Z,45.5,-63.5,0,980612.345 mGal,0.01\n");
  try {
    read_ties(bad);
    FAIL() << "expected a throw";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind(bad + ":2: ", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("g_mgal"), std::string::npos) << e.what();
  }
}

// Data domain (csv_reader.hpp): ties outside it are refused naming file, line and column; nav lines outside
// it are skipped and counted as out_of_range.
TEST_F(CsvReaderTest, TiesOutsideTheirDomainAreRefusedNamingFileLineAndColumn) {
  const std::string good = "2026-01-01T00:00:00Z,2026-01-01T01:00:00Z,45.5,-63.5,0,980612.345,0.01";
  const std::string later = "2026-01-01T02:00:00Z,2026-01-01T03:00:00Z,45.5,-63.5,0,980612.345,0.01";
  struct Case {
    std::string rows;  // data rows
    int line;          // the line blamed
    const char* expect;
  };
  const std::vector<Case> cases = {
      {"2026-01-01T00:00:00Z,2026-01-01T01:00:00Z,45.5,-63.5,0,980612.345,0", 2, "sigma_mgal must be > 0"},
      {"2026-01-01T00:00:00Z,2026-01-01T01:00:00Z,45.5,-63.5,0,980612.345,-1", 2, "sigma_mgal must be > 0 (every tie has an uncertainty), got '-1'"},
      {"2026-01-01T00:00:00Z,2026-01-01T01:00:00Z,45.5,-63.5,0,980612.345,5000", 2, "column 'sigma_mgal'"},
      {"2026-01-01T00:00:00Z,2026-01-01T01:00:00Z,200,-63.5,0,980612.345,0.01", 2,
       "out of range in column 'lat_deg': '200' (allowed [-90, 90] deg)"},
      {"2026-01-01T00:00:00Z,2026-01-01T01:00:00Z,45.5,500,0,980612.345,0.01", 2, "column 'lon_deg'"},
      {"2026-01-01T00:00:00Z,2026-01-01T01:00:00Z,45.5,-63.5,-800,980612.345,0.01", 2, "column 'depth_m'"},
      {"2026-01-01T00:00:00Z,2026-01-01T01:00:00Z,45.5,-63.5,0,1e308,0.01", 2, "column 'g_mgal': '1e308'"},
      {"2026-01-01T00:00:00Z,2026-01-01T01:00:00Z,45.5,-63.5,0,12.5,0.01", 2, "column 'g_mgal'"},
      {"2026-01-01T01:00:00Z,2026-01-01T00:00:00Z,45.5,-63.5,0,980612.345,0.01", 2, "t_end must be after t_start"},
      {later + "\n" + good + "\n" + good, 4, "the same tie window as line 3"},
      {good + "\n2026-01-01T00:30:00Z,2026-01-01T01:30:00Z,45.5,-63.5,0,980612.345,0.01", 3,
       "overlaps that of line 2"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string p = write("t" + std::to_string(i) + ".csv", std::string(kTiesHeader) + "\n" + cases[i].rows + "\n");
    try {
      read_ties(p);
      ADD_FAILURE() << "accepted: " << cases[i].rows;
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(p + ":" + std::to_string(cases[i].line) + ": ", 0), 0u) << what;
      EXPECT_NE(what.find(cases[i].expect), std::string::npos) << what;
    }
  }
  // Both bounds are inclusive where stated; two ties that only touch are fine.
  const std::string edge = write("edge.csv", std::string(kTiesHeader) + "\n" +
                                                 "2026-01-01T00:00:00Z,2026-01-01T01:00:00Z,-90,360,12000,970000,1000\n" +
                                                 "2026-01-01T01:00:00Z,2026-01-01T02:00:00Z,90,-360,-50,990000,1e-9\n");
  EXPECT_EQ(read_ties(edge).size(), 2u);
}

TEST_F(CsvReaderTest, NavOutsideTheGeographicDomainIsSkippedAndCounted) {
  const std::string row = ",45.5,-63.5,10,1,0,0,90,0,0\n";
  const std::string p = write("nav.csv", std::string(kNavHeader) + "\n" + "2026-01-01T00:00:00Z" + row +
                                             "2026-01-01T00:00:01Z,45.5,500,10,1,0,0,90,0,0\n" +
                                             "2026-01-01T00:00:02Z,-91,-63.5,10,1,0,0,90,0,0\n" +
                                             "2026-01-01T00:00:03Z,45.5,-63.5,10,1,0,0,725,0,0\n" +
                                             "2026-01-01T00:00:04Z,45.5,359.5,10,1,0,0,-359,0,0\n");
  NavReader r({p});
  std::vector<NavSample> got;
  NavSample s;
  while (r.next(s)) got.push_back(s);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[1].lon_deg, 359.5);
  EXPECT_EQ(r.stats().bad[static_cast<std::size_t>(BadLine::kOutOfRange)], 3u);
  ASSERT_EQ(r.stats().messages.size(), 3u);
  EXPECT_EQ(r.stats().messages[0], p + ":3: out of range in column 'lon_deg': '500' (allowed [-360, 360] deg)");
  EXPECT_NE(r.stats().messages[1].find(":4: out of range in column 'lat_deg'"), std::string::npos);
  EXPECT_NE(r.stats().messages[2].find(":5: out of range in column 'heading_deg'"), std::string::npos);
  EXPECT_STREQ(to_string(BadLine::kOutOfRange), "out_of_range");
}

// A fraction of 19 or more digits overflowed int64 in the fast ISO path (undefined behaviour, UBSan);
// more than 9 fraction digits are refused (as models::parse_iso8601_utc_ns does), whatever their number.
TEST_F(CsvReaderTest, LongFractionsAreRefusedCleanly) {
  for (int digits : {10, 18, 19, 20, 40}) {
    const std::string t = "2026-01-01T00:00:00." + std::string(static_cast<std::size_t>(digits), '9') + "Z";
    try {
      parse_time_field(t);
      ADD_FAILURE() << "accepted " << t;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("more than 9 fractional digits"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(parse_time_field("2026-01-01T00:00:00.999999999Z"), kT0 + 999'999'999);
  // In a triax file: the line is a bad time, the next one is read.
  const std::string p = write("tri.csv", std::string(kTriaxHeader) + "\n" +
                                             "2026-01-01T00:00:00.12345678901234567890Z,0,0,9.8,9.8,20,0,0\n" +
                                             "2026-01-01T00:00:01Z,0,0,9.8,9.8,20,1,0\n");
  TriaxReader r({p});
  TriaxSample s;
  ASSERT_TRUE(r.next(s));
  EXPECT_EQ(s.t_ns, kT0 + 1'000'000'000);
  EXPECT_EQ(r.stats().bad[static_cast<std::size_t>(BadLine::kBadTime)], 1u);
}

// ---------------------------------------------------------------------------------------------------------
// Light read (TriaxReader::restrict_to_windows): the tie pass's time-only parse of lines outside its windows.

namespace {
bool inside(const TimeWindows& w, std::int64_t t) {
  for (const auto& x : w)
    if (t >= x.first && t <= x.second) return true;
  return false;
}
}  // namespace

TEST_F(CsvReaderTest, LightReadReturnsExactlyTheInWindowSamplesOfAFullRead) {
  const auto in = random_triax(20000, 3);
  write_triax(path("triax.csv"), in);
  TriaxReader full({path("triax.csv")});
  const auto all = read_all(full);
  // Two windows given out of order, one overlapping the other, one edge exactly on a sample time.
  const TimeWindows w = {{in[15000].t_ns, in[15999].t_ns},
                         {in[100].t_ns - 1, in[2000].t_ns},
                         {in[1500].t_ns, in[3000].t_ns + 1},
                         {in[19990].t_ns, in[19990].t_ns - 1}};  // empty (end before start): ignored
  TriaxReader light({path("triax.csv")});
  EXPECT_TRUE(light.restrict_to_windows(w));
  const auto got = read_all(light);
  std::vector<TriaxSample> want;
  for (const auto& s : all)
    if (inside(w, s.t_ns)) want.push_back(s);
  ASSERT_EQ(want.size(), 2901u + 1000u);
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) expect_same(want[i], got[i], i);
  const ReaderStats& s = light.stats();
  EXPECT_EQ(s.lines_read, full.stats().lines_read);
  EXPECT_EQ(s.samples, want.size());
  EXPECT_EQ(s.skipped, in.size() - want.size());
  EXPECT_EQ(s.bad_total(), 0u);
  EXPECT_EQ(full.stats().skipped, 0u);
  // No windows at all: a full read.
  TriaxReader none({path("triax.csv")});
  none.restrict_to_windows({});
  EXPECT_EQ(read_all(none).size(), in.size());
  EXPECT_EQ(none.stats().skipped, 0u);
}

TEST_F(CsvReaderTest, LightReadRejectsBadTimesAsAFullReadAndBadLinesInsideTheWindows) {
  const std::string p = write("bad.csv", kTriaxHead +                                              // 1
                                             kGood +                                               // 2  t=0 outside
                                             "2026-01-01T00:00:01Z,0.1,0.2,9.8,9.8,4.5,7\n" +      // 3  outside
                                             "2026-01-01T00:00:02Z,abc,0.2,9.8,9.8,4.5,7,0\n" +    // 4  outside
                                             "2026-01-01T00:00:03Z,9.8 m/s2,0.2,9.8,9.8,4.5,7,0\n" +  // 5 trailing text
                                             "2026-01-01T00:00:04Z,0.1,nan,9.8,9.8,4.5,7,0\n" +    // 6 non-finite
                                             "2026-01-01T00:00:05Z,0.1,0.2,9.8,9.8,4.5,7,0\n" +    // 7 good
                                             "2026-13-01T00:00:06Z,0.1,0.2,9.8,9.8,4.5,7,0\n" +    // 8 bad time
                                             "2026-01-01T00:00:07Z,0.1,0.2,9.8,9.8,4.5\n" +        // 9 field count
                                             "2026-01-01T00:00:08Z,0.1,0.2,9.8,9.8,4.5,-1,0\n" +   // 10 seq negative
                                             "\n" +                                                // 11 blank
                                             "2026-01-01T00:00:09Z,0.1,0.2,9.8,9.8,4.5,8,0\r\n" +  // 12 outside
                                             "noon,0.1,0.2,9.8,9.8,4.5,9,0\n" +                    // 13 bad time
                                             " 2026-01-01T00:00:10Z ,x,0.2,1e999,9.8,4.5,7,0\n" +  // 14 outside
                                             "2026-01-01T00:00:11Z,0.1,0.2,9.8,9.8,4.5,7,0,\n");   // 15 outside
  TriaxReader r({p});
  r.restrict_to_windows({{kT0 + 3'000'000'000, kT0 + 8'000'000'000}});
  const auto v = read_all(r);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].t_ns, kT0 + 5'000'000'000);
  const ReaderStats& s = r.stats();
  EXPECT_EQ(s.lines_read, 13u);
  EXPECT_EQ(s.skipped, 6u);  // lines 2, 3, 4, 12, 14, 15: time only
  EXPECT_EQ(s.bad_count(BadLine::kTrailingText), 1u);
  EXPECT_EQ(s.bad_count(BadLine::kNonFinite), 1u);
  EXPECT_EQ(s.bad_count(BadLine::kFieldCount), 1u);
  EXPECT_EQ(s.bad_count(BadLine::kNotANumber), 1u);
  EXPECT_EQ(s.bad_count(BadLine::kBadTime), 2u);  // as the full read: lines 8 and 13, same messages
  EXPECT_EQ(s.samples + s.skipped + s.bad_total(), s.lines_read);
  TriaxReader full({p});
  read_all(full);
  std::vector<std::string> full_time_msgs, light_time_msgs;
  for (const auto& m : full.stats().messages)
    if (m.find("bad time") != std::string::npos) full_time_msgs.push_back(m);
  for (const auto& m : s.messages)
    if (m.find("bad time") != std::string::npos) light_time_msgs.push_back(m);
  EXPECT_EQ(light_time_msgs, full_time_msgs);
  EXPECT_EQ(s.bad_count(BadLine::kBadTime), full.stats().bad_count(BadLine::kBadTime));
  ASSERT_EQ(s.messages.size(), 6u);
  EXPECT_EQ(s.messages[0].rfind(p + ":5: ", 0), 0u) << s.messages[0];
  EXPECT_EQ(s.messages[3].rfind(p + ":9: ", 0), 0u) << s.messages[3];
}

TEST_F(CsvReaderTest, LightReadFindsTheTimeColumnAnywhereAndNumbersSkippedLinesWithoutSeq) {
  std::string text = "ax_mps2 , ay_mps2,stamp,az_mps2,v_mps2,temp_degC\n";
  for (int i = 0; i < 100; ++i) {
    text += "0.1,0.2, " + std::to_string(1767225600 + i) + ".5 ,9.8,9.80255," + std::to_string(4 + i) + "\n";
  }
  const std::string p = write("foreign.csv", text);
  const ColumnMap map = {{"time", "stamp"}};
  TriaxReader full({p}, map);
  const auto all = read_all(full);
  ASSERT_EQ(all.size(), 100u);
  TriaxReader light({p}, map);
  light.restrict_to_windows({{all[40].t_ns, all[59].t_ns}});
  const auto got = read_all(light);
  ASSERT_EQ(got.size(), 20u);
  for (std::size_t i = 0; i < got.size(); ++i) expect_same(all[40 + i], got[i], i);
  EXPECT_EQ(got[0].seq, 40u);
  EXPECT_EQ(light.stats().skipped, 80u);
}

TEST_F(CsvReaderTest, LightReadStillRefusesOverlappingFiles) {
  const auto in = random_triax(200, 4);
  write_triax(path("a.csv"), std::vector<TriaxSample>(in.begin(), in.begin() + 150));
  write_triax(path("b.csv"), std::vector<TriaxSample>(in.begin() + 100, in.end()));  // starts inside a.csv
  TriaxReader light({path("a.csv"), path("b.csv")});
  light.restrict_to_windows({{in[10].t_ns, in[20].t_ns}});  // b.csv's lines are all passed over
  EXPECT_THROW(read_all(light), std::runtime_error);
}

// The readers' exact fast path for short decimals (csv_reader.cpp fast_decimal) must give the value
// std::from_chars gives, bit for bit, for every text — and leave every other text to it.
TEST_F(CsvReaderTest, NumbersParseBitForBitAsFromChars) {
  std::mt19937_64 rng(11);
  std::vector<std::string> texts = {"0", "-0", "0.0", "-0.000", "1", "9.8", "0.1", "0.3", "-2.5", "123.456",
                                    "9007199254740992", "9007199254740993", "9007199254740991.5",
                                    "900719925474099.3", "0.0000000000000000000001", "0.00000000000000000000001",
                                    "1234567890123456789", "12345678901234567890", "00000000000000000001.25",
                                    "4.000000000000000000001", "0.30000000000000004", "1e5", "1.5E-3", "1.",
                                    ".5", "-.5", "17976931348623157e292", "2.2250738585072014e-308"};
  auto digits = [&](int n) {
    std::string d;
    for (int i = 0; i < n; ++i) d += static_cast<char>('0' + rng() % 10);
    return d;
  };
  for (int i = 0; i < 60000; ++i) {
    std::string t = (rng() % 4 == 0) ? "-" : "";
    const int n_int = 1 + static_cast<int>(rng() % 10), n_frac = static_cast<int>(rng() % 19);
    t += digits(n_int);
    if (n_frac > 0) t += "." + digits(n_frac);
    texts.push_back(t);
  }
  std::string csv = kTriaxHead;
  std::vector<std::string> used;
  for (std::size_t i = 0; i + 2 < texts.size(); i += 3) {
    csv += models::format_iso8601_utc_ns(kT0 + static_cast<std::int64_t>(i) * 1'000'000) + "," + texts[i] + "," +
           texts[i + 1] + "," + texts[i + 2] + ",9.8,4.5,1,0\n";
    used.insert(used.end(), {texts[i], texts[i + 1], texts[i + 2]});
  }
  TriaxReader r({write("numbers.csv", csv)});
  const auto v = read_all(r);
  ASSERT_EQ(v.size() * 3, used.size());  // every text above is a valid finite number
  std::size_t checked = 0;
  for (std::size_t k = 0; k < v.size(); ++k) {
    const double got[3] = {v[k].ax_mps2, v[k].ay_mps2, v[k].az_mps2};
    for (int c = 0; c < 3; ++c) {
      const std::string& t = used[3 * k + static_cast<std::size_t>(c)];
      double want = 0;
      const auto res = std::from_chars(t.data(), t.data() + t.size(), want);
      ASSERT_EQ(res.ptr, t.data() + t.size()) << t;
      std::uint64_t a = 0, b = 0;
      std::memcpy(&a, &got[c], 8);
      std::memcpy(&b, &want, 8);
      EXPECT_EQ(a, b) << "'" << t << "': " << got[c] << " vs from_chars " << want;
      ++checked;
    }
  }
  EXPECT_EQ(checked, used.size());
  // Texts that are not plain numbers are still refused by reason (trailing text, not a number).
  TriaxReader bad({write("bad_numbers.csv", kTriaxHead + "2026-01-01T00:00:00Z,1.5x,0,9.8,9.8,4.5,1,0\n" +
                                                "2026-01-01T00:00:01Z,-,0,9.8,9.8,4.5,1,0\n" +
                                                "2026-01-01T00:00:02Z,1..5,0,9.8,9.8,4.5,1,0\n" +
                                                "2026-01-01T00:00:03Z,1.5 ,0,9.8,9.8,4.5,1,0\n")});
  const auto bv = read_all(bad);
  ASSERT_EQ(bv.size(), 1u);  // "1.5 " is trimmed
  EXPECT_EQ(bv[0].ax_mps2, 1.5);
  EXPECT_EQ(bad.stats().bad_count(BadLine::kTrailingText), 2u);
  EXPECT_EQ(bad.stats().bad_count(BadLine::kNotANumber), 1u);
}
