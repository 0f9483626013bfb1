// The SDO frame layout both ends share (CiA 301, 7.2.4.3): always 8 data
// bytes; byte 0 the command specifier and its flags, bytes 1-2 the index
// (little-endian) and byte 3 the sub-index in the initiate and abort frames,
// bytes 4-7 expedited data, a size or an abort code; segments carry 7 data
// bytes in bytes 1-7. Client to server on 0x600 + node, server to client on
// 0x580 + node. Block transfer is not implemented (a block request is
// answered with an abort).
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "ilc/canopen/sdo_abort.hpp"
#include "ilc/hal/can_frame.hpp"
#include "ilc/hal/dictionary.hpp"

namespace ilc::canopen::sdo {

inline constexpr std::uint16_t kCobRequestBase = hal::dict::kCobSdoRequestBase;    // client -> server (0x600)
inline constexpr std::uint16_t kCobResponseBase = hal::dict::kCobSdoResponseBase;  // server -> client (0x580)
inline constexpr std::size_t kFrameSize = 8;
inline constexpr std::size_t kSegmentData = 7;
inline constexpr std::size_t kExpeditedMax = 4;

[[nodiscard]] constexpr std::uint16_t request_cob(std::uint8_t node) noexcept {
  return static_cast<std::uint16_t>(kCobRequestBase + node);
}
[[nodiscard]] constexpr std::uint16_t response_cob(std::uint8_t node) noexcept {
  return static_cast<std::uint16_t>(kCobResponseBase + node);
}

// Command specifiers, bits 5-7 of byte 0.
namespace ccs {  // client
inline constexpr std::uint8_t kDownloadSegment = 0;
inline constexpr std::uint8_t kInitiateDownload = 1;
inline constexpr std::uint8_t kInitiateUpload = 2;
inline constexpr std::uint8_t kUploadSegment = 3;
inline constexpr std::uint8_t kAbort = 4;
inline constexpr std::uint8_t kBlockUpload = 5;
inline constexpr std::uint8_t kBlockDownload = 6;
}  // namespace ccs
namespace scs {  // server
inline constexpr std::uint8_t kUploadSegment = 0;
inline constexpr std::uint8_t kDownloadSegment = 1;
inline constexpr std::uint8_t kInitiateUpload = 2;
inline constexpr std::uint8_t kInitiateDownload = 3;
inline constexpr std::uint8_t kAbort = 4;
}  // namespace scs

inline constexpr std::uint8_t kToggle = 0x10;     // bit 4 of a segment's byte 0
inline constexpr std::uint8_t kExpedited = 0x02;  // e, initiate
inline constexpr std::uint8_t kSizeIndicated = 0x01;  // s, initiate
inline constexpr std::uint8_t kLastSegment = 0x01;    // c, segment

using Bytes = std::array<std::uint8_t, kFrameSize>;

[[nodiscard]] constexpr std::uint8_t command_of(std::uint8_t byte0) noexcept { return byte0 >> 5; }
[[nodiscard]] constexpr std::uint8_t with_command(std::uint8_t cs) noexcept { return static_cast<std::uint8_t>(cs << 5); }

// A well-formed SDO frame: standard id, data (not remote, not FD), exactly 8 bytes.
[[nodiscard]] inline bool is_sdo_frame(const hal::CanFrame& f, std::uint16_t cob) noexcept {
  return f.id() == cob && !f.is_extended() && !f.is_remote() && !f.is_error() && !f.is_fd() && f.size() == kFrameSize;
}

[[nodiscard]] inline Bytes bytes_of(const hal::CanFrame& f) noexcept {
  Bytes b{};
  for (std::size_t i = 0; i < kFrameSize; ++i) b[i] = f[i];
  return b;
}
[[nodiscard]] constexpr std::uint16_t index_of(const Bytes& b) noexcept {
  return static_cast<std::uint16_t>(b[1] | (b[2] << 8));
}
[[nodiscard]] constexpr std::uint32_t u32_of(const Bytes& b) noexcept {
  return static_cast<std::uint32_t>(b[4]) | (static_cast<std::uint32_t>(b[5]) << 8) |
         (static_cast<std::uint32_t>(b[6]) << 16) | (static_cast<std::uint32_t>(b[7]) << 24);
}
constexpr void put_multiplexer(Bytes& b, std::uint16_t index, std::uint8_t sub) noexcept {
  b[1] = static_cast<std::uint8_t>(index);
  b[2] = static_cast<std::uint8_t>(index >> 8);
  b[3] = sub;
}
constexpr void put_u32(Bytes& b, std::uint32_t v) noexcept {
  for (std::size_t i = 0; i < 4; ++i) b[4 + i] = static_cast<std::uint8_t>(v >> (8 * i));
}

[[nodiscard]] inline hal::CanFrame frame(std::uint16_t cob, const Bytes& b) noexcept {
  // 8 bytes on an 11-bit id always make a valid classic frame.
  return hal::CanFrame::classic(cob, b).value();
}

[[nodiscard]] inline hal::CanFrame abort_frame(std::uint16_t cob, std::uint16_t index, std::uint8_t sub,
                                               SdoAbort code) noexcept {
  Bytes b{};
  b[0] = with_command(ccs::kAbort);  // the abort specifier is 4 for both directions
  put_multiplexer(b, index, sub);
  put_u32(b, static_cast<std::uint32_t>(code));
  return frame(cob, b);
}

}  // namespace ilc::canopen::sdo
