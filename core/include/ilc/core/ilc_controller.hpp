// The repetitive segmented-training ILC neural-network controller.
//
//   IlcController<S, N, M, K, Basis, Kernel>
//     S      float or double
//     N      state/feature dimension n       (visual servoing: 8 image coordinates)
//     M      input dimension m                (6 joint velocities)
//     K      maximum samples per trajectory   (5 s at 20 ms: 251)
//     Basis  phi(t,x) policy, e.g. TaylorBasis<S,N> (L = N+1) or GaussianRbfBasis
//     Kernel learning-kernel policy, ConstantKernel<S> (paper) or FirstOrderKernel<S>
//
// Configuration ("model", set before training, validated): parameters
// (ilc_params.hpp), the desired trajectory x_d(k), per-row parameter bounds,
// initial row weights. State ("data"): the local-network table, the kernels'
// per-element state, the segmented-training bookkeeping and the trial cursor.
//
// Per trial:   begin_trial();  for k = 0, 1, ...: step(k, x(k), out) until
//              out.trial_finished;  end_trial(summary).
// step() is the per-sample path: fixed work, no allocation, no I/O, no
// virtual calls, no exceptions. It computes, for sample k of trial i
// (d = learning_lead, 0 in the paper):
//   e        = x_d(k) - x
//   if ||e|| > eps_M: the trial stops here (segment cut), u = 0, nothing learned
//   e_delta  = deadzone(e)                                     eq. (4)
//   phi      = Basis(x_d(k), x)
//   eps      = e_delta - b e_delta(k-1)                         innovation (b = 0: paper)
//           or e_delta - e_delta(k-1) + tau w(k-1-d)            closed-loop signal (ilc_params.hpp)
//   row k-d <- bounded laws (18)-(20) with eps, phi(k-d), u(k-d-1,i), gains x schedule
//   e_p      = e   or   e - tau sum_{j=1..d} w(k-j)              in-flight prediction
//   v        = xdot_d_hat(k+1, i-1) + F(0) e_delta(e_p)        one-step-ahead (section 5)
//           or xdot_d_hat(k, i)                                 plain (9)
//   u        = G_hat(k)^+ (v - W_f(k) phi + K1 e_p + K2 e_p)    eq. (6)/(24)
//              (with correction_damping >= 0 the correction terms get their
//               own damped solve; w(k) = G_hat(k) u_correction)
// and at the segment's last sample learns and returns u = 0 (trial finished).
// Every rejected call returns a Status and leaves all state bit-for-bit
// unchanged; every call that returns kOk leaves finite state and finite
// outputs. For that: x and x_d must be within magnitude_limit.hpp's limit
// (else kOutOfRange), so e and ||e|| are finite; bounds follow
// parameter_bounds.hpp's rule, so projections are finite; and every row a step
// commits, the last sample's included, is checked finite first (else kOverflow:
// huge gains or weights).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "ilc/core/deadzone.hpp"
#include "ilc/core/desired_trajectory.hpp"
#include "ilc/core/ilc_params.hpp"
#include "ilc/core/learning_gain_schedule.hpp"
#include "ilc/core/learning_laws.hpp"
#include "ilc/core/least_norm_solver.hpp"
#include "ilc/core/local_network_table.hpp"
#include "ilc/core/magnitude_limit.hpp"
#include "ilc/core/parameter_bounds.hpp"
#include "ilc/core/projection.hpp"
#include "ilc/core/sample_history.hpp"
#include "ilc/core/segmented_training.hpp"
#include "ilc/core/state_hash.hpp"
#include "ilc/core/status.hpp"
#include "ilc/core/training_events.hpp"

