// The zero-phase low-pass (zero_phase_lowpass.hpp): a second-order
// Butterworth section run forward and then backward, each pass started in the
// steady state of the mean of its first `edge` values; |H|^2 = 1 / (1 +
// (f'/f'_c)^4) with the bilinear transform's warped frequencies (exact at the
// cutoff, where it is 1/2), zero phase. tan comes from tan_quarter_pi.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "ilc/core/zero_phase_lowpass.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;
using Lowpass = ilc::ButterworthLowpass2<double>;

// Units in the last place of b between a and b.
template <typename S>
double ulps(S a, S b) {
  const S spacing = std::nextafter(b, std::numeric_limits<S>::infinity()) - b;
  return static_cast<double>(std::abs(a - b) / spacing);
}

// The amplitude and phase of y against sin(w n) over whole periods in the
// middle of the sequence (projection on sin and cos).
struct Sinusoid {
  double amplitude, phase;
};
Sinusoid fit_sinusoid(const std::vector<double>& y, double w, int first, int count) {
  double s = 0, c = 0;
  for (int n = first; n < first + count; ++n) {
    s += y[static_cast<std::size_t>(n)] * std::sin(w * n);
    c += y[static_cast<std::size_t>(n)] * std::cos(w * n);
  }
  return {2.0 * std::hypot(s, c) / count, std::atan2(c, s)};
}

}  // namespace

TEST(ZeroPhaseLowpass, TanQuarterPiIsWithinAFewUlpsOfTheLibrarysTan) {
  EXPECT_EQ(ilc::detail::tan_quarter_pi(0.0), 0.0);
  double worst = 0, worst_f = 0;
  for (int i = 1; i <= 2000; ++i) {
    const double x = kPi / 4 * i / 2000.0;
    worst = std::max(worst, ulps(ilc::detail::tan_quarter_pi(x), std::tan(x)));
    const float xf = static_cast<float>(x);
    worst_f = std::max(worst_f, ulps(ilc::detail::tan_quarter_pi(xf), std::tan(xf)));
  }
  std::printf("tan_quarter_pi on [0, pi/4]: at most %.1f ulp (double), %.1f ulp (float) from std::tan\n", worst,
              worst_f);
  EXPECT_LE(worst, 4.0);
  EXPECT_LE(worst_f, 4.0);
}

// The biquad's DC gain (b0 + b1 + b2) / (1 + a1 + a2) is 1 at every cutoff.
// The tolerance grows as (f_c tau)^-2 towards low cutoffs: 1 + a1 + a2 =
// 4 K^2 / D is a difference of numbers near 2 and 1, so computing the ratio
// itself loses digits there (measured 1.7e-10 at f_c tau = 1e-4).
TEST(ZeroPhaseLowpass, DcGainIsOne) {
  for (double fc_tau : {1e-4, 1e-3, 0.01, 0.04, 0.1, 0.2, 0.249}) {
    const Lowpass f = Lowpass::design(fc_tau / 0.02, 0.02);
    const double tolerance = std::max(1e-14, 1e-15 / (fc_tau * fc_tau));
    EXPECT_NEAR((f.b0 + f.b1 + f.b2) / (1.0 + f.a1 + f.a2), 1.0, tolerance) << fc_tau;
    EXPECT_EQ(f.b1, 2.0 * f.b0);
    EXPECT_EQ(f.b2, f.b0);
  }
}

// Each pass starts in the steady state of its first value: a constant
// sequence comes out unchanged (up to rounding), whatever `edge`.
TEST(ZeroPhaseLowpass, AConstantPassesUnchanged) {
  const Lowpass f = Lowpass::design(2.0, 0.02);
  for (int edge : {1, 5, 1000}) {
    std::vector<double> x(60, 0.37);
    ilc::zero_phase_lowpass(f, x.data(), 60, 1, edge);
    for (double v : x) EXPECT_NEAR(v, 0.37, 4e-16) << "edge " << edge;
  }
  // One value, or none: nothing to filter.
  double one = 5.0;
  ilc::zero_phase_lowpass(f, &one, 1, 1);
  EXPECT_EQ(one, 5.0);
  ilc::zero_phase_lowpass(f, &one, 0, 1);
  EXPECT_EQ(one, 5.0);
}

