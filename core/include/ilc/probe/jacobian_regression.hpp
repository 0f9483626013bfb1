// The image Jacobian of one pose from P probe poses, by least squares: the
// averaged features x_p (N) against the drives' measured joint positions q_p
// (M), with an intercept,
//
//   x_p = c + J (q_p - q_mean) + r_p,      J (N x M), p = 0 .. P-1.
//
// The joint side is the encoders' (1e-6 rad), so only the features carry
// noise: ordinary least squares of features on joints is the right estimator
// (no errors-in-variables bias). Q is the P x M matrix of centred joint
// offsets; each feature row l is fitted on its own: J_l = (Q^T Q)^-1 Q^T y_l.
// The residuals give each row's noise level s_l^2 = |r_l|^2 / (P - M - 1)
// (what is left of the image noise after averaging, plus the curvature the
// linear model does not hold), and the standard error of an element is
// s_l sqrt([(Q^T Q)^-1]_cc): the probe's own measure of how well it knows J.
//
// Fixed work for a given P, no heap (Q^T Q is solved with core's fixed-loop
// Cholesky, least_norm_solver.hpp). kRankDeficient when the poses do not
// span the M joints (a design shrunk to nothing, a joint that did not move
// or two that moved together), kNonFiniteInput for NaN/Inf,
// kInvalidParameter for P < M + 2 (no residual degree of freedom).
#pragma once

#include <array>
#include <cmath>
#include <limits>

#include "ilc/core/finite.hpp"
#include "ilc/core/least_norm_solver.hpp"
#include "ilc/core/status.hpp"
#include "ilc/core/types.hpp"

namespace ilc::probe {

template <typename S, int N, int M>
struct JacobianFit {
  Mat<S, N, M> jacobian = Mat<S, N, M>::Zero();
  Mat<S, N, M> standard_error = Mat<S, N, M>::Zero();
  Vec<S, N> intercept = Vec<S, N>::Zero();   // the fitted features at q_mean
  Vec<S, M> q_mean = Vec<S, M>::Zero();
  Vec<S, N> residual_sigma = Vec<S, N>::Zero();  // s_l
  int poses = 0;

  // The fitted features at q (the linear model).
  Vec<S, N> predict(const Vec<S, M>& q) const noexcept { return intercept + jacobian * (q - q_mean); }
};

template <typename S, int N, int M, std::size_t Capacity>
Status fit_jacobian(const std::array<Vec<S, M>, Capacity>& q, const std::array<Vec<S, N>, Capacity>& x, int poses,
                    JacobianFit<S, N, M>& fit) noexcept {
  if (poses < M + 2 || poses > static_cast<int>(Capacity)) return Status::kInvalidParameter;
  for (int p = 0; p < poses; ++p)
    if (!all_finite(q[static_cast<std::size_t>(p)]) || !all_finite(x[static_cast<std::size_t>(p)]))
      return Status::kNonFiniteInput;
  JacobianFit<S, N, M> f;
  f.poses = poses;
  Vec<S, N> x_mean = Vec<S, N>::Zero();
  for (int p = 0; p < poses; ++p) {
    f.q_mean += q[static_cast<std::size_t>(p)];
    x_mean += x[static_cast<std::size_t>(p)];
  }
  f.q_mean /= S(poses);
  x_mean /= S(poses);
  // Q^T Q and Q^T Y, summed in pose order.
  S qtq[M][M] = {};
  Mat<S, M, N> qty = Mat<S, M, N>::Zero();
  for (int p = 0; p < poses; ++p) {
    const Vec<S, M> dq = q[static_cast<std::size_t>(p)] - f.q_mean;
    const Vec<S, N> dx = x[static_cast<std::size_t>(p)] - x_mean;
    for (int a = 0; a < M; ++a) {
      for (int b = 0; b < M; ++b) qtq[a][b] += dq(a) * dq(b);
      for (int l = 0; l < N; ++l) qty(a, l) += dq(a) * dx(l);
    }
  }
  // A joint whose centred offsets are no more than the rounding of its mean
  // (it did not move: every pose reports the same value, which the mean need
  // not reproduce to the bit) spans nothing. The Cholesky below judges each
  // pivot against its own diagonal, so such a column, orthogonal to the
  // others, would pass and give J a column fitted to rounding noise.
  for (int a = 0; a < M; ++a) {
    const S level = S(8) * std::numeric_limits<S>::epsilon() * std::fabs(f.q_mean(a));
    if (!(qtq[a][a] > S(poses) * level * level)) return Status::kRankDeficient;
  }
  // (Q^T Q)^-1 column by column (its diagonal gives the standard errors).
  Mat<S, M, M> inv;
  for (int c = 0; c < M; ++c) {
    S a[M][M];
    S b[M];
    for (int r = 0; r < M; ++r) {
      for (int k = 0; k < M; ++k) a[r][k] = qtq[r][k];
      b[r] = r == c ? S(1) : S(0);
    }
    if (!ilc::detail::cholesky_solve<S, M>(a, b)) return Status::kRankDeficient;
    for (int r = 0; r < M; ++r) inv(r, c) = b[r];
  }
  const Mat<S, M, N> jt = inv * qty;  // J^T
  f.jacobian = jt.transpose();
  f.intercept = x_mean;
  Vec<S, N> ss = Vec<S, N>::Zero();
  for (int p = 0; p < poses; ++p) {
    const Vec<S, N> r = (x[static_cast<std::size_t>(p)] - x_mean) - f.jacobian * (q[static_cast<std::size_t>(p)] - f.q_mean);
    ss += r.cwiseProduct(r);
  }
  f.residual_sigma = (ss / S(poses - M - 1)).cwiseSqrt();
  for (int l = 0; l < N; ++l)
    for (int c = 0; c < M; ++c) f.standard_error(l, c) = f.residual_sigma(l) * std::sqrt(inv(c, c));
  if (!all_finite(f.jacobian) || !all_finite(f.standard_error)) return Status::kOverflow;
  fit = f;
  return Status::kOk;
}

}  // namespace ilc::probe
