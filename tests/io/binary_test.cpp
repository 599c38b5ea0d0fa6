// Binary sample format (io/binary.hpp): byte layout, round trips, truncation, refusals, CSV/binary factory.
#include "auvgrav/io/formats/binary.hpp"
#include "auvgrav/io/formats/csv.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

namespace fs = std::filesystem;
using namespace auvgrav;
using namespace auvgrav::io;

namespace {

class BinaryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("auvgrav_binary_" + std::string(info->name()) + "_" + std::to_string(static_cast<long>(::getpid())));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

constexpr std::int64_t kT0 = 1'767'225'600'000'000'000;  // 2026-01-01T00:00:00Z

std::vector<unsigned char> bytes(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}
void put_bytes(const std::string& p, const std::vector<unsigned char>& b) {
  std::ofstream f(p, std::ios::binary);
  f.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

std::vector<TriaxSample> make_triax(std::size_t n, std::int64_t t0) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  std::vector<TriaxSample> v(n);
  for (std::size_t i = 0; i < n; ++i) {
    auto& s = v[i];
    s.t_ns = t0 + static_cast<std::int64_t>(i) * 50'000'000 + 3;
    s.ax_mps2 = u(rng);
    s.ay_mps2 = u(rng);
    s.az_mps2 = 9.8 + u(rng) * 1e-6;
    s.v_mps2 = u(rng);
    s.temp_degC = u(rng);
    s.seq = static_cast<std::uint32_t>(rng());
    s.status = static_cast<std::uint32_t>(rng());
  }
  if (n > 2) {
    v[0].ax_mps2 = std::numeric_limits<double>::denorm_min();
    v[1].ay_mps2 = -0.0;
    v[2].t_ns = -5;  // before the epoch, and going backwards: passed through
  }
  return v;
}

void write_triax_bin(const std::string& p, const std::vector<TriaxSample>& v) {
  BinaryWriter w(p, BinaryRecordType::kTriax);
  for (const auto& s : v) w.write(s);
  w.close();
}

std::vector<TriaxSample> read_all(TriaxSource& r) {
  std::vector<TriaxSample> v;
  TriaxSample s;
  while (r.next(s)) v.push_back(s);
  return v;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST_F(BinaryTest, HeaderAndRecordLayoutAreAsDocumented) {
  TriaxSample s;
  s.t_ns = 0x0102030405060708;
  s.ax_mps2 = 1.0;  // 0x3FF0000000000000
  s.seq = 0xA1B2C3D4;
  s.status = 1;
  write_triax_bin(path("t.bin"), {s});
  const auto b = bytes(path("t.bin"));
  ASSERT_EQ(b.size(), kBinaryHeaderSize + kBinaryTriaxRecordSize);
  EXPECT_EQ(std::string(b.begin(), b.begin() + 8), "AUVGRAV1");
  EXPECT_EQ(b[8], 1);   // triax
  EXPECT_EQ(b[9], 1);   // version
  EXPECT_EQ(b[10], 56);  // record size, little-endian
  EXPECT_EQ(b[11], 0);
  for (int i = 12; i < 16; ++i) EXPECT_EQ(b[static_cast<std::size_t>(i)], 0) << i;
  const unsigned char t_le[8] = {0x08, 0x07, 0x06, 0x05, 0x04, 0x03, 0x02, 0x01};
  EXPECT_EQ(std::memcmp(b.data() + 16, t_le, 8), 0);
  const unsigned char one_le[8] = {0, 0, 0, 0, 0, 0, 0xF0, 0x3F};
  EXPECT_EQ(std::memcmp(b.data() + 24, one_le, 8), 0);
  const unsigned char seq_le[4] = {0xD4, 0xC3, 0xB2, 0xA1};
  EXPECT_EQ(std::memcmp(b.data() + 16 + 48, seq_le, 4), 0);
  EXPECT_EQ(b[16 + 52], 1);

  NavSample n;
  n.quality = 2;
  BinaryWriter w(path("n.bin"), BinaryRecordType::kNav);
  w.write(n);
  w.close();
  const auto nb = bytes(path("n.bin"));
  ASSERT_EQ(nb.size(), kBinaryHeaderSize + kBinaryNavRecordSize);
  EXPECT_EQ(nb[8], 2);
  EXPECT_EQ(nb[10], 84);
  EXPECT_EQ(nb[16 + 80], 2);
}

TEST_F(BinaryTest, TriaxRoundTripIsBitExact) {
  const auto in = make_triax(40000, kT0);  // > one read buffer (16384 records)
  write_triax_bin(path("t.bin"), in);
  BinaryTriaxReader r({path("t.bin")});
  const auto out = read_all(r);
  ASSERT_EQ(out.size(), in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    ASSERT_EQ(out[i].t_ns, in[i].t_ns) << i;
    ASSERT_TRUE(same_bits(out[i].ax_mps2, in[i].ax_mps2)) << i;
    ASSERT_TRUE(same_bits(out[i].ay_mps2, in[i].ay_mps2)) << i;
    ASSERT_TRUE(same_bits(out[i].az_mps2, in[i].az_mps2)) << i;
    ASSERT_TRUE(same_bits(out[i].v_mps2, in[i].v_mps2)) << i;
    ASSERT_TRUE(same_bits(out[i].temp_degC, in[i].temp_degC)) << i;
    ASSERT_EQ(out[i].seq, in[i].seq) << i;
    ASSERT_EQ(out[i].status, in[i].status) << i;
  }
  EXPECT_EQ(r.stats().samples, in.size());
  EXPECT_EQ(r.stats().lines_read, in.size());
  EXPECT_EQ(r.stats().bad_total(), 0u);
}

TEST_F(BinaryTest, NavRoundTripIsBitExact) {
  std::vector<NavSample> in(1000);
  for (std::size_t i = 0; i < in.size(); ++i) {
    auto& s = in[i];
    const double x = static_cast<double>(i);
    s.t_ns = kT0 + static_cast<std::int64_t>(i) * 100'000'000;
    s.lat_deg = 45.0 + x * 1e-7;
    s.lon_deg = -63.0 - x * 1e-7;
    s.depth_m = 100.0 + x / 3.0;
    s.v_east_mps = 1.0 / (x + 1.0);
    s.v_north_mps = -x;
    s.v_up_mps = 1e-300 * x;
    s.heading_deg = std::fmod(x, 360.0);
    s.pitch_deg = x / 7.0;
    s.roll_deg = -x / 11.0;
    s.quality = static_cast<std::uint32_t>(i % 3);
  }
  {
    BinaryWriter w(path("n.bin"), BinaryRecordType::kNav);
    for (const auto& s : in) w.write(s);
  }  // the destructor closes
  BinaryNavReader r({path("n.bin")});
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
    EXPECT_EQ(s.quality, in[i].quality);
    ++i;
  }
  EXPECT_EQ(i, in.size());
}

TEST_F(BinaryTest, TruncatedLastRecordCountedNotCrashed) {
  const auto in = make_triax(10, kT0);
  write_triax_bin(path("t.bin"), in);
  auto b = bytes(path("t.bin"));
  b.resize(b.size() - 20);  // the 10th record loses its last 20 bytes
  put_bytes(path("t.bin"), b);
  BinaryTriaxReader r({path("t.bin")});
  const auto out = read_all(r);
  ASSERT_EQ(out.size(), 9u);
  EXPECT_EQ(out[8].t_ns, in[8].t_ns);
  EXPECT_EQ(r.stats().bad_count(BadLine::kTruncatedRecord), 1u);
  EXPECT_EQ(r.stats().lines_read, 10u);
  ASSERT_EQ(r.stats().messages.size(), 1u);
  const std::string want = path("t.bin") + ":record 10 (byte " + std::to_string(16 + 9 * 56) + "): ";
  EXPECT_EQ(r.stats().messages[0].rfind(want, 0), 0u) << r.stats().messages[0];
  EXPECT_NE(r.stats().messages[0].find("36 of 56 bytes"), std::string::npos) << r.stats().messages[0];
}

TEST_F(BinaryTest, NonFiniteRecordSkippedAsInCsv) {
  auto in = make_triax(5, kT0);
  in[3].temp_degC = std::numeric_limits<double>::quiet_NaN();
  write_triax_bin(path("t.bin"), in);
  BinaryTriaxReader r({path("t.bin")});
  const auto out = read_all(r);
  ASSERT_EQ(out.size(), 4u);
  EXPECT_EQ(out[3].t_ns, in[4].t_ns);
  EXPECT_EQ(r.stats().bad_count(BadLine::kNonFinite), 1u);
  ASSERT_EQ(r.stats().messages.size(), 1u);
  EXPECT_NE(r.stats().messages[0].find(":record 4 "), std::string::npos) << r.stats().messages[0];
  EXPECT_NE(r.stats().messages[0].find("temp_degC"), std::string::npos) << r.stats().messages[0];
}

TEST_F(BinaryTest, WrongFilesRefusedAtOpenNamingThem) {
  write_triax_bin(path("t.bin"), make_triax(3, kT0));
  {
    BinaryWriter w(path("n.bin"), BinaryRecordType::kNav);
  }
  const auto expect_throw = [](auto&& make, const std::string& needle1, const std::string& needle2) {
    try {
      make();
      ADD_FAILURE() << "expected a throw mentioning " << needle2;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(needle1), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(needle2), std::string::npos) << e.what();
    }
  };
  expect_throw([&] { BinaryTriaxReader r({path("n.bin")}); }, path("n.bin"), "holds nav records, expected triax");
  expect_throw([&] { BinaryNavReader r({path("t.bin")}); }, path("t.bin"), "holds triax records, expected nav");
  expect_throw([&] { BinaryTriaxReader r({path("missing.bin")}); }, path("missing.bin"), "cannot open");
  std::ofstream(path("text.bin")) << std::string(kTriaxHeader) << "\n";
  expect_throw([&] { BinaryTriaxReader r({path("text.bin")}); }, path("text.bin"), "not an auvgrav binary file");
  auto b = bytes(path("t.bin"));
  b[9] = 2;
  put_bytes(path("v2.bin"), b);
  expect_throw([&] { BinaryTriaxReader r({path("v2.bin")}); }, path("v2.bin"), "version 2 not supported");
  b[9] = 1;
  b[10] = 60;
  put_bytes(path("rs.bin"), b);
  expect_throw([&] { BinaryTriaxReader r({path("rs.bin")}); }, path("rs.bin"), "record size 60");
  put_bytes(path("short.bin"), std::vector<unsigned char>(b.begin(), b.begin() + 10));
  expect_throw([&] { BinaryTriaxReader r({path("short.bin")}); }, path("short.bin"), "header truncated");

