// Internal: the checks every classic-frame decoder starts with.
#pragma once

#include <cstdint>

#include "ilc/hal/can_frame.hpp"
#include "ilc/hal/codec_status.hpp"

namespace ilc::hal::detail {

// A standard-id classic data frame (not remote, not error, not FD).
[[nodiscard]] constexpr bool is_classic_data(const CanFrame& f) {
  return !f.is_error() && !f.is_remote() && !f.is_extended() && !f.is_fd();
}

[[nodiscard]] constexpr CodecStatus check_classic(const CanFrame& f, std::uint16_t expected_id, std::size_t expected_dlc) {
  if (!is_classic_data(f)) return CodecStatus::kWrongFormat;
  if (f.id() != expected_id) return CodecStatus::kWrongId;
  if (f.size() != expected_dlc) return CodecStatus::kWrongLength;
  return CodecStatus::kOk;
}

}  // namespace ilc::hal::detail
