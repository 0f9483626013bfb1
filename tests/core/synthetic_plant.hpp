// A synthetic repetitive plant for the core tests:
//   dx/dt = f(t, x) + G(t, x) u,   n = 2, m = 2,
// with time-varying f and G that repeat over trials, f != 0 (so the W_f path
// matters) and a mild x-dependence of both. Integrated with RK4 substeps under
// a zero-order hold of u over each sample period tau, like a real sampled loop.
#pragma once

#include <cmath>

#include <Eigen/Core>

namespace ilc_test {

struct SyntheticPlant {
  using V = Eigen::Vector2d;
  using U = Eigen::Vector2d;
  using G = Eigen::Matrix2d;
  static constexpr double kPi = 3.14159265358979323846;

  double period;  // trajectory length in seconds (for the time variation)
  // true: f fades in from 0 at t = 0, so the plant rests at x_d(0) until the
  // first command acts (like a robot standing still at the demonstration's
  // start; with a loop delay the first samples cannot be corrected).
  bool starts_at_rest = false;

  static V f(double t, const V& x, double T) {
    return V(0.20 * std::cos(2 * kPi * t / T) - 0.30 * x(0),
             0.10 * std::sin(2 * kPi * t / T) - 0.20 * x(1) + 0.10 * x(0) * x(1));
  }
  V drift(double t, const V& x) const {
    const V v = f(t, x, period);
    return starts_at_rest ? V(0.5 * (1 - std::cos(2 * kPi * t / period)) * v) : v;
  }
  static G g(double t, const V& x, double T) {
    G m;
    m << 1.0 + 0.3 * std::sin(kPi * t / T), 0.2 + 0.1 * x(1),
        -0.1 + 0.1 * std::cos(kPi * t / T), 0.8 + 0.1 * std::sin(x(0));
    return m;
  }
  G jacobian(double t, const V& x) const { return g(t, x, period); }
  V rhs(double t, const V& x, const U& u) const { return drift(t, x) + g(t, x, period) * u; }

  // Advance x over [t, t + tau] with u held; `sub` RK4 substeps.
  V advance(double t, const V& x, const U& u, double tau, int sub = 8) const {
    V y = x;
    const double h = tau / sub;
    for (int s = 0; s < sub; ++s) {
      const double ts = t + s * h;
      const V k1 = rhs(ts, y, u);
      const V k2 = rhs(ts + h / 2, y + h / 2 * k1, u);
      const V k3 = rhs(ts + h / 2, y + h / 2 * k2, u);
      const V k4 = rhs(ts + h, y + h * k3, u);
      y += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    return y;
  }

  // The desired trajectory: smooth, starts at rest at the origin.
  V desired(double t) const {
    return V(0.4 * (1 - std::cos(kPi * t / period)), 0.3 * std::sin(2 * kPi * t / period) * std::sin(kPi * t / period));
  }
};

}  // namespace ilc_test