namespace ilc {

template <typename S, int M>
struct IlcStepOutput {
  Vec<S, M> command = Vec<S, M>::Zero();  // u(k): joint-velocity set-point for [k, k+1)
  S error_norm = S(0);                    // ||e(k)||
  bool trial_finished = false;            // no further step() in this trial
  bool stopped = false;                   // finished because ||e|| > eps_M (segment cut at k)
};

template <typename S, int N, int M, int K, typename Basis, typename Kernel>
  requires ControllerScalar<S> && std::is_same_v<typename Basis::Scalar, S> &&
           std::is_same_v<typename Kernel::Scalar, S> && (Basis::kStateDim == N)
class IlcController {
 public:
  static constexpr int kN = N;
  static constexpr int kM = M;
  static constexpr int kL = Basis::kLength;
  static constexpr int kK = K;
  using Scalar = S;
  using Layout = LocalNetworkLayout<N, M, kL>;
  using Params = IlcParams<S, N, Kernel>;
  using BasisParams = typename Basis::Params;
  using Row = RowWeights<S, N, M, kL>;
  using Table = LocalNetworkTable<S, N, M, kL, K, Kernel::kStatePerElement>;
  using Bounds = ParameterBounds<S, N, M, kL, K>;
  using Trajectory = DesiredTrajectory<S, N, K>;
  using StepOutput = IlcStepOutput<S, M>;
  using Summary = TrialSummary<S>;
  using Training = SegmentedTraining<S>;
  static constexpr int kWeights = Layout::kWeights;
  using History = SampleHistory<S, N, M, kL, kMaxLearningLead + 2>;

  IlcController() noexcept {
    training_.reset(K, K - 1);
  }

  // --- configuration (only between trials) --------------------------------

  // Validates and applies parameters; resets the segmented training (segment
  // = initial_segment_end) but keeps the table. Rejected -> nothing changes.
  Status configure(const Params& p, const BasisParams& bp = BasisParams{}) noexcept {
    if (training_.phase() != Training::Phase::kIdle) return Status::kOutOfOrder;
    const Status s = p.validate(K);
    if (!ok(s)) return s;
    if (!Basis::valid(bp)) return Status::kInvalidParameter;
    params_ = p;
    basis_ = bp;
    const int len = p.length == 0 ? K : p.length;
    training_.reset(len, p.initial_segment_end == -1 ? len - 1 : p.initial_segment_end);
    u_prev_.setZero();
    ed_prev_.setZero();
    history_.clear();
    last_learned_ = -1;
    return Status::kOk;
  }

  Status set_desired(int k, const Vec<S, N>& x_d) noexcept {
    if (training_.phase() != Training::Phase::kIdle) return Status::kOutOfOrder;
    return trajectory_.set(k, x_d);
  }

  // Sets row k's bounds and projects the row's current weights into them.
  Status set_row_bounds(int k, const Row& lower, const Row& upper) noexcept {
    if (training_.phase() != Training::Phase::kIdle) return Status::kOutOfOrder;
    const Status s = bounds_.set(k, lower, upper);
    if (!ok(s)) return s;
    S* w = table_.row(k);
    for (int e = 0; e < kWeights; ++e) w[e] = project(w[e], bounds_.lower(k)[e], bounds_.upper(k)[e]);
    return Status::kOk;
  }

  // Sets row k's weights (must be finite and inside the row's bounds) and
  // clears its kernel state.
  Status set_row_weights(int k, const Row& w) noexcept {
    if (training_.phase() != Training::Phase::kIdle) return Status::kOutOfOrder;
    if (k < 0 || k >= K) return Status::kSampleOutOfRange;
    std::array<S, kWeights> flat{};
    w.to_flat(flat.data());
    for (int e = 0; e < kWeights; ++e)
      if (!is_finite(flat[static_cast<std::size_t>(e)])) return Status::kNonFiniteInput;
    if (!bounds_.contains(k, flat.data())) return Status::kOutsideBounds;
    S* row = table_.row(k);
    for (int e = 0; e < kWeights; ++e) row[e] = flat[static_cast<std::size_t>(e)];
    S* st = table_.kernel_state(k);
    for (int e = 0; e < kWeights * Kernel::kStatePerElement; ++e) st[e] = S(0);
    trials_learned_[static_cast<std::size_t>(k)] = 0;
    return Status::kOk;
  }

  // --- trials ---------------------------------------------------------------

  Status begin_trial() noexcept {
    if (training_.phase() != Training::Phase::kIdle) return Status::kOutOfOrder;
    if (!trajectory_.complete(training_.length())) return Status::kNotReady;
    training_.begin_trial();
    u_prev_.setZero();
    ed_prev_.setZero();
    history_.clear();
    last_learned_ = -1;
    return Status::kOk;
  }

