// Endian-explicit, bounds-checked byte streams over a caller's buffer: what
// the learned-state codec (learned_state_codec.hpp) writes and reads. No heap,
// no I/O. Every value is stored little-endian whatever the host; floats and
// doubles as their IEEE-754 bit patterns (so a float state written on a
// Cortex-M reads back bit for bit on x86-64 and aarch64).
//
// A write past the end of the buffer, or a read past the end of the data,
// sets the stream's failed() flag and stores/returns nothing (zero); the
// caller checks the flag once at the end instead of after every field.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace ilc {

class ByteWriter {
 public:
  ByteWriter(unsigned char* buffer, std::size_t capacity) noexcept : buf_(buffer), cap_(capacity) {}

  void u8(std::uint8_t v) noexcept { put(v, 1); }
  void u16(std::uint16_t v) noexcept { put(v, 2); }
  void u32(std::uint32_t v) noexcept { put(v, 4); }
  void u64(std::uint64_t v) noexcept { put(v, 8); }
  void i32(std::int32_t v) noexcept { put(static_cast<std::uint32_t>(v), 4); }
  void f32(float v) noexcept {
    std::uint32_t b;
    std::memcpy(&b, &v, 4);
    put(b, 4);
  }
  void f64(double v) noexcept {
    std::uint64_t b;
    std::memcpy(&b, &v, 8);
    put(b, 8);
  }
  template <typename S>
  void scalar(S v) noexcept {
    if constexpr (sizeof(S) == 4) f32(static_cast<float>(v)); else f64(static_cast<double>(v));
  }

  std::size_t size() const noexcept { return pos_; }
  bool failed() const noexcept { return failed_; }
  const unsigned char* data() const noexcept { return buf_; }

 private:
  void put(std::uint64_t v, int bytes) noexcept {
    if (failed_ || cap_ - pos_ < static_cast<std::size_t>(bytes)) {
      failed_ = true;
      return;
    }
    for (int i = 0; i < bytes; ++i) buf_[pos_++] = static_cast<unsigned char>(v >> (8 * i));
  }
  unsigned char* buf_;
  std::size_t cap_;
  std::size_t pos_ = 0;
  bool failed_ = false;
};

class ByteReader {
 public:
  ByteReader(const unsigned char* data, std::size_t size) noexcept : buf_(data), size_(size) {}

  std::uint8_t u8() noexcept { return static_cast<std::uint8_t>(get(1)); }
  std::uint16_t u16() noexcept { return static_cast<std::uint16_t>(get(2)); }
  std::uint32_t u32() noexcept { return static_cast<std::uint32_t>(get(4)); }
  std::uint64_t u64() noexcept { return get(8); }
  std::int32_t i32() noexcept { return static_cast<std::int32_t>(static_cast<std::uint32_t>(get(4))); }
  float f32() noexcept {
    const std::uint32_t b = static_cast<std::uint32_t>(get(4));
    float v;
    std::memcpy(&v, &b, 4);
    return v;
  }
  double f64() noexcept {
    const std::uint64_t b = get(8);
    double v;
    std::memcpy(&v, &b, 8);
    return v;
  }
  template <typename S>
  S scalar() noexcept {
    if constexpr (sizeof(S) == 4) return static_cast<S>(f32()); else return static_cast<S>(f64());
  }

  std::size_t position() const noexcept { return pos_; }
  std::size_t remaining() const noexcept { return size_ - pos_; }
  bool failed() const noexcept { return failed_; }

 private:
  std::uint64_t get(int bytes) noexcept {
    if (failed_ || size_ - pos_ < static_cast<std::size_t>(bytes)) {
      failed_ = true;
      return 0;
    }
    std::uint64_t v = 0;
    for (int i = 0; i < bytes; ++i) v |= static_cast<std::uint64_t>(buf_[pos_++]) << (8 * i);
    return v;
  }
  const unsigned char* buf_;
  std::size_t size_;
  std::size_t pos_ = 0;
  bool failed_ = false;
};

}  // namespace ilc
