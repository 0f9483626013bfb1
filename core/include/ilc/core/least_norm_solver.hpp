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
//
// Arithmetic order (what makes results bit-identical across targets and
// revisions): every Gram and right-hand-side element is a left-to-right sum
// over the n (or m) products starting from 0, every Cholesky element the
// left-to-right subtraction of its products, as written below. G is read row
// by row (a row-major copy when G is column-major), so the Gram matrix is
// formed a row at a time with element-wise loops over its columns, which the
// compiler may vectorise without changing any lane's operations; the
// symmetric half is formed the same way (the products commute exactly), not
// copied.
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

// In-place Cholesky A = R^T R of the D x D row-major matrix a (only its upper
// triangle is read; R is written there) followed by the two triangular solves
// for A x = b. Fixed loops; a pivot that is not clearly positive (<= 4 eps
// times its diagonal) is recorded and replaced by 1 so that the work stays the
// same.
template <typename S, int D>
bool cholesky_factor(S (&a)[D][D]) noexcept {
  bool pd = true;
  for (int j = 0; j < D; ++j) {
    const S diag = a[j][j];
    S d = diag;
    for (int p = 0; p < j; ++p) d -= a[p][j] * a[p][j];
    // A pivot that is only rounding noise relative to its column's own
    // diagonal means the column is (numerically) in the span of the previous
    // ones: treat it as singular rather than divide by noise.
    const bool singular = !(d > S(4) * std::numeric_limits<S>::epsilon() * diag);
    pd = pd & !singular;
    d = singular ? S(1) : d;
    const S r = std::sqrt(d);
    a[j][j] = r;
    for (int c = j + 1; c < D; ++c) {
      S s = a[j][c];
      for (int p = 0; p < j; ++p) s -= a[p][j] * a[p][c];
      a[j][c] = s / r;
    }
  }
  return pd;
}

// The two triangular solves with the factor R of cholesky_factor: A x = b.
template <typename S, int D>
void cholesky_substitute(const S (&a)[D][D], S (&b)[D]) noexcept {
  // R^T y = b
  for (int i = 0; i < D; ++i) {
    S s = b[i];
    for (int p = 0; p < i; ++p) s -= a[p][i] * b[p];
    b[i] = s / a[i][i];
  }
  // R x = y
  for (int i = D - 1; i >= 0; --i) {
    S s = b[i];
    for (int p = i + 1; p < D; ++p) s -= a[i][p] * b[p];
    b[i] = s / a[i][i];
  }
}

template <typename S, int D>
bool cholesky_solve(S (&a)[D][D], S (&b)[D]) noexcept {
  const bool pd = cholesky_factor<S, D>(a);
  cholesky_substitute<S, D>(a, b);
  return pd;
}

// The same for an Eigen matrix and vector (kept for callers of the earlier form).
template <typename S, int D>
bool cholesky_solve(Mat<S, D, D>& A, Vec<S, D>& b) noexcept {
  S a[D][D];
  S x[D];
  for (int r = 0; r < D; ++r) {
    for (int c = 0; c < D; ++c) a[r][c] = A(r, c);
    x[r] = b(r);
  }
  const bool pd = cholesky_solve<S, D>(a, x);
  for (int r = 0; r < D; ++r) {
    for (int c = r; c < D; ++c) A(r, c) = a[r][c];
    b(r) = x[r];
  }
  return pd;
}

// The rows of a row-major R x C matrix, read in place.
template <typename S, int R, int C>
struct RowView {
  explicit RowView(const Eigen::Matrix<S, R, C, Eigen::RowMajor>& G) noexcept : p(G.data()) {}
  const S* row(int r) const noexcept { return p + r * C; }
  const S* p;
};

// G's rows as a row-major R x C array (no copy when G is row-major already).
template <typename S, int R, int C, int Options>
struct RowMajorView {
  explicit RowMajorView(const Eigen::Matrix<S, R, C, Options>& G) noexcept {
    if constexpr ((Options & Eigen::RowMajor) != 0 || R == 1 || C == 1) {
      p = G.data();
    } else {
      for (int r = 0; r < R; ++r)
        for (int c = 0; c < C; ++c) copy[r * C + c] = G(r, c);
      p = copy;
    }
  }
  const S* row(int r) const noexcept { return p + r * C; }
  const S* p = nullptr;
  S copy[R * C];
};

}  // namespace detail

