// Two-slot (A/B) storage of one blob on a FlashRegion, for firmware that must
// keep its learned state across power cycles. The region is split into two
// slots of whole erase units. Each slot is a 32-byte header and the payload:
//   magic "ILCS" (u32) | format 1 (u16) | 0 (u16) | sequence (u32) |
//   payload length (u32) | CRC-32 of the payload (u32) | CRC-32 of the first
//   20 header bytes (u32) | 8 bytes 0xFF                    (little-endian)
// save() writes the slot that does not hold the newest valid copy: erase it,
// program the payload, then the header last. The header is the commit: until
// it is complete and its CRC matches, the slot is invalid, and load() returns
// the other slot, the old state. So a power cut at any point of a save leaves
// the old state or the new one loadable, never neither (tests: torn writes at
// every byte). load() returns the valid slot with the newer sequence number
// (compared modulo 2^32, so the counter may wrap).
#pragma once

#include <cstddef>
#include <cstdint>

#include "ilc/hal/storage/flash_region.hpp"

namespace ilc::hal::storage {

class AbSlotStore {
 public:
  static constexpr std::size_t kHeaderBytes = 32;
  static constexpr std::uint32_t kMagic = 0x53434C49u;  // "ILCS"
  static constexpr std::uint16_t kFormat = 1;

  explicit AbSlotStore(FlashRegion& flash) noexcept;

  // Payload bytes one slot can hold (0 if the region is too small for two slots).
  std::size_t capacity() const noexcept { return slot_ > kHeaderBytes ? slot_ - kHeaderBytes : 0; }

  StoreStatus save(const unsigned char* data, std::size_t size) noexcept;
  // The newest valid copy into buffer[0..capacity); `size` gets its length.
  // kNotFound: nothing was ever saved; kCorrupt: a slot was written but none
  // passes its checks.
  StoreStatus load(unsigned char* buffer, std::size_t capacity, std::size_t& size) const noexcept;
  // The sequence number of the newest valid copy (0: none).
  std::uint32_t newest_sequence() const noexcept;

 private:
  struct SlotInfo {
    bool present = false;  // the slot's magic is there (written at least partly)
    bool valid = false;
    std::uint32_t sequence = 0;
    std::uint32_t length = 0;
  };
  SlotInfo inspect(int slot) const noexcept;
  int newest(const SlotInfo (&s)[2]) const noexcept;  // -1: none valid

  FlashRegion& flash_;
  std::size_t slot_ = 0;  // bytes per slot (whole erase units)
};

}  // namespace ilc::hal::storage
