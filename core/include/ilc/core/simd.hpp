// Fixed-width vectors of S (16 bytes: 4 floats or 2 doubles) through the
// GCC/Clang vector extensions, for the per-sample kernels (row_kernels.hpp).
//
// Only element-wise IEEE operations (+, -, *), loads, stores, broadcasts and
// lane shuffles are used: every lane does exactly what the scalar code does
// for that element, in the same order, so results are bit-identical to the
// scalar forms (nothing is re-associated; -ffp-contract=off keeps a * b + c
// two roundings). Enabled where the target has 16-byte SIMD registers (x86-64
// SSE2, aarch64/ARM NEON); elsewhere (Cortex-M) ILC_CORE_SIMD is 0 and the
// kernels use their scalar loops, which the tests and the firmware-versus-host
// comparison show to give the same bits.
#pragma once

#include <cstdint>
#include <cstring>
#include <type_traits>

#if (defined(__GNUC__) || defined(__clang__)) && (defined(__SSE2__) || defined(__ARM_NEON))
#define ILC_CORE_SIMD 1
#else
#define ILC_CORE_SIMD 0
#endif

#if ILC_CORE_SIMD

namespace ilc::simd {

// (Spelled out per type: GCC drops vector_size on a dependent type.)
template <typename S>
struct Traits;
template <>
struct Traits<float> {
  static constexpr int kLanes = 4;
  typedef float V __attribute__((vector_size(16)));
  using U = std::uint32_t;
  typedef std::uint32_t VU __attribute__((vector_size(16)));
};
template <>
struct Traits<double> {
  static constexpr int kLanes = 2;
  typedef double V __attribute__((vector_size(16)));
  using U = std::uint64_t;
  typedef std::uint64_t VU __attribute__((vector_size(16)));
};

template <typename S>
using V = typename Traits<S>::V;
template <typename S>
using VU = typename Traits<S>::VU;

template <typename S>
inline V<S> load(const S* p) noexcept {
  V<S> v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
template <typename S>
inline void store(S* p, V<S> v) noexcept {
  std::memcpy(p, &v, sizeof v);
}
inline V<float> broadcast(float x) noexcept { return V<float>{x, x, x, x}; }
inline V<double> broadcast(double x) noexcept { return V<double>{x, x}; }

template <typename S>
inline typename Traits<S>::U or_lanes(VU<S> v) noexcept {
  typename Traits<S>::U r = 0;
  for (int i = 0; i < Traits<S>::kLanes; ++i) r |= v[i];
  return r;
}

// Transpose of kLanes x kLanes values held as kLanes vectors (in place).
inline void transpose(V<float> (&r)[4]) noexcept {
  const V<float> t0 = __builtin_shufflevector(r[0], r[1], 0, 4, 1, 5);
  const V<float> t1 = __builtin_shufflevector(r[2], r[3], 0, 4, 1, 5);
  const V<float> t2 = __builtin_shufflevector(r[0], r[1], 2, 6, 3, 7);
  const V<float> t3 = __builtin_shufflevector(r[2], r[3], 2, 6, 3, 7);
  r[0] = __builtin_shufflevector(t0, t1, 0, 1, 4, 5);
  r[1] = __builtin_shufflevector(t0, t1, 2, 3, 6, 7);
  r[2] = __builtin_shufflevector(t2, t3, 0, 1, 4, 5);
  r[3] = __builtin_shufflevector(t2, t3, 2, 3, 6, 7);
}
inline void transpose(V<double> (&r)[2]) noexcept {
  const V<double> t0 = __builtin_shufflevector(r[0], r[1], 0, 2);
  const V<double> t1 = __builtin_shufflevector(r[0], r[1], 1, 3);
  r[0] = t0;
  r[1] = t1;
}

}  // namespace ilc::simd

#endif  // ILC_CORE_SIMD
