// Deadzone error, eq. (4) of the paper:
//
//   e_delta(t,i) = e(t,i) - phi(t,i),
//   phi_j       = eps_fj * sat(e_j / eps_fj),   sat(y) = clamp(y, -1, 1).
//
// Inside the band |e_j| <= eps_fj the learning signal is zero; outside it is
// the excess over the band, e_j - sign(e_j) eps_fj. (With innovation learning,
// IlcParams::innovation_pole > 0, the learning signal combines the deadzone
// errors of samples k and k-1; see ilc_params.hpp.) The band absorbs the
// modelling error and the weak initial-reset error (|e_j(0,i)| < eps_fj).
#pragma once

#include "ilc/core/types.hpp"

namespace ilc {

// Per-component deadzone; eps_f (n widths, indexable as eps_f(j): an Eigen
// vector or IlcModelParams' ParamVector) must be > 0 componentwise (checked by
// the parameter validation, not here: this is the per-sample path).
template <typename S, int N, typename Widths>
Vec<S, N> deadzone_error(const Vec<S, N>& e, const Widths& eps_f) noexcept {
  Vec<S, N> out;
  for (int j = 0; j < N; ++j) {
    const S ej = e(j);
    const S w = eps_f(j);
    // e - w * sat(e / w), written without the division so that it is exact at
    // the band edges and cannot produce Inf for tiny widths.
    out(j) = ej > w ? ej - w : (ej < -w ? ej + w : S(0));
  }
  return out;
}

}  // namespace ilc