  // The per-sample step. See the file comment.
  Status step(int k, const Vec<S, N>& x, StepOutput& out) noexcept {
    if (training_.phase() == Training::Phase::kIdle) return Status::kOutOfOrder;
    if (k < 0 || k >= training_.length()) return Status::kSampleOutOfRange;
    if (k > training_.segment_end()) return Status::kSampleOutsideSegment;
    if (training_.phase() != Training::Phase::kInTrial || k != training_.next_sample()) return Status::kOutOfOrder;
    if (!all_finite(x)) return Status::kNonFiniteInput;
    if (!all_within_magnitude_limit(x)) return Status::kOutOfRange;

    const Vec<S, N> xd = trajectory_.at(k);
    const Vec<S, N> e = xd - x;
    const S norm = e.norm();
    StepOutput o;
    o.error_norm = norm;

    if (norm > params_.eps_m) {  // left Omega_M: stop, cut, learn nothing here
      training_.record_cut(k, norm);
      o.trial_finished = true;
      o.stopped = true;
      out = o;
      return Status::kOk;
    }

    const Vec<S, N> ed = deadzone_error<S, N>(e, params_.eps_f);
    Vec<S, kL> phi;
    Basis::evaluate(basis_, xd, x, phi);
    const int d = params_.learning_lead;
    const int r = k - d;  // the row whose command this error is the first to show (d = 0: row k)
    // With a lead, e(d) comes before any command has acted (the first one,
    // u(0), reaches e(d+1)), so row 0 has nothing to learn from; rows
    // 1 .. K-1-d learn. With d = 0 every row learns, as in the paper.
    const bool learns = r >= (d > 0 ? 1 : 0);

    // New row r (and kernel state) computed aside; committed only on success.
    std::array<S, Table::kRowScalars> row{};
    if (learns) {
      const S* cur = table_.row(r);
      for (int i = 0; i < Table::kRowScalars; ++i) row[static_cast<std::size_t>(i)] = cur[i];
      // Both errors are deadzone errors, so once every sample is inside the
      // band nothing is learned any more, as in the paper (see ilc_params.hpp).
      // The previous error counts only if the previous row could learn from
      // it: under a lead, e(d) precedes every command, and subtracting it
      // would leave that initial offset in the trajectory for good. (With
      // d = 0, e_delta(-1) = 0 at the trial's start, as before.)
      const bool previous_counts = d == 0 || r >= 2;
      Vec<S, N> signal;
      if (params_.learning_signal == LearningSignal::kClosedLoop) {
        signal = previous_counts ? Vec<S, N>(ed - ed_prev_) : ed;
        signal += params_.sample_period * history_.correction_velocity(k - 1 - d);
      } else if (previous_counts) {
        signal = ed - params_.innovation_pole * ed_prev_;
      } else {
        signal = ed;
      }
      const Vec<S, kL> phi_r = d == 0 ? phi : history_.phi(r);
      const Vec<S, M> u_r = d == 0 ? u_prev_ : history_.command(r - 1);
      const LearningGains<Kernel> gains = scheduled_gains(r);
      apply_learning_laws<Kernel, N, M, kL>(gains, signal, phi_r, u_r, bounds_.lower(r), bounds_.upper(r), row.data(),
                                             row.data() + kWeights);
    }

    const bool last = k == training_.segment_end();
    Vec<S, N> w = Vec<S, N>::Zero();  // nominal image velocity of the correction part
    if (!last) {
      // Row k's weights as they are now: just learned when d = 0, else from
      // the last trial in which row k learned.
      const S* row_k = d == 0 ? row.data() : table_.row(k);
      const Eigen::Map<const Vec<S, N>> xdh_k(row_k + Layout::kVelocityOffset);
      const Eigen::Map<const Mat<S, N, kL>> wf_k(row_k + Layout::kWfOffset);
      Mat<S, N, M> G;
      for (int l = 0; l < N; ++l) {
        const Eigen::Map<const Mat<S, kL, M>> wl(row_k + Layout::wl_offset(l));
        G.row(l).noalias() = phi.transpose() * wl;
      }
      Vec<S, N> e_c = e;  // the error the correction terms act on
      if (params_.predict_in_flight)
        for (int j = 1; j <= d; ++j) e_c -= params_.sample_period * history_.correction_velocity(k - j);
      const Vec<S, N> ed_c = params_.predict_in_flight ? deadzone_error<S, N>(e_c, params_.eps_f) : ed;
      const S f0 = correction_factor(k + 1) * Kernel::f0(params_.gains.velocity);
      Vec<S, M> u;
      if (!split_solve()) {  // the paper's single solve, operation for operation
        Vec<S, N> v;
        if (params_.one_step_ahead) {
          v = table_.xdot_d_hat(k + 1) + f0 * ed;
        } else {
          v = xdh_k;
        }
        v -= wf_k * phi;
        for (int j = 0; j < N; ++j) v(j) += (params_.k1(j) + params_.k2) * e(j);
        const Status s = least_norm_solve<S, N, M>(G, v, params_.solver_damping, u);
        if (!ok(s)) return s;  // nothing committed
      } else {
        Vec<S, N> v_ff = params_.one_step_ahead ? Vec<S, N>(table_.xdot_d_hat(k + 1)) : Vec<S, N>(xdh_k);
        v_ff -= wf_k * phi;
        Vec<S, N> c;
        for (int j = 0; j < N; ++j)
          c(j) = (params_.k1(j) + params_.k2) * e_c(j) + (params_.one_step_ahead ? f0 * ed_c(j) : S(0));
        Vec<S, M> u_ff;
        Vec<S, M> u_c;
        Status s = least_norm_solve<S, N, M>(G, v_ff, params_.solver_damping, u_ff);
        if (!ok(s)) return s;  // nothing committed
        const S damping_c = params_.correction_damping >= S(0) ? params_.correction_damping : params_.solver_damping;
        s = least_norm_solve<S, N, M>(G, c, damping_c, u_c);
        if (!ok(s)) return s;
        u = u_ff + u_c;
        w.noalias() = G * u_c;
      }
      o.command = u;
    }

    if (learns) {
      if (!all_finite_fixed_work(row.data(), Table::kRowScalars)) return Status::kOverflow;  // nothing committed
      S* dst = table_.row(r);
      for (int i = 0; i < Table::kRowScalars; ++i) dst[i] = row[static_cast<std::size_t>(i)];
      last_learned_ = r;
    }
    history_.push(k, o.command, phi, w);
    u_prev_ = o.command;
    ed_prev_ = ed;
    training_.record_sample(k, norm, params_.eps_d);
    o.trial_finished = last;
    out = o;
    return Status::kOk;
  }

