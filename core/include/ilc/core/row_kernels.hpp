// The per-sample arithmetic on one table row, written for speed and with the
// exact operations and summation order of the reference forms (the
// element-by-element laws of learning_laws.hpp, and the Eigen expressions the
// controller evaluated before), so that results are bit-identical on every
// target (tests/core/test_row_kernels.cpp compares them on random rows).
//
// Why they are faster:
//   - learn_row() reads the old row and writes the new one into a second row
//     (the table's spare, local_network_table.hpp): no copy in, no copy out;
//     its loops are element-wise over contiguous memory (the compiler may
//     vectorise them: each lane does the same IEEE operations as the scalar
//     code, nothing is re-associated, and -ffp-contract=off forbids fusing);
//     only the bound pattern's elements are projected, every other element is
//     unbounded and its projection the identity (bound_pattern.hpp); and it
//     checks the values it writes for Inf/NaN as it goes.
//   - input_matrix(), subtract_feedforward() and times_command() are plain
//     loops in the summation order Eigen 3.4 uses under EIGEN_DONT_VECTORIZE
//     for phi^T W_l and G u (pairwise halves, its unrolled reduction) and for
//     v -= W_f phi (left to right, then one subtraction; this one can be
//     vectorised across the n rows).
#pragma once

#include <array>
#include <bit>
#include <cstring>

#include "ilc/core/constant_kernel.hpp"
#include "ilc/core/finite.hpp"
#include "ilc/core/learning_laws.hpp"
#include "ilc/core/local_network_layout.hpp"
#include "ilc/core/projection.hpp"
#include "ilc/core/simd.hpp"
#include "ilc/core/types.hpp"

