// The overwrite-oldest SPSC ring: the newest Capacity records survive, the
// lost ones are counted, and under a two-thread stress run every record the
// consumer gets is intact and newer than the previous one, and records seen +
// records counted lost == records pushed.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <thread>

#include "ilc/loop/overwriting_spsc_ring.hpp"

using ilc::loop::OverwritingSpscRing;

namespace {
struct Rec {
  std::uint32_t seq;
  std::uint32_t words[6];
  static Rec make(std::uint32_t s) {
    Rec r{s, {}};
    for (std::uint32_t i = 0; i < 6; ++i) r.words[i] = s * (2 * i + 3) + i;
    return r;
  }
  bool consistent() const {
    for (std::uint32_t i = 0; i < 6; ++i)
      if (words[i] != seq * (2 * i + 3) + i) return false;
    return true;
  }
};
}  // namespace

TEST(OverwritingSpscRing, FifoWhileNotFull) {
  OverwritingSpscRing<int, 8> r;
  int v = -1;
  EXPECT_FALSE(r.pop(v));
  EXPECT_EQ(v, -1);
  for (int i = 0; i < 6; ++i) r.push(i);
  EXPECT_EQ(r.size(), 6u);
  for (int i = 0; i < 6; ++i) {
    ASSERT_TRUE(r.pop(v));
    EXPECT_EQ(v, i);
  }
  EXPECT_EQ(r.dropped(), 0u);
  EXPECT_TRUE(r.empty());
}

TEST(OverwritingSpscRing, KeepsTheNewestAndCountsTheOverwritten) {
  OverwritingSpscRing<int, 4> r;
  for (int i = 0; i < 11; ++i) r.push(i);
  EXPECT_EQ(r.size(), 4u);
  int v;
  for (int want = 7; want <= 10; ++want) {
    ASSERT_TRUE(r.pop(v));
    EXPECT_EQ(v, want);
  }
  EXPECT_FALSE(r.pop(v));
  EXPECT_EQ(r.dropped(), 7u);
  EXPECT_EQ(r.pushed(), 11u);
}

TEST(OverwritingSpscRing, TwoThreadStressRecordsIntactNewerAndAccountedFor) {
  constexpr std::uint32_t kRecords = 300000;
  static OverwritingSpscRing<Rec, 32> ring;
  std::atomic<bool> done{false};
  std::atomic<bool> started{false};
  std::uint32_t received = 0, inconsistent = 0, not_newer = 0;
  std::thread consumer([&] {
    Rec r;
    std::int64_t last = -1;
    started.store(true, std::memory_order_release);
    for (;;) {
      const bool finished = done.load(std::memory_order_acquire);
      while (ring.pop(r)) {
        ++received;
        if (!r.consistent()) ++inconsistent;
        if (static_cast<std::int64_t>(r.seq) <= last) ++not_newer;
        last = r.seq;
      }
      if (finished && ring.empty()) break;
    }
  });
  while (!started.load(std::memory_order_acquire)) std::this_thread::yield();
  // Yield now and then so that producer and consumer really interleave
  // (copies overlap with overwrites) instead of running one after the other.
  for (std::uint32_t s = 0; s < kRecords; ++s) {
    ring.push(Rec::make(s));
    if (s % 16 == 0) std::this_thread::yield();
  }
  done.store(true, std::memory_order_release);
  consumer.join();
  EXPECT_EQ(inconsistent, 0u);
  EXPECT_EQ(not_newer, 0u);
  EXPECT_EQ(received + ring.dropped(), kRecords);
  EXPECT_GT(received, 0u);
  std::printf("overwriting stress: %u received, %u overwritten of %u\n", received, ring.dropped(), kRecords);
}
