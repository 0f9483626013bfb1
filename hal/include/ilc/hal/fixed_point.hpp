// Little-endian packing and fixed-point quantisation shared by the codecs.
// Quantisation rounds to nearest (ties away from zero) and REJECTS values outside
// the stated range or non-finite values; it never saturates.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "ilc/hal/codec_status.hpp"
#include "ilc/hal/result.hpp"

namespace ilc::hal::fixed_point {

// raw = round(value / resolution), |raw| <= max_raw.
[[nodiscard]] inline Result<std::int32_t, CodecStatus> quantize(double value, double resolution, std::int32_t max_raw) {
  if (!std::isfinite(value)) return CodecStatus::kNotFinite;
  const double scaled = std::round(value / resolution);
  if (!(std::fabs(scaled) <= static_cast<double>(max_raw))) return CodecStatus::kOutOfRange;
  return static_cast<std::int32_t>(scaled);
}

[[nodiscard]] constexpr double to_physical(std::int32_t raw, double resolution) {
  return static_cast<double>(raw) * resolution;
}

constexpr void put_u16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
constexpr void put_i16(std::uint8_t* p, std::int16_t v) { put_u16(p, static_cast<std::uint16_t>(v)); }
constexpr void put_i24(std::uint8_t* p, std::int32_t v) {
  const auto u = static_cast<std::uint32_t>(v);
  p[0] = static_cast<std::uint8_t>(u);
  p[1] = static_cast<std::uint8_t>(u >> 8);
  p[2] = static_cast<std::uint8_t>(u >> 16);
}
constexpr void put_i32(std::uint8_t* p, std::int32_t v) {
  const auto u = static_cast<std::uint32_t>(v);
  p[0] = static_cast<std::uint8_t>(u);
  p[1] = static_cast<std::uint8_t>(u >> 8);
  p[2] = static_cast<std::uint8_t>(u >> 16);
  p[3] = static_cast<std::uint8_t>(u >> 24);
}
[[nodiscard]] constexpr std::uint16_t get_u16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
[[nodiscard]] constexpr std::int16_t get_i16(const std::uint8_t* p) { return static_cast<std::int16_t>(get_u16(p)); }
[[nodiscard]] constexpr std::int32_t get_i24(const std::uint8_t* p) {
  std::uint32_t u = static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
                    (static_cast<std::uint32_t>(p[2]) << 16);
  if (u & 0x800000U) u |= 0xFF000000U;  // sign-extend bit 23
  return static_cast<std::int32_t>(u);
}
[[nodiscard]] constexpr std::int32_t get_i32(const std::uint8_t* p) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
                                   (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24));
}

}  // namespace ilc::hal::fixed_point