namespace detail {

// The normal-equation matrix of G, formed once per G whatever the right-hand sides:
// N >= M: A = G^T G (M x M, solve A u = G^T v); N < M: A = G G^T (N x N, solve A w = v,
// u = G^T w). tr is its trace, which scales the damping.
template <typename S, int N, int M, int Options>
struct Gram {
  static constexpr int D = N >= M ? M : N;
  template <typename View>  // RowMajorView or RowView: row(p) gives row p of G
  explicit Gram(const View& g) noexcept {
    if constexpr (N >= M) {
      for (int r = 0; r < M; ++r) {
        S acc[M];
        for (int c = 0; c < M; ++c) acc[c] = S(0);
        for (int p = 0; p < N; ++p) {
          const S* gp = g.row(p);
          const S gpr = gp[r];
          for (int c = 0; c < M; ++c) acc[c] += gpr * gp[c];
        }
        for (int c = 0; c < M; ++c) a[r][c] = acc[c];
      }
    } else {
      for (int r = 0; r < N; ++r) {
        const S* gr = g.row(r);
        for (int c = 0; c < N; ++c) {
          const S* gc = g.row(c);
          S s = S(0);
          for (int p = 0; p < M; ++p) s += gr[p] * gc[p];
          a[r][c] = s;
        }
      }
    }
    for (int r = 0; r < D; ++r) tr += a[r][r];
  }
  S a[D][D];
  S tr = S(0);
};

// The damped Gram matrix of G factored in place, lambda = damping * tr / D;
// false when it is not (numerically) positive definite.
template <typename S, int N, int M, int Options>
bool factor_gram(Gram<S, N, M, Options>& gram, S damping) noexcept {
  constexpr int D = Gram<S, N, M, Options>::D;
  const S lambda = damping * gram.tr / S(D);
  for (int r = 0; r < D; ++r) gram.a[r][r] += lambda;
  return cholesky_factor<S, D>(gram.a);
}

// Solves with one right-hand side v (already checked finite) on the factored
// Gram matrix of G (factor_gram; pd its verdict).
template <typename S, int N, int M, int Options, typename View>
Status solve_on_factor(const View& g, const Gram<S, N, M, Options>& gram, bool pd,
                       const Vec<S, N>& v, Vec<S, M>& u) noexcept {
  if constexpr (N >= M) {
    S b[M];
    for (int c = 0; c < M; ++c) b[c] = S(0);
    for (int p = 0; p < N; ++p) {
      const S* gp = g.row(p);
      for (int c = 0; c < M; ++c) b[c] += gp[c] * v(p);
    }
    cholesky_substitute<S, M>(gram.a, b);
    if (!pd || !all_finite_fixed_work(b, M)) return Status::kRankDeficient;
    for (int c = 0; c < M; ++c) u(c) = b[c];
  } else {
    S w[N];
    for (int r = 0; r < N; ++r) w[r] = v(r);
    cholesky_substitute<S, N>(gram.a, w);
    if (!pd || !all_finite_fixed_work(w, N)) return Status::kRankDeficient;
    for (int c = 0; c < M; ++c) {
      S s = S(0);
      for (int p = 0; p < N; ++p) s += g.row(p)[c] * w[p];
      u(c) = s;
    }
  }
  return Status::kOk;
}

// Solves with one right-hand side v (already checked finite) on the Gram matrix of G, damped
// by lambda = damping * tr / D. The matrix is factored in place: `gram` is used up.
template <typename S, int N, int M, int Options>
Status solve_on_gram(const RowMajorView<S, N, M, Options>& g, Gram<S, N, M, Options>& gram, const Vec<S, N>& v,
                     S damping, Vec<S, M>& u) noexcept {
  const bool pd = factor_gram(gram, damping);
  return solve_on_factor(g, gram, pd, v, u);
}

}  // namespace detail

template <typename S, int N, int M, int Options>
Status least_norm_solve(const Eigen::Matrix<S, N, M, Options>& G, const Vec<S, N>& v, S damping,
                        Vec<S, M>& u) noexcept {
  u.setZero();
  if (!all_finite_fixed_work(G.data(), N * M) || !all_finite_fixed_work(v.data(), N)) return Status::kNonFiniteInput;
  const detail::RowMajorView<S, N, M, Options> g(G);
  detail::Gram<S, N, M, Options> gram(g);
  return detail::solve_on_gram(g, gram, v, damping, u);
}

// Least-norm solves of several right-hand sides with one G and one damping
// (the split solve's feed-forward and correction terms, the joint-space
// error): G is checked, its Gram matrix formed and factored once, each
// right-hand side is then checked and solved. Every result and status is that
// of least_norm_solve(G, v, damping, u) with the same v: the same operations
// in the same order. Fixed work per solve.
template <typename S, int N, int M>
class LeastNormFactor {
 public:
  using Matrix = Eigen::Matrix<S, N, M, Eigen::RowMajor>;
  // G must outlive the factor (its rows are read in place, not copied).
  LeastNormFactor(const Matrix& G, S damping) noexcept
      : g_(G), gram_(g_), finite_(all_finite_fixed_work(G.data(), N * M)) {
    pd_ = detail::factor_gram(gram_, damping);
  }
  Status solve(const Vec<S, N>& v, Vec<S, M>& u) const noexcept {
    u.setZero();
    if (!finite_ || !all_finite_fixed_work(v.data(), N)) return Status::kNonFiniteInput;
    return detail::solve_on_factor(g_, gram_, pd_, v, u);
  }

 private:
  detail::RowView<S, N, M> g_;
  detail::Gram<S, N, M, Eigen::RowMajor> gram_;
  bool finite_;
  bool pd_ = false;
};

}  // namespace ilc
