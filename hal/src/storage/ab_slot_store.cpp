#include "ilc/hal/storage/ab_slot_store.hpp"

#include "ilc/core/crc32.hpp"

namespace ilc::hal::storage {

namespace {

void put32(unsigned char* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<unsigned char>(v >> (8 * i));
}
std::uint32_t get32(const unsigned char* p) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(p[i]) << (8 * i);
  return v;
}

}  // namespace

AbSlotStore::AbSlotStore(FlashRegion& flash) noexcept : flash_(flash) {
  const std::size_t unit = flash.erase_unit();
  if (unit > 0) slot_ = (flash.size() / 2) / unit * unit;
}

AbSlotStore::SlotInfo AbSlotStore::inspect(int slot) const noexcept {
  SlotInfo info;
  if (capacity() == 0) return info;
  const std::size_t base = static_cast<std::size_t>(slot) * slot_;
  unsigned char h[kHeaderBytes];
  if (flash_.read(base, h, kHeaderBytes) != StoreStatus::kOk) return info;
  if (get32(h) != kMagic) return info;
  info.present = true;
  if ((h[4] | (h[5] << 8)) != kFormat) return info;
  if (ilc::crc32(h, 20) != get32(h + 20)) return info;
  const std::uint32_t length = get32(h + 12);
  if (length > capacity()) return info;
  // the payload's CRC, read in chunks
  std::uint32_t crc = 0;
  unsigned char chunk[64];
  for (std::size_t done = 0; done < length;) {
    const std::size_t n = length - done < sizeof(chunk) ? length - done : sizeof(chunk);
    if (flash_.read(base + kHeaderBytes + done, chunk, n) != StoreStatus::kOk) return info;
    crc = ilc::crc32(chunk, n, crc);
    done += n;
  }
  if (crc != get32(h + 16)) return info;
  info.valid = true;
  info.sequence = get32(h + 8);
  info.length = length;
  return info;
}

int AbSlotStore::newest(const SlotInfo (&s)[2]) const noexcept {
  if (s[0].valid && s[1].valid)
    return static_cast<std::int32_t>(s[1].sequence - s[0].sequence) > 0 ? 1 : 0;
  if (s[0].valid) return 0;
  if (s[1].valid) return 1;
  return -1;
}

std::uint32_t AbSlotStore::newest_sequence() const noexcept {
  const SlotInfo s[2] = {inspect(0), inspect(1)};
  const int n = newest(s);
  return n < 0 ? 0 : s[n].sequence;
}

StoreStatus AbSlotStore::save(const unsigned char* data, std::size_t size) noexcept {
  if (size > capacity()) return StoreStatus::kTooLarge;
  const SlotInfo s[2] = {inspect(0), inspect(1)};
  const int n = newest(s);
  const int target = n < 0 ? 0 : 1 - n;
  const std::uint32_t sequence = n < 0 ? 1u : s[n].sequence + 1u;
  const std::size_t base = static_cast<std::size_t>(target) * slot_;
  StoreStatus st = flash_.erase(base, slot_);
  if (st != StoreStatus::kOk) return st;
  st = flash_.program(base + kHeaderBytes, data, size);
  if (st != StoreStatus::kOk) return st;
  unsigned char h[kHeaderBytes];
  for (unsigned char& b : h) b = 0xFF;
  put32(h, kMagic);
  h[4] = static_cast<unsigned char>(kFormat);
  h[5] = static_cast<unsigned char>(kFormat >> 8);
  h[6] = 0;
  h[7] = 0;
  put32(h + 8, sequence);
  put32(h + 12, static_cast<std::uint32_t>(size));
  put32(h + 16, ilc::crc32(data, size));
  put32(h + 20, ilc::crc32(h, 20));
  st = flash_.program(base, h, kHeaderBytes);  // the commit
  if (st != StoreStatus::kOk) return st;
  const SlotInfo check = inspect(target);  // read back what the device holds now
  if (!check.valid || check.sequence != sequence) return StoreStatus::kIoError;
  return StoreStatus::kOk;
}

StoreStatus AbSlotStore::load(unsigned char* buffer, std::size_t capacity, std::size_t& size) const noexcept {
  size = 0;
  const SlotInfo s[2] = {inspect(0), inspect(1)};
  const int n = newest(s);
  if (n < 0) return (s[0].present || s[1].present) ? StoreStatus::kCorrupt : StoreStatus::kNotFound;
  if (s[n].length > capacity) return StoreStatus::kTooLarge;
  const StoreStatus st = flash_.read(static_cast<std::size_t>(n) * slot_ + kHeaderBytes, buffer, s[n].length);
  if (st != StoreStatus::kOk) return st;
  size = s[n].length;
  return StoreStatus::kOk;
}

}  // namespace ilc::hal::storage
