// Parameters of the ILC neural-network controller (configuration, not state).
// Defaults are the paper's visual-servoing values (section 5) where the paper
// gives one: K2 = 3, F = 10, F_J = 2, eps_M = 3e-4, eps_D = 3e-5,
// eps_f = 5e-7, one-step-ahead on, generalising initialisation on.
//
// Two forms with the same fields and one validation rule:
//   IlcParams       what users fill in: the two per-coordinate vectors (eps_f,
//                   k1) are Eigen vectors;
//   IlcModelParams  what a model stores (ilc_model.hpp): the same with
//                   std::array, a literal type, so that a model can be built
//                   at compile time and placed in flash.
// Both derive the scalar fields (and their defaults) from IlcScalarParams.
#pragma once

#include <array>
#include <cmath>

#include "ilc/core/finite.hpp"
#include "ilc/core/learning_laws.hpp"
#include "ilc/core/least_norm_solver.hpp"
#include "ilc/core/status.hpp"

namespace ilc {

// How the rows of a new part of the segment are initialised when a trained
// segment is extended (paper section 5: "generalisation" as in CMAC).
enum class Generalisation : unsigned char {
  kNone,                       // rows past the trained end keep their values
  kAverageVelocity,            // paper: xdot_d_hat := mean over the last `window` trained rows
  kAverageVelocityAndWeights,  // also W_f, W_l := those of the last trained row (beyond the paper)
  // Beyond the paper: xdot_d_hat(r) := v_d(r) + mean over the window of
  // (xdot_d_hat - v_d), where v_d(r) is the desired trajectory's own velocity
  // for row r (IlcController::desired_velocity). The new rows keep the shape
  // of the demonstration's velocity ahead and carry over only the correction
  // learned at the end of the trained part. Needs sample_period > 0.
  kDesiredVelocityOffset,
};

// What the laws (9)/(11)/(13) learn from at sample k (d = learning_lead).
enum class LearningSignal : unsigned char {
  // eps = e_delta(k) - innovation_pole * e_delta(k-1); innovation_pole = 0 is
  // the paper's law.
  kInnovationPole,
  // eps = e_delta(k) - e_delta(k-1) + tau * w(k-1-d), w = G_hat u_c the
  // nominal image velocity of the correction part of the command (the K e and
  // one-step-ahead F(0) e_delta terms) issued at sample k-1-d, the first
  // command whose effect reaches e(k). It is the part of the error change that
  // the controller's own corrections do not explain, i.e. what the row's
  // feed-forward got wrong; with a scalar loop e(k) ~ (1 - tau K) e(k-1) + ...
  // it is the innovation with pole b = 1 - tau K, but it needs no pole to be
  // chosen and follows any correction gain or delay. Needs
  // sample_period > 0.
  kClosedLoop,
  // The closed-loop signal in joint space (position-domain learning). The
  // error of each sample is mapped into the joints through that sample's
  // row, dq(k) = G_hat(k)^+ e_delta(k), and the change the corrections do
  // not explain is mapped back through the row r - 1 whose command caused it:
  //   eps = G_hat(r-1) (dq(k) - dq(k-1) + tau u_c(k-1-d)),  r = k - d.
  // With G_hat(r-1)^+ G_hat(r-1) = I the joint motion a row learns is
  // dq(k) - dq(k-1) (+ the corrections'), so over the rows the learned joint
  // positions add up to dq(k): each sample's error is corrected where it was
  // measured, by a Newton step in joint space. The closed-loop signal's
  // image-space change instead adds up through a G_hat^+ that varies along
  // the trajectory: in the weakly seen direction (depth) G_hat^+ is large and
  // turns fast, so the image noise of every earlier sample is integrated into
  // the joint positions instead of cancelling (measured on the real cell: it
  // sets a noise floor of several mm). Needs sample_period > 0.
  kJointSpace,
};

// Largest learning lead d (samples); the controller keeps d + 2 samples of history.
inline constexpr int kMaxLearningLead = 6;

namespace detail {

// sqrt(sum of squares) of v[0..n) with the summation order of Eigen 3.4's
// norm() under EIGEN_DONT_VECTORIZE: pairwise halves (its completely unrolled
// reduction) while the reduction's cost 3n - 1 is within Eigen's unrolling
// limit of 110, a left-to-right loop beyond. Usable at compile time, so the
// validation below gives the same verdict for both parameter forms.
template <typename S, typename V>
constexpr S pairwise_sum_of_squares(const V& v, int start, int n) noexcept {
  if (n == 1) return v[start] * v[start];
  const int h = n / 2;
  return pairwise_sum_of_squares<S>(v, start, h) + pairwise_sum_of_squares<S>(v, start + h, n - h);
}
template <typename S, int N, typename V>
constexpr S eigen_order_norm(const V& v) noexcept {
  S s = S(0);
  if constexpr (3 * N - 1 <= 110) {
    s = pairwise_sum_of_squares<S>(v, 0, N);
  } else {
    s = v[0] * v[0];
    for (int j = 1; j < N; ++j) s += v[j] * v[j];
  }
  return std::sqrt(s);
}

}  // namespace detail

// The scalar parameters and their defaults (see IlcParams for eps_f and k1).
template <typename S, typename Kernel>
struct IlcScalarParams {
  // --- the paper's law (the defaults are its values) ---
  S eps_m = S(3e-4);                               // permitted region Omega_M
  S eps_d = S(3e-5);                               // desired region Omega_D
  S k2 = S(3);                                     // K_2 of (6)/(24)
  LearningGains<Kernel> gains{};                   // F, F_f, F_l (kernel parameters)
  bool one_step_ahead = true;                      // section 5 modification of (9)
  Generalisation generalisation = Generalisation::kAverageVelocity;
  int generalisation_window = 6;                   // rows averaged (paper: t = 1.2 .. 1.3 s)
  int length = 0;                                  // samples in the trajectory (0: use K)
  int initial_segment_end = -1;                    // first segment end (-1: length - 1, the paper's whole trajectory)
  // --- beyond the paper (numerics, and the options a real cell's configuration uses:
  // tools/experiment/*.conf, docs/experiment.md); every default is the paper's law bit for bit ---
  // Relative damping of the least-norm solve: a numerical guard, ~16 eps by default.
  S solver_damping = default_solver_damping<S>();  // see least_norm_solver.hpp
  // The one-step-ahead correction term is one_step_ahead_correction * F(0)
  // e_delta (1: the paper's). Beyond the paper, < 1 keeps the one-step-ahead
  // feed-forward (xdot_d_hat(k+1), the row whose command the error of k+1+d
  // shows) but decouples the correction gain from the learning gain: with
  // learning gains tau F near 1 (averaging schedules) F(0) e_delta would be a
  // dead-beat correction, unstable with two samples of loop delay. 0..1.
  S one_step_ahead_correction = S(1);
  // Innovation learning (beyond the paper; 0 = the paper's laws). The laws
  // (9)/(11)/(13) learn from
  //   eps(k, i) = e_delta(k, i) - innovation_pole * e_delta(k-1, i)
  // instead of e_delta(k, i) (e_delta(-1, i) = 0 at every trial's start).
  // With a pole b of the nominal closed loop, e(k) ~ b e(k-1) + (what row k's
  // feed-forward got wrong), so eps is the part of the error that row k is
  // responsible for; the part inherited from earlier samples, which the
  // feedback removes on its own, is not learned again at every later row.
  // That takes most of the cross-talk between rows out of the trial-to-trial
  // iteration (a D-type flavour of ILC; the paper's section 3 mentions D-type
  // learning). On the visual-servoing experiment it turns "converges, then
  // drifts away" into a fall to a far lower error (docs/experiment.md).
  // Deadzone: both terms are deadzone errors (4), so when every sample is
  // inside the band nothing is learned, as in the paper. Transiently, with
  // b > 0, a row whose own error is inside the band but whose predecessor's
  // is not learns -b e_delta(k-1): it gives back the part it was credited for.
  // (Zeroing eps there instead was measured to be less robust:
  // docs/experiment.md.) 0 <= innovation_pole < 1.
  S innovation_pole = S(0);

