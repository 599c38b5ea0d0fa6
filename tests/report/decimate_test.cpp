// Display decimation of the HTML report (io/report/decimate.hpp): min/max per bucket keeps every spike.
#include "auvgrav/io/report/decimate.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

using auvgrav::io::decimate_minmax;

TEST(Decimate, ShortSeriesAreKeptWhole) {
  const std::vector<double> y = {3, 1, 2};
  const auto idx = decimate_minmax(3, {&y}, 100);
  EXPECT_EQ(idx, (std::vector<std::size_t>{0, 1, 2}));
}

TEST(Decimate, KeepsSpikesGapsEndsAndTheBound) {
  const std::size_t n = 100000;
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<double> y(n);
  for (auto& v : y) v = noise(rng);
  y[12345] = 50.0;   // a one-sample spike up
  y[67890] = -40.0;  // and down
  y[4242] = std::numeric_limits<double>::quiet_NaN();  // a gap
  const auto idx = decimate_minmax(n, {&y}, 2000);
  EXPECT_LE(idx.size(), 2000u + 2u + 1000u);  // 2 per bucket, the ends, at most one NaN per bucket
  EXPECT_GE(idx.size(), 1000u);
  for (std::size_t i = 1; i < idx.size(); ++i) ASSERT_LT(idx[i - 1], idx[i]);
  EXPECT_EQ(idx.front(), 0u);
  EXPECT_EQ(idx.back(), n - 1);
  const auto has = [&](std::size_t i) { return std::find(idx.begin(), idx.end(), i) != idx.end(); };
  EXPECT_TRUE(has(12345));
  EXPECT_TRUE(has(67890));
  EXPECT_TRUE(has(4242));
  // Every bucket's extremes are kept: the kept maximum of each bucket equals the true one.
  const std::size_t buckets = 1000;
  for (std::size_t b = 0; b < buckets; ++b) {
    const std::size_t lo = b * n / buckets, hi = (b + 1) * n / buckets;
    double mx = -1e300, kept = -1e300;
    for (std::size_t i = lo; i < hi; ++i)
      if (std::isfinite(y[i])) mx = std::max(mx, y[i]);
    for (std::size_t i : idx)
      if (i >= lo && i < hi && std::isfinite(y[i])) kept = std::max(kept, y[i]);
    ASSERT_EQ(kept, mx) << "bucket " << b;
  }
}

TEST(Decimate, SeveralSeriesAndBadArguments) {
  std::vector<double> a(1000, 0.0), b(1000, 0.0), c(10, 0.0);
  a[10] = 1;
  b[990] = -1;
  const auto idx = decimate_minmax(1000, {&a, &b}, 100);
  EXPECT_NE(std::find(idx.begin(), idx.end(), 10u), idx.end());
  EXPECT_NE(std::find(idx.begin(), idx.end(), 990u), idx.end());
  EXPECT_THROW(decimate_minmax(1000, {&a, &c}, 100), std::invalid_argument);
  EXPECT_THROW(decimate_minmax(1000, {&a}, 1), std::invalid_argument);
}
