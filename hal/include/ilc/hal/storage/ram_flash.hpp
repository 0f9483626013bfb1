// A FlashRegion in the caller's RAM (no heap), for the simulator and the
// tests: erase sets bytes to 0xFF, program ANDs the new bytes in (NOR flash
// clears bits only), and a power cut can be injected: after tear_after(n), the
// next erase or program operations change only their first n bytes between
// them and then fail, as a write cut by losing power would leave the device.
#pragma once

#include <cstddef>
#include <limits>

#include "ilc/hal/storage/flash_region.hpp"

namespace ilc::hal::storage {

class RamFlash final : public FlashRegion {
 public:
  RamFlash(unsigned char* memory, std::size_t size, std::size_t erase_unit) noexcept
      : mem_(memory), size_(size), unit_(erase_unit) {}

  std::size_t size() const noexcept override { return size_; }
  std::size_t erase_unit() const noexcept override { return unit_; }

  StoreStatus erase(std::size_t offset, std::size_t length) noexcept override {
    if (unit_ == 0 || offset % unit_ != 0 || length % unit_ != 0 || offset > size_ || length > size_ - offset)
      return StoreStatus::kIoError;
    for (std::size_t i = 0; i < length; ++i) {
      if (!spend()) return StoreStatus::kIoError;
      mem_[offset + i] = 0xFF;
    }
    return StoreStatus::kOk;
  }
  StoreStatus program(std::size_t offset, const unsigned char* data, std::size_t length) noexcept override {
    if (offset > size_ || length > size_ - offset) return StoreStatus::kIoError;
    for (std::size_t i = 0; i < length; ++i) {
      if (!spend()) return StoreStatus::kIoError;
      mem_[offset + i] &= data[i];
    }
    return StoreStatus::kOk;
  }
  StoreStatus read(std::size_t offset, unsigned char* data, std::size_t length) const noexcept override {
    if (offset > size_ || length > size_ - offset) return StoreStatus::kIoError;
    for (std::size_t i = 0; i < length; ++i) data[i] = mem_[offset + i];
    return StoreStatus::kOk;
  }

  // The power fails after `bytes` more bytes have been erased or programmed.
  void tear_after(std::size_t bytes) noexcept { budget_ = bytes; }
  void no_tear() noexcept { budget_ = std::numeric_limits<std::size_t>::max(); }

 private:
  bool spend() noexcept {
    if (budget_ == 0) return false;
    if (budget_ != std::numeric_limits<std::size_t>::max()) --budget_;
    return true;
  }
  unsigned char* mem_;
  std::size_t size_;
  std::size_t unit_;
  std::size_t budget_ = std::numeric_limits<std::size_t>::max();
};

}  // namespace ilc::hal::storage
