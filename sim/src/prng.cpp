#include "ilc/sim/prng.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace ilc::sim {

namespace {
constexpr std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
}  // namespace

std::uint64_t SplitMix64::next() {
  std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

Xoshiro256StarStar::Xoshiro256StarStar(std::uint64_t s0, std::uint64_t s1, std::uint64_t s2, std::uint64_t s3)
    : s_{s0, s1, s2, s3} {
  if ((s0 | s1 | s2 | s3) == 0) {
    throw std::invalid_argument("xoshiro256**: the all-zero state is not allowed");
  }
}

Xoshiro256StarStar Xoshiro256StarStar::for_stream(std::uint64_t seed, std::uint64_t trial, std::uint64_t purpose) {
  SplitMix64 a(seed);
  const std::uint64_t k1 = a.next();
  SplitMix64 b(k1 ^ trial);
  const std::uint64_t k2 = b.next();
  SplitMix64 c(k2 ^ purpose);
  const std::uint64_t s0 = c.next();
  const std::uint64_t s1 = c.next();
  const std::uint64_t s2 = c.next();
  std::uint64_t s3 = c.next();
  if ((s0 | s1 | s2 | s3) == 0) s3 = 1;  // practically unreachable; keeps the constructor's contract
  return Xoshiro256StarStar(s0, s1, s2, s3);
}

std::uint64_t Xoshiro256StarStar::next() {
  const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

double Xoshiro256StarStar::uniform() {
  return static_cast<double>(next() >> 11) * 0x1.0p-53;
}

double NormalGenerator::next() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  // u1 in (0, 1] so the logarithm is finite.
  const double u1 = 1.0 - source_.uniform();
  const double u2 = source_.uniform();
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double phi = 2.0 * std::numbers::pi * u2;
  spare_ = r * std::sin(phi);
  has_spare_ = true;
  return r * std::cos(phi);
}

}  // namespace ilc::sim
