// The baseline: dynamic Broyden Jacobian estimation for uncalibrated visual
// servoing, paper eq. (22), with the bounded identification (23). It adapts
// in the time domain only, so it cannot improve from repetition; users run it
// to compare against the ILC controller. Same rules as the rest of core/: no
// heap, fixed work per step, Status codes, state unchanged on rejection.
//
// Reading of eq. (22) (the PDF conversion garbled it; this is Piepmeier's
// dynamic Broyden update in the paper's notation, error e = x_d - x):
//   secant update at sample k >= 1 of a trial:
//     dq = q(k) - q(k-1)             joint displacement (measured joint positions)
//     dx = x(k) - x(k-1)             feature displacement
//     J <- J + (dx - J dq) dq^T / (dq^T dq + s)
//   The paper writes the innovation as (De + xdot_d tau - J dq) with its error
//   sign convention e = x - x_d; with the desired increment xdot_d tau taken as
//   the backward difference x_d(k) - x_d(k-1) that is exactly dx - J dq.
//   bounded identification (23): J <- clamp(J, J_min(k), J_max(k)) elementwise,
//   applied at every sample (the bounds move along the trajectory).
//   control (velocity form): u(k) = J^+ (xdot_d(k) + K e(k)), held for tau, with
//   xdot_d(k) = (x_d(k+1) - x_d(k)) / tau (forward difference; 0 at the last
//   sample). K = 13 is read as a rate in 1/s: as a per-sample gain the
//   position form theta(k+1) = theta(k) + J^+(K e) would have loop gain
//   |1 - 13| > 1 and diverge; 13 is also the ILC's F + K2 = 10 + 3.
// The estimate J is carried from the end of one trial into the next.
// Finite state: x, q and x_d must be within magnitude_limit.hpp's limit (else
// kOutOfRange), so dq, dx, e and their norms are finite; bounds follow
// projection.hpp's valid_bounds; and the updated J is checked finite before it
// is committed, at every sample including the last, where no solve checks it
// (else kOverflow: a huge J times dq).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "ilc/core/desired_trajectory.hpp"
#include "ilc/core/broyden_params.hpp"
#include "ilc/core/least_norm_solver.hpp"
#include "ilc/core/magnitude_limit.hpp"
#include "ilc/core/projection.hpp"
#include "ilc/core/state_hash.hpp"
#include "ilc/core/status.hpp"

namespace ilc {

template <typename S, int M>
struct BroydenStepOutput {
  Vec<S, M> command = Vec<S, M>::Zero();
  S error_norm = S(0);
  bool trial_finished = false;
};

template <typename S, int N, int M, int K>
  requires ControllerScalar<S>
class BroydenController {
 public:
  // The sizes and scalar, named as IlcController names them (generic set-up
  // and benchmark code takes either controller as a type).
  using Scalar = S;
  static constexpr int kN = N;
  static constexpr int kM = M;
  static constexpr int kK = K;
  using Params = BroydenParams<S>;
  using Jacobian = Mat<S, N, M>;
  using StepOutput = BroydenStepOutput<S, M>;
  static constexpr std::size_t kBoundsBytes = static_cast<std::size_t>(K) * 2 * N * M * sizeof(S);

  struct Summary {
    int trial = 0;
    int samples_tracked = 0;
    S max_error_norm = S(0);
    bool left_permitted_region = false;  // some sample had ||e|| > eps_M
    bool aborted = false;
  };

  BroydenController() noexcept {
    J_.setZero();
    for (int k = 0; k < K; ++k) {
      jmin_[static_cast<std::size_t>(k)].setConstant(-std::numeric_limits<S>::infinity());
      jmax_[static_cast<std::size_t>(k)].setConstant(std::numeric_limits<S>::infinity());
    }
    x_prev_.setZero();
    q_prev_.setZero();
  }

  Status configure(const Params& p) noexcept {
    if (in_trial_) return Status::kOutOfOrder;
    const Status s = p.validate(K);
    if (!ok(s)) return s;
    params_ = p;
    length_ = p.length == 0 ? K : p.length;
    return Status::kOk;
  }

  Status set_desired(int k, const Vec<S, N>& x_d) noexcept {
    if (in_trial_) return Status::kOutOfOrder;
    return trajectory_.set(k, x_d);
  }

  Status set_bounds(int k, const Jacobian& lo, const Jacobian& hi) noexcept {
    if (in_trial_) return Status::kOutOfOrder;
    if (k < 0 || k >= K) return Status::kSampleOutOfRange;
    for (int c = 0; c < M; ++c)
      for (int r = 0; r < N; ++r)
        if (!valid_bounds(lo(r, c), hi(r, c))) return Status::kBoundsInverted;
    jmin_[static_cast<std::size_t>(k)] = lo;
    jmax_[static_cast<std::size_t>(k)] = hi;
    return Status::kOk;
  }