  // tau [s], the sample period. Needed by LearningSignal::kClosedLoop and kJointSpace
  // and Generalisation::kDesiredVelocityOffset; 0 = unknown.
  S sample_period = S(0);
  // Delay-aware learning (the ILC lead). With a loop delay of d samples
  // (camera latency plus the CANopen cycle: the set-point computed at sample k
  // acts from the next SYNC, the camera reports an older frame) the command of
  // sample k first shows in the error at k + 1 + d. Row k - d then learns at
  // sample k, from e(k), with its own phi(k-d) and u(k-d-1): each row is paired
  // with the error its own command caused. 0 <= learning_lead <= kMaxLearningLead.
  int learning_lead = 0;
  LearningSignal learning_signal = LearningSignal::kInnovationPole;
  // (The in-flight prediction, a separately damped correction solve and a
  // floor of the decreasing gains were options here; no configuration used
  // them and they were removed: docs/experiment.md, "The real cell".)
  // Decreasing gains (learning_gain_schedule.hpp): the laws' gains are scaled
  // per row by 1 / (1 + gain_decay * n), n = trials the row has
  // learned in; the correction terms, (K1 + K2) e and the one-step-ahead
  // F(0) e_delta, by 1 / (1 + correction_decay * n), n of the row whose
  // feed-forward the command uses (strong correction where the feed-forward is
  // new, weak where it has been learned, so that measurement noise is not fed
  // back at full gain: with three samples of loop delay a correction gain
  // g = tau K passes about g / (2 - g) of the noise power into the motion).
  S gain_decay = S(0);
  S correction_decay = S(0);
  // A zero-phase low-pass of what each trial learned (beyond the paper; 0 =
  // off). At the trial boundary (end_trial, O(K n) work, outside step()) the
  // trial's increments of xdot_d_hat along the rows that learned, Delta(r),
  // pass a second-order Butterworth low-pass forward and then backward (no
  // phase, |H|^2 of the Butterworth: -6 dB at the cutoff), and each row keeps
  // xdot_d_hat(r, i-1) + LP(Delta)(r). White measurement noise learned in a
  // trial is spread over the whole band; the desired image velocity lies
  // almost entirely below 1 Hz, so a cutoff of a few Hz keeps the signal and
  // drops most of the noise (at 2 Hz and tau = 20 ms about 7 % of it is kept).
  // Cutoff in Hz, 0 < trial_filter_hz < 0.25 / sample_period (half the
  // Nyquist frequency). Needs sample_period > 0 and a kernel without state
  // (the constant kernel): the filter changes the learned values after the
  // kernel has seen them. Only xdot_d_hat is filtered: with F_f = F_J = 0 (no
  // W_f or W_l learning) nothing else integrates the filter's residual.
  S trial_filter_hz = S(0);

