// A node's object dictionary (CiA 301) as a static table plus its owner's
// values: the table (index, sub-index, data type, access, size, range, name)
// is constexpr data that also describes the node to tools (the EDS files in
// hal/eds/ are checked against it); the values live in the owner, which reads
// and writes them through ObjectValues. The SDO server calls upload() and
// download(); both check everything the table says (existence, access, size,
// range) before the owner sees a value, and a refused access changes nothing.
// No allocation, no exceptions; the owner's write() may refuse a value the
// table allows (a mode it does not support, a change in the wrong state).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "ilc/canopen/sdo_abort.hpp"

namespace ilc::canopen {

// CiA 301 data type indices (the EDS's DataType).
enum class DataType : std::uint16_t {
  kBoolean = 0x0001,
  kInteger8 = 0x0002,
  kInteger16 = 0x0003,
  kInteger32 = 0x0004,
  kUnsigned8 = 0x0005,
  kUnsigned16 = 0x0006,
  kUnsigned32 = 0x0007,
  kVisibleString = 0x0009,
  kInteger24 = 0x0010,
};

enum class Access : std::uint8_t {
  kReadOnly,   // "ro": the device may change it (a statusword)
  kWriteOnly,  // "wo"
  kReadWrite,  // "rw"
  kConstant,   // "const": never changes
};

[[nodiscard]] constexpr bool readable(Access a) noexcept { return a != Access::kWriteOnly; }
[[nodiscard]] constexpr bool writable(Access a) noexcept { return a == Access::kWriteOnly || a == Access::kReadWrite; }
[[nodiscard]] constexpr bool is_signed(DataType t) noexcept {
  return t == DataType::kInteger8 || t == DataType::kInteger16 || t == DataType::kInteger24 ||
         t == DataType::kInteger32;
}
[[nodiscard]] constexpr bool is_integer(DataType t) noexcept { return t != DataType::kVisibleString; }

struct ObjectEntry {
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  DataType type = DataType::kUnsigned8;
  Access access = Access::kReadOnly;
  bool pdo_mappable = false;
  std::uint8_t size = 1;   // bytes on the bus: the type's size, or a string's fixed length
  std::int64_t min = 0;    // integers: the inclusive range a download must lie in
  std::int64_t max = 0;
  const char* name = "";   // the EDS's ParameterName (of the sub-index, for a record's sub-entries)
};

// The largest value any dictionary here holds (strings included).
inline constexpr std::size_t kMaxObjectSize = 32;

// What the dictionary's owner provides. Called only for an entry of its table,
// with exactly entry.size bytes, after the checks of the table.
class ObjectValues {
 public:
  // Little-endian value of `e` into out (out.size() == e.size).
  virtual void read(const ObjectEntry& e, std::span<std::uint8_t> out) const noexcept = 0;
  // Stores `value` (value.size() == e.size, in range). kNone, or why not: then
  // nothing changed.
  virtual SdoAbort write(const ObjectEntry& e, std::span<const std::uint8_t> value) noexcept = 0;

 protected:
  ObjectValues() = default;
  ObjectValues(const ObjectValues&) = default;
  ObjectValues& operator=(const ObjectValues&) = default;
  ~ObjectValues() = default;
};

// Little-endian integer of `size` (1..4) bytes, sign-extended for the signed types.
[[nodiscard]] constexpr std::int64_t decode_integer(DataType t, std::span<const std::uint8_t> v) noexcept {
  std::uint32_t u = 0;
  for (std::size_t i = 0; i < v.size() && i < 4; ++i) u |= static_cast<std::uint32_t>(v[i]) << (8 * i);
  if (is_signed(t) && !v.empty() && v.size() < 4 && (v[v.size() - 1] & 0x80U) != 0)
    u |= ~((std::uint32_t{1} << (8 * v.size())) - 1);
  if (is_signed(t)) return static_cast<std::int32_t>(u);
  return u;
}
constexpr void encode_integer(std::int64_t value, std::span<std::uint8_t> out) noexcept {
  const auto u = static_cast<std::uint64_t>(value);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = static_cast<std::uint8_t>(u >> (8 * i));
}

class ObjectDictionary {
 public:
  // `entries` sorted by (index, sub), static storage (the table outlives the dictionary).
  constexpr ObjectDictionary(std::span<const ObjectEntry> entries, ObjectValues& values) noexcept
      : entries_(entries), values_(values) {}

  // The entry, or nullptr with why: kObjectDoesNotExist (no such index) or
  // kSubIndexDoesNotExist (the index exists, not the sub-index).
  [[nodiscard]] const ObjectEntry* find(std::uint16_t index, std::uint8_t sub, SdoAbort& why) const noexcept {
    bool index_seen = false;
    for (const ObjectEntry& e : entries_) {
      if (e.index != index) continue;
      index_seen = true;
      if (e.sub == sub) return &e;
    }
    why = index_seen ? SdoAbort::kSubIndexDoesNotExist : SdoAbort::kObjectDoesNotExist;
    return nullptr;
  }

  // Reads an object for an upload: its bytes into out (which holds at least
  // kMaxObjectSize), their count into `size`.
  SdoAbort upload(std::uint16_t index, std::uint8_t sub, std::span<std::uint8_t> out, std::size_t& size) const noexcept {
    SdoAbort why = SdoAbort::kNone;
    const ObjectEntry* e = find(index, sub, why);
    if (e == nullptr) return why;
    if (!readable(e->access)) return SdoAbort::kWriteOnly;
    if (out.size() < e->size) return SdoAbort::kOutOfMemory;
    values_.read(*e, out.first(e->size));
    size = e->size;
    return SdoAbort::kNone;
  }

  // Checks a download against the table (access, then length, then range),
  // then hands it to the owner. Checked in this order so that a client learns
  // the first thing that is wrong; nothing is stored unless all pass.
  SdoAbort download(std::uint16_t index, std::uint8_t sub, std::span<const std::uint8_t> value) noexcept {
    SdoAbort why = SdoAbort::kNone;
    const ObjectEntry* e = find(index, sub, why);
    if (e == nullptr) return why;
    if (!writable(e->access)) return SdoAbort::kReadOnly;
    if (value.size() > e->size) return SdoAbort::kLengthTooHigh;
    if (value.size() < e->size) return SdoAbort::kLengthTooLow;
    if (is_integer(e->type)) {
      const std::int64_t v = decode_integer(e->type, value);
      if (v > e->max) return SdoAbort::kValueTooHigh;
      if (v < e->min) return SdoAbort::kValueTooLow;
    }
    return values_.write(*e, value);
  }

  // The entry's size for a download's initiate (so a wrong length is refused
  // before the segments come), or 0 with why.
  [[nodiscard]] std::size_t writable_size(std::uint16_t index, std::uint8_t sub, SdoAbort& why) const noexcept {
    const ObjectEntry* e = find(index, sub, why);
    if (e == nullptr) return 0;
    if (!writable(e->access)) {
      why = SdoAbort::kReadOnly;
      return 0;
    }
    return e->size;
  }

  [[nodiscard]] std::span<const ObjectEntry> entries() const noexcept { return entries_; }
  [[nodiscard]] const ObjectValues& values() const noexcept { return values_; }

 private:
  std::span<const ObjectEntry> entries_;
  ObjectValues& values_;
};

}  // namespace ilc::canopen
