// A point-to-point move of M velocity-controlled joints, planned once from the
// measured start: every joint follows the same trapezoidal velocity profile
// in T periods, scaled to its own displacement,
//
//   v_j(c) = V_j * min(c + 1, T - c, R) / R,   c = 0 .. T-1,   V_j = dq_j / (tau * sum_c shape(c)),
//
// so the commanded velocities add up to exactly dq_j / tau: a drive that
// integrates its set-point (with a lag or an acceleration limit that it
// catches up with, the total is the same) ends at the target without any
// feedback. T and the ramp R are the smallest that keep every |V_j| <= the
// velocity limit and every change of the set-point V_j / R <= the
// acceleration limit times tau. Between the probe's poses the moves are 0.03
// to 0.06 rad: about ten periods at 5 rad/s^2.
#pragma once

#include <cmath>

#include "ilc/core/types.hpp"

namespace ilc::probe {

template <typename S, int M>
class JointMove {
 public:
  static constexpr int kMaxPeriods = 4096;

  // False (nothing planned) for non-finite input, limits <= 0, or a move that
  // needs more than kMaxPeriods.
  bool plan(const Vec<S, M>& from, const Vec<S, M>& to, S max_velocity, S max_acceleration, S period) noexcept {
    periods_ = 0;
    next_ = 0;
    if (!(max_velocity > S(0)) || !(max_acceleration > S(0)) || !(period > S(0))) return false;
    const Vec<S, M> dq = to - from;
    S d = S(0);
    for (int j = 0; j < M; ++j) {
      if (!std::isfinite(dq(j))) return false;
      d = std::fabs(dq(j)) > d ? std::fabs(dq(j)) : d;
    }
    if (d == S(0)) return true;  // there already: no period
    // sum_c shape(c) = t - r + 1 for 1 <= r <= ceil(t / 2). For each t the
    // ramp is the longest the velocity limit allows (the longer the ramp,
    // the gentler the acceleration), then the acceleration is checked.
    for (int t = 1; t <= kMaxPeriods; ++t) {
      int r = (t + 1) / 2;
      const S velocity_room = S(t + 1) - d / (max_velocity * period);  // r <= this
      if (S(r) > velocity_room) r = static_cast<int>(std::floor(velocity_room));
      if (r < 1) continue;
      const S sum = S(t - r + 1);
      const S v = d / (period * sum);
      if (v > max_velocity * (S(1) + S(1e-12)) || v / S(r) > max_acceleration * period * (S(1) + S(1e-12))) continue;
      periods_ = t;
      ramp_ = r;
      for (int j = 0; j < M; ++j) peak_(j) = dq(j) / (period * sum);
      return true;
    }
    return false;
  }

  // The set-point of the next period; zero once the move is done.
  Vec<S, M> next() noexcept {
    if (next_ >= periods_) return Vec<S, M>::Zero();
    const S f = shape(next_, periods_, ramp_);
    ++next_;
    return peak_ * f;
  }
  [[nodiscard]] bool done() const noexcept { return next_ >= periods_; }
  [[nodiscard]] int periods() const noexcept { return periods_; }

 private:
  static S shape(int c, int t, int r) noexcept {
    int m = c + 1;
    if (t - c < m) m = t - c;
    if (r < m) m = r;
    return S(m) / S(r);
  }

  Vec<S, M> peak_ = Vec<S, M>::Zero();
  int periods_ = 0;
  int ramp_ = 1;
  int next_ = 0;
};

}  // namespace ilc::probe
