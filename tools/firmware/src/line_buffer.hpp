// A fixed-capacity text line builder: no heap, no printf, no locale, no libm.
//
// The firmware and its host twin format every number through this one class, so a given float
// prints the same characters on Cortex-M4 and on x86-64. Floats are written twice: as the exact
// IEEE-754 bit pattern in hex (the value the comparison relies on) and as a 6-significant-digit
// decimal for people. The decimal conversion uses only IEEE double +, *, / and conversions, which
// are correctly rounded on both targets (libgcc's soft-float on the M4, SSE2 on x86-64), so it
// is deterministic too; it is not guaranteed to be the closest decimal, the hex value is.
// Appends that do not fit are cut off and remembered (truncated()), never written out of bounds.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace ilc::firmware {

template <std::size_t Capacity>
class LineBuffer {
  static_assert(Capacity >= 2, "room for at least one character and the terminating NUL");

 public:
  LineBuffer() { text_[0] = '\0'; }

  const char* c_str() const { return text_; }
  std::size_t size() const { return size_; }
  bool truncated() const { return truncated_; }
  void clear() {
    size_ = 0;
    truncated_ = false;
    text_[0] = '\0';
  }

  LineBuffer& append(char c) {
    if (size_ + 1 < Capacity) {
      text_[size_++] = c;
      text_[size_] = '\0';
    } else {
      truncated_ = true;
    }
    return *this;
  }

  LineBuffer& append(const char* s) {
    while (*s != '\0') append(*s++);
    return *this;
  }

  LineBuffer& append_unsigned(std::uint64_t value) {
    char digits[20];
    int count = 0;
    do {
      digits[count++] = static_cast<char>('0' + value % 10U);
      value /= 10U;
    } while (value != 0U);
    while (count > 0) append(digits[--count]);
    return *this;
  }

  LineBuffer& append_signed(std::int64_t value) {
    if (value < 0) {
      append('-');
      // Negate in unsigned arithmetic so INT64_MIN does not overflow.
      return append_unsigned(~static_cast<std::uint64_t>(value) + 1U);
    }
    return append_unsigned(static_cast<std::uint64_t>(value));
  }

  // "0x" followed by exactly `digits` lower-case hex digits (the low 4*digits bits of value).
  LineBuffer& append_hex(std::uint64_t value, int digits) {
    append("0x");
    for (int shift = 4 * (digits - 1); shift >= 0; shift -= 4) {
      append("0123456789abcdef"[(value >> shift) & 0xFU]);
    }
    return *this;
  }

  static std::uint32_t float_bits(float value) {
    std::uint32_t bits;
    static_assert(sizeof bits == sizeof value);
    std::memcpy(&bits, &value, sizeof bits);
    return bits;
  }

  // d.ddddde+XX with 6 significant digits; "nan", "inf", "-inf" for non-finite values.
  LineBuffer& append_scientific(float value) {
    const std::uint32_t bits = float_bits(value);
    const bool negative = (bits >> 31) != 0U;
    const std::uint32_t exponent_field = (bits >> 23) & 0xFFU;
    const std::uint32_t mantissa_field = bits & 0x7FFFFFU;
    if (exponent_field == 0xFFU) return append(mantissa_field != 0U ? "nan" : (negative ? "-inf" : "inf"));
    if (negative) append('-');
    double magnitude = negative ? -static_cast<double>(value) : static_cast<double>(value);
    int exponent10 = 0;
    if (magnitude != 0.0) {
      while (magnitude >= 10.0) {
        magnitude /= 10.0;
        ++exponent10;
      }
      while (magnitude < 1.0) {
        magnitude *= 10.0;
        --exponent10;
      }
    }
    auto digits = static_cast<std::uint32_t>(magnitude * 100000.0 + 0.5);
    if (digits >= 1000000U) {  // rounding carried into a new leading digit (9.999996 -> 10.0000)
      digits /= 10U;
      ++exponent10;
    }
    append(static_cast<char>('0' + digits / 100000U));
    append('.');
    for (std::uint32_t scale = 10000U; scale != 0U; scale /= 10U) {
      append(static_cast<char>('0' + (digits / scale) % 10U));
    }
    append('e');
    append(exponent10 < 0 ? '-' : '+');
    const int abs_exponent = exponent10 < 0 ? -exponent10 : exponent10;
    if (abs_exponent < 10) append('0');
    return append_unsigned(static_cast<std::uint64_t>(abs_exponent));
  }

  // The exact bit pattern and the readable value: 0x3c23d70a(1.00000e-02).
  LineBuffer& append_float(float value) {
    append_hex(float_bits(value), 8);
    append('(');
    append_scientific(value);
    return append(')');
  }

 private:
  char text_[Capacity];
  std::size_t size_ = 0;
  bool truncated_ = false;
};

}  // namespace ilc::firmware
