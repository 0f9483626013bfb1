// Gaussian RBF basis with C neurons centred around the desired point:
//
//   phi_c(t, x) = exp(-||x - p_c(t)||^2 / sigma_c^2),   p_c(t) = x_d(t) + o_c,
//
// i.e. paper section 2, item 1, with the centres travelling with x_d(t) (each
// sample's local network covers a neighbourhood of its own desired point).
// The offsets o_c and widths sigma_c are parameters. An optional constant
// neuron (phi_0 = 1) lets the network represent an offset exactly.
//
// Note on determinism: this basis calls std::exp, whose last-bit rounding is
// the C library's (glibc, newlib, ...). Results are bit-identical for one
// library; across libraries they may differ in the last bit. The Taylor basis
// has no such call.
#pragma once

#include <cmath>

#include "ilc/core/finite.hpp"

namespace ilc {

template <typename S, int N, int C, bool WithBias = true>
struct GaussianRbfBasis {
  using Scalar = S;
  static constexpr int kStateDim = N;
  static constexpr int kLength = C + (WithBias ? 1 : 0);
  struct Params {
    Mat<S, N, C> offsets = Mat<S, N, C>::Zero();
    Vec<S, C> widths = Vec<S, C>::Ones();
  };

  static bool valid(const Params& p) noexcept {
    if (!all_finite(p.offsets) || !all_finite(p.widths)) return false;
    for (int c = 0; c < C; ++c)
      if (!(p.widths(c) > S(0))) return false;
    return true;
  }

  static void evaluate(const Params& p, const Vec<S, N>& x_desired, const Vec<S, N>& x,
                       Vec<S, kLength>& phi) noexcept {
    constexpr int o = WithBias ? 1 : 0;
    if constexpr (WithBias) phi(0) = S(1);
    for (int c = 0; c < C; ++c) {
      S d2 = S(0);
      for (int j = 0; j < N; ++j) {
        const S d = x(j) - x_desired(j) - p.offsets(j, c);
        d2 += d * d;
      }
      const S w = p.widths(c);
      phi(o + c) = std::exp(-d2 / (w * w));
    }
  }
};

}  // namespace ilc
