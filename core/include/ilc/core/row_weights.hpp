// A value type holding one row's parameters (or one row's lower/upper bounds):
// what a user passes to set a row and gets back when reading it. The table
// itself stores rows flat (local_network_table.hpp); this is the readable form.
#pragma once

#include <array>

#include "ilc/core/local_network_layout.hpp"
#include "ilc/core/types.hpp"

namespace ilc {

template <typename S, int N, int M, int L>
struct RowWeights {
  using Layout = LocalNetworkLayout<N, M, L>;
  Vec<S, N> xdot_d_hat = Vec<S, N>::Zero();
  Mat<S, N, L> W_f = Mat<S, N, L>::Zero();
  std::array<Mat<S, L, M>, N> W_l{};  // W_l[l]: row l of G_hat is phi^T W_l[l]

  RowWeights() {
    for (auto& w : W_l) w.setZero();
  }

  static RowWeights constant(S v) {
    RowWeights r;
    r.xdot_d_hat.setConstant(v);
    r.W_f.setConstant(v);
    for (auto& w : r.W_l) w.setConstant(v);
    return r;
  }

  // Flat copy in the table's layout (see LocalNetworkLayout).
  void to_flat(S* out) const noexcept {
    for (int j = 0; j < N; ++j) out[Layout::kVelocityOffset + j] = xdot_d_hat(j);
    for (int c = 0; c < L; ++c)
      for (int j = 0; j < N; ++j) out[Layout::kWfOffset + c * N + j] = W_f(j, c);
    for (int l = 0; l < N; ++l)
      for (int c = 0; c < M; ++c)
        for (int j = 0; j < L; ++j) out[Layout::wl_offset(l) + c * L + j] = W_l[static_cast<std::size_t>(l)](j, c);
  }
  void from_flat(const S* in) noexcept {
    for (int j = 0; j < N; ++j) xdot_d_hat(j) = in[Layout::kVelocityOffset + j];
    for (int c = 0; c < L; ++c)
      for (int j = 0; j < N; ++j) W_f(j, c) = in[Layout::kWfOffset + c * N + j];
    for (int l = 0; l < N; ++l)
      for (int c = 0; c < M; ++c)
        for (int j = 0; j < L; ++j) W_l[static_cast<std::size_t>(l)](j, c) = in[Layout::wl_offset(l) + c * L + j];
  }
};

}  // namespace ilc
