// The fast per-sample arithmetic (row_kernels.hpp, least_norm_solver.hpp,
// projection.hpp's project_branchless, ilc_params.hpp's norm) gives the same
// bits as the reference forms it replaced: the element-by-element laws
// (apply_learning_laws), the Eigen expressions the controller evaluated, and
// the solver as it was written before (reference_least_norm_solve below, the
// earlier code verbatim). Random rows with values over many magnitudes, plus
// signed zeros, subnormals and (where a result may be non-finite) Inf and NaN.
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "ilc/core/ilc.hpp"

namespace {

template <typename S>
bool same_bits(S a, S b) {
  return std::memcmp(&a, &b, sizeof(S)) == 0;
}

template <typename S>
struct Values {
  std::mt19937_64 rng{12345};
  S any() {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    switch (rng() % 16) {
      case 0: return S(0);
      case 1: return -S(0);
      case 2: return std::numeric_limits<S>::denorm_min() * S(static_cast<int>(rng() % 7) - 3);
      default: return S(u(rng) * std::pow(10.0, 6.0 * u(rng)));
    }
  }
  S special() {  // also Inf and NaN
    switch (rng() % 20) {
      case 0: return std::numeric_limits<S>::infinity();
      case 1: return -std::numeric_limits<S>::infinity();
      case 2: return std::numeric_limits<S>::quiet_NaN();
      case 3: return std::numeric_limits<S>::max();
      default: return any();
    }
  }
};

// --- the solver as it was written before this revision (reference) ---------------

template <typename S, int D>
bool reference_cholesky_solve(ilc::Mat<S, D, D>& A, ilc::Vec<S, D>& b) {
  bool pd = true;
  for (int j = 0; j < D; ++j) {
    const S diag = A(j, j);
    S d = diag;
    for (int p = 0; p < j; ++p) d -= A(p, j) * A(p, j);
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
  for (int i = 0; i < D; ++i) {
    S s = b(i);
    for (int p = 0; p < i; ++p) s -= A(p, i) * b(p);
    b(i) = s / A(i, i);
  }
  for (int i = D - 1; i >= 0; --i) {
    S s = b(i);
    for (int p = i + 1; p < D; ++p) s -= A(i, p) * b(p);
    b(i) = s / A(i, i);
  }
  return pd;
}

template <typename S, int N, int M>
ilc::Status reference_least_norm_solve(const ilc::Mat<S, N, M>& G, const ilc::Vec<S, N>& v, S damping,
                                       ilc::Vec<S, M>& u) {
  u.setZero();
  if (!ilc::all_finite(G) || !ilc::all_finite(v)) return ilc::Status::kNonFiniteInput;
  if constexpr (N >= M) {
    ilc::Mat<S, M, M> A;
    ilc::Vec<S, M> b;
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
    const bool pd = reference_cholesky_solve<S, M>(A, b);
    if (!pd || !ilc::all_finite(b)) return ilc::Status::kRankDeficient;
    u = b;
  } else {
    ilc::Mat<S, N, N> A;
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
    ilc::Vec<S, N> w = v;
    const bool pd = reference_cholesky_solve<S, N>(A, w);
    if (!pd || !ilc::all_finite(w)) return ilc::Status::kRankDeficient;
    for (int c = 0; c < M; ++c) {
      S s = S(0);
      for (int p = 0; p < N; ++p) s += G(p, c) * w(p);
      u(c) = s;
    }
  }
  return ilc::Status::kOk;
}

// --- learn_row against copy + apply_learning_laws ----------------------------------

template <typename Kernel, int N, int M, int L, typename Pattern>
void check_learn_row(int rounds) {
  using S = typename Kernel::Scalar;
  using Layout = ilc::LocalNetworkLayout<N, M, L>;
  constexpr int W = Layout::kWeights;
  constexpr int R = W * (1 + Kernel::kStatePerElement);
  Values<S> val;
  for (int round = 0; round < rounds; ++round) {
    const bool specials = round % 4 == 3;
    std::vector<S> src(R), dst(R, S(7)), ref(R);
    for (int i = 0; i < R; ++i) src[static_cast<std::size_t>(i)] = val.any();
    ilc::Vec<S, N> e;
    ilc::Vec<S, L> phi;
    ilc::Vec<S, M> u;
    for (int j = 0; j < N; ++j) e(j) = specials ? val.special() : val.any();
    for (int j = 0; j < L; ++j) phi(j) = val.any();
    for (int j = 0; j < M; ++j) u(j) = val.any();
    ilc::LearningGains<Kernel> g;
    g.velocity.gain = S(10);
    g.f_weights.gain = round % 2 == 0 ? S(0) : S(3);
    g.g_weights.gain = S(2);
    if constexpr (requires { g.velocity.zero; }) {
      g.velocity.zero = S(0.25);
      g.g_weights.zero = S(-0.5);
    }
    // bounds: a random valid box on the pattern's elements, (-Inf, +Inf) elsewhere
    std::vector<S> lo_all(W, -std::numeric_limits<S>::infinity()), hi_all(W, std::numeric_limits<S>::infinity());
    std::vector<S> lo(Pattern::kCount), hi(Pattern::kCount);
    for (int b = 0; b < Pattern::kCount; ++b) {
      S a = val.any(), c = val.any();
      if (c < a) std::swap(a, c);
      if (val.rng() % 5 == 0) a = -std::numeric_limits<S>::infinity();
      if (val.rng() % 5 == 0) c = std::numeric_limits<S>::infinity();
      lo[static_cast<std::size_t>(b)] = a;
      hi[static_cast<std::size_t>(b)] = c;
      lo_all[static_cast<std::size_t>(Pattern::element(b))] = a;
      hi_all[static_cast<std::size_t>(Pattern::element(b))] = c;
    }
    ref = src;
    ilc::apply_learning_laws<Kernel, N, M, L>(g, e, phi, u, lo_all.data(), hi_all.data(), ref.data(), ref.data() + W);
    const bool finite = ilc::learn_row<Kernel, N, M, L, Pattern>(g, e, phi, u, lo.data(), hi.data(), src.data(), dst.data());
    for (int i = 0; i < R; ++i) {
      const S a = dst[static_cast<std::size_t>(i)], b = ref[static_cast<std::size_t>(i)];
      if (std::isnan(a) && std::isnan(b)) continue;  // a NaN row is never committed; its sign bit is not specified
      ASSERT_TRUE(same_bits(a, b)) << "round " << round << " element " << i << ": " << a << " vs " << b;
    }
    // "finite" promises a finite row; a row with Inf/NaN must report false.
    // (false with a finite row is allowed: a finite bound may have caught an infinity)
    if (finite) {
      EXPECT_TRUE(ilc::all_finite_fixed_work(dst.data(), R)) << "round " << round;
    }
    if (!ilc::all_finite_fixed_work(dst.data(), R)) {
      EXPECT_FALSE(finite) << "round " << round;
    }
  }
}

}  // namespace

TEST(RowKernels, LearnRowEqualsTheElementwiseLaws) {
  check_learn_row<ilc::ConstantKernel<float>, 8, 6, 9, ilc::JacobianTermBounded<8, 6, 9>>(400);
  check_learn_row<ilc::ConstantKernel<double>, 8, 6, 9, ilc::JacobianTermBounded<8, 6, 9>>(400);
  // The two-camera configurations: vs::two_camera::IlcNnTaylor, 96 bounded weights of 1920, and
  // vs::two_camera::IlcNn (constant basis), 96 of 128.
  check_learn_row<ilc::ConstantKernel<float>, 16, 6, 17, ilc::JacobianTermBounded<16, 6, 17>>(100);
  check_learn_row<ilc::ConstantKernel<double>, 16, 6, 17, ilc::JacobianTermBounded<16, 6, 17>>(100);
  check_learn_row<ilc::ConstantKernel<float>, 16, 6, 1, ilc::JacobianTermBounded<16, 6, 1>>(200);
  check_learn_row<ilc::ConstantKernel<double>, 16, 6, 1, ilc::JacobianTermBounded<16, 6, 1>>(200);
  check_learn_row<ilc::ConstantKernel<double>, 8, 6, 9, ilc::AllElementsBounded<8, 6, 9>>(200);
  check_learn_row<ilc::FirstOrderKernel<double>, 2, 2, 3, ilc::AllElementsBounded<2, 2, 3>>(400);
  check_learn_row<ilc::FirstOrderKernel<float>, 3, 5, 4, ilc::JacobianTermBounded<3, 5, 4>>(400);
}

namespace {

template <typename S, int N, int M, int L>
void check_row_reads(int rounds) {
  using Layout = ilc::LocalNetworkLayout<N, M, L>;
  Values<S> val;
  for (int round = 0; round < rounds; ++round) {
    std::vector<S> row(Layout::kWeights);
    for (auto& x : row) x = round % 3 == 2 ? val.special() : val.any();
    ilc::Vec<S, L> phi;
    ilc::Vec<S, N> v;
    ilc::Vec<S, M> u;
    for (int j = 0; j < L; ++j) phi(j) = val.any();
    for (int j = 0; j < N; ++j) v(j) = val.any();
    for (int j = 0; j < M; ++j) u(j) = val.any();
    if (round % 7 == 0) {  // signed zeros everywhere: the order of the first addition shows
      for (auto& x : row) x = (val.rng() % 2) ? S(0) : -S(0);
      v.setConstant(-S(0));
    }
    // G_hat = phi^T W_l, row by row, as the controller computed it before
    ilc::Mat<S, N, M> G_ref;
    for (int l = 0; l < N; ++l) {
      const Eigen::Map<const ilc::Mat<S, L, M>> wl(row.data() + Layout::wl_offset(l));
      G_ref.row(l).noalias() = phi.transpose() * wl;
    }
    ilc::Mat<S, N, M> G_col;
    Eigen::Matrix<S, N, M, Eigen::RowMajor> G_row;
    ilc::input_matrix<S, N, M, L>(phi, row.data(), G_col);
    ilc::input_matrix<S, N, M, L>(phi, row.data(), G_row);
    for (int l = 0; l < N; ++l)
      for (int c = 0; c < M; ++c) {
        if (std::isnan(G_ref(l, c))) {
          EXPECT_TRUE(std::isnan(G_col(l, c)) && std::isnan(G_row(l, c)));
          continue;
        }
        ASSERT_TRUE(same_bits(G_col(l, c), G_ref(l, c))) << round << " G(" << l << "," << c << ")";
        ASSERT_TRUE(same_bits(G_row(l, c), G_ref(l, c))) << round << " G(" << l << "," << c << ")";
      }
    // v -= W_f phi
    ilc::Vec<S, N> v_ref = v;
    const Eigen::Map<const ilc::Mat<S, N, L>> wf(row.data() + Layout::kWfOffset);
    v_ref -= wf * phi;
    ilc::Vec<S, N> v_new = v;
    ilc::subtract_feedforward<S, N, M, L>(phi, row.data(), v_new);
    for (int j = 0; j < N; ++j) {
      if (std::isnan(v_ref(j))) {
        EXPECT_TRUE(std::isnan(v_new(j)));
        continue;
      }
      ASSERT_TRUE(same_bits(v_new(j), v_ref(j)))
          << "N=" << N << " L=" << L << " round " << round << " v(" << j << "): " << v_new(j) << " vs " << v_ref(j)
          << " (v was " << v(j) << ")";
    }
    // w = G u
    ilc::Vec<S, N> w_ref;
    w_ref.noalias() = G_ref * u;
    ilc::Vec<S, N> w_new;
    ilc::times_command(G_row, u, w_new);
    for (int j = 0; j < N; ++j) {
      if (std::isnan(w_ref(j))) {
        EXPECT_TRUE(std::isnan(w_new(j)));
        continue;
      }
      ASSERT_TRUE(same_bits(w_new(j), w_ref(j))) << round << " w(" << j << ")";
    }
  }
}

template <typename S, int N, int M>
void check_solver(int rounds) {
  Values<S> val;
  std::uniform_real_distribution<double> u01(-1.0, 1.0);
  for (int round = 0; round < rounds; ++round) {
    ilc::Mat<S, N, M> G;
    ilc::Vec<S, N> v;
    const double scale = std::pow(10.0, 3.0 * u01(val.rng));
    for (int i = 0; i < N * M; ++i) G.data()[i] = S(scale * u01(val.rng));
    for (int i = 0; i < N; ++i) v(i) = S(u01(val.rng));
    switch (round % 6) {
      case 0: G.col(1) = G.col(0); break;                   // rank deficient
      case 1: G(round % N, round % M) = val.special(); break;  // maybe non-finite
      case 2: G *= S(1e-20); break;                           // tiny
      default: break;
    }
    const S damping = round % 3 == 0 ? S(0) : (round % 3 == 1 ? ilc::default_solver_damping<S>() : S(1e-3));
    ilc::Vec<S, M> u_ref, u_col, u_row;
    const ilc::Status s_ref = reference_least_norm_solve<S, N, M>(G, v, damping, u_ref);
    const Eigen::Matrix<S, N, M, Eigen::RowMajor> G_row = G;
    const ilc::Status s_col = ilc::least_norm_solve<S, N, M>(G, v, damping, u_col);
    const ilc::Status s_row = ilc::least_norm_solve(G_row, v, damping, u_row);
    ASSERT_EQ(s_col, s_ref) << round;
    ASSERT_EQ(s_row, s_ref) << round;
    for (int c = 0; c < M; ++c) {
      ASSERT_TRUE(same_bits(u_col(c), u_ref(c))) << round << " u(" << c << ") " << u_col(c) << " vs " << u_ref(c);
      ASSERT_TRUE(same_bits(u_row(c), u_ref(c))) << round;
    }
  }
}

}  // namespace

TEST(RowKernels, RowReadsEqualTheEigenExpressions) {
  check_row_reads<float, 8, 6, 9>(3000);
  check_row_reads<double, 8, 6, 9>(3000);
  check_row_reads<double, 2, 2, 3>(2000);
  check_row_reads<float, 3, 5, 4>(2000);
  check_row_reads<double, 8, 2, 8>(1000);   // the GEMV form at depth 8
  check_row_reads<double, 7, 3, 8>(1000);   // a coefficient product at depth 8
  check_row_reads<float, 9, 7, 16>(1000);   // depth 16, m = 7
  check_row_reads<float, 16, 6, 17>(1000);  // depth 17: vs::two_camera::IlcNnTaylor (n = 16, L = 17)
  check_row_reads<double, 16, 6, 17>(1000);
  check_row_reads<float, 16, 6, 1>(1000);   // depth 1: vs::two_camera::IlcNn (constant basis)
  check_row_reads<double, 16, 6, 1>(1000);
  check_row_reads<double, 8, 6, 1>(1000);   // depth 1: vs::IlcNnConstantBasis
  check_row_reads<double, 5, 3, 17>(1000);  // depth 17 with n < 8: v -= W_f phi as pairwise halves
  check_row_reads<double, 3, 17, 4>(1000);  // w = G u at depth m = 17 (G by Eigen itself, m >= 8)
  check_row_reads<double, 4, 9, 5>(1000);   // m >= 8: G by Eigen itself
  check_row_reads<double, 9, 9, 20>(300);   // everything by Eigen itself (depth 20 > 17)
}

TEST(RowKernels, SolverEqualsTheEarlierSolver) {
  check_solver<float, 8, 6>(6000);
  check_solver<double, 8, 6>(6000);
  check_solver<double, 2, 2>(3000);
  check_solver<double, 3, 5>(3000);  // wide
  check_solver<float, 2, 3>(3000);
}

TEST(RowKernels, BranchlessProjectionEqualsTheProjection) {
  Values<double> val;
  const double inf = std::numeric_limits<double>::infinity();
  const double specials[] = {0.0, -0.0, 1.0, -1.0, inf, -inf, std::numeric_limits<double>::quiet_NaN(), 1e-310, -1e300};
  std::vector<double> w_values(std::begin(specials), std::end(specials));
  for (int i = 0; i < 200; ++i) w_values.push_back(val.any());
  for (double lo : {-inf, -1.0, -0.0, 0.0, 0.5}) {
    for (double hi : {inf, 1.0, 0.0, -0.0, 0.5}) {
      if (!ilc::valid_bounds(lo, hi)) continue;
      for (double w : w_values) {
        const double a = ilc::project(w, lo, hi), b = ilc::project_branchless(w, lo, hi);
        if (std::isnan(a)) {
          EXPECT_TRUE(std::isnan(b));
          continue;
        }
        EXPECT_TRUE(same_bits(a, b)) << "w=" << w << " lo=" << lo << " hi=" << hi;
      }
    }
  }
}

namespace {
template <int N>
void check_norm() {
  Values<double> val;
  for (int round = 0; round < 2000; ++round) {
    ilc::Vec<double, N> v;
    for (int j = 0; j < N; ++j) v(j) = val.any();
    const double a = v.norm();
    const double b = ilc::detail::eigen_order_norm<double, N>(v);
    ASSERT_TRUE(same_bits(a, b)) << "N=" << N << " round " << round;
    ilc::Vec<float, N> f = v.template cast<float>();
    ASSERT_TRUE(same_bits(f.norm(), ilc::detail::eigen_order_norm<float, N>(f))) << "N=" << N;
  }
}
}  // namespace

// The parameter validation's ||eps_f|| is Eigen's norm(), bit for bit, on
// both sides of Eigen's unrolling limit.
TEST(RowKernels, ValidationNormIsEigensNorm) {
  check_norm<1>();
  check_norm<2>();
  check_norm<3>();
  check_norm<8>();
  check_norm<37>();
  check_norm<38>();
  check_norm<50>();
}
