// Least-norm solution u = G^+ v of the control law (6)/(24), with fixed work.
//
// Method: damped normal equations solved by a hand-written Cholesky
// factorisation with fixed loop counts:
//   n >= m (tall, the visual-servoing case 8 x 6):  (G^T G + lambda I) u = G^T v
//   n <  m (wide):                                  u = G^T (G G^T + lambda I)^-1 v
//   lambda = damping * trace(Gram) / dim  (scale-free; damping >= 0)
// Why not Eigen's decompositions: CompleteOrthogonalDecomposition::solve
// allocates a temporary when rank < cols, and JacobiSVD iterates until it
// converges (data-dependent time). Cholesky of a fixed-size SPD matrix does
// neither: the same number of operations every call, no allocation.
//
// Behaviour:
// - G of full rank min(n, m): with damping = 0 the result is exactly the
//   Moore-Penrose solution (least squares for tall G; least norm for wide G;
//   both coincide with G^+ v). A small damping (the default is 16 machine
//   epsilons) perturbs it by O(damping * cond(G)^2) relative.
// - G rank deficient (or nearly): with damping > 0 the result is the Tikhonov
//   solution argmin ||G u - v||^2 + lambda ||u||^2, which is the minimum-norm
//   solution of the damped problem, tends to G^+ v as lambda -> 0, and is
//   bounded: ||u|| <= ||v|| / (2 sqrt(lambda)). With damping = 0, or G = 0, a
//   pivot below 4 eps of its diagonal is detected: kRankDeficient is returned
//   and u is zero (the caller stops the robot rather than send a command
//   dominated by rounding noise). The same happens when damping is so small
//   that lambda drowns in rounding (e.g. the default damping on an exactly
//   rank-deficient G); a damping of 1e-8 or more gives the Tikhonov solution.
//   The bounded identification (23) keeps G_hat away from that case in use.
// - Non-finite G or v: kNonFiniteInput, u zero.
#pragma once

#include <cmath>
#include <limits>

#include "ilc/core/finite.hpp"
#include "ilc/core/status.hpp"
#include "ilc/core/types.hpp"

namespace ilc {

template <typename S>
constexpr S default_solver_damping() noexcept {
  return S(16) * std::numeric_limits<S>::epsilon();
}

namespace detail {

// In-place Cholesky A = R^T R (upper R stored in A's upper triangle) followed
// by the two triangular solves for A x = b. Fixed loops; a pivot that is not
// clearly positive (<= 4 eps times its diagonal) is recorded and replaced by 1
// so that the work stays the same.
template <typename S, int D>
bool cholesky_solve(Mat<S, D, D>& A, Vec<S, D>& b) noexcept {
  bool pd = true;
  for (int j = 0; j < D; ++j) {
    const S diag = A(j, j);
    S d = diag;
    for (int p = 0; p < j; ++p) d -= A(p, j) * A(p, j);
    // A pivot that is only rounding noise relative to its column's own
    // diagonal means the column is (numerically) in the span of the previous
    // ones: treat it as singular rather than divide by noise.
    if (!(d > S(4) * std::numeric_limits<S>::epsilon() * diag)) {
      pd = false;
      d = S(1);
    }
    const S r = std::sqrt(d);
    A(j, j) = r;
    for (int c = j + 1; c < D; ++c) {
      S s = A(j, c);
      for (int p = 0; p < j; ++p) s -= A(p, j) * A(p, c);
      A(j, c) = s / r;
    }
  }
  // R^T y = b
  for (int i = 0; i < D; ++i) {
    S s = b(i);
    for (int p = 0; p < i; ++p) s -= A(p, i) * b(p);
    b(i) = s / A(i, i);
  }
  // R x = y
  for (int i = D - 1; i >= 0; --i) {
    S s = b(i);
    for (int p = i + 1; p < D; ++p) s -= A(i, p) * b(p);
    b(i) = s / A(i, i);
  }
  return pd;
}

}  // namespace detail

template <typename S, int N, int M>
Status least_norm_solve(const Mat<S, N, M>& G, const Vec<S, N>& v, S damping, Vec<S, M>& u) noexcept {
  u.setZero();
  if (!all_finite(G) || !all_finite(v)) return Status::kNonFiniteInput;
  if constexpr (N >= M) {
    Mat<S, M, M> A;
    Vec<S, M> b;
    for (int r = 0; r < M; ++r) {
      for (int c = r; c < M; ++c) {
        S s = S(0);
        for (int p = 0; p < N; ++p) s += G(p, r) * G(p, c);
        A(r, c) = s;
        A(c, r) = s;
      }
      S s = S(0);
      for (int p = 0; p < N; ++p) s += G(p, r) * v(p);
      b(r) = s;
    }
    S tr = S(0);
    for (int r = 0; r < M; ++r) tr += A(r, r);
    const S lambda = damping * tr / S(M);
    for (int r = 0; r < M; ++r) A(r, r) += lambda;
    const bool pd = detail::cholesky_solve<S, M>(A, b);
    if (!pd || !all_finite(b)) return Status::kRankDeficient;
    u = b;
  } else {
    Mat<S, N, N> A;
    for (int r = 0; r < N; ++r)
      for (int c = r; c < N; ++c) {
        S s = S(0);
        for (int p = 0; p < M; ++p) s += G(r, p) * G(c, p);
        A(r, c) = s;
        A(c, r) = s;
      }
    S tr = S(0);
    for (int r = 0; r < N; ++r) tr += A(r, r);
    const S lambda = damping * tr / S(N);
    for (int r = 0; r < N; ++r) A(r, r) += lambda;
    Vec<S, N> w = v;
    const bool pd = detail::cholesky_solve<S, N>(A, w);
    if (!pd || !all_finite(w)) return Status::kRankDeficient;
    for (int c = 0; c < M; ++c) {
      S s = S(0);
      for (int p = 0; p < N; ++p) s += G(p, c) * w(p);
      u(c) = s;
    }
  }
  return Status::kOk;
}

}  // namespace ilc
