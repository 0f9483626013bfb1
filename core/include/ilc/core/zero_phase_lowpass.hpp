// A zero-phase low-pass over a finite sequence: a second-order Butterworth
// section run forward, then backward over its own output (the filtfilt
// scheme). The two passes cancel each other's phase, so a feature of the
// sequence stays where it is, and the magnitude is the Butterworth's squared:
//   |H(f)|^2 = 1 / (1 + (f / f_c)^4)   (-6 dB at the cutoff f_c).
// Used at the trial boundary to smooth what a trial learned along the rows
// (IlcScalarParams::trial_filter_hz), so it runs on whole trials, never in a
// step: O(length) work per channel, no heap, no state kept between calls.
//
// The biquad comes from the analogue Butterworth by the bilinear transform
// with the cutoff pre-warped, K = tan(pi f_c tau):
//   b0 = b2 = K^2 / D, b1 = 2 b0, a1 = 2 (K^2 - 1) / D, a2 = (1 - sqrt(2) K + K^2) / D,
//   D = 1 + sqrt(2) K + K^2,   y(n) = b0 x(n) + b1 x(n-1) + b2 x(n-2) - a1 y(n-1) - a2 y(n-2).
// Its DC gain is 1. Each pass starts in the steady state of its first value
// (as if the sequence had held that value before it began), so a constant
// sequence passes unchanged and the ends are not pulled towards zero.
//
// K is computed with basic IEEE operations in a fixed order (tan_quarter_pi
// below), not with the C library's tan, whose last bit differs between glibc
// and newlib: the filter gives the same bits on the host, aarch64 and the
// Cortex-M images.
#pragma once

namespace ilc {

namespace detail {

// tan(x) for 0 <= x <= pi/4 as the ratio of the Taylor series of sin and cos
// to x^17 and x^16 (the first terms left out are below 1e-16 relative there).
template <typename S>
constexpr S tan_quarter_pi(S x) noexcept {
  const S x2 = x * x;
  S sin_s = S(1);
  S cos_s = S(1);
  // Horner from the highest term: sin x = x (1 - x^2/(2.3) (1 - x^2/(4.5) (...)))
  for (int n = 8; n >= 1; --n) {
    sin_s = S(1) - x2 / S((2 * n) * (2 * n + 1)) * sin_s;
    cos_s = S(1) - x2 / S((2 * n - 1) * (2 * n)) * cos_s;
  }
  return x * sin_s / cos_s;
}

}  // namespace detail

template <typename S>
struct ButterworthLowpass2 {
  S b0{}, b1{}, b2{}, a1{}, a2{};

  // cutoff_hz * period_s in (0, 0.25) (half the Nyquist frequency, where
  // tan_quarter_pi is exact); not checked here (IlcScalarParams validation).
  static ButterworthLowpass2 design(S cutoff_hz, S period_s) noexcept {
    const S pi = S(3.14159265358979323846);
    const S k = detail::tan_quarter_pi(pi * cutoff_hz * period_s);
    const S sqrt2 = S(1.41421356237309504880);
    const S d = S(1) + sqrt2 * k + k * k;
    ButterworthLowpass2 f;
    f.b0 = k * k / d;
    f.b1 = S(2) * f.b0;
    f.b2 = f.b0;
    f.a1 = S(2) * (k * k - S(1)) / d;
    f.a2 = (S(1) - sqrt2 * k + k * k) / d;
    return f;
  }
};

// Filters x[0], x[stride], ..., x[(count - 1) stride] in place, forward and
// then backward (count >= 1; count 1 leaves it unchanged). Each pass starts in
// the steady state of the mean of its first `edge` values (1: the first
// value itself; more: a single noisy end value is not extended over the
// filter's whole memory).
template <typename S>
void zero_phase_lowpass(const ButterworthLowpass2<S>& f, S* x, int count, int stride, int edge = 1) noexcept {
  if (count < 2) return;
  const int m = edge < 1 ? 1 : (edge > count ? count : edge);
  auto pass = [&](int start, int step) {
    S mean = S(0);
    for (int i = 0, n = start; i < m; ++i, n += step) mean += x[n * stride];
    mean /= S(m);
    S x1 = mean, x2 = mean, y1 = mean, y2 = mean;
    for (int i = 0, n = start; i < count; ++i, n += step) {
      S& v = x[n * stride];
      const S in = v;
      const S out = f.b0 * in + f.b1 * x1 + f.b2 * x2 - f.a1 * y1 - f.a2 * y2;
      x2 = x1;
      x1 = in;
      y2 = y1;
      y1 = out;
      v = out;
    }
  };
  pass(0, 1);
  pass(count - 1, -1);
}

}  // namespace ilc