// The stride: every second value is one channel, the others are untouched.
TEST(ZeroPhaseLowpass, StrideFiltersOneChannelOnly) {
  const Lowpass f = Lowpass::design(2.0, 0.02);
  std::vector<double> interleaved(80), alone(40);
  for (int n = 0; n < 40; ++n) {
    alone[static_cast<std::size_t>(n)] = interleaved[static_cast<std::size_t>(2 * n)] = n % 7 == 0 ? 1.0 : 0.1 * n;
    interleaved[static_cast<std::size_t>(2 * n + 1)] = -3.0 * n;
  }
  ilc::zero_phase_lowpass(f, interleaved.data(), 40, 2, 3);
  ilc::zero_phase_lowpass(f, alone.data(), 40, 1, 3);
  for (int n = 0; n < 40; ++n) {
    EXPECT_EQ(interleaved[static_cast<std::size_t>(2 * n)], alone[static_cast<std::size_t>(n)]) << n;
    EXPECT_EQ(interleaved[static_cast<std::size_t>(2 * n + 1)], -3.0 * n) << n;
  }
}

// No phase: a symmetric pulse keeps its peak where it was and stays
// symmetric; a one-way (causal) pass of the same section would delay it.
// Symmetric up to 1e-9: the forward pass's tail at the far end has not quite
// died out when the backward pass starts there (pole radius 0.84 at f_c tau =
// 0.04, 100 samples: ~2e-8 of the peak; measured 4e-11).
TEST(ZeroPhaseLowpass, ASymmetricPulseKeepsItsPeak) {
  const Lowpass f = Lowpass::design(2.0, 0.02);
  const int count = 201, centre = 100;
  std::vector<double> x(count), causal(count);
  for (int n = 0; n < count; ++n) {
    const double t = (n - centre) / 6.0;
    x[static_cast<std::size_t>(n)] = std::exp(-t * t);
  }
  // The forward pass alone, for contrast.
  double x1 = 0, x2 = 0, y1 = 0, y2 = 0;
  for (int n = 0; n < count; ++n) {
    const double in = x[static_cast<std::size_t>(n)];
    const double out = f.b0 * in + f.b1 * x1 + f.b2 * x2 - f.a1 * y1 - f.a2 * y2;
    x2 = x1;
    x1 = in;
    y2 = y1;
    y1 = out;
    causal[static_cast<std::size_t>(n)] = out;
  }
  ilc::zero_phase_lowpass(f, x.data(), count, 1);
  auto argmax = [](const std::vector<double>& v) {
    return static_cast<int>(std::max_element(v.begin(), v.end()) - v.begin());
  };
  EXPECT_EQ(argmax(x), centre);
  EXPECT_GE(argmax(causal), centre + 3);  // the causal pass delays it by several samples
  for (int i = 1; i <= 60; ++i)
    EXPECT_NEAR(x[static_cast<std::size_t>(centre - i)], x[static_cast<std::size_t>(centre + i)], 1e-9) << i;
  EXPECT_LT(x[centre], 1.0);  // it was smoothed
}

// |H|^2 = 1/2 at the cutoff (-6 dB: -3 dB per pass) and no phase, measured on
// a long sinusoid away from the ends; and the warped Butterworth magnitude
// well inside and well outside the band.
TEST(ZeroPhaseLowpass, MagnitudeIsMinusSixDecibelsAtTheCutoff) {
  const double tau = 0.02, fc = 2.0;
  const Lowpass f = Lowpass::design(fc, tau);
  const int count = 3000;
  for (double ratio : {0.25, 1.0, 3.0}) {
    const double freq = ratio * fc;
    const double w = 2 * kPi * freq * tau;
    std::vector<double> y(count);
    for (int n = 0; n < count; ++n) y[static_cast<std::size_t>(n)] = std::sin(w * n);
    ilc::zero_phase_lowpass(f, y.data(), count, 1);
    // Whole periods of the sinusoid (25 / ratio samples) in the middle.
    const int period_samples = static_cast<int>(std::lround(1.0 / (freq * tau)));
    const int periods = 1000 / period_samples;
    const Sinusoid s = fit_sinusoid(y, w, 1000, periods * period_samples);
    const double warp = std::tan(kPi * freq * tau) / std::tan(kPi * fc * tau);
    const double expected = 1.0 / (1.0 + std::pow(warp, 4));  // |H|^2 of the Butterworth
    std::printf("f = %.1f f_c: amplitude %.6f (expected %.6f), phase %.2e rad\n", ratio, s.amplitude, expected,
                s.phase);
    EXPECT_NEAR(s.amplitude, expected, 1e-4 * std::max(expected, 0.01)) << ratio;
    EXPECT_NEAR(s.phase, 0.0, 1e-6) << ratio;
    if (ratio == 1.0) {
      EXPECT_NEAR(s.amplitude, 0.5, 5e-5);
    }
  }
}

