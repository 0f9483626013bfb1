#include "ilc/canopen/pdo_channel.hpp"

#include <algorithm>

namespace ilc::canopen {

std::size_t PdoChannel::bytes() const noexcept {
  std::size_t n = 0;
  for (std::uint32_t e : mapping()) n += mapped_bits(e) / 8U;
  return n;
}

bool PdoChannel::maps(std::span<const std::uint32_t> m) const noexcept {
  return m.size() == count && std::equal(m.begin(), m.end(), entries.begin());
}

SdoAbort PdoChannel::write_cob_id(std::uint32_t value) noexcept {
  // Bit 30 (no RTR) is accepted either way: remote requests are never answered here.
  const std::uint32_t id = value & 0x1FFFFFFFU;
  if ((value & 0x20000000U) != 0 || id != can_id) return SdoAbort::kInvalidValue;
  valid = (value & kInvalid) == 0;
  return SdoAbort::kNone;
}

SdoAbort PdoChannel::write_transmission_type(std::uint8_t value) noexcept {
  const bool ok = direction == PdoDirection::kReceive ? value <= 240 : (value >= 1 && value <= 240);
  if (!ok) return SdoAbort::kInvalidValue;
  transmission_type = value;
  return SdoAbort::kNone;
}

SdoAbort PdoChannel::check_entry(std::uint32_t value, const ObjectDictionary& od) const noexcept {
  SdoAbort why = SdoAbort::kNone;
  const ObjectEntry* e = od.find(mapped_index(value), mapped_sub(value), why);
  if (e == nullptr) return SdoAbort::kObjectDoesNotExist;
  const bool allowed = direction == PdoDirection::kReceive ? writable(e->access) : readable(e->access);
  if (!e->pdo_mappable || !allowed || mapped_bits(value) != 8U * e->size) return SdoAbort::kNotMappable;
  return SdoAbort::kNone;
}

SdoAbort PdoChannel::write_count(std::uint8_t n, const ObjectDictionary& od) noexcept {
  if (valid) return SdoAbort::kNotInPresentDeviceState;
  if (n > kMaxEntries) return SdoAbort::kPdoLengthExceeded;
  std::size_t bits = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (const SdoAbort a = check_entry(entries[i], od); a != SdoAbort::kNone) return a;
    bits += mapped_bits(entries[i]);
  }
  if (bits > 64) return SdoAbort::kPdoLengthExceeded;
  count = n;
  return SdoAbort::kNone;
}

SdoAbort PdoChannel::write_entry(std::uint8_t sub, std::uint32_t value, const ObjectDictionary& od) noexcept {
  if (valid || count != 0) return SdoAbort::kNotInPresentDeviceState;
  if (sub < 1 || sub > kMaxEntries) return SdoAbort::kSubIndexDoesNotExist;
  if (const SdoAbort a = check_entry(value, od); a != SdoAbort::kNone) return a;
  entries[sub - 1U] = value;
  return SdoAbort::kNone;
}

std::size_t PdoChannel::pack(const ObjectDictionary& od, std::span<std::uint8_t> out) const noexcept {
  std::size_t n = 0;
  for (std::uint32_t e : mapping()) {
    const std::size_t size = mapped_bits(e) / 8U;
    std::array<std::uint8_t, kMaxObjectSize> b{};
    std::size_t got = 0;
    if (n + size > out.size() || od.upload(mapped_index(e), mapped_sub(e), b, got) != SdoAbort::kNone || got != size)
      return 0;
    std::copy_n(b.begin(), size, out.begin() + static_cast<std::ptrdiff_t>(n));
    n += size;
  }
  return n;
}

}  // namespace ilc::canopen