  // An empty file and a header-only file hold no samples and are not errors.
  put_bytes(path("empty.bin"), {});
  BinaryTriaxReader e({path("empty.bin"), path("t.bin")});
  EXPECT_EQ(read_all(e).size(), 3u);
  BinaryNavReader h({path("n.bin")});
  NavSample n;
  EXPECT_FALSE(h.next(n));

  BinaryWriter w(path("w.bin"), BinaryRecordType::kTriax);
  EXPECT_THROW(w.write(NavSample{}), std::logic_error);
}

TEST_F(BinaryTest, OverlappingBinaryFilesRefused) {
  write_triax_bin(path("a.bin"), make_triax(5, kT0 + 1'000'000'000'000));
  write_triax_bin(path("b.bin"), make_triax(5, kT0 + 2'000'000'000'000));
  {
    // in order: fine (make_triax puts one sample at t = −5 ns in each, but only file starts are compared)
    std::vector<TriaxSample> c = make_triax(5, kT0 + 3'000'000'000'000);
    c[2].t_ns = kT0 + 3'000'000'000'000 + 1;
    write_triax_bin(path("c.bin"), c);
  }
  BinaryTriaxReader ok({path("a.bin"), path("c.bin")});
  EXPECT_EQ(read_all(ok).size(), 10u);
  BinaryTriaxReader bad({path("b.bin"), path("a.bin")});
  TriaxSample s;
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(bad.next(s));
  try {
    bad.next(s);
    FAIL() << "expected a throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'" + path("a.bin") + "' starts at"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'" + path("b.bin") + "' ends at"), std::string::npos) << e.what();
  }
}