namespace ilc {

namespace detail {

template <typename Pattern>
struct PatternElements {
  static constexpr std::array<int, static_cast<std::size_t>(Pattern::kCount)> make() noexcept {
    std::array<int, static_cast<std::size_t>(Pattern::kCount)> a{};
    for (int i = 0; i < Pattern::kCount; ++i) a[static_cast<std::size_t>(i)] = Pattern::element(i);
    return a;
  }
  static constexpr std::array<int, static_cast<std::size_t>(Pattern::kCount)> kIndex = make();
};

// One element of a law: dst[i] = src[i] + increment, the kernel state carried
// over and advanced; returns the finiteness markers of what it wrote.
template <typename Kernel>
inline FinitenessMarker<typename Kernel::Scalar> learn_element(const typename Kernel::Params& g, int i,
                                                               typename Kernel::Scalar y,
                                                               const typename Kernel::Scalar* __restrict src,
                                                               typename Kernel::Scalar* __restrict dst,
                                                               int weights) noexcept {
  using S = typename Kernel::Scalar;
  constexpr int ks = Kernel::kStatePerElement;
  const S v = src[i] + Kernel::increment(g, y, src + weights + i * ks);
  dst[i] = v;
  FinitenessMarker<S> m = finiteness_marker(v);
  if constexpr (ks > 0) {
    S* st = dst + weights + i * ks;
    for (int s = 0; s < ks; ++s) st[s] = src[weights + i * ks + s];
    Kernel::advance(st, y);
    for (int s = 0; s < ks; ++s) m |= finiteness_marker(st[s]);
  }
  return m;
}

#if ILC_CORE_SIMD
// learn_row for the constant kernel with explicit 16-byte vectors: the same
// operations per element as the generic loops, with one identity used: the
// laws (11) and (13) add gain * (-z), which is src - gain * z bit for bit
// (negation is exact and sign-symmetric, and IEEE subtraction is the addition
// of the negation). Blocks are walked in whole vectors; the few elements left
// at a block's end go through the scalar form. The written values are checked
// as v - v, which is zero for every finite v (+0 in the default rounding mode,
// -0 when rounding downward) and NaN for Inf and NaN, ORed into an integer:
// nonzero whenever a value was not finite. (Under downward rounding a finite
// row can read as nonzero too; the caller then checks the projected row itself,
// so the verdict stays right.)
// Returns true when every value written was finite.
template <typename S, int N, int M, int L>
bool learn_constant_kernel_simd(const LearningGains<ConstantKernel<S>>& gains, const S* e, const S* p,
                                const Vec<S, M>& u, const S* __restrict src, S* __restrict dst) noexcept {
  using Layout = LocalNetworkLayout<N, M, L>;
  using Vs = simd::V<S>;
  using Vu = simd::VU<S>;
  using U = typename simd::Traits<S>::U;
  constexpr int W = simd::Traits<S>::kLanes;
  const auto bits = [](Vs v) noexcept {
    Vu b;
    std::memcpy(&b, &v, sizeof b);
    return b;
  };
  Vu vmarks = bits(simd::broadcast(S(0)));
  U marks = 0;
  // (9)/(18): src + F e_j
  {
    const S g = gains.velocity.gain;
    const Vs gv = simd::broadcast(g);
    int j = 0;
    for (; j + W <= N; j += W) {
      const int i = Layout::kVelocityOffset + j;
      const Vs v = simd::load(src + i) + gv * simd::load(e + j);
      simd::store(dst + i, v);
      vmarks |= bits(v - v);
    }
    for (; j < N; ++j) {
      const int i = Layout::kVelocityOffset + j;
      const S v = src[i] + g * e[j];
      dst[i] = v;
      marks |= std::bit_cast<U>(S(v - v));
    }
  }
  // (11)/(19): src - F_f (e_j phi_c)
  {
    const S g = gains.f_weights.gain;
    const Vs gv = simd::broadcast(g);
    for (int c = 0; c < L; ++c) {
      const int base = Layout::kWfOffset + c * N;
      const Vs pc = simd::broadcast(p[c]);
      int j = 0;
      for (; j + W <= N; j += W) {
        const Vs v = simd::load(src + base + j) - gv * (simd::load(e + j) * pc);
        simd::store(dst + base + j, v);
        vmarks |= bits(v - v);
      }
      for (; j < N; ++j) {
        const S v = src[base + j] - g * (e[j] * p[c]);
        dst[base + j] = v;
        marks |= std::bit_cast<U>(S(v - v));
      }
    }
  }
  // (13)/(20): src - F_l ((e_l u_c) phi_j), each W_l one block of L m elements
  {
    constexpr int B = Layout::kWlBlock;
    alignas(16) S u_rep[B];
    alignas(16) S phi_rep[B];
    for (int c = 0; c < M; ++c)
      for (int j = 0; j < L; ++j) {
        u_rep[c * L + j] = u(c);
        phi_rep[c * L + j] = p[j];
      }
    const S g = gains.g_weights.gain;
    const Vs gv = simd::broadcast(g);
    for (int l = 0; l < N; ++l) {
      const int base = Layout::wl_offset(l);
      const S el = e[l];
      const Vs elv = simd::broadcast(el);
      int b = 0;
#pragma GCC unroll 32
      for (; b + W <= B; b += W) {
        const Vs z = (elv * simd::load(u_rep + b)) * simd::load(phi_rep + b);
        const Vs v = simd::load(src + base + b) - gv * z;
        simd::store(dst + base + b, v);
        vmarks |= bits(v - v);
      }
      for (; b < B; ++b) {
        const S v = src[base + b] - g * ((el * u_rep[b]) * phi_rep[b]);
        dst[base + b] = v;
        marks |= std::bit_cast<U>(S(v - v));
      }
    }
  }
  return (marks | simd::or_lanes<S>(vmarks)) == 0;
}
#endif  // ILC_CORE_SIMD

}  // namespace detail

// The laws (9)/(11)/(13) for any kernel, element by element (the compiler
// vectorises the loops where it can). Returns true when everything it wrote
// was finite.
template <typename Kernel, int N, int M, int L>
bool learn_generic(const LearningGains<Kernel>& gains,
                                                        const typename Kernel::Scalar* e,
                                                        const typename Kernel::Scalar* p,
                                                        const Vec<typename Kernel::Scalar, M>& u,
                                                        const typename Kernel::Scalar* __restrict src,
                                                        typename Kernel::Scalar* __restrict dst) noexcept {
  using S = typename Kernel::Scalar;
  using Layout = LocalNetworkLayout<N, M, L>;
  constexpr int W = Layout::kWeights;
  FinitenessMarker<S> marks = 0;
  // (9)/(18): y = e_delta_j
  {
    const typename Kernel::Params g = gains.velocity;
    for (int j = 0; j < N; ++j) marks |= detail::learn_element<Kernel>(g, Layout::kVelocityOffset + j, e[j], src, dst, W);
  }
  // (11)/(19): y = -(e_delta_j phi_c), W_f column-major (n x L)
  {
    const typename Kernel::Params g = gains.f_weights;
    for (int c = 0; c < L; ++c) {
      const S pc = p[c];
      const int base = Layout::kWfOffset + c * N;
      for (int j = 0; j < N; ++j) marks |= detail::learn_element<Kernel>(g, base + j, -(e[j] * pc), src, dst, W);
    }
  }
  // (13)/(20): y = -((e_delta_l u_c) phi_j), W_l column-major (L x m). Each
  // W_l is one block of L m contiguous elements, i = c L + j: with u_c and
  // phi_j laid out along the block once (u_rep, phi_rep) the block is one
  // element-wise loop, y_i = -((e_delta_l u_rep_i) phi_rep_i), the same two
  // products in the same order as the scalar form.
  {
    constexpr int B = Layout::kWlBlock;  // L * M
    S u_rep[B];
    S phi_rep[B];
    for (int c = 0; c < M; ++c)
      for (int j = 0; j < L; ++j) {
        u_rep[c * L + j] = u(c);
        phi_rep[c * L + j] = p[j];
      }
    const typename Kernel::Params g = gains.g_weights;
    for (int l = 0; l < N; ++l) {
      const S el = e[l];
      const int base = Layout::wl_offset(l);
      for (int b = 0; b < B; ++b)
        marks |= detail::learn_element<Kernel>(g, base + b, -((el * u_rep[b]) * phi_rep[b]), src, dst, W);
    }
  }
  return !marked_non_finite<S>(marks);
}

// The bounded laws (18)-(20) for one row: reads the row `src` (kWeights
// values and kWeights * kStatePerElement kernel states), writes the learned
// row to `dst` (same layout; the two must not overlap). lo/hi: the bounds of
// the pattern's elements (Pattern::kCount each). The same values, bit for bit,
// as copying src to dst and calling apply_learning_laws on dst with the
// pattern's bounds and (-Inf, +Inf) elsewhere.
// Returns true when every value it computed before the projection was finite;
// then the whole new row is finite (the projection of a finite value onto
// valid bounds is finite). False means a value overflowed: the caller checks
// the projected row itself (a finite bound may have caught an infinity).
template <typename Kernel, int N, int M, int L, typename Pattern>
bool learn_row(const LearningGains<Kernel>& gains, const Vec<typename Kernel::Scalar, N>& eps,
               const Vec<typename Kernel::Scalar, L>& phi, const Vec<typename Kernel::Scalar, M>& u,
               const typename Kernel::Scalar* lo, const typename Kernel::Scalar* hi,
               const typename Kernel::Scalar* __restrict src, typename Kernel::Scalar* __restrict dst) noexcept {
  using S = typename Kernel::Scalar;
  // Local copies: the compiler can see they do not alias the rows.
  S e[N];
  S p[L];
  for (int j = 0; j < N; ++j) e[j] = eps(j);
  for (int j = 0; j < L; ++j) p[j] = phi(j);
  bool finite = true;
#if ILC_CORE_SIMD
  if constexpr (std::is_same_v<Kernel, ConstantKernel<S>>) {
    finite = detail::learn_constant_kernel_simd<S, N, M, L>(gains, e, p, u, src, dst);
  } else
#endif
  {
    finite = learn_generic<Kernel, N, M, L>(gains, e, p, u, src, dst);
  }
  // The projection (18)-(20) of the bounded elements (project() in the form
  // that compiles to min/max instructions without branches, see projection.hpp).
  constexpr const auto& index = detail::PatternElements<Pattern>::kIndex;
#pragma GCC unroll 64
  for (int b = 0; b < Pattern::kCount; ++b) {
    S& v = dst[index[static_cast<std::size_t>(b)]];
    v = project_branchless(v, lo[b], hi[b]);
  }
  return finite;
}

namespace detail {

// t[Start] + ... + t[Start + Len - 1] in pairwise halves (Eigen's unrolled reduction).
template <typename S, int Start, int Len>
inline S pairwise_sum(const S* t) noexcept {
  if constexpr (Len == 1) {
    return t[Start];
  } else {
    return pairwise_sum<S, Start, Len / 2>(t) + pairwise_sum<S, Start + Len / 2, Len - Len / 2>(t);
  }
}

// Which algorithm Eigen 3.4 picks for a fixed-size (Rows x Depth) * (Depth x
// Cols) product (GeneralProduct.h): a dimension of 8 or more is "large"
// (EIGEN_CACHEFRIENDLY_PRODUCT_THRESHOLD); a matrix-vector product with large
// rows and depth goes to the GEMV kernel, whose column-major form sums each
// output left to right from 0 over the depth (one block below 128 columns)
// and then adds alpha times the sum to the destination; otherwise (with a
// vector operand) each coefficient is a reduction of its products, unrolled
// into pairwise halves. The fast forms below follow these two rules for the
// sizes where they were checked against Eigen (tests/core/test_row_kernels.cpp:
// depths 1 to 17: 1, the constant basis of vs::two_camera::IlcNn, and 17,
// the first-order basis length L = n + 1 of vs::two_camera::IlcNnTaylor)
// and call the Eigen expression itself otherwise. (Eigen unrolls such a
// reduction while its cost, 3 per product and 1 per addition, stays within
// EIGEN_UNROLLING_LIMIT, 110: to depth 27; beyond, it sums left to right. The
// limit is where the bits were checked, not that bound.)
inline constexpr int kEigenLarge = 8;
inline constexpr int kPairwiseMaxDepth = 17;

}  // namespace detail

// G_hat(k) = [phi^T W_l]_{l = 1..n} of row `row` (the input-matrix estimate,
// n x m, either storage order): each element as Eigen computes
// G.row(l).noalias() = phi.transpose() * W_l (a coefficient-based product for
// m < 8: pairwise halves over the L products).
template <typename S, int N, int M, int L, int Options>
void input_matrix(const Vec<S, L>& phi, const S* row, Eigen::Matrix<S, N, M, Options>& G) noexcept {
  using Layout = LocalNetworkLayout<N, M, L>;
  if constexpr (M < detail::kEigenLarge && L <= detail::kPairwiseMaxDepth) {
#if ILC_CORE_SIMD
    // kLanes outputs at a time: their L x kLanes weights transposed into
    // kLanes-wide rows (lane i = output i), multiplied by phi_j and summed
    // over j in the same pairwise halves, lane by lane.
    using Vs = simd::V<S>;
    constexpr int W = simd::Traits<S>::kLanes;
    constexpr int kOutputs = N * M;
    Vs ph[L];
    for (int j = 0; j < L; ++j) ph[j] = simd::broadcast(phi(j));
    constexpr auto offsets = [] {
      std::array<int, static_cast<std::size_t>(kOutputs)> a{};
      for (int q = 0; q < kOutputs; ++q) a[static_cast<std::size_t>(q)] = Layout::wl_offset(q / M) + (q % M) * L;
      return a;
    }();
#pragma GCC unroll 64
    for (int o = 0; o < kOutputs; o += W) {
      const S* col[W];
      for (int i = 0; i < W; ++i) {
        const int q = o + i < kOutputs ? o + i : kOutputs - 1;  // a short last group repeats an output
        col[i] = row + offsets[static_cast<std::size_t>(q)];
      }
      Vs t[L];
      int j = 0;
      for (; j + W <= L; j += W) {
        Vs r[W];
        for (int i = 0; i < W; ++i) r[i] = simd::load(col[i] + j);
        simd::transpose(r);
        for (int i = 0; i < W; ++i) t[j + i] = ph[j + i] * r[i];
      }
      for (; j < L; ++j) {
        Vs r;
        for (int i = 0; i < W; ++i) r[i] = col[i][j];
        t[j] = ph[j] * r;
      }
      const Vs sum = detail::pairwise_sum<Vs, 0, L>(t);
      for (int i = 0; i < W && o + i < kOutputs; ++i) G((o + i) / M, (o + i) % M) = sum[i];
    }
    return;
#endif
    const S* p = phi.data();
    for (int l = 0; l < N; ++l) {
      const S* wl = row + Layout::wl_offset(l);
      for (int c = 0; c < M; ++c) {
        S t[L];
        for (int j = 0; j < L; ++j) t[j] = p[j] * wl[c * L + j];
        G(l, c) = detail::pairwise_sum<S, 0, L>(t);
      }
    }
  } else {
    for (int l = 0; l < N; ++l) {
      const Eigen::Map<const Mat<S, L, M>> wl(row + Layout::wl_offset(l));
      G.row(l).noalias() = phi.transpose() * wl;
    }
  }
}

// v -= W_f phi for row `row`, as Eigen computes v -= W_f * phi: for n >= 8
// and L >= 8 the GEMV kernel, t_j = sum_c W_f(j, c) phi_c left to right from
// 0, then v_j + (-1) t_j (= v_j - t_j, vectorisable across j); for smaller
// sizes v_j - (pairwise sum of the L products).
template <typename S, int N, int M, int L>
void subtract_feedforward(const Vec<S, L>& phi, const S* row, Vec<S, N>& v) noexcept {
  using Layout = LocalNetworkLayout<N, M, L>;
  const S* wf = row + Layout::kWfOffset;
  if constexpr (N >= detail::kEigenLarge && L >= detail::kEigenLarge && L < 128) {
#if ILC_CORE_SIMD
    if constexpr (N % simd::Traits<S>::kLanes == 0) {
      using Vs = simd::V<S>;
      constexpr int W = simd::Traits<S>::kLanes;
      Vs t[N / W];
      for (int q = 0; q < N / W; ++q) t[q] = simd::broadcast(S(0));
      for (int c = 0; c < L; ++c) {
        const Vs pc = simd::broadcast(phi(c));
        for (int q = 0; q < N / W; ++q) t[q] += simd::load(wf + c * N + q * W) * pc;
      }
      for (int q = 0; q < N / W; ++q) {
        const Vs r = simd::load(v.data() + q * W) - t[q];
        simd::store(v.data() + q * W, r);
      }
      return;
    }
#endif
    S t[N];
    for (int j = 0; j < N; ++j) t[j] = S(0);
    for (int c = 0; c < L; ++c) {
      const S pc = phi(c);
      for (int j = 0; j < N; ++j) t[j] += wf[c * N + j] * pc;
    }
    for (int j = 0; j < N; ++j) v(j) -= t[j];
  } else if constexpr (!(N >= detail::kEigenLarge && L >= detail::kEigenLarge) && L <= detail::kPairwiseMaxDepth) {
    for (int j = 0; j < N; ++j) {
      S t[L];
      for (int c = 0; c < L; ++c) t[c] = wf[c * N + j] * phi(c);
      v(j) -= detail::pairwise_sum<S, 0, L>(t);
    }
  } else {
    const Eigen::Map<const Mat<S, N, L>> W_f(wf);
    v -= W_f * phi;
  }
}

// w = G u as Eigen computes w.noalias() = G * u for a column-major G (the
// coefficient-based product, pairwise halves over m, unless n and m are both
// 8 or more: then Eigen's own product on a column-major copy).
template <typename S, int N, int M, int Options>
void times_command(const Eigen::Matrix<S, N, M, Options>& G, const Vec<S, M>& u, Vec<S, N>& w) noexcept {
  if constexpr (!(N >= detail::kEigenLarge && M >= detail::kEigenLarge) && M <= detail::kPairwiseMaxDepth) {
    for (int l = 0; l < N; ++l) {
      S t[M];
      for (int c = 0; c < M; ++c) t[c] = G(l, c) * u(c);
      w(l) = detail::pairwise_sum<S, 0, M>(t);
    }
  } else {
    const Mat<S, N, M> column_major = G;
    w.noalias() = column_major * u;
  }
}

}  // namespace ilc
