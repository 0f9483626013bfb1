// Reading a fuzz input as a stream of small decisions and scalars. Scalars are
// drawn mostly from the values that break numerical code (0, -0, subnormals,
// 1e300, the largest finite value, Inf, NaN, the magnitude limit and its
// neighbours) and otherwise taken raw from 8 (or 4) input bytes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>

namespace ilc_fuzz {

class Input {
 public:
  Input(const std::uint8_t* p, std::size_t n) : p_(p), n_(n) {}
  [[nodiscard]] bool empty() const { return n_ == 0; }
  std::uint8_t byte() {
    if (n_ == 0) return 0;
    --n_;
    return *p_++;
  }
  int index(int count) { return count <= 1 ? 0 : byte() % count; }
  bool flag() { return (byte() & 1) != 0; }

  template <typename S>
  S scalar() {
    const std::uint8_t b = byte();
    if (b < 128) return special<S>(b);
    if (b < 192) {  // a modest value: -4 .. 4 in steps of 1/8
      return static_cast<S>(static_cast<int>(byte()) - 128) / S(32);
    }
    if constexpr (sizeof(S) == 8) {
      std::uint64_t raw = 0;
      for (int i = 0; i < 8; ++i) raw = raw << 8 | byte();
      S v;
      std::memcpy(&v, &raw, sizeof v);
      return v;
    } else {
      std::uint32_t raw = 0;
      for (int i = 0; i < 4; ++i) raw = raw << 8 | byte();
      S v;
      std::memcpy(&v, &raw, sizeof v);
      return v;
    }
  }

 private:
  template <typename S>
  static S special(std::uint8_t b) {
    using L = std::numeric_limits<S>;
    const S table[] = {S(0),
                       -S(0),
                       S(1),
                       S(-1),
                       S(1e-3),
                       S(-1e-3),
                       L::denorm_min(),
                       L::min(),
                       S(1e30),
                       -S(1e30),
                       L::max(),
                       -L::max(),
                       L::infinity(),
                       -L::infinity(),
                       L::quiet_NaN(),
                       S(sizeof(S) == 8 ? 1e150 : 1e14),
                       S(sizeof(S) == 8 ? 1.0000000001e150 : 1.0001e14),
                       S(sizeof(S) == 8 ? 1.3e154 : 1.9e19),
                       S(sizeof(S) == 8 ? 1e300 : 3e38),
                       S(5e-7),
                       S(3e-4),
                       S(3e-5),
                       S(10),
                       S(0.5),
                       L::epsilon()};
    constexpr int n = sizeof(table) / sizeof(table[0]);
    // Half of the draws are small "sane" values so that long call sequences happen.
    if (b % 2 == 0) return S(static_cast<int>(b / 2 % 16) - 8) / S(16);
    return table[(b / 2) % n];
  }

  const std::uint8_t* p_;
  std::size_t n_;
};

}  // namespace ilc_fuzz
