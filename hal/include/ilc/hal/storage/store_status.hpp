// What a state store reports (atomic_file_store.hpp, ab_slot_store.hpp).
#pragma once

#include <cstdint>

namespace ilc::hal::storage {

enum class StoreStatus : std::uint8_t {
  kOk = 0,
  kNotFound,    // nothing stored yet (no file; no valid slot)
  kCorrupt,     // something is stored but fails its checks (CRC, magic, length)
  kTooLarge,    // the data does not fit the store or the caller's buffer
  kNoSpace,     // the device is full (ENOSPC / EDQUOT)
  kIoError,     // any other failure of the device or the operating system
};

constexpr const char* to_string(StoreStatus s) noexcept {
  switch (s) {
    case StoreStatus::kOk: return "ok";
    case StoreStatus::kNotFound: return "not found";
    case StoreStatus::kCorrupt: return "corrupt";
    case StoreStatus::kTooLarge: return "too large";
    case StoreStatus::kNoSpace: return "no space left on the device";
    case StoreStatus::kIoError: return "I/O error";
  }
  return "unknown";
}

}  // namespace ilc::hal::storage
