// CRC-32 and the endian-explicit byte streams of the persisted state.
#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

#include "ilc/core/byte_stream.hpp"
#include "ilc/core/crc32.hpp"

TEST(Crc32, CheckValueAndContinuation) {
  const unsigned char s[] = "123456789";
  EXPECT_EQ(ilc::crc32(s, 9), 0xCBF43926u);
  EXPECT_EQ(ilc::crc32(s + 4, 5, ilc::crc32(s, 4)), 0xCBF43926u);
  EXPECT_EQ(ilc::crc32(s, 0), 0u);
}

TEST(ByteStream, LittleEndianAndIeeeBitPatterns) {
  unsigned char buf[32];
  ilc::ByteWriter w(buf, sizeof buf);
  w.u16(0x1234);
  w.u32(0xA1B2C3D4u);
  w.f32(1.0f);
  w.f64(-2.5);
  ASSERT_FALSE(w.failed());
  ASSERT_EQ(w.size(), 18u);
  const unsigned char expect[] = {0x34, 0x12, 0xD4, 0xC3, 0xB2, 0xA1, 0x00, 0x00, 0x80, 0x3F,
                                  0, 0, 0, 0, 0, 0, 0x04, 0xC0};
  EXPECT_EQ(std::memcmp(buf, expect, sizeof expect), 0);
  ilc::ByteReader r(buf, w.size());
  EXPECT_EQ(r.u16(), 0x1234);
  EXPECT_EQ(r.u32(), 0xA1B2C3D4u);
  EXPECT_EQ(r.f32(), 1.0f);
  EXPECT_EQ(r.f64(), -2.5);
  EXPECT_FALSE(r.failed());
  EXPECT_EQ(r.remaining(), 0u);
}

TEST(ByteStream, OverrunsFailAndWriteOrReadNothing) {
  unsigned char buf[5] = {9, 9, 9, 9, 9};
  ilc::ByteWriter w(buf, sizeof buf);
  w.u32(1);
  w.u16(2);  // does not fit
  EXPECT_TRUE(w.failed());
  EXPECT_EQ(w.size(), 4u);
  EXPECT_EQ(buf[4], 9);
  ilc::ByteReader r(buf, 3);
  EXPECT_EQ(r.u32(), 0u);
  EXPECT_TRUE(r.failed());
  EXPECT_EQ(r.u8(), 0u);  // stays failed
}
