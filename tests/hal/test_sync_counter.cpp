// The CANopen SYNC counter (hal/sync_counter.hpp).
#include <gtest/gtest.h>

#include "ilc/hal/sync_counter.hpp"

using namespace ilc::hal;

TEST(SyncCounter, StartsAtOneAndWrapsAfter240) {
  SyncCounter c;
  EXPECT_EQ(c.value(), 1);
  for (int i = 1; i < 240; ++i) ++c;
  EXPECT_EQ(c.value(), 240);
  EXPECT_EQ(c.next().value(), 1);
  EXPECT_EQ(SyncCounter().previous().value(), 240);
  EXPECT_EQ(SyncCounter::from_raw(0).status(), CodecStatus::kOutOfRange);
  EXPECT_EQ(SyncCounter::from_raw(241).status(), CodecStatus::kOutOfRange);
  EXPECT_TRUE(SyncCounter::from_raw(240).ok());
  const SyncCounter a = SyncCounter::from_raw(238).value();
  const SyncCounter b = SyncCounter::from_raw(3).value();
  EXPECT_EQ(b.periods_since(a), 5);
  EXPECT_EQ(a.periods_since(b), 235);
  EXPECT_EQ(a.periods_since(a), 0);
}
