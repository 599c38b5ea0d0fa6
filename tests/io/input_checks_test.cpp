// A run that produced nothing usable fails, and says why (io/input_checks.hpp).
#include "auvgrav/io/mission/input_checks.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

using namespace auvgrav;
using io::TimeSpan;

namespace {
constexpr std::int64_t kS = 1'000'000'000LL;
constexpr std::int64_t kT0 = 1'772'323'200LL * kS;  // 2026-03-01T00:00:00Z

TimeSpan span(std::int64_t from, std::int64_t to, std::int64_t step = kS) {
  TimeSpan s;
  for (std::int64_t t = from; t <= to; t += step) s.add(t);
  return s;
}
std::string message(const engine::RunCounters& c, std::uint64_t outputs, const TimeSpan& tri, const TimeSpan& nav,
                    const io::ReaderStats& tr = {}, double offset_s = 0) {
  try {
    io::check_run_result(c, outputs, tri, tr, nav, {}, offset_s, "'triax.csv'", "'nav.csv'");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}
engine::RunCounters counters(std::int64_t in, std::int64_t used) {
  engine::RunCounters c;
  c.triax_in = in;
  c.triax_used = used;
  c.rejected[static_cast<int>(engine::Reject::kTriaxNoNavigation)] = in - used;
  return c;
}
}  // namespace

TEST(InputChecks, TimeSpanCountsStepsBack) {
  TimeSpan s;
  for (std::int64_t t : {5, 4, 3, 7}) s.add(t);
  EXPECT_EQ(s.samples, 4u);
  EXPECT_EQ(s.backwards, 2u);
  EXPECT_EQ(s.first_ns, 5);
  EXPECT_EQ(s.last_ns, 7);
  EXPECT_EQ(s.min_ns, 3);
  EXPECT_EQ(s.max_ns, 7);
}

TEST(InputChecks, AGoodRunPasses) {
  const TimeSpan tri = span(kT0, kT0 + 1800 * kS), nav = span(kT0, kT0 + 1800 * kS, kS / 10);
  EXPECT_EQ(message(counters(1801, 1800), 170, tri, nav), "");
}

TEST(InputChecks, NoOutputPointsFails) {
  // Spans fine, triax used: the mission is shorter than the output filter.
  const TimeSpan tri = span(kT0, kT0 + 100 * kS), nav = span(kT0, kT0 + 100 * kS, kS / 10);
  const std::string m = message(counters(101, 100), 0, tri, nav);
  EXPECT_NE(m.find("no output points"), std::string::npos) << m;
  EXPECT_NE(m.find("filter.length_s"), std::string::npos) << m;
}

TEST(InputChecks, TheThresholdIsTenPercentOfTheTriaxLines) {
  // Nav covers the first 15 % / 5 % of the triax span: 15 % used passes, 5 % fails with the counts.
  const TimeSpan tri = span(kT0, kT0 + 1000 * kS);
  EXPECT_EQ(message(counters(1001, 150), 10, tri, span(kT0, kT0 + 150 * kS)), "");
  const std::string m = message(counters(1001, 50), 3, tri, span(kT0, kT0 + 50 * kS));
  EXPECT_NE(m.find("used only 50 of the 1001 triax data lines"), std::string::npos) << m;
  EXPECT_NE(m.find("only 5.0 % of the triax time span is inside the navigation's"), std::string::npos) << m;
  // Exactly 10 % used fails too (the documented rule: 10 % or less).
  EXPECT_NE(message(counters(1000, 100), 5, tri, tri), "");
}

TEST(InputChecks, DisjointSpansNameBothSpansAndTheTimeZone) {
  const TimeSpan tri = span(kT0 - 7200 * kS, kT0 - 5400 * kS), nav = span(kT0, kT0 + 1800 * kS, kS / 10);
  const std::string m = message(counters(1801, 0), 0, tri, nav);
  EXPECT_NE(m.find("all 1801 triax samples are outside the navigation's time span"), std::string::npos) << m;
  EXPECT_NE(m.find("triax 2026-02-28T22:00:00"), std::string::npos) << m;
  EXPECT_NE(m.find("navigation 2026-03-01T00:00:00"), std::string::npos) << m;
  EXPECT_NE(m.find("2.00 h after"), std::string::npos) << m;
  EXPECT_NE(m.find("time zone"), std::string::npos) << m;
  // The same spans brought together by nav_time_offset_s: no time-span explanation, the counts instead.
  const std::string m2 = message(counters(1801, 0), 0, tri, nav, {}, 7200);
  EXPECT_EQ(m2.find("time zone"), std::string::npos) << m2;
  EXPECT_NE(m2.find("triax_no_navigation 1801"), std::string::npos) << m2;
}

TEST(InputChecks, ReversedAndEmptyStreams) {
  TimeSpan rev;
  for (std::int64_t t = kT0 + 1800 * kS; t >= kT0; t -= kS) rev.add(t);
  const std::string m = message(counters(1801, 1), 0, rev, span(kT0, kT0 + 1800 * kS));
  EXPECT_NE(m.find("run backwards (1800 of 1800 steps"), std::string::npos) << m;
  EXPECT_NE(m.find("'triax.csv' in reverse order"), std::string::npos) << m;

  io::ReaderStats bad;
  bad.lines_read = 3;
  bad.add_bad(io::BadLine::kBadTime, "triax.csv:2", "bad time");
  const std::string e = message(counters(0, 0), 0, TimeSpan{}, span(kT0, kT0 + 10 * kS), bad);
  EXPECT_NE(e.find("all 3 data lines of 'triax.csv' are bad (first: triax.csv:2: bad time)"), std::string::npos) << e;
  const std::string n = message(counters(0, 0), 0, TimeSpan{}, span(kT0, kT0 + 10 * kS));
  EXPECT_NE(n.find("'triax.csv' has no data lines"), std::string::npos) << n;
}
