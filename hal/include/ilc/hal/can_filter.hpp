// Acceptance filters with the kernel's CAN_RAW_FILTER semantics: a frame passes
// when (frame_id & mask) == (filter_id & mask), where both ids carry the EFF and RTR
// flag bits. The factories below always include the EFF and RTR bits in the mask,
// so a standard-id filter never lets an extended frame with the same low bits, or
// a remote request, through. Error frames are not subject to these filters (they
// are selected by the error mask), exactly as in the kernel.
#pragma once

#include <cstdint>
#include <span>

#include "ilc/hal/can_frame.hpp"

namespace ilc::hal {

// Kernel encoding of the id word (linux/can.h).
inline constexpr std::uint32_t kCanEffFlag = 0x80000000U;
inline constexpr std::uint32_t kCanRtrFlag = 0x40000000U;
inline constexpr std::uint32_t kCanErrFlag = 0x20000000U;
inline constexpr std::size_t kMaxKernelFilters = 512;  // CAN_RAW_FILTER_MAX

// The id word the kernel would carry for this frame (id | EFF | RTR | ERR flags).
[[nodiscard]] constexpr std::uint32_t kernel_can_id(const CanFrame& f) {
  std::uint32_t word = f.id();
  if (f.is_error()) return word | kCanErrFlag;
  if (f.is_extended()) word |= kCanEffFlag;
  if (f.is_remote()) word |= kCanRtrFlag;
  return word;
}

struct CanFilter {
  std::uint32_t can_id = 0;   // kernel encoding, including flag bits
  std::uint32_t can_mask = 0;  // kernel encoding, including flag bits

  // Exactly one standard data-frame id.
  [[nodiscard]] static constexpr CanFilter standard(std::uint32_t id, std::uint32_t mask = kMaxStandardId) {
    return {id & kMaxStandardId, (mask & kMaxStandardId) | kCanEffFlag | kCanRtrFlag};
  }
  // Extended data-frame ids matching id under mask.
  [[nodiscard]] static constexpr CanFilter extended(std::uint32_t id, std::uint32_t mask = kMaxExtendedId) {
    return {(id & kMaxExtendedId) | kCanEffFlag, (mask & kMaxExtendedId) | kCanEffFlag | kCanRtrFlag};
  }
  // Every data and remote frame.
  [[nodiscard]] static constexpr CanFilter all() { return {0, 0}; }

  [[nodiscard]] constexpr bool matches(const CanFrame& f) const {
    return (kernel_can_id(f) & can_mask) == (can_id & can_mask);
  }
  constexpr bool operator==(const CanFilter&) const = default;
};

// True when the frame passes the filter list (empty list = accept all) - the
// kernel ORs the filters of one socket. Error frames always pass here.
[[nodiscard]] constexpr bool passes_filters(std::span<const CanFilter> filters, const CanFrame& f) {
  if (f.is_error() || filters.empty()) return true;
  for (const CanFilter& filter : filters) {
    if (filter.matches(f)) return true;
  }
  return false;
}

}  // namespace ilc::hal
