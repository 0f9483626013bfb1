// CiA 301 object 0x1003, the pre-defined error field: the errors a node has
// signalled by EMCY, newest first. Sub-index 0 is the number of errors held;
// sub-index k (1..kDepth) the k-th newest, its EMCY error code in bits 0-15
// and the manufacturer-specific additional information in bits 16-31 (this
// project's EMCYs carry none: 0). A new error pushes the others down; beyond
// kDepth the oldest is forgotten. Writing 0 to sub-index 0 clears the field;
// any other value is refused with 0x06090030 (CiA 301). The EMCY "error reset
// / no error" (0x0000) is not an error and is not recorded. A sub-index beyond
// the number held reads 0.
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "ilc/canopen/object_dictionary.hpp"

namespace ilc::canopen {

class ErrorHistory {
 public:
  static constexpr std::uint8_t kDepth = 8;

  constexpr void record(std::uint16_t code, std::uint16_t additional = 0) noexcept {
    if (code == 0) return;
    for (std::size_t i = kDepth - 1; i > 0; --i) entries_[i] = entries_[i - 1];
    entries_[0] = static_cast<std::uint32_t>(additional) << 16 | code;
    if (count_ < kDepth) ++count_;
  }
  constexpr void clear() noexcept {
    entries_ = {};
    count_ = 0;
  }
  [[nodiscard]] constexpr std::uint8_t count() const noexcept { return count_; }
  // Sub-index 1..kDepth (0 beyond the number held).
  [[nodiscard]] constexpr std::uint32_t entry(std::uint8_t sub) const noexcept {
    return sub >= 1 && sub <= count_ ? entries_[sub - 1U] : 0;
  }

  // The dictionary's read and write of 0x1003 (the table is od::error_field_entries()).
  void read(const ObjectEntry& e, std::span<std::uint8_t> out) const noexcept {
    encode_integer(e.sub == 0 ? std::int64_t{count_} : std::int64_t{entry(e.sub)}, out);
  }
  SdoAbort write(std::int64_t value) noexcept {
    if (value != 0) return SdoAbort::kInvalidValue;
    clear();
    return SdoAbort::kNone;
  }

 private:
  std::array<std::uint32_t, kDepth> entries_{};
  std::uint8_t count_ = 0;
};

namespace od {
inline constexpr std::array<const char*, ErrorHistory::kDepth> kStandardErrorFieldNames{
    "Standard error field 1", "Standard error field 2", "Standard error field 3", "Standard error field 4",
    "Standard error field 5", "Standard error field 6", "Standard error field 7", "Standard error field 8"};
// The table entries of 0x1003: sub 0 (rw, only 0 is accepted) and the kDepth fields (ro).
constexpr std::array<ObjectEntry, ErrorHistory::kDepth + 1> error_field_entries() {
  std::array<ObjectEntry, ErrorHistory::kDepth + 1> t{};
  t[0] = {0x1003, 0, DataType::kUnsigned8, Access::kReadWrite, false, 1, 0, 0xFF, "Number of errors"};
  for (std::uint8_t s = 1; s <= ErrorHistory::kDepth; ++s)
    t[s] = {0x1003, s, DataType::kUnsigned32, Access::kReadOnly, false, 4, 0, 0xFFFFFFFF,
            kStandardErrorFieldNames[s - 1U]};
  return t;
}
}  // namespace od

}  // namespace ilc::canopen