// `edge`: each pass starts in the steady state of the mean of its first edge
// values. One noisy end value (the others zero) with edge 1 is extended over
// the filter's whole memory, as if the sequence had held it before it began:
// it leaves more than twice the disturbance the same value leaves inside the
// sequence (where the filter spreads a unit impulse to a total of about 1.1).
// With edge = 12 only a twelfth of it starts the pass and the disturbance is
// below that of an interior value. Measured: sum |y| 2.562 (edge 1), 0.765
// (edge 12), 1.143 (interior); y(5) 0.157 / 0.060.
TEST(ZeroPhaseLowpass, EdgeMeanStartDoesNotExtendOneNoisyEndValue) {
  const Lowpass f = Lowpass::design(2.0, 0.02);  // the trial filter's edge at 2 Hz, 20 ms: 12
  auto filtered = [&](int at, int edge) {
    std::vector<double> x(100, 0.0);
    x[static_cast<std::size_t>(at)] = 1.0;
    ilc::zero_phase_lowpass(f, x.data(), 100, 1, edge);
    double sum = 0;
    for (double v : x) sum += std::abs(v);
    return std::make_pair(x, sum);
  };
  const auto [one, sum_one] = filtered(0, 1);
  const auto [twelve, sum_twelve] = filtered(0, 12);
  const double sum_interior = filtered(50, 12).second;
  std::printf("one noisy end value 1: sum |y| edge 1 %.3f, edge 12 %.3f, interior %.3f; y(5) %.3f / %.3f\n", sum_one,
              sum_twelve, sum_interior, one[5], twelve[5]);
  EXPECT_GT(sum_one, 2.0 * sum_interior);
  EXPECT_LT(sum_twelve, sum_interior);
  EXPECT_GT(one[5], 2.0 * twelve[5]);
  // A mean over more values than there are is the mean of all; edge < 1 is 1.
  std::vector<double> a(10), b(10), c(10), d(10);
  for (int n = 0; n < 10; ++n) a[static_cast<std::size_t>(n)] = b[static_cast<std::size_t>(n)] = c[static_cast<std::size_t>(n)] =
      d[static_cast<std::size_t>(n)] = std::sin(0.7 * n) + 0.1 * n;
  ilc::zero_phase_lowpass(f, a.data(), 10, 1, 10);
  ilc::zero_phase_lowpass(f, b.data(), 10, 1, 1000);
  ilc::zero_phase_lowpass(f, c.data(), 10, 1, 0);
  ilc::zero_phase_lowpass(f, d.data(), 10, 1, 1);
  for (int n = 0; n < 10; ++n) {
    EXPECT_EQ(a[static_cast<std::size_t>(n)], b[static_cast<std::size_t>(n)]) << n;
    EXPECT_EQ(c[static_cast<std::size_t>(n)], d[static_cast<std::size_t>(n)]) << n;
  }
  EXPECT_NE(a[0], d[0]);
}

// A hand value: two values, edge 1, the recurrence written out. Forward from
// the steady state of x0, then backward from the steady state of the forward
// pass's last output; the same operations in the same order, so the same bits.
TEST(ZeroPhaseLowpass, TwoValuesByHand) {
  const Lowpass f = Lowpass::design(5.0, 0.02);
  const double x0 = 1.0, x1 = 3.0;
  // forward: state (x1, x2, y1, y2) = (x0, x0, x0, x0)
  const double f0 = f.b0 * x0 + f.b1 * x0 + f.b2 * x0 - f.a1 * x0 - f.a2 * x0;
  const double f1 = f.b0 * x1 + f.b1 * x0 + f.b2 * x0 - f.a1 * f0 - f.a2 * x0;
  // backward from f1: state (f1, f1, f1, f1)
  const double g1 = f.b0 * f1 + f.b1 * f1 + f.b2 * f1 - f.a1 * f1 - f.a2 * f1;
  const double g0 = f.b0 * f0 + f.b1 * f1 + f.b2 * f1 - f.a1 * g1 - f.a2 * f1;
  double x[2] = {x0, x1};
  ilc::zero_phase_lowpass(f, x, 2, 1);
  EXPECT_EQ(x[0], g0);
  EXPECT_EQ(x[1], g1);
}
