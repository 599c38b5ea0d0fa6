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

// format_fixed (csv.hpp; the MGD77T writer's fixed decimals) must write what std::to_chars(…, fixed,
// decimals) writes: on values the fast path takes, on exact and near halves (which it leaves to
// std::to_chars), on ±0 and tiny negatives ("-0.000"), on values too large for it, and on random bits.
TEST(FixedDouble, EqualsToCharsFixedForEveryDecimalCount) {
  const auto fixed_ours = [](double v, int d) {
    char b[400];
    return std::string(b, auvgrav::io::format_fixed(v, d, b));
  };
  const auto fixed_theirs = [](double v, int d) {
    char b[400];
    return std::string(b, std::to_chars(b, b + sizeof b, v, std::chars_format::fixed, d).ptr);
  };
  for (int d = 0; d <= 12; ++d) {
    for (double v : {0.0, -0.0, 0.5, -0.5, 1.5, 2.5, 0.125, 0.375, -0.125, 1e-10, -1e-10, 0.0005, -0.0005, 0.00049999999999999,
                     45.1234565, 999.9995, -999.9995, 4503599627370495.0, 4503599627370496.0, 1e15, 1e22, -1e22,
                     123456.789, std::numeric_limits<double>::min(), std::numeric_limits<double>::max(),
                     std::numeric_limits<double>::denorm_min()}) {
      ASSERT_EQ(fixed_ours(v, d), fixed_theirs(v, d)) << v << " with " << d << " decimals";
    }
  }
  std::mt19937_64 rng(20261225);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> ex(-8, 9), dec(0, 9);
  for (int i = 0; i < 1'500'000; ++i) {
    const int d = dec(rng);
    // Data-like values (degrees, metres, mGal) and values on or near a decimal half at d.
    const double v = u(rng) * std::pow(10.0, ex(rng));
    ASSERT_EQ(fixed_ours(v, d), fixed_theirs(v, d)) << v << " " << d;
    const double half = (std::round(v * std::pow(10.0, d)) + 0.5) / std::pow(10.0, d);
    ASSERT_EQ(fixed_ours(half, d), fixed_theirs(half, d)) << half << " " << d;
    ASSERT_EQ(fixed_ours(std::nextafter(half, 0.0), d), fixed_theirs(std::nextafter(half, 0.0), d)) << d;
    // Any finite bit pattern (mostly far outside the fast path).
    std::uint64_t bits = rng();
    double x;
    std::memcpy(&x, &bits, sizeof x);
    if (std::isfinite(x)) {
      ASSERT_EQ(fixed_ours(x, d), fixed_theirs(x, d)) << bits << " " << d;
    }
  }
}
