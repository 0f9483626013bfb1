// The learning laws of the paper for one row k at trial i, in recursion form:
//
//   (9)/(18)  xdot_d_hat(k,i) = P[ xdot_d_hat(k,i-1) + dF  (+ e_delta(k,i)) ]
//   (11)/(19) W_f(k,i)        = P[ W_f(k,i-1)        + dF_f(- e_delta(k,i) phi^T) ]
//   (13)/(20) W_l(k,i)        = P[ W_l(k,i-1)        + dF_l(- e_delta_l(k,i) phi u^T) ]
//
// where dF(y) is the kernel's increment of sum_j F(i-j) y(j) (constant_kernel.hpp,
// first_order_kernel.hpp) and P the projection onto the row's bounds
// (projection.hpp; with infinite bounds P is the identity and the laws are
// (9), (11), (13) exactly).
//
// Discrete reading of (13)/(20): the paper pairs e_delta(t,i) with u(t,i) in
// continuous time. Sampled with a zero-order hold, the error at sample k is the
// first measurement that shows the effect of u(k-1,i), the control held over
// the interval that ends at sample k, so `u` below is u(k-1,i) (zero at k = 0,
// where nothing has been applied yet).
//
// Every element goes through the same arithmetic whatever the data: the work
// per row is fixed (kWeights kernel increments and projections). This is the
// reference form, element by element and in place; the controller's step uses
// learn_row (row_kernels.hpp), which gives the same bits from the old row into
// a second one and projects only the bound pattern's elements.
#pragma once

#include "ilc/core/local_network_layout.hpp"
#include "ilc/core/projection.hpp"
#include "ilc/core/types.hpp"

namespace ilc {

template <typename Kernel>
struct LearningGains {
  typename Kernel::Params velocity{};  // F   in (9)/(18)
  typename Kernel::Params f_weights{};  // F_f in (11)/(19)
  typename Kernel::Params g_weights{};  // F_l in (13)/(20)
};

// Apply the bounded laws to a row held in `w` (kWeights values) and its kernel
// state `state` (kWeights * Kernel::kStatePerElement values), in place, given
// the deadzone error, the basis vector and u(k-1,i). The learning input of
// each element is formed on the fly (no kWeights-sized temporary):
//   (9)  y = e_delta_j          (11) y = -e_delta_j phi_c      (13) y = -e_delta_l phi_j u_c
template <typename Kernel, int N, int M, int L>
void apply_learning_laws(const LearningGains<Kernel>& gains, const Vec<typename Kernel::Scalar, N>& e_delta,
                         const Vec<typename Kernel::Scalar, L>& phi, const Vec<typename Kernel::Scalar, M>& u,
                         const typename Kernel::Scalar* lo, const typename Kernel::Scalar* hi,
                         typename Kernel::Scalar* w, typename Kernel::Scalar* state) noexcept {
  using S = typename Kernel::Scalar;
  using Layout = LocalNetworkLayout<N, M, L>;
  constexpr int ks = Kernel::kStatePerElement;
  auto learn = [&](const typename Kernel::Params& p, int e, S y) {
    S* st = state + e * ks;
    w[e] = project_step(w[e], Kernel::increment(p, y, st), lo[e], hi[e]);
    Kernel::advance(st, y);
  };
  for (int j = 0; j < N; ++j) learn(gains.velocity, Layout::kVelocityOffset + j, e_delta(j));  // (9)/(18)
  for (int c = 0; c < L; ++c)
    for (int j = 0; j < N; ++j) learn(gains.f_weights, Layout::kWfOffset + c * N + j, -(e_delta(j) * phi(c)));  // (11)/(19)
  for (int l = 0; l < N; ++l) {
    const int base = Layout::wl_offset(l);
    for (int c = 0; c < M; ++c) {
      const S eu = e_delta(l) * u(c);
      for (int j = 0; j < L; ++j) learn(gains.g_weights, base + c * L + j, -(eu * phi(j)));  // (13)/(20)
    }
  }
}

}  // namespace ilc