  constexpr IlcScalarParams() noexcept { set_constant_gains(S(10), S(0), S(2)); }

  // Convenience for kernels whose Params has a `gain` field.
  constexpr void set_constant_gains(S f, S f_f, S f_l) noexcept {
    gains.velocity.gain = f;
    gains.f_weights.gain = f_f;
    gains.g_weights.gain = f_l;
  }
};

// Check everything; `max_length` is the table's K. P is IlcParams or
// IlcModelParams (eps_f and k1 indexable with operator()).
template <int N, typename Kernel, typename P>
constexpr Status validate_ilc_params(const P& p, int max_length) noexcept {
  using S = decltype(p.eps_m);
  for (int j = 0; j < N; ++j) {
    if (!is_finite(p.eps_f(j)) || !(p.eps_f(j) > S(0))) return Status::kInvalidParameter;
    if (!is_finite(p.k1(j)) || p.k1(j) < S(0)) return Status::kInvalidParameter;
  }
  if (!is_finite(p.eps_m) || !is_finite(p.eps_d) || !(p.eps_d > S(0)) || !(p.eps_m > p.eps_d))
    return Status::kInvalidParameter;
  // Omega_D must be larger than the deadzone (section 4): eps_D > ||eps_f||.
  if (!(p.eps_d > detail::eigen_order_norm<S, N>(p.eps_f))) return Status::kInvalidParameter;
  if (!is_finite(p.k2) || p.k2 < S(0)) return Status::kInvalidParameter;
  if (!Kernel::valid(p.gains.velocity) || !Kernel::valid(p.gains.f_weights) || !Kernel::valid(p.gains.g_weights))
    return Status::kInvalidParameter;
  if (p.generalisation_window < 1) return Status::kInvalidParameter;
  const int len = p.length == 0 ? max_length : p.length;
  if (len < 2 || len > max_length) return Status::kInvalidParameter;
  if (p.initial_segment_end != -1 && (p.initial_segment_end < 1 || p.initial_segment_end > len - 1))
    return Status::kInvalidParameter;
  if (!is_finite(p.solver_damping) || p.solver_damping < S(0)) return Status::kInvalidParameter;
  if (!is_finite(p.innovation_pole) || p.innovation_pole < S(0) || !(p.innovation_pole < S(1)))
    return Status::kInvalidParameter;
  if (!is_finite(p.sample_period) || p.sample_period < S(0)) return Status::kInvalidParameter;
  if (p.learning_lead < 0 || p.learning_lead > kMaxLearningLead || p.learning_lead > len - 2)
    return Status::kInvalidParameter;
  if (p.learning_signal != LearningSignal::kInnovationPole && p.learning_signal != LearningSignal::kClosedLoop &&
      p.learning_signal != LearningSignal::kJointSpace)
    return Status::kInvalidParameter;
  if (p.generalisation != Generalisation::kNone && p.generalisation != Generalisation::kAverageVelocity &&
      p.generalisation != Generalisation::kAverageVelocityAndWeights &&
      p.generalisation != Generalisation::kDesiredVelocityOffset)
    return Status::kInvalidParameter;
  const bool needs_tau = p.learning_signal != LearningSignal::kInnovationPole ||
                         p.generalisation == Generalisation::kDesiredVelocityOffset;
  if (needs_tau && !(p.sample_period > S(0))) return Status::kInvalidParameter;
  if (!is_finite(p.gain_decay) || p.gain_decay < S(0) || !is_finite(p.correction_decay) || p.correction_decay < S(0))
    return Status::kInvalidParameter;
  if (!is_finite(p.one_step_ahead_correction) || p.one_step_ahead_correction < S(0) ||
      p.one_step_ahead_correction > S(1))
    return Status::kInvalidParameter;
  if (!is_finite(p.trial_filter_hz) || p.trial_filter_hz < S(0)) return Status::kInvalidParameter;
  if (p.trial_filter_hz > S(0)) {
    if (!(p.sample_period > S(0)) || !(p.trial_filter_hz * p.sample_period < S(0.25)))
      return Status::kInvalidParameter;
    if (Kernel::kStatePerElement != 0) return Status::kInvalidParameter;
  }
  return Status::kOk;
}

// n values indexable like an Eigen vector (v(j)), a literal type.
template <typename S, int N>
struct ParamVector {
  std::array<S, N> v{};
  constexpr S& operator()(int j) noexcept { return v[static_cast<std::size_t>(j)]; }
  constexpr const S& operator()(int j) const noexcept { return v[static_cast<std::size_t>(j)]; }
  constexpr const S& operator[](int j) const noexcept { return v[static_cast<std::size_t>(j)]; }
  constexpr void setConstant(S x) noexcept { v.fill(x); }
  constexpr const S* data() const noexcept { return v.data(); }
  constexpr bool operator==(const ParamVector&) const noexcept = default;
};

template <typename S, int N, typename Kernel>
struct IlcParams;

// The stored form (literal type): a model's parameters, built at compile time
// for a constant model, or converted from IlcParams.
template <typename S, int N, typename Kernel>
struct IlcModelParams : IlcScalarParams<S, Kernel> {
  ParamVector<S, N> eps_f = constant(S(5e-7));  // deadzone widths, eq. (4)
  ParamVector<S, N> k1{};                       // diagonal K_1 of (6)

