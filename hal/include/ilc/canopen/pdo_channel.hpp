// One PDO's communication and mapping parameters (CiA 301 0x1400+/0x1600+
// for an RPDO, 0x1800+/0x1A00+ for a TPDO) and the rules an SDO write of them
// must follow, plus packing the mapped objects into a frame and out of one.
//
//   COB-ID (sub 1)  bit 31 = 1: the PDO does not exist (is not valid). Only
//                   bit 31 may change here: the CAN-ID is the node's default
//                   one (0x180/0x280 + n, 0x200 + n) and 29-bit ids are not
//                   supported (kInvalidValue).
//   transmission    RPDO 0..240: synchronous (takes effect at the next SYNC);
//   type (sub 2)    TPDO 1..240: after every n-th SYNC. Others: kInvalidValue.
//   mapping         sub 0 the number of mapped objects, subs 1..8 the entries
//                   index << 16 | sub-index << 8 | bit length. Changed only while
//                   the PDO is not valid, and the entries only while sub 0 is 0
//                   (kNotInPresentDeviceState); an entry must name an existing,
//                   PDO-mappable object, writable for an RPDO and readable for a
//                   TPDO, with its own length in whole bytes (kObjectDoesNotExist,
//                   kNotMappable); sub 0 = n checks entries 1..n again and that
//                   they fit 64 bits (kPdoLengthExceeded).
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "ilc/canopen/object_dictionary.hpp"

namespace ilc::canopen {

enum class PdoDirection : std::uint8_t { kReceive, kTransmit };

struct PdoChannel {
  static constexpr std::size_t kMaxEntries = 8;
  static constexpr std::uint32_t kInvalid = 0x80000000U;

  PdoDirection direction = PdoDirection::kReceive;
  std::uint16_t can_id = 0;        // the node's default CAN-ID for this PDO
  bool valid = false;              // COB-ID bit 31 clear
  std::uint8_t transmission_type = 1;
  std::uint8_t count = 0;          // mapping sub 0
  std::array<std::uint32_t, kMaxEntries> entries{};

  [[nodiscard]] std::uint32_t cob_id() const noexcept { return can_id | (valid ? 0U : kInvalid); }
  [[nodiscard]] std::span<const std::uint32_t> mapping() const noexcept { return {entries.data(), count}; }
  // The bytes the mapped objects take.
  [[nodiscard]] std::size_t bytes() const noexcept;
  [[nodiscard]] bool maps(std::span<const std::uint32_t> m) const noexcept;

  SdoAbort write_cob_id(std::uint32_t value) noexcept;
  SdoAbort write_transmission_type(std::uint8_t value) noexcept;
  SdoAbort write_count(std::uint8_t n, const ObjectDictionary& od) noexcept;
  SdoAbort write_entry(std::uint8_t sub, std::uint32_t value, const ObjectDictionary& od) noexcept;
  // Whether `value` may be entry `sub` (checked again by write_count).
  [[nodiscard]] SdoAbort check_entry(std::uint32_t value, const ObjectDictionary& od) const noexcept;

  // The mapped objects' values, read through `od`, into `out` (at least 8 bytes);
  // their count, or 0 for an empty mapping.
  std::size_t pack(const ObjectDictionary& od, std::span<std::uint8_t> out) const noexcept;
};

[[nodiscard]] constexpr std::uint16_t mapped_index(std::uint32_t e) noexcept { return static_cast<std::uint16_t>(e >> 16); }
[[nodiscard]] constexpr std::uint8_t mapped_sub(std::uint32_t e) noexcept { return static_cast<std::uint8_t>(e >> 8); }
[[nodiscard]] constexpr std::uint8_t mapped_bits(std::uint32_t e) noexcept { return static_cast<std::uint8_t>(e); }

}  // namespace ilc::canopen