  // Closes the trial (also an unfinished one: then it is reported aborted and
  // the segment is left as it was), applies the segment cut or extension and,
  // on extension, the generalisation policy to the new rows. Bounded work,
  // O(K * row size), at the trial boundary only.
  Status end_trial(Summary& summary) noexcept {
    if (training_.phase() == Training::Phase::kIdle) return Status::kOutOfOrder;
    summary = training_.end_trial();
    for (int r = 0; r <= last_learned_; ++r) {
      auto& n = trials_learned_[static_cast<std::size_t>(r)];
      if (n < kMaxTrialsLearned) ++n;
    }
    // With a lead d the segment's last d rows did not learn in this trial
    // (their commands' effects fall after it ended): the trained part ends at
    // segment_end - d, and the new rows are initialised from there.
    if (summary.events & kEventSegmentExtended) {
      const int trained_end = summary.segment_end_before - params_.learning_lead;
      generalise(trained_end < 0 ? 0 : trained_end);
    }
    u_prev_.setZero();
    ed_prev_.setZero();
    history_.clear();
    last_learned_ = -1;
    return Status::kOk;
  }

  // --- read access ------------------------------------------------------------

  const Params& params() const noexcept { return params_; }
  const Table& table() const noexcept { return table_; }
  const Bounds& bounds() const noexcept { return bounds_; }
  const Trajectory& desired() const noexcept { return trajectory_; }
  const Training& training() const noexcept { return training_; }
  int length() const noexcept { return training_.length(); }
  // Trials row k has learned in since it was last initialised (the decreasing-gain count).
  int trials_learned(int k) const noexcept { return trials_learned_[static_cast<std::size_t>(k)]; }