  constexpr IlcModelParams() noexcept = default;
  // Field by field, exact.
  explicit IlcModelParams(const IlcParams<S, N, Kernel>& p) noexcept : IlcScalarParams<S, Kernel>(p) {
    for (int j = 0; j < N; ++j) {
      eps_f(j) = p.eps_f(j);
      k1(j) = p.k1(j);
    }
  }
  constexpr Status validate(int max_length) const noexcept { return validate_ilc_params<N, Kernel>(*this, max_length); }

 private:
  static constexpr ParamVector<S, N> constant(S x) noexcept {
    ParamVector<S, N> r{};
    r.setConstant(x);
    return r;
  }
};

// What users fill in (the defaults are the paper's).
template <typename S, int N, typename Kernel>
struct IlcParams : IlcScalarParams<S, Kernel> {
  Vec<S, N> eps_f = Vec<S, N>::Constant(S(5e-7));  // deadzone widths, eq. (4)
  Vec<S, N> k1 = Vec<S, N>::Zero();                // diagonal K_1 of (6)

  IlcParams() = default;
  // Field by field, exact.
  explicit IlcParams(const IlcModelParams<S, N, Kernel>& p) noexcept : IlcScalarParams<S, Kernel>(p) {
    for (int j = 0; j < N; ++j) {
      eps_f(j) = p.eps_f(j);
      k1(j) = p.k1(j);
    }
  }

  // Check everything; `max_length` is the table's K.
  Status validate(int max_length) const noexcept { return validate_ilc_params<N, Kernel>(*this, max_length); }
};

}  // namespace ilc
