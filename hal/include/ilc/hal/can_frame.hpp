// A CAN frame: classic (0..8 data bytes) or CAN FD (0..64 bytes, valid FD lengths
// only), 11-bit standard or 29-bit extended id, remote (RTR) request, or an error
// frame as SocketCAN reports it (CAN_ERR_FLAG, error classes in the id bits).
//
// Frames are only built through validating factories, so every CanFrame value is
// well-formed: code holding one never has to re-check lengths or id widths.
// Fixed 72-byte storage, no allocation, trivially copyable.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "ilc/hal/result.hpp"
#include "ilc/hal/status.hpp"

namespace ilc::hal {

enum class IdFormat : std::uint8_t { Standard, Extended };

struct FdFlags {
  bool bit_rate_switch = false;        // BRS: data phase at the second bit rate
  bool error_state_indicator = false;  // ESI: transmitter is error passive (set by controllers, not senders)
  constexpr bool operator==(const FdFlags&) const = default;
};

inline constexpr std::uint32_t kMaxStandardId = 0x7FFU;
inline constexpr std::uint32_t kMaxExtendedId = 0x1FFFFFFFU;
inline constexpr std::size_t kMaxClassicLength = 8;
inline constexpr std::size_t kMaxFdLength = 64;

// CAN FD payload lengths are 0..8, 12, 16, 20, 24, 32, 48, 64 (DLC 0..15).
[[nodiscard]] constexpr bool is_valid_fd_length(std::size_t len) {
  return len <= 8 || len == 12 || len == 16 || len == 20 || len == 24 || len == 32 || len == 48 || len == 64;
}
// DLC code (0..15) for a valid length (classic or FD).
[[nodiscard]] constexpr std::uint8_t length_to_dlc(std::size_t len) {
  if (len <= 8) return static_cast<std::uint8_t>(len);
  switch (len) {
    case 12: return 9;
    case 16: return 10;
    case 20: return 11;
    case 24: return 12;
    case 32: return 13;
    case 48: return 14;
    default: return 15;
  }
}
[[nodiscard]] constexpr std::size_t fd_dlc_to_length(std::uint8_t dlc) {
  constexpr std::array<std::uint8_t, 16> table{0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64};
  return table[dlc & 0x0FU];
}

class CanFrame {
 public:
  // An empty classic data frame with standard id 0.
  constexpr CanFrame() = default;

  // Classic data frame, data.size() <= 8.
  [[nodiscard]] static Result<CanFrame, Status> classic(std::uint32_t id, std::span<const std::uint8_t> data,
                                                        IdFormat format = IdFormat::Standard);
  // Classic remote request with the given DLC (0..8) and no payload.
  [[nodiscard]] static Result<CanFrame, Status> remote(std::uint32_t id, std::uint8_t dlc,
                                                       IdFormat format = IdFormat::Standard);
  // CAN FD data frame; data.size() must be a valid FD length.
  [[nodiscard]] static Result<CanFrame, Status> fd(std::uint32_t id, std::span<const std::uint8_t> data,
                                                   IdFormat format = IdFormat::Standard, FdFlags flags = {});
  // Error frame as SocketCAN delivers it: error_class is the CAN_ERR_* class mask
  // (29 bits), data is at most 8 bytes (the kernel always sends 8).
  [[nodiscard]] static Result<CanFrame, Status> error(std::uint32_t error_class, std::span<const std::uint8_t> data);

  // For data/remote frames the 11/29-bit identifier; for error frames the class mask.
  [[nodiscard]] constexpr std::uint32_t id() const { return id_; }
  [[nodiscard]] constexpr IdFormat format() const { return has(kExtended) ? IdFormat::Extended : IdFormat::Standard; }
  [[nodiscard]] constexpr bool is_extended() const { return has(kExtended); }
  [[nodiscard]] constexpr bool is_remote() const { return has(kRemote); }
  [[nodiscard]] constexpr bool is_error() const { return has(kError); }
  [[nodiscard]] constexpr bool is_fd() const { return has(kFd); }
  [[nodiscard]] constexpr FdFlags fd_flags() const { return FdFlags{has(kBrs), has(kEsi)}; }
  // Payload length in bytes (for a remote frame: 0; see remote_dlc()).
  [[nodiscard]] constexpr std::size_t size() const { return is_remote() ? 0 : size_; }
  // DLC code on the wire (for remote frames the requested DLC).
  [[nodiscard]] constexpr std::uint8_t dlc() const { return length_to_dlc(size_); }
  [[nodiscard]] constexpr std::uint8_t remote_dlc() const { return is_remote() ? size_ : 0; }
  [[nodiscard]] std::span<const std::uint8_t> data() const { return {data_.data(), size()}; }
  // Payload bytes may be changed in place; length, id and kind cannot, so the
  // frame stays valid.
  [[nodiscard]] std::span<std::uint8_t> mutable_data() { return {data_.data(), size()}; }
  [[nodiscard]] constexpr std::uint8_t operator[](std::size_t i) const { return data_[i]; }

  [[nodiscard]] bool operator==(const CanFrame& other) const;

 private:
  static constexpr std::uint8_t kExtended = 0x01, kRemote = 0x02, kError = 0x04, kFd = 0x08, kBrs = 0x10,
                                kEsi = 0x20;
  [[nodiscard]] constexpr bool has(std::uint8_t f) const { return (flags_ & f) != 0; }

  std::uint32_t id_ = 0;
  std::uint8_t size_ = 0;  // payload bytes, or the requested DLC of a remote frame
  std::uint8_t flags_ = 0;
  std::array<std::uint8_t, kMaxFdLength> data_{};  // bytes past size_ are always zero
};

}  // namespace ilc::hal
