// The drop-newest SPSC ring: FIFO order, capacity, drop counting, and a
// two-thread stress run (bounded: a fixed number of records) in which every
// record the consumer sees is intact, in order and seen once, and every
// record is either seen or counted as dropped.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <thread>

#include "ilc/loop/spsc_ring.hpp"

using ilc::loop::SpscRing;

namespace {
// A record whose fields all derive from its sequence number: a torn or stale
// copy shows up as an inconsistent record.
struct Rec {
  std::uint32_t seq;
  std::uint32_t a, b, c;
  static Rec make(std::uint32_t s) { return Rec{s, s * 2654435761u, ~s, s ^ 0x5a5a5a5au}; }
  bool consistent() const { return a == seq * 2654435761u && b == ~seq && c == (seq ^ 0x5a5a5a5au); }
};
}  // namespace

TEST(SpscRing, FifoOrderAndEmptyPop) {
  SpscRing<int, 8> r;
  int v = -1;
  EXPECT_FALSE(r.pop(v));
  EXPECT_EQ(v, -1);  // untouched
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(r.push(i));
  EXPECT_EQ(r.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(r.pop(v));
    EXPECT_EQ(v, i);
  }
  EXPECT_TRUE(r.empty());
  EXPECT_EQ(r.dropped(), 0u);
}

TEST(SpscRing, DropsNewestWhenFullAndCountsIt) {
  SpscRing<int, 4> r;
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(r.push(i));
  EXPECT_FALSE(r.push(100));
  EXPECT_FALSE(r.push(101));
  EXPECT_EQ(r.dropped(), 2u);
  EXPECT_EQ(r.size(), 4u);
  int v;
  ASSERT_TRUE(r.pop(v));
  EXPECT_EQ(v, 0);  // the oldest survive
  EXPECT_TRUE(r.push(4));  // room again
  for (int want = 1; want <= 4; ++want) {
    ASSERT_TRUE(r.pop(v));
    EXPECT_EQ(v, want);
  }
  EXPECT_EQ(r.pushed(), 5u);
}

TEST(SpscRing, WrapsAroundManyTimes) {
  SpscRing<std::uint32_t, 4> r;
  std::uint32_t v;
  for (std::uint32_t i = 0; i < 1000; ++i) {
    ASSERT_TRUE(r.push(i));
    ASSERT_TRUE(r.push(i + 1000000));
    ASSERT_TRUE(r.pop(v));
    EXPECT_EQ(v, i);
    ASSERT_TRUE(r.pop(v));
    EXPECT_EQ(v, i + 1000000);
  }
  EXPECT_EQ(r.dropped(), 0u);
}

TEST(SpscRing, TwoThreadStressEveryRecordSeenOnceInOrderOrCountedDropped) {
  constexpr std::uint32_t kRecords = 300000;
  static SpscRing<Rec, 64> ring;  // small: the producer does hit "full"
  std::atomic<bool> done{false};
  std::atomic<bool> started{false};
  std::uint32_t received = 0, inconsistent = 0, out_of_order = 0;
  std::thread consumer([&] {
    Rec r;
    std::int64_t last = -1;
    started.store(true, std::memory_order_release);
    for (;;) {
      const bool finished = done.load(std::memory_order_acquire);
      while (ring.pop(r)) {
        ++received;
        if (!r.consistent()) ++inconsistent;
        if (static_cast<std::int64_t>(r.seq) <= last) ++out_of_order;
        last = r.seq;
      }
      if (finished) break;  // drained after the producer was seen done
      std::this_thread::yield();
    }
  });
  std::uint32_t accepted = 0;
  while (!started.load(std::memory_order_acquire)) std::this_thread::yield();
  // First half paced (the consumer keeps up), second half flat out (the ring
  // fills and drops): both regimes run concurrently with the consumer.
  for (std::uint32_t s = 0; s < kRecords; ++s) {
    accepted += ring.push(Rec::make(s)) ? 1u : 0u;
    if (s < kRecords / 2 && s % 16 == 0) std::this_thread::yield();
  }
  done.store(true, std::memory_order_release);
  consumer.join();
  EXPECT_EQ(inconsistent, 0u);
  EXPECT_EQ(out_of_order, 0u);
  EXPECT_EQ(received, accepted);
  EXPECT_EQ(accepted + ring.dropped(), kRecords);
  EXPECT_GT(received, 0u);
  std::printf("spsc stress: %u received, %u dropped of %u\n", received, ring.dropped(), kRecords);
}