  // The initial estimate (before the first trial); must be finite and inside
  // the bounds of sample 0.
  Status set_jacobian(const Jacobian& J) noexcept {
    if (in_trial_) return Status::kOutOfOrder;
    if (!all_finite(J)) return Status::kNonFiniteInput;
    for (int c = 0; c < M; ++c)
      for (int r = 0; r < N; ++r)
        if (!(J(r, c) >= jmin_[0](r, c) && J(r, c) <= jmax_[0](r, c))) return Status::kOutsideBounds;
    J_ = J;
    return Status::kOk;
  }

  Status begin_trial() noexcept {
    if (in_trial_) return Status::kOutOfOrder;
    if (!trajectory_.complete(length_)) return Status::kNotReady;
    in_trial_ = true;
    finished_ = false;
    next_ = 0;
    summary_ = Summary{};
    summary_.trial = trials_;
    return Status::kOk;
  }

  // x: features at sample k; q: measured joint positions at sample k.
  Status step(int k, const Vec<S, N>& x, const Vec<S, M>& q, StepOutput& out) noexcept {
    if (!in_trial_ || finished_) return Status::kOutOfOrder;
    if (k < 0 || k >= length_) return Status::kSampleOutOfRange;
    if (k != next_) return Status::kOutOfOrder;
    if (!all_finite(x) || !all_finite(q)) return Status::kNonFiniteInput;
    if (!all_within_magnitude_limit(x) || !all_within_magnitude_limit(q)) return Status::kOutOfRange;

    Jacobian J = J_;
    if (k > 0) {
      const Vec<S, M> dq = q - q_prev_;
      const Vec<S, N> dx = x - x_prev_;
      const Vec<S, N> innovation = dx - J * dq;
      const S denom = dq.squaredNorm() + params_.s;
      J.noalias() += (innovation / denom) * dq.transpose();
    }
    const Jacobian& lo = jmin_[static_cast<std::size_t>(k)];
    const Jacobian& hi = jmax_[static_cast<std::size_t>(k)];
    for (int c = 0; c < M; ++c)
      for (int r = 0; r < N; ++r) J(r, c) = project(J(r, c), lo(r, c), hi(r, c));
    if (!all_finite_fixed_work(J.data(), N * M)) return Status::kOverflow;  // nothing committed

    const Vec<S, N> xd = trajectory_.at(k);
    const Vec<S, N> e = xd - x;
    StepOutput o;
    o.error_norm = e.norm();
    const bool last = k == length_ - 1;
    if (!last) {
      const Vec<S, N> xd_dot = (Vec<S, N>(trajectory_.at(k + 1)) - xd) / params_.tau;
      const Vec<S, N> v = xd_dot + params_.gain * e;
      Vec<S, M> u;
      const Status s = least_norm_solve<S, N, M>(J, v, params_.solver_damping, u);
      if (!ok(s)) return s;
      o.command = u;
    }
    // commit
    J_ = J;
    x_prev_ = x;
    q_prev_ = q;
    next_ = k + 1;
    ++summary_.samples_tracked;
    if (o.error_norm > summary_.max_error_norm) summary_.max_error_norm = o.error_norm;
    if (o.error_norm > params_.eps_m) summary_.left_permitted_region = true;
    finished_ = last;
    o.trial_finished = last;
    out = o;
    return Status::kOk;
  }

  Status end_trial(Summary& s) noexcept {
    if (!in_trial_) return Status::kOutOfOrder;
    summary_.aborted = !finished_;
    s = summary_;
    in_trial_ = false;
    ++trials_;
    return Status::kOk;
  }

  const Jacobian& jacobian() const noexcept { return J_; }
  const Params& params() const noexcept { return params_; }
  int length() const noexcept { return length_; }
  std::uint64_t state_hash() const noexcept {
    std::uint64_t h = fnv1a64(J_.data(), sizeof(S) * N * M);
    h = fnv1a64(x_prev_.data(), sizeof(S) * N, h);
    h = fnv1a64(q_prev_.data(), sizeof(S) * M, h);
    const int words[] = {next_, trials_, in_trial_ ? 1 : 0, finished_ ? 1 : 0};
    return fnv1a64(words, sizeof(words), h);
  }

 private:
  Params params_{};
  int length_ = K;
  Jacobian J_;
  std::array<Jacobian, K> jmin_;
  std::array<Jacobian, K> jmax_;
  DesiredTrajectory<S, N, K> trajectory_{};
  Vec<S, N> x_prev_;
  Vec<S, M> q_prev_;
  int next_ = 0;
  int trials_ = 0;
  bool in_trial_ = false;
  bool finished_ = false;
  Summary summary_{};
};

}  // namespace ilc