  // The desired trajectory's own velocity for row k's feed-forward: the row's
  // xdot_d_hat is used at sample k-1 (one-step-ahead) or k, its command acts
  // d samples later, so v_d(k) = (x_d(k+s) - x_d(k+s-1)) / tau with
  // s = d (one-step-ahead) or d + 1, indices clamped to the trajectory. The
  // natural prior for xdot_d_hat (set it with set_row_weights) and what
  // Generalisation::kDesiredVelocityOffset extrapolates with. Zero when
  // sample_period is 0.
  Vec<S, N> desired_velocity(int k) const noexcept {
    if (!(params_.sample_period > S(0))) return Vec<S, N>::Zero();
    const int n = training_.length() - 1;
    const int shift = params_.learning_lead + (params_.one_step_ahead ? 0 : 1);
    int a = k + shift;
    int b = a - 1;
    a = a < 0 ? 0 : (a > n ? n : a);
    b = b < 0 ? 0 : (b > n ? n : b);
    return (trajectory_.at(a) - trajectory_.at(b)) / params_.sample_period;
  }
  int segment_end() const noexcept { return training_.segment_end(); }
  Row row(int k) const { return table_.weights(k); }

  // G_hat(k) at state x (for inspection and tests).
  Mat<S, N, M> input_matrix_estimate(int k, const Vec<S, N>& x) const noexcept {
    Vec<S, kL> phi;
    Basis::evaluate(basis_, trajectory_.at(k), x, phi);
    Mat<S, N, M> G;
    for (int l = 0; l < N; ++l) G.row(l).noalias() = phi.transpose() * table_.W_l(k, l);
    return G;
  }

  // Hash of the learned table (weights and kernel state).
  std::uint64_t table_hash() const noexcept { return fnv1a64(table_.bytes(), Table::size_bytes()); }
  // Hash of everything that changes while training (table, training state,
  // u(k-1), e_delta(k-1)).
  std::uint64_t state_hash() const noexcept {
    std::uint64_t h = table_hash();
    const int words[] = {training_.segment_end(), training_.trials(), training_.next_sample(),
                         static_cast<int>(training_.phase()), training_.trajectory_complete() ? 1 : 0};
    h = fnv1a64(words, sizeof(words), h);
    h = fnv1a64(u_prev_.data(), sizeof(S) * M, h);
    h = fnv1a64(ed_prev_.data(), sizeof(S) * N, h);
    if (!extended_state_in_use()) return h;  // the paper's configuration: as before
    h = fnv1a64(history_.bytes(), History::size_bytes(), h);
    h = fnv1a64(trials_learned_.data(), sizeof(trials_learned_), h);
    return fnv1a64(&last_learned_, sizeof(last_learned_), h);
  }

  // Hash of the configuration tables (bounds and desired trajectory).
  std::uint64_t model_hash() const noexcept { return trajectory_.hash(bounds_.hash()); }

  static constexpr std::size_t table_bytes() noexcept { return Table::kBytes; }
  static constexpr std::size_t bounds_bytes() noexcept { return Bounds::kBytes; }
  static constexpr std::size_t trajectory_bytes() noexcept { return Trajectory::kBytes; }
  // Per-row state beyond the table (the decreasing-gain count), and the few
  // samples of history.
  static constexpr std::size_t per_row_state_bytes() noexcept { return static_cast<std::size_t>(K) * sizeof(std::uint16_t); }
  static constexpr std::size_t history_bytes() noexcept { return History::size_bytes(); }

 private:
  static constexpr int kMaxTrialsLearned = 65535;

