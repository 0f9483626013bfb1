// SplitMix64: a tiny seeded generator whose sequence is the same on every compiler
// and platform (std:: distributions are not), used for reproducible fault injection.
#pragma once

#include <cstdint>

namespace ilc::hal {

class DeterministicRng {
 public:
  constexpr explicit DeterministicRng(std::uint64_t seed = 0) : state_(seed) {}
  constexpr std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  // Uniform in [0, bound) for bound > 0 (multiply-shift; bias < 2^-32 for small bounds).
  constexpr std::uint32_t below(std::uint32_t bound) {
    return static_cast<std::uint32_t>(((next() >> 32) * static_cast<std::uint64_t>(bound)) >> 32);
  }
  // True with probability ppm / 1e6.
  constexpr bool chance_ppm(std::uint32_t ppm) { return ppm != 0 && below(1000000U) < ppm; }

 private:
  std::uint64_t state_;
};

}  // namespace ilc::hal
