// onboard::StreamTracker (io/onboard/src/onboard_support.hpp): the live node's loss and duplicate accounting
// per input topic. Triax holes are counted exactly from the seq; nav holes are estimated from the interval
// against the median of the last ones; re-sent history (restart, rediscovery after a lease expiry) is
// recognised as already recorded; samples older than the newest are counted as out of order, not as loss.

#include "onboard_support.hpp"

#include <gtest/gtest.h>

#include <cstdint>

namespace {

using auvgrav::io::onboard::StreamTracker;

constexpr std::int64_t kT0_ns = 1'780'000'000'000'000'000;  // 2026-05-28, any UTC time
constexpr std::int64_t kTriaxStep_ns = 10'000'000;           // 100 Hz
constexpr std::int64_t kNavStep_ns = 100'000'000;            // 10 Hz
constexpr std::uint64_t kWriterA = 0x0a, kWriterB = 0x0b;

std::int64_t triax_t(std::uint32_t seq) { return kT0_ns + static_cast<std::int64_t>(seq) * kTriaxStep_ns; }

TEST(StreamTracker, TriaxConsecutiveSeqIsNoLoss) {
  StreamTracker tr(1000, true);
  EXPECT_TRUE(tr.empty());
  for (std::uint32_t s = 1; s <= 50; ++s) EXPECT_EQ(tr.add(triax_t(s), s, kWriterA), 0u) << s;
  EXPECT_FALSE(tr.empty());
  EXPECT_EQ(tr.missing(), 0u);
  EXPECT_EQ(tr.gap_events(), 0u);
  EXPECT_EQ(tr.seq_restarts(), 0u);
  EXPECT_EQ(tr.out_of_order(), 0u);
  EXPECT_EQ(tr.last_seq(), 50u);
  EXPECT_EQ(tr.last_t_ns(), triax_t(50));
}

TEST(StreamTracker, TriaxGapsAreCountedExactlyFromTheSeq) {
  StreamTracker tr(1000, true);
  tr.add(triax_t(1), 1, kWriterA);
  tr.add(triax_t(2), 2, kWriterA);
  EXPECT_EQ(tr.add(triax_t(6), 6, kWriterA), 3u);  // 3, 4, 5 never arrived
  EXPECT_EQ(tr.add(triax_t(7), 7, kWriterA), 0u);
  EXPECT_EQ(tr.add(triax_t(108), 108, kWriterA), 100u);  // 8 .. 107
  EXPECT_EQ(tr.missing(), 103u);
  EXPECT_EQ(tr.gap_events(), 2u);
  EXPECT_EQ(tr.seq_restarts(), 0u);
}

TEST(StreamTracker, TriaxSeqWrapsAroundUint32) {
  StreamTracker tr(1000, true);
  tr.add(kT0_ns, 0xfffffffeu, kWriterA);
  EXPECT_EQ(tr.add(kT0_ns + kTriaxStep_ns, 0xffffffffu, kWriterA), 0u);
  EXPECT_EQ(tr.add(kT0_ns + 2 * kTriaxStep_ns, 0u, kWriterA), 0u);  // wrap, nothing lost
  EXPECT_EQ(tr.add(kT0_ns + 5 * kTriaxStep_ns, 3u, kWriterA), 2u);  // 1 and 2 lost
  EXPECT_EQ(tr.missing(), 2u);
  EXPECT_EQ(tr.seq_restarts(), 0u);
}

TEST(StreamTracker, TriaxPublisherRestartIsNotLoss) {
  StreamTracker tr(1000, true);
  for (std::uint32_t s = 500; s < 510; ++s) tr.add(triax_t(s), s, kWriterA);
  // The publisher restarts: its seq starts again at 0 while the time goes on.
  EXPECT_EQ(tr.add(triax_t(520), 0u, kWriterB), 0u);
  EXPECT_EQ(tr.add(triax_t(521), 1u, kWriterB), 0u);
  // The same seq again with a later time is a restart too, not a huge wrap-around loss.
  EXPECT_EQ(tr.add(triax_t(522), 1u, kWriterB), 0u);
  EXPECT_EQ(tr.seq_restarts(), 2u);
  EXPECT_EQ(tr.missing(), 0u);
  EXPECT_EQ(tr.gap_events(), 0u);
}

TEST(StreamTracker, DuplicatesAreHeldPerWriter) {
  StreamTracker tr(1000, true);
  for (std::uint32_t s = 1; s <= 10; ++s) tr.add(triax_t(s), s, kWriterA);
  for (std::uint32_t s = 1; s <= 10; ++s) EXPECT_TRUE(tr.holds(triax_t(s), s, kWriterA)) << s;
  EXPECT_FALSE(tr.holds(triax_t(5), 5, kWriterB));          // a second publisher's sample is new
  EXPECT_FALSE(tr.holds(triax_t(5), 6, kWriterA));          // same time, other seq: not the same sample
  EXPECT_FALSE(tr.holds(triax_t(5) + 1, 5, kWriterA));      // between two recorded times
  EXPECT_FALSE(tr.holds(triax_t(11), 11, kWriterA));        // newer than anything recorded
  EXPECT_FALSE(tr.holds(triax_t(0), 0, kWriterA));          // older than the window
}

TEST(StreamTracker, ReplayedSamplesMatchAnyWriter) {
  // --resume replays the recording with writer 0 (unknown): the re-sent history of any writer matches.
  StreamTracker tr(1000, true);
  for (std::uint32_t s = 1; s <= 10; ++s) tr.add(triax_t(s), s, 0);
  EXPECT_TRUE(tr.holds(triax_t(3), 3, kWriterA));
  EXPECT_TRUE(tr.holds(triax_t(3), 3, kWriterB));
  EXPECT_EQ(tr.missing(), 0u);
}

TEST(StreamTracker, OutOfOrderSampleIsRecordedNotTracked) {
  StreamTracker tr(1000, true);
  for (std::uint32_t s = 1; s <= 5; ++s) tr.add(triax_t(s), s, kWriterA);
  tr.add(triax_t(8), 8, kWriterA);                       // 6, 7 missing so far
  EXPECT_EQ(tr.missing(), 2u);
  EXPECT_EQ(tr.add(triax_t(6), 6, kWriterA), 0u);        // late: recorded, but the loss count stays
  EXPECT_EQ(tr.out_of_order(), 1u);
  EXPECT_EQ(tr.last_seq(), 8u);
  EXPECT_EQ(tr.last_t_ns(), triax_t(8));
  EXPECT_FALSE(tr.holds(triax_t(6), 6, kWriterA));       // not kept in the (time-sorted) window
  EXPECT_EQ(tr.add(triax_t(9), 9, kWriterA), 0u);        // the stream goes on from 8
  EXPECT_EQ(tr.missing(), 2u);
}

TEST(StreamTracker, RediscoveryResendsHistoryAsDuplicatesThenCountsTheRest) {
  // 1..100 recorded; a partition longer than the lease; the writer is rediscovered and re-sends its
  // TRANSIENT_LOCAL history (here 61..100, already recorded), then live samples from 151: 101..150 are lost.
  StreamTracker tr(1000, true);
  for (std::uint32_t s = 1; s <= 100; ++s) tr.add(triax_t(s), s, kWriterA);
  std::uint64_t duplicates = 0;
  for (std::uint32_t s = 61; s <= 100; ++s) {
    if (tr.holds(triax_t(s), s, kWriterA)) {
      ++duplicates;
    } else {
      tr.add(triax_t(s), s, kWriterA);
    }
  }
  EXPECT_EQ(duplicates, 40u);
  EXPECT_EQ(tr.out_of_order(), 0u);
  EXPECT_EQ(tr.add(triax_t(151), 151, kWriterA), 50u);
  EXPECT_EQ(tr.missing(), 50u);
  EXPECT_EQ(tr.gap_events(), 1u);
}

TEST(StreamTracker, RediscoveryWhoseHistoryCoversTheGapLosesNothing) {
  // The re-sent history reaches back before the partition: the samples not recorded are new, in order.
  StreamTracker tr(1000, true);
  for (std::uint32_t s = 1; s <= 100; ++s) tr.add(triax_t(s), s, kWriterA);
  std::uint64_t duplicates = 0, added = 0;
  for (std::uint32_t s = 81; s <= 160; ++s) {
    if (tr.holds(triax_t(s), s, kWriterA)) {
      ++duplicates;
    } else {
      EXPECT_EQ(tr.add(triax_t(s), s, kWriterA), 0u) << s;
      ++added;
    }
  }
  EXPECT_EQ(duplicates, 20u);
  EXPECT_EQ(added, 60u);
  EXPECT_EQ(tr.missing(), 0u);
  EXPECT_EQ(tr.gap_events(), 0u);
}

TEST(StreamTracker, WindowIsBounded) {
  StreamTracker tr(4, true);
  for (std::uint32_t s = 1; s <= 10; ++s) tr.add(triax_t(s), s, kWriterA);
  for (std::uint32_t s = 1; s <= 6; ++s) EXPECT_FALSE(tr.holds(triax_t(s), s, kWriterA)) << s;
  for (std::uint32_t s = 7; s <= 10; ++s) EXPECT_TRUE(tr.holds(triax_t(s), s, kWriterA)) << s;
  // A re-sent sample older than the window is recorded again (not held): it is out of order, not loss.
  EXPECT_EQ(tr.add(triax_t(3), 3, kWriterA), 0u);
  EXPECT_EQ(tr.out_of_order(), 1u);
  EXPECT_EQ(tr.missing(), 0u);
}

TEST(StreamTracker, NavHolesAreEstimatedFromTheNominalInterval) {
  StreamTracker tr(1000, false);
  EXPECT_EQ(tr.nominal_interval(), 0);
  std::int64_t t = kT0_ns;
  for (int i = 0; i < 20; ++i, t += kNavStep_ns) EXPECT_EQ(tr.add(t, 0, kWriterA), 0u) << i;
  t -= kNavStep_ns;
  EXPECT_EQ(tr.nominal_interval(), kNavStep_ns);
  // 0.5 s later: 4 samples of 0.1 s are missing.
  t += 5 * kNavStep_ns;
  EXPECT_EQ(tr.add(t, 0, kWriterA), 4u);
  // Jitter up to 1.5 intervals is not loss.
  t += kNavStep_ns * 14 / 10;
  EXPECT_EQ(tr.add(t, 0, kWriterA), 0u);
  t += kNavStep_ns * 6 / 10;
  EXPECT_EQ(tr.add(t, 0, kWriterA), 0u);
  // 1.6 intervals rounds to 2: one missing.
  t += kNavStep_ns * 16 / 10;
  EXPECT_EQ(tr.add(t, 0, kWriterA), 1u);
  EXPECT_EQ(tr.missing(), 5u);
  EXPECT_EQ(tr.gap_events(), 2u);
  EXPECT_EQ(tr.nominal_interval(), kNavStep_ns);  // the median ignores the few odd intervals
}

TEST(StreamTracker, NavFirstIntervalHasNoNominalToCompareWith) {
  StreamTracker tr(1000, false);
  tr.add(kT0_ns, 0, kWriterA);
  EXPECT_EQ(tr.add(kT0_ns + 10 * kNavStep_ns, 0, kWriterA), 0u);  // no nominal yet: nothing claimed
  EXPECT_EQ(tr.nominal_interval(), 10 * kNavStep_ns);
  EXPECT_EQ(tr.missing(), 0u);
}

TEST(StreamTracker, NavDuplicatesAreMatchedByTimeAlone) {
  StreamTracker tr(1000, false);
  for (int i = 0; i < 10; ++i) tr.add(kT0_ns + i * kNavStep_ns, 0, kWriterA);
  EXPECT_TRUE(tr.holds(kT0_ns + 3 * kNavStep_ns, 0, kWriterA));
  EXPECT_TRUE(tr.holds(kT0_ns + 3 * kNavStep_ns, 77, kWriterA));  // nav has no seq: ignored
  EXPECT_FALSE(tr.holds(kT0_ns + 3 * kNavStep_ns, 0, kWriterB));
  EXPECT_FALSE(tr.holds(kT0_ns + 3 * kNavStep_ns + 1, 0, kWriterA));
  EXPECT_EQ(tr.add(kT0_ns + 5 * kNavStep_ns, 0, kWriterA), 0u);  // a late duplicate not caught: out of order
  EXPECT_EQ(tr.out_of_order(), 1u);
  EXPECT_EQ(tr.missing(), 0u);
}

}  // namespace