  // Anything beyond the paper's law configured? (state_hash keeps the paper's
  // configuration's hash as it was.)
  bool extended_state_in_use() const noexcept {
    return params_.learning_lead != 0 || split_solve() || params_.gain_decay > S(0) ||
           params_.correction_decay > S(0);
  }
  // The correction terms get a solve of their own (needed for their damping,
  // for w, the in-flight prediction and the closed-loop signal).
  bool split_solve() const noexcept {
    return params_.correction_damping >= S(0) || params_.predict_in_flight ||
           params_.learning_signal == LearningSignal::kClosedLoop;
  }
  // The laws' gains for row r under the decreasing-gain schedule.
  LearningGains<Kernel> scheduled_gains(int r) const noexcept {
    if (!(params_.gain_decay > S(0))) return params_.gains;
    const S f = decreasing_gain_factor(params_.gain_decay, params_.gain_floor,
                                       trials_learned_[static_cast<std::size_t>(r)]);
    LearningGains<Kernel> g;
    g.velocity = Kernel::scaled(params_.gains.velocity, f);
    g.f_weights = Kernel::scaled(params_.gains.f_weights, f);
    g.g_weights = Kernel::scaled(params_.gains.g_weights, f);
    return g;
  }
  // The one-step-ahead term's factor for the feed-forward row `row`.
  S correction_factor(int row) const noexcept {
    if (!(params_.correction_decay > S(0))) return S(1);
    const int rr = row < training_.length() ? row : training_.length() - 1;
    return decreasing_gain_factor(params_.correction_decay, S(0), trials_learned_[static_cast<std::size_t>(rr)]);
  }
  void generalise(int trained_end) noexcept {
    if (params_.generalisation == Generalisation::kNone) return;
    const int first = trained_end - params_.generalisation_window + 1 < 0 ? 0
                                                                          : trained_end - params_.generalisation_window + 1;
    const bool offset = params_.generalisation == Generalisation::kDesiredVelocityOffset;
    Vec<S, N> mean = Vec<S, N>::Zero();
    for (int r = first; r <= trained_end; ++r) mean += table_.xdot_d_hat(r) - (offset ? desired_velocity(r) : Vec<S, N>::Zero());
    const S count = S(trained_end - first + 1);
    mean /= count;
    // The sum of finite rows can overflow where their mean does not: then
    // divide first (only then, so that ordinary results keep their bits) and
    // saturate a last rounding overflow to the largest finite value.
    for (int j = 0; j < N; ++j) {
      if (is_finite(mean(j))) continue;
      S m = S(0);
      for (int r = first; r <= trained_end; ++r)
        m += (table_.xdot_d_hat(r)(j) - (offset ? desired_velocity(r)(j) : S(0))) / count;
      const S big = std::numeric_limits<S>::max();
      mean(j) = m > big ? big : (m < -big ? -big : m);
    }
    const S* src = table_.row(trained_end);
    for (int r = trained_end + 1; r < training_.length(); ++r) {
      S* dst = table_.row(r);
      const S* lo = bounds_.lower(r);
      const S* hi = bounds_.upper(r);
      const Vec<S, N> base = offset ? desired_velocity(r) : Vec<S, N>::Zero();
      for (int j = 0; j < N; ++j) {
        const int e = Layout::kVelocityOffset + j;
        dst[e] = project(offset ? base(j) + mean(j) : mean(j), lo[e], hi[e]);
      }
      if (params_.generalisation == Generalisation::kAverageVelocityAndWeights) {
        for (int e = Layout::kWfOffset; e < kWeights; ++e) dst[e] = project(src[e], lo[e], hi[e]);
      }
      S* st = table_.kernel_state(r);
      for (int e = 0; e < kWeights * Kernel::kStatePerElement; ++e) st[e] = S(0);
      trials_learned_[static_cast<std::size_t>(r)] = 0;
    }
  }

  Params params_{};
  BasisParams basis_{};
  Table table_{};
  Bounds bounds_{};
  Trajectory trajectory_{};
  Training training_{};
  Vec<S, M> u_prev_ = Vec<S, M>::Zero();
  Vec<S, N> ed_prev_ = Vec<S, N>::Zero();  // e_delta(k-1, i) for the innovation
  History history_{};                      // the last samples' u, phi, w (lead, prediction)
  int last_learned_ = -1;                  // the highest row that learned in this trial
  std::array<std::uint16_t, K> trials_learned_{};  // per row, for the decreasing gains
};

}  // namespace ilc
