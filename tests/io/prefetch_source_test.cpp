// PrefetchSource: the wrapped source's samples, in order, whatever the block size; its exception at the same
// place in the stream; its stats exact at the end; restrict_to_windows forwarded before the first next().
#include "auvgrav/io/formats/prefetch_source.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

using namespace auvgrav;
using namespace auvgrav::io;

namespace {

// n samples t = 1..n; throws after `fail_after` of them when ≥ 0.
class Counting final : public TriaxSource {
 public:
  Counting(std::int64_t n, std::int64_t fail_after = -1) : n_(n), fail_after_(fail_after) {}
  bool next(TriaxSample& out) override {
    if (fail_after_ >= 0 && i_ == fail_after_) throw std::runtime_error("triax.csv:" + std::to_string(i_ + 2) + ": bad");
    if (i_ == n_) return false;
    ++i_;
    out = TriaxSample{};
    out.t_ns = i_;
    out.az_mps2 = 9.8 + 1e-9 * static_cast<double>(i_);
    ++stats_.samples;
    ++stats_.lines_read;
    return true;
  }
  const ReaderStats& stats() const override { return stats_; }
  bool restrict_to_windows(TimeWindows w) override {
    windows = std::move(w);
    return true;
  }
  TimeWindows windows;

 private:
  std::int64_t n_, fail_after_, i_ = 0;
  ReaderStats stats_;
};

TEST(PrefetchSource, TheSameSamplesInOrder) {
  for (const std::int64_t n : {0, 1, 63, 64, 65, 1000, 4097}) {
    for (const std::size_t block : {std::size_t{1}, std::size_t{64}, std::size_t{4096}}) {
      Counting inner(n);
      PrefetchTriaxSource src(inner, block);
      TriaxSample s;
      std::int64_t k = 0;
      while (src.next(s)) {
        ++k;
        ASSERT_EQ(s.t_ns, k) << "n " << n << " block " << block;
        ASSERT_EQ(s.az_mps2, 9.8 + 1e-9 * static_cast<double>(k));
      }
      EXPECT_EQ(k, n) << "block " << block;
      EXPECT_FALSE(src.next(s));  // and stays at the end
      EXPECT_EQ(src.stats().samples, static_cast<std::uint64_t>(n));
    }
  }
}

TEST(PrefetchSource, TheSourcesExceptionAtItsPlace) {
  Counting inner(1000, 130);
  PrefetchTriaxSource src(inner, 64);
  TriaxSample s;
  std::int64_t k = 0;
  try {
    while (src.next(s)) ++k;
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "triax.csv:132: bad");
  }
  EXPECT_EQ(k, 130);  // every sample before the bad line
  EXPECT_FALSE(src.next(s));
  EXPECT_EQ(src.stats().samples, 130u);
}

TEST(PrefetchSource, StoppingEarlyDoesNotHang) {
  Counting inner(100000);
  {
    PrefetchTriaxSource src(inner, 16);
    TriaxSample s;
    for (int i = 0; i < 40; ++i) ASSERT_TRUE(src.next(s));
  }
  SUCCEED();
}

TEST(PrefetchSource, RestrictToWindowsIsForwardedBeforeTheFirstNext) {
  Counting inner(10);
  PrefetchTriaxSource src(inner, 4);
  EXPECT_TRUE(src.restrict_to_windows({{1, 5}}));
  ASSERT_EQ(inner.windows.size(), 1u);
  TriaxSample s;
  ASSERT_TRUE(src.next(s));
  EXPECT_THROW(src.restrict_to_windows({{1, 5}}), std::logic_error);
}

TEST(PrefetchSource, RefusesAZeroBlock) {
  Counting inner(1);
  EXPECT_THROW(PrefetchTriaxSource(inner, 0), std::invalid_argument);
}

}  // namespace
