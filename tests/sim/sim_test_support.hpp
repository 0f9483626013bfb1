// Helpers shared by the sim tests.
#pragma once

#include <cstdint>
#include <cstring>

#include <Eigen/Core>

namespace ilc::sim::test {

// FNV-1a over the bytes of doubles: equal hashes <=> bit-identical outputs
// (for the purpose of a determinism test).
class Fnv1a {
 public:
  void add(double v) {
    unsigned char b[sizeof(double)];
    std::memcpy(b, &v, sizeof v);
    for (unsigned char c : b) {
      h_ ^= c;
      h_ *= 0x100000001b3ULL;
    }
  }
  template <typename Derived>
  void add(const Eigen::MatrixBase<Derived>& m) {
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      for (Eigen::Index i = 0; i < m.rows(); ++i) add(static_cast<double>(m(i, j)));
  }
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ULL;
};

}  // namespace ilc::sim::test
