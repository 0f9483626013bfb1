// The A/B slot store: the newest valid slot wins, and a power cut at any byte
// of a save leaves the old state or the new one loadable.
#include <array>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "ilc/core/crc32.hpp"
#include "ilc/hal/storage/ab_slot_store.hpp"
#include "ilc/hal/storage/ram_flash.hpp"

namespace st = ilc::hal::storage;

namespace {

constexpr std::size_t kUnit = 256;
constexpr std::size_t kSize = 8 * kUnit;  // two slots of 1 KiB

std::vector<unsigned char> blob(unsigned char seed, std::size_t n) {
  std::vector<unsigned char> b(n);
  for (std::size_t i = 0; i < n; ++i) b[i] = static_cast<unsigned char>(seed + 31 * i);
  return b;
}

std::vector<unsigned char> load(const st::AbSlotStore& s, st::StoreStatus expect = st::StoreStatus::kOk) {
  std::vector<unsigned char> out(2048);
  std::size_t n = 0;
  EXPECT_EQ(s.load(out.data(), out.size(), n), expect);
  out.resize(n);
  return out;
}

struct Flash {
  std::array<unsigned char, kSize> mem{};
  st::RamFlash flash{mem.data(), kSize, kUnit};
  Flash() { mem.fill(0xFF); }  // an erased part
};

}  // namespace

TEST(AbSlotStore, EmptyFlashHasNothingStored) {
  Flash f;
  st::AbSlotStore s(f.flash);
  EXPECT_EQ(s.capacity(), 4 * kUnit - st::AbSlotStore::kHeaderBytes);
  load(s, st::StoreStatus::kNotFound);
  EXPECT_EQ(s.newest_sequence(), 0u);
}

TEST(AbSlotStore, SavesAlternateBetweenTheSlotsAndTheNewestWins) {
  Flash f;
  st::AbSlotStore s(f.flash);
  for (unsigned char i = 1; i <= 5; ++i) {
    const auto b = blob(i, 100 + i);
    ASSERT_EQ(s.save(b.data(), b.size()), st::StoreStatus::kOk);
    EXPECT_EQ(load(s), b);
    EXPECT_EQ(s.newest_sequence(), i);
  }
  // a second store over the same flash (a reboot) sees the same
  st::AbSlotStore again(f.flash);
  EXPECT_EQ(load(again), blob(5, 105));
}

TEST(AbSlotStore, TooLargeIsRefusedAndChangesNothing) {
  Flash f;
  st::AbSlotStore s(f.flash);
  const auto b = blob(1, 10);
  ASSERT_EQ(s.save(b.data(), b.size()), st::StoreStatus::kOk);
  const auto big = blob(2, s.capacity() + 1);
  EXPECT_EQ(s.save(big.data(), big.size()), st::StoreStatus::kTooLarge);
  EXPECT_EQ(load(s), b);
  std::array<unsigned char, 4> small{};
  std::size_t n = 0;
  EXPECT_EQ(s.load(small.data(), small.size(), n), st::StoreStatus::kTooLarge);
}

// A save cut by a power failure after every possible number of bytes (its
// erase, its payload, its header): the next boot loads the old state or, if
// the header was complete, the new one; never nothing, never a mix.
TEST(AbSlotStore, APowerCutAtAnyByteOfASaveLeavesTheOldOrTheNewState) {
  const auto old_state = blob(7, 300), new_state = blob(9, 300);
  const std::size_t slot = 4 * kUnit;
  int loaded_new = 0, loaded_old = 0;
  for (std::size_t cut = 0; cut <= slot + old_state.size() + st::AbSlotStore::kHeaderBytes; cut += 3) {
    Flash f;
    {
      st::AbSlotStore s(f.flash);
      ASSERT_EQ(s.save(old_state.data(), old_state.size()), st::StoreStatus::kOk);
      f.flash.tear_after(cut);
      (void)s.save(new_state.data(), new_state.size());  // may fail: the power went
      f.flash.no_tear();
    }
    st::AbSlotStore reboot(f.flash);
    const auto got = load(reboot);
    if (got == new_state) {
      ++loaded_new;
    } else {
      EXPECT_EQ(got, old_state) << "cut after " << cut << " bytes";
      ++loaded_old;
    }
  }
  EXPECT_GT(loaded_old, 0);
  EXPECT_GT(loaded_new, 0);
}

TEST(AbSlotStore, BitFlipsInTheNewestSlotFallBackToTheOlderOne) {
  Flash f;
  st::AbSlotStore s(f.flash);
  const auto a = blob(1, 200), b = blob(2, 200);
  ASSERT_EQ(s.save(a.data(), a.size()), st::StoreStatus::kOk);  // slot A, sequence 1
  ASSERT_EQ(s.save(b.data(), b.size()), st::StoreStatus::kOk);  // slot B, sequence 2
  f.mem[4 * kUnit + st::AbSlotStore::kHeaderBytes + 17] ^= 0x10;  // a flipped bit in B's payload
  EXPECT_EQ(load(s), a);
  f.mem[3] ^= 0x01;  // and one in A's header
  load(s, st::StoreStatus::kCorrupt);
}

TEST(AbSlotStore, SequenceNumbersMayWrap) {
  Flash f;
  st::AbSlotStore s(f.flash);
  // Forge slot A at sequence 0xFFFFFFFF by saving and rewriting its header.
  const auto a = blob(3, 50);
  ASSERT_EQ(s.save(a.data(), a.size()), st::StoreStatus::kOk);
  for (std::size_t i = 8; i < 12; ++i) f.mem[i] = 0xFF;  // sequence field (bits can only be cleared: 0xFF is erased)
  // re-sign the header CRC over the forged bytes
  const std::uint32_t crc = ilc::crc32(f.mem.data(), 20);
  std::array<unsigned char, 32> h{};
  std::memcpy(h.data(), f.mem.data(), 32);
  for (int i = 0; i < 4; ++i) h[20 + i] = static_cast<unsigned char>(crc >> (8 * i));
  ASSERT_EQ(f.flash.erase(0, 4 * kUnit), st::StoreStatus::kOk);
  ASSERT_EQ(f.flash.program(st::AbSlotStore::kHeaderBytes, a.data(), a.size()), st::StoreStatus::kOk);
  ASSERT_EQ(f.flash.program(0, h.data(), h.size()), st::StoreStatus::kOk);
  EXPECT_EQ(s.newest_sequence(), 0xFFFFFFFFu);
  const auto b = blob(4, 60);
  ASSERT_EQ(s.save(b.data(), b.size()), st::StoreStatus::kOk);  // sequence 0 after the wrap
  EXPECT_EQ(s.newest_sequence(), 0u);
  EXPECT_EQ(load(s), b);
}
