// format_shortest (io/formats/csv.hpp) must write exactly what std::to_chars(first, last, double) writes:
// the CSV writers switched to it for speed, and their files must stay byte for byte the same.
#include "auvgrav/io/formats/csv.hpp"

#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>

using auvgrav::io::format_shortest;

namespace {

std::string ours(double v) {
  char b[64];
  return std::string(b, format_shortest(v, b));
}
std::string theirs(double v) {
  char b[64];
  return std::string(b, std::to_chars(b, b + sizeof b, v).ptr);
}

}  // namespace

TEST(ShortestDouble, SpecialAndEdgeValues) {
  const double lim[] = {0.0,
                        -0.0,
                        1.0,
                        -1.0,
                        0.1,
                        9.80665,
                        983969.5373455879,
                        1e-5,
                        1e-4,
                        123456789012345680.0,
                        1e15,
                        1e16,
                        1e17,
                        1e21,
                        1e22,
                        1e23,
                        5e-324,
                        std::numeric_limits<double>::min(),
                        std::numeric_limits<double>::max(),
                        std::numeric_limits<double>::lowest(),
                        std::numeric_limits<double>::epsilon(),
                        std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity(),
                        std::numeric_limits<double>::quiet_NaN(),
                        -std::numeric_limits<double>::quiet_NaN(),
                        0.3,
                        2.0 / 3.0,
                        100.0,
                        1234.5,
                        0.001,
                        0.00123,
                        1.5e-7,
                        12345678.0};
  for (double v : lim) EXPECT_EQ(ours(v), theirs(v)) << theirs(v);
  // Every power of ten and its neighbours (the fixed/scientific choice turns on the exponent).
  for (int k = -320; k <= 308; ++k) {
    const double p = std::pow(10.0, k);
    for (double v : {p, std::nextafter(p, 0.0), std::nextafter(p, INFINITY), 3.0 * p, -7.25 * p}) {
      ASSERT_EQ(ours(v), theirs(v)) << k;
    }
  }
}

TEST(ShortestDouble, RandomBitPatternsAndDataLikeValues) {
  std::mt19937_64 rng(20261218);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> ex(-12, 8);
  std::int64_t checked = 0;
  for (int i = 0; i < 2'000'000; ++i) {
    // Any finite bit pattern.
    std::uint64_t bits = rng();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    if (std::isfinite(v)) {
      ASSERT_EQ(ours(v), theirs(v)) << bits;
      ++checked;
    }
    // Values such as the writers see (accelerations, degrees, mGal, metres, short decimals).
    const double d = u(rng) * std::pow(10.0, ex(rng));
    ASSERT_EQ(ours(d), theirs(d));
    const double r = std::round(d * 1e7) / 1e7;
    ASSERT_EQ(ours(r), theirs(r));
    checked += 2;
  }
  EXPECT_GT(checked, 5'000'000);
}
