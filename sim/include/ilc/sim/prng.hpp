// Small, fully specified pseudo-random generators, so the simulation's noise
// and perturbations are bit-identical on every standard library and platform
// (std::normal_distribution and friends are implementation-defined).
//
//   SplitMix64          Steele/Lea/Flood; used only to expand seeds.
//   Xoshiro256StarStar  Blackman/Vigna xoshiro256** 1.0, the stream generator.
//   NormalGenerator     Box-Muller transform on xoshiro256** uniforms.
#pragma once

#include <cstdint>

namespace ilc::sim {

class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next();

 private:
  std::uint64_t state_;
};

class Xoshiro256StarStar {
 public:
  // State words as given; they must not all be zero (throws std::invalid_argument).
  Xoshiro256StarStar(std::uint64_t s0, std::uint64_t s1, std::uint64_t s2, std::uint64_t s3);

  // Independent stream for (seed, trial, purpose): the three keys are mixed
  // through SplitMix64, so a trial's noise does not depend on which trials ran
  // before it.
  static Xoshiro256StarStar for_stream(std::uint64_t seed, std::uint64_t trial, std::uint64_t purpose);

  std::uint64_t next();

  // Uniform on [0, 1) with 53 random bits.
  double uniform();

 private:
  std::uint64_t s_[4];
};

class NormalGenerator {
 public:
  explicit NormalGenerator(Xoshiro256StarStar source) : source_(source) {}

  // Standard normal deviate. Box-Muller yields pairs; the second of each pair
  // is returned by the next call.
  double next();

 private:
  Xoshiro256StarStar source_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace ilc::sim