TEST_F(BinaryTest, FactoryChoosesByMagicAndBothPathsAgree) {
  const auto in = make_triax(100, kT0);
  write_triax_bin(path("t.bin"), in);
  {
    CsvWriter w(path("t.csv"), kTriaxHeader);
    for (const auto& s : in) {
      w.time(s.t_ns).num(s.ax_mps2).num(s.ay_mps2).num(s.az_mps2).num(s.v_mps2).num(s.temp_degC).integer(s.seq).integer(
          s.status);
      w.end_row();
    }
  }
  EXPECT_TRUE(is_binary_file(path("t.bin")));
  EXPECT_FALSE(is_binary_file(path("t.csv")));
  auto bin = open_triax({path("t.bin")});
  auto csv = open_triax({path("t.csv")});
  EXPECT_NE(dynamic_cast<BinaryTriaxReader*>(bin.get()), nullptr);
  EXPECT_NE(dynamic_cast<TriaxReader*>(csv.get()), nullptr);
  const auto a = read_all(*bin);
  const auto b = read_all(*csv);
  ASSERT_EQ(a.size(), in.size());
  ASSERT_EQ(b.size(), in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ(a[i].t_ns, b[i].t_ns);
    EXPECT_TRUE(same_bits(a[i].ax_mps2, b[i].ax_mps2));
    EXPECT_TRUE(same_bits(a[i].ay_mps2, b[i].ay_mps2));
    EXPECT_EQ(a[i].seq, b[i].seq);
  }
  EXPECT_THROW(open_triax({path("t.bin"), path("t.csv")}), std::runtime_error);
  EXPECT_THROW(open_nav({path("missing.csv")}), std::runtime_error);
  {
    BinaryWriter w(path("n.bin"), BinaryRecordType::kNav);
    w.write(NavSample{});
  }
  auto nav = open_nav({path("n.bin")});
  NavSample n;
  EXPECT_TRUE(nav->next(n));
  EXPECT_FALSE(nav->next(n));
}
