// Parameters of the ILC neural-network controller (configuration, not state).
// Defaults are the paper's visual-servoing values (section 5) where the paper
// gives one: K2 = 3, F = 10, F_J = 2, eps_M = 3e-4, eps_D = 3e-5,
// eps_f = 5e-7, one-step-ahead on, generalising initialisation on.
#pragma once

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
  // chosen and follows any correction gain, damping or delay. Needs
  // sample_period > 0.
  kClosedLoop,
};

// Largest learning lead d (samples); the controller keeps d + 2 samples of history.
inline constexpr int kMaxLearningLead = 6;

template <typename S, int N, typename Kernel>
struct IlcParams {
  Vec<S, N> eps_f = Vec<S, N>::Constant(S(5e-7));  // deadzone widths, eq. (4)
  S eps_m = S(3e-4);                               // permitted region Omega_M
  S eps_d = S(3e-5);                               // desired region Omega_D
  Vec<S, N> k1 = Vec<S, N>::Zero();                // diagonal K_1 of (6)
  S k2 = S(3);                                     // K_2 of (6)/(24)
  LearningGains<Kernel> gains{};                   // F, F_f, F_l (kernel parameters)
  bool one_step_ahead = true;                      // section 5 modification of (9)
  Generalisation generalisation = Generalisation::kAverageVelocity;
  int generalisation_window = 6;                   // rows averaged (paper: t = 1.2 .. 1.3 s)
  int length = 0;                                  // samples in the trajectory (0: use K)
  int initial_segment_end = -1;                    // first segment end (-1: length - 1)
  S solver_damping = default_solver_damping<S>();  // see least_norm_solver.hpp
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

  // --- options for a real cell (beyond the paper; the defaults are the paper's law bit for bit) ---
  // tau [s], the sample period. Needed by LearningSignal::kClosedLoop,
  // predict_in_flight and Generalisation::kDesiredVelocityOffset; 0 = unknown.
  S sample_period = S(0);
  // Delay-aware learning (the ILC lead). With a loop delay of d samples
  // (camera latency plus the CANopen cycle: the set-point computed at sample k
  // acts from the next SYNC, the camera reports an older frame) the command of
  // sample k first shows in the error at k + 1 + d. Row k - d then learns at
  // sample k, from e(k), with its own phi(k-d) and u(k-d-1): each row is paired
  // with the error its own command caused. 0 <= learning_lead <= kMaxLearningLead.
  int learning_lead = 0;
  LearningSignal learning_signal = LearningSignal::kInnovationPole;
  // The correction terms act on the error predicted d samples ahead,
  //   e_p(k) = e(k) - tau * sum_{j=1..d} w(k-j),
  // i.e. minus the corrections already commanded but not yet visible (a Smith
  // predictor for the correction part; the feed-forward needs none because it
  // is learned with the lead). Without it the correction loop sees d extra
  // samples of delay. Needs learning_lead > 0 and sample_period > 0.
  bool predict_in_flight = false;
  // The guard for the directions the camera barely sees. < 0: the whole
  // command is one least-norm solve (6)/(24), as in the paper. >= 0: the
  // correction terms are solved separately with this relative damping (see
  // least_norm_solver.hpp): u = G^+ v_ff + G_damped^+ (K e + F(0) e_delta).
  // Damped least squares attenuates directions whose singular value lies far
  // below the mean, where G_hat^+ turns image noise into large joint
  // velocities; the learned feed-forward keeps the undamped inverse. The
  // floor: a direction with singular value sigma is corrected with gain
  // sigma^2 / (sigma^2 + lambda), lambda = correction_damping * trace(G^T G) / m.
  S correction_damping = S(-1);
  // Decreasing gains (learning_gain_schedule.hpp): the laws' gains are scaled
  // per row by max(gain_floor, 1 / (1 + gain_decay * n)), n = trials the row has
  // learned in; the one-step-ahead F(0) e_delta term by 1 / (1 + correction_decay * n)
  // (strong correction where the feed-forward is new, weak where it has been
  // learned, so that measurement noise is not fed back at full gain).
  S gain_decay = S(0);
  S gain_floor = S(0);
  S correction_decay = S(0);

  IlcParams() {
    set_constant_gains(S(10), S(0), S(2));
  }

  // Convenience for kernels whose Params has a `gain` field.
  void set_constant_gains(S f, S f_f, S f_l) {
    gains.velocity.gain = f;
    gains.f_weights.gain = f_f;
    gains.g_weights.gain = f_l;
  }

  // Check everything; `max_length` is the table's K.
  Status validate(int max_length) const noexcept {
    for (int j = 0; j < N; ++j) {
      if (!is_finite(eps_f(j)) || !(eps_f(j) > S(0))) return Status::kInvalidParameter;
      if (!is_finite(k1(j)) || k1(j) < S(0)) return Status::kInvalidParameter;
    }
    if (!is_finite(eps_m) || !is_finite(eps_d) || !(eps_d > S(0)) || !(eps_m > eps_d)) return Status::kInvalidParameter;
    // Omega_D must be larger than the deadzone (section 4): eps_D > ||eps_f||.
    if (!(eps_d > eps_f.norm())) return Status::kInvalidParameter;
    if (!is_finite(k2) || k2 < S(0)) return Status::kInvalidParameter;
    if (!Kernel::valid(gains.velocity) || !Kernel::valid(gains.f_weights) || !Kernel::valid(gains.g_weights))
      return Status::kInvalidParameter;
    if (generalisation_window < 1) return Status::kInvalidParameter;
    const int len = length == 0 ? max_length : length;
    if (len < 2 || len > max_length) return Status::kInvalidParameter;
    if (initial_segment_end != -1 && (initial_segment_end < 1 || initial_segment_end > len - 1))
      return Status::kInvalidParameter;
    if (!is_finite(solver_damping) || solver_damping < S(0)) return Status::kInvalidParameter;
    if (!is_finite(innovation_pole) || innovation_pole < S(0) || !(innovation_pole < S(1)))
      return Status::kInvalidParameter;
    if (!is_finite(sample_period) || sample_period < S(0)) return Status::kInvalidParameter;
    if (learning_lead < 0 || learning_lead > kMaxLearningLead || learning_lead > len - 2) return Status::kInvalidParameter;
    if (learning_signal != LearningSignal::kInnovationPole && learning_signal != LearningSignal::kClosedLoop)
      return Status::kInvalidParameter;
    if (generalisation != Generalisation::kNone && generalisation != Generalisation::kAverageVelocity &&
        generalisation != Generalisation::kAverageVelocityAndWeights &&
        generalisation != Generalisation::kDesiredVelocityOffset)
      return Status::kInvalidParameter;
    const bool needs_tau = learning_signal == LearningSignal::kClosedLoop || predict_in_flight ||
                           generalisation == Generalisation::kDesiredVelocityOffset;
    if (needs_tau && !(sample_period > S(0))) return Status::kInvalidParameter;
    if (predict_in_flight && learning_lead < 1) return Status::kInvalidParameter;
    if (!is_finite(correction_damping)) return Status::kInvalidParameter;  // < 0 means off
    if (!is_finite(gain_decay) || gain_decay < S(0) || !is_finite(gain_floor) || gain_floor < S(0) ||
        gain_floor > S(1) || !is_finite(correction_decay) || correction_decay < S(0))
      return Status::kInvalidParameter;
    return Status::kOk;
  }
};

}  // namespace ilc
