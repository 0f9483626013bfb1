// The algorithms of the ILC neural-network controller on a (model, data) pair
// (ilc_model.hpp: fixed configuration; ilc_data.hpp: what training changes):
//
//   ilc::set_row_weights(model, data, k, w)   initial weights of row k (between trials)
//   ilc::project_row(model, data, k)          project row k onto the model's bounds
//   ilc::begin_trial(model, data)
//   ilc::step(model, data, k, x, out)         the per-sample path
//   ilc::end_trial(model, data, summary)      segment cut / extension, generalisation
//
// The model is only read, so it can be const (in flash) and shared by several
// data objects. IlcTrainer<Model> pairs one model with one data object and
// offers the controller's per-trial API on them; IlcController
// (ilc_controller.hpp) owns one of each.
//
// step() computes, for sample k of trial i (d = learning_lead, 0 in the paper):
//   e        = x_d(k) - x
//   if ||e|| > eps_M: the trial stops here (segment cut), u = 0, nothing learned
//   e_delta  = deadzone(e)                                     eq. (4)
//   phi      = Basis(x_d(k), x)
//   eps      = e_delta - b e_delta(k-1)                         innovation (b = 0: paper)
//           or e_delta - e_delta(k-1) + tau w(k-1-d)            closed-loop signal (ilc_params.hpp)
//           or G_hat(k-d-1) (dq(k) - dq(k-1)) + tau w(k-1-d),
//              dq = G_hat(k)^+ e_delta                          joint-space signal (ilc_params.hpp)
//   row k-d <- bounded laws (18)-(20) with eps, phi(k-d), u(k-d-1,i), gains x schedule
//   v        = xdot_d_hat(k+1, i-1) + c F(0) e_delta           one-step-ahead (section 5; c = 1 in
//                                                               the paper, one_step_ahead_correction)
//           or xdot_d_hat(k, i)                                 plain (9)
//   u        = G_hat(k)^+ (v - W_f(k) phi + K1 e + K2 e)        eq. (6)/(24); the correction
//                                                               terms x 1/(1 + correction_decay n)
//              (with the closed-loop or joint-space signal the correction terms
//               get a solve of their own; w(k) = G_hat(k) u_correction)
// and at the segment's last sample learns and returns u = 0 (trial finished).
// Fixed work, no allocation, no I/O, no virtual calls, no exceptions.
// end_trial() optionally low-passes what the trial learned (trial_filter_hz):
// zero-phase along the rows, bounded work at the trial boundary.
//
// Every rejected call returns a Status and leaves the data bit-for-bit
// unchanged (state_hash); every call that returns kOk leaves finite state and
// finite outputs. For that: x and x_d must be within magnitude_limit.hpp's
// limit (else kOutOfRange), so e and ||e|| are finite; bounds follow
// parameter_bounds.hpp's rule, so projections are finite; and every row a step
// commits, the last sample's included, is checked finite first (else
// kOverflow: huge gains or weights). The learned row is computed into the
// table's spare row (local_network_table.hpp) and committed by swapping two
// indices only after the two checks that can still fail once the laws have
// run, the least-norm solve (kRankDeficient, kNonFiniteInput) and the
// finiteness of the row (kOverflow), have passed: no row is copied.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>

#include "ilc/core/deadzone.hpp"
#include "ilc/core/finite.hpp"
#include "ilc/core/ilc_data.hpp"
#include "ilc/core/ilc_model.hpp"
#include "ilc/core/learning_gain_schedule.hpp"
#include "ilc/core/learning_laws.hpp"
#include "ilc/core/least_norm_solver.hpp"
#include "ilc/core/magnitude_limit.hpp"
#include "ilc/core/projection.hpp"
#include "ilc/core/row_kernels.hpp"
#include "ilc/core/status.hpp"
#include "ilc/core/training_events.hpp"
#include "ilc/core/zero_phase_lowpass.hpp"

namespace ilc {

template <typename S, int M>
struct IlcStepOutput {
  Vec<S, M> command = Vec<S, M>::Zero();  // u(k): joint-velocity set-point for [k, k+1)
  S error_norm = S(0);                    // ||e(k)||
  bool trial_finished = false;            // no further step() in this trial
  bool stopped = false;                   // finished because ||e|| > eps_M (segment cut at k)
};

template <typename Model>
struct IlcAlgorithm {
  using S = typename Model::Scalar;
  static constexpr int N = Model::kN;
  static constexpr int M = Model::kM;
  static constexpr int L = Model::kL;
  static constexpr int K = Model::kK;
  using Basis = typename Model::BasisType;
  using Kernel = typename Model::KernelType;
  using Pattern = typename Model::BoundPattern;
  using Layout = typename Model::Layout;
  using Data = IlcData<Model>;
  using Table = typename Data::Table;
  using Training = typename Data::Training;
  using Row = typename Model::Row;
  using StepOutput = IlcStepOutput<S, M>;
  using Summary = TrialSummary<S>;
  static constexpr int kWeights = Layout::kWeights;

  // Row k's weights (finite, inside the model's bounds); clears its kernel
  // state and its decreasing-gain count. Between trials.
  static Status set_row_weights(const Model& model, Data& d, int k, const Row& w) noexcept {
    if (d.training_.phase() != Training::Phase::kIdle) return Status::kOutOfOrder;
    if (k < 0 || k >= K) return Status::kSampleOutOfRange;
    std::array<S, kWeights> flat{};
    w.to_flat(flat.data());
    for (int e = 0; e < kWeights; ++e)
      if (!is_finite(flat[static_cast<std::size_t>(e)])) return Status::kNonFiniteInput;
    if (!model.bounds().contains(k, flat.data())) return Status::kOutsideBounds;
    S* row = d.table_.row(k);
    for (int e = 0; e < kWeights; ++e) row[e] = flat[static_cast<std::size_t>(e)];
    S* st = d.table_.kernel_state(k);
    for (int e = 0; e < kWeights * Kernel::kStatePerElement; ++e) st[e] = S(0);
    d.trials_learned_[static_cast<std::size_t>(k)] = 0;
    return Status::kOk;
  }

  // Projects row k's weights onto the model's bounds of row k (after the
  // bounds changed). Between trials.
  static Status project_row(const Model& model, Data& d, int k) noexcept {
    if (d.training_.phase() != Training::Phase::kIdle) return Status::kOutOfOrder;
    if (k < 0 || k >= K) return Status::kSampleOutOfRange;
    model.bounds().project_row(k, d.table_.row(k));
    return Status::kOk;
  }

  static Status begin_trial(const Model& model, Data& d) noexcept {
    if (d.training_.phase() != Training::Phase::kIdle) return Status::kOutOfOrder;
    if (model.length() != d.training_.length()) return Status::kOutOfOrder;  // not reset() to this model
    if (!model.ready()) return Status::kNotReady;
    d.training_.begin_trial();
    d.clear_trial();
    return Status::kOk;
  }

  static Status step(const Model& model, Data& d, int k, const Vec<S, N>& x, StepOutput& out) noexcept {
    Training& training = d.training_;
    if (training.phase() == Training::Phase::kIdle) return Status::kOutOfOrder;
    if (k < 0 || k >= training.length()) return Status::kSampleOutOfRange;
    if (k > training.segment_end()) return Status::kSampleOutsideSegment;
    if (training.phase() != Training::Phase::kInTrial || k != training.next_sample()) return Status::kOutOfOrder;
    if (model.length() != training.length()) return Status::kOutOfOrder;
    // One pass over x on the normal path: the magnitude limit also rejects NaN and Inf, and
    // only a rejected x is read again, to say which of the two it was.
    if (!all_within_magnitude_limit(x)) return all_finite(x) ? Status::kOutOfRange : Status::kNonFiniteInput;

    const auto& p = model.params();
    const Vec<S, N> xd = model.desired().at(k);
    const Vec<S, N> e = xd - x;
    const S norm = e.norm();
    StepOutput o;
    o.error_norm = norm;

    if (norm > p.eps_m) {  // left Omega_M: stop, cut, learn nothing here
      training.record_cut(k, norm);
      o.trial_finished = true;
      o.stopped = true;
      out = o;
      return Status::kOk;
    }

    const Vec<S, N> ed = deadzone_error<S, N>(e, p.eps_f);
    Vec<S, L> phi;
    Basis::evaluate(model.basis(), xd, x, phi);
    const int lead = p.learning_lead;
    const int r = k - lead;  // the row whose command this error is the first to show (d = 0: row k)
    // With a lead, e(d) comes before any command has acted (the first one,
    // u(0), reaches e(d+1)), so row 0 has nothing to learn from; rows
    // 1 .. K-1-d learn. With d = 0 every row learns, as in the paper.
    const bool learns = r >= (lead > 0 ? 1 : 0);
    Table& table = d.table_;

    // The joint-space error of this sample, through row k as it stands
    // before this step (LearningSignal::kJointSpace). Under a lead row k does
    // not learn in this step, so the same G_hat(k) and its factorisation also
    // give the command below.
    using Factor = LeastNormFactor<S, N, M>;
    Vec<S, M> dq = Vec<S, M>::Zero();
    const bool joint_space = p.learning_signal == LearningSignal::kJointSpace;
    Eigen::Matrix<S, N, M, Eigen::RowMajor> G;  // row-major: what the solver reads
    std::optional<Factor> factor;               // of G
    if (joint_space) {
      input_matrix<S, N, M, L>(phi, table.row(k), G);
      factor.emplace(G, p.solver_damping);
      const Status s = factor->solve(ed, dq);
      if (!ok(s)) return s;  // nothing committed
    }

    // New row r (and kernel state) into the spare row; committed only on success.
    bool learned_finite = true;
    if (learns) {
      // Both errors are deadzone errors, so once every sample is inside the
      // band nothing is learned any more, as in the paper (see ilc_params.hpp).
      // The previous error counts only if the previous row could learn from
      // it: under a lead, e(d) precedes every command, and subtracting it
      // would leave that initial offset in the trajectory for good. (With
      // d = 0, e_delta(-1) = 0 at the trial's start, as before.)
      const bool previous_counts = lead == 0 || r >= 2;
      Vec<S, N> signal;
      if (joint_space) {
        // Back into the image through the row whose command caused the
        // change: row r - 1 under the one-step-ahead form (its command used
        // xdot_d_hat(r)), row r otherwise; its phi from the history.
        const int c = p.one_step_ahead && r >= 1 ? r - 1 : r;
        Eigen::Matrix<S, N, M, Eigen::RowMajor> Gc;
        input_matrix<S, N, M, L>(c == k ? phi : d.history_.phi(c), table.row(c), Gc);
        const Vec<S, M> change = previous_counts ? Vec<S, M>(dq - d.dq_prev_) : dq;
        times_command(Gc, change, signal);
        signal += p.sample_period * d.history_.correction_velocity(k - 1 - lead);
      } else if (p.learning_signal == LearningSignal::kClosedLoop) {
        signal = previous_counts ? Vec<S, N>(ed - d.ed_prev_) : ed;
        signal += p.sample_period * d.history_.correction_velocity(k - 1 - lead);
      } else if (previous_counts) {
        signal = ed - p.innovation_pole * d.ed_prev_;
      } else {
        signal = ed;
      }
      const Vec<S, L> phi_r = lead == 0 ? phi : d.history_.phi(r);
      const Vec<S, M> u_r = d.history_.command(r - 1);  // u(k-1) when d = 0
      const LearningGains<Kernel> gains = scheduled_gains(p, d, r);
      learned_finite = learn_row<Kernel, N, M, L, Pattern>(gains, signal, phi_r, u_r, model.bounds().lower_stored(r),
                                                           model.bounds().upper_stored(r), table.row(r), table.spare());
    }

    const bool last = k == training.segment_end();
    Vec<S, N> w = Vec<S, N>::Zero();  // nominal image velocity of the correction part
    if (!last) {
      // Row k's weights as they are now: just learned when d = 0, else from
      // the last trial in which row k learned.
      const S* row_k = lead == 0 ? table.spare() : table.row(k);
      // Under a lead with the joint-space signal, G and its factor are row k's already.
      const bool factored = factor.has_value() && lead > 0;
      if (!factored) {
        factor.reset();
        input_matrix<S, N, M, L>(phi, row_k, G);
      }
      // The correction terms' decreasing factor (1 without correction_decay:
      // then the gains keep their bits), of the row whose feed-forward this
      // command uses: k + 1 under the one-step-ahead form, k under plain (9).
      const S cf = correction_factor(p, d, p.one_step_ahead ? k + 1 : k);
      S f0 = cf * Kernel::f0(p.gains.velocity);
      if (p.one_step_ahead_correction != S(1)) f0 *= p.one_step_ahead_correction;
      std::array<S, N> k12 = model.correction_gains();
      if (p.correction_decay > S(0))
        for (int j = 0; j < N; ++j) k12[static_cast<std::size_t>(j)] *= cf;
      const Eigen::Map<const Vec<S, N>> xdh_k(row_k + Layout::kVelocityOffset);
      Vec<S, M> u;
      if (!model.split_solve()) {  // the paper's single solve, operation for operation
        Vec<S, N> v;
        if (p.one_step_ahead) {
          v = table.xdot_d_hat(k + 1) + f0 * ed;
        } else {
          v = xdh_k;
        }
        subtract_feedforward<S, N, M, L>(phi, row_k, v);
        for (int j = 0; j < N; ++j) v(j) += k12[static_cast<std::size_t>(j)] * e(j);
        const Status s = least_norm_solve(G, v, p.solver_damping, u);
        if (!ok(s)) return s;  // nothing committed
      } else {
        Vec<S, N> v_ff = p.one_step_ahead ? Vec<S, N>(table.xdot_d_hat(k + 1)) : Vec<S, N>(xdh_k);
        subtract_feedforward<S, N, M, L>(phi, row_k, v_ff);
        Vec<S, N> c;
        for (int j = 0; j < N; ++j)
          c(j) = k12[static_cast<std::size_t>(j)] * e(j) + (p.one_step_ahead ? f0 * ed(j) : S(0));
        Vec<S, M> u_ff;
        Vec<S, M> u_c;
        // One check of G and one factorisation for both right-hand sides.
        if (!factored) factor.emplace(G, p.solver_damping);
        Status s = factor->solve(v_ff, u_ff);
        if (ok(s)) s = factor->solve(c, u_c);
        if (!ok(s)) return s;  // nothing committed
        u = u_ff + u_c;
        times_command(G, u_c, w);
      }
      o.command = u;
    }

    if (learns) {
      // learn_row checked every value before its projection; only when one
      // overflowed must the projected row itself be checked (a finite bound
      // may have caught an infinity): the same verdict as checking it always.
      if (!learned_finite && !all_finite_fixed_work(table.spare(), Table::kRowScalars))
        return Status::kOverflow;  // nothing committed
      table.commit_spare(r);  // row r's old values are the spare now
      if (p.trial_filter_hz > S(0)) {
        S* inc = d.trial_increments_.data() + r * N;
        const S* now = table.row(r) + Layout::kVelocityOffset;
        const S* before = table.spare() + Layout::kVelocityOffset;
        for (int j = 0; j < N; ++j) inc[j] = now[j] - before[j];
      }
      d.last_learned_ = r;
    }
    d.history_.push(k, o.command, phi, w);
    d.ed_prev_ = ed;
    d.dq_prev_ = dq;
    training.record_sample(k, norm, p.eps_d);
    o.trial_finished = last;
    out = o;
    return Status::kOk;
  }

  // Closes the trial (also an unfinished one: then it is reported aborted and
  // the segment is left as it was), applies the segment cut or extension and,
  // on extension, the generalisation policy to the new rows. Bounded work,
  // O(K * row size), at the trial boundary only.
  static Status end_trial(const Model& model, Data& d, Summary& summary) noexcept {
    if (d.training_.phase() == Training::Phase::kIdle) return Status::kOutOfOrder;
    if (model.length() != d.training_.length()) return Status::kOutOfOrder;
    summary = d.training_.end_trial();
    if (model.params().trial_filter_hz > S(0)) filter_trial(model, d);
    for (int r = 0; r <= d.last_learned_; ++r) {
      auto& n = d.trials_learned_[static_cast<std::size_t>(r)];
      if (n < Data::kMaxTrialsLearned) ++n;
    }
    // With a lead d the segment's last d rows did not learn in this trial
    // (their commands' effects fall after it ended): the trained part ends at
    // segment_end - d, and the new rows are initialised from there.
    if (summary.events & kEventSegmentExtended) {
      const int trained_end = summary.segment_end_before - model.params().learning_lead;
      generalise(model, d, trained_end < 0 ? 0 : trained_end);
    }
    d.clear_trial();
    return Status::kOk;
  }

 private:
  using StoredParams = typename Model::StoredParams;

  // The laws' gains for row r under the decreasing-gain schedule.
  static LearningGains<Kernel> scheduled_gains(const StoredParams& p, const Data& d, int r) noexcept {
    if (!(p.gain_decay > S(0))) return p.gains;
    const S f = decreasing_gain_factor(p.gain_decay, d.trials_learned_[static_cast<std::size_t>(r)]);
    LearningGains<Kernel> g;
    g.velocity = Kernel::scaled(p.gains.velocity, f);
    g.f_weights = Kernel::scaled(p.gains.f_weights, f);
    g.g_weights = Kernel::scaled(p.gains.g_weights, f);
    return g;
  }
  // The trial-boundary low-pass (IlcScalarParams::trial_filter_hz): the rows
  // that learned in this trial, first .. last_learned_ (row 0 does not learn
  // under a lead), keep their value before the trial plus the zero-phase
  // low-passed increments, projected onto their bounds. O(K n).
  static void filter_trial(const Model& model, Data& d) noexcept {
    const StoredParams& p = model.params();
    const int first = p.learning_lead > 0 ? 1 : 0;
    const int last = d.last_learned_;
    if (last - first < 1) return;
    S* inc = d.trial_increments_.data();
    // Back to the values before the trial (in place: no K-long temporary on
    // the stack), filter the increments, then add them again.
    for (int r = first; r <= last; ++r) {
      S* v = d.table_.row(r) + Layout::kVelocityOffset;
      for (int j = 0; j < N; ++j) v[j] -= inc[r * N + j];
    }
    const auto f = ButterworthLowpass2<S>::design(p.trial_filter_hz, p.sample_period);
    // The ends start from the mean of the first and last half period of the
    // cutoff, at most the whole trial (limited before the conversion: a low
    // cutoff's half period can exceed an int, and converting it is undefined).
    const S half_period = S(0.5) / (p.trial_filter_hz * p.sample_period);
    const int edge = half_period < S(K) ? static_cast<int>(half_period) : K;
    for (int j = 0; j < N; ++j) zero_phase_lowpass(f, inc + first * N + j, last - first + 1, N, edge);
    const auto& bounds = model.bounds();
    for (int r = first; r <= last; ++r) {
      S* row = d.table_.row(r);
      for (int j = 0; j < N; ++j) {
        const int e = Layout::kVelocityOffset + j;
        // A value the filter would take beyond the finite range (only near
        // the largest doubles) keeps its value before the trial: the state
        // stays finite.
        const S filtered = row[e] + inc[r * N + j];
        row[e] = project(is_finite(filtered) ? filtered : row[e], bounds.lower(r, e), bounds.upper(r, e));
      }
    }
  }
  // The correction terms' factor for the feed-forward row `row`.
  static S correction_factor(const StoredParams& p, const Data& d, int row) noexcept {
    if (!(p.correction_decay > S(0))) return S(1);
    const int rr = row < d.training_.length() ? row : d.training_.length() - 1;
    return decreasing_gain_factor(p.correction_decay, d.trials_learned_[static_cast<std::size_t>(rr)]);
  }
  static void generalise(const Model& model, Data& d, int trained_end) noexcept {
    const StoredParams& p = model.params();
    if (p.generalisation == Generalisation::kNone) return;
    Table& table = d.table_;
    const int first =
        trained_end - p.generalisation_window + 1 < 0 ? 0 : trained_end - p.generalisation_window + 1;
    const bool offset = p.generalisation == Generalisation::kDesiredVelocityOffset;
    Vec<S, N> mean = Vec<S, N>::Zero();
    for (int r = first; r <= trained_end; ++r)
      mean += table.xdot_d_hat(r) - (offset ? model.desired_velocity(r) : Vec<S, N>::Zero());
    const S count = S(trained_end - first + 1);
    mean /= count;
    // The sum of finite rows can overflow where their mean does not: then
    // divide first (only then, so that ordinary results keep their bits) and
    // saturate a last rounding overflow to the largest finite value.
    for (int j = 0; j < N; ++j) {
      if (is_finite(mean(j))) continue;
      S m = S(0);
      for (int r = first; r <= trained_end; ++r)
        m += (table.xdot_d_hat(r)(j) - (offset ? model.desired_velocity(r)(j) : S(0))) / count;
      const S big = std::numeric_limits<S>::max();
      mean(j) = m > big ? big : (m < -big ? -big : m);
    }
    const S* src = table.row(trained_end);
    const auto& bounds = model.bounds();
    for (int r = trained_end + 1; r < d.training_.length(); ++r) {
      S* dst = table.row(r);
      const Vec<S, N> base = offset ? model.desired_velocity(r) : Vec<S, N>::Zero();
      for (int j = 0; j < N; ++j) {
        const int e = Layout::kVelocityOffset + j;
        dst[e] = project(offset ? base(j) + mean(j) : mean(j), bounds.lower(r, e), bounds.upper(r, e));
      }
      if (p.generalisation == Generalisation::kAverageVelocityAndWeights) {
        for (int e = Layout::kWfOffset; e < kWeights; ++e) dst[e] = project(src[e], bounds.lower(r, e), bounds.upper(r, e));
      }
      S* st = table.kernel_state(r);
      for (int e = 0; e < kWeights * Kernel::kStatePerElement; ++e) st[e] = S(0);
      d.trials_learned_[static_cast<std::size_t>(r)] = 0;
    }
  }
};

// --- the free-function form ------------------------------------------------------

template <typename Model>
Status set_row_weights(const Model& model, IlcData<Model>& data, int k, const typename Model::Row& w) noexcept {
  return IlcAlgorithm<Model>::set_row_weights(model, data, k, w);
}
template <typename Model>
Status project_row(const Model& model, IlcData<Model>& data, int k) noexcept {
  return IlcAlgorithm<Model>::project_row(model, data, k);
}
template <typename Model>
Status begin_trial(const Model& model, IlcData<Model>& data) noexcept {
  return IlcAlgorithm<Model>::begin_trial(model, data);
}
template <typename Model>
Status step(const Model& model, IlcData<Model>& data, int k, const Vec<typename Model::Scalar, Model::kN>& x,
            IlcStepOutput<typename Model::Scalar, Model::kM>& out) noexcept {
  return IlcAlgorithm<Model>::step(model, data, k, x, out);
}
template <typename Model>
Status end_trial(const Model& model, IlcData<Model>& data, TrialSummary<typename Model::Scalar>& summary) noexcept {
  return IlcAlgorithm<Model>::end_trial(model, data, summary);
}

// One data object training against one (const, shared) model, with the
// controller's per-trial API: what a control loop (ilc/loop/trial_step_update.hpp)
// or a firmware image with its model in flash holds. Refers to both; owns neither.
template <typename Model>
class IlcTrainer {
 public:
  using Scalar = typename Model::Scalar;
  static constexpr int kN = Model::kN;
  static constexpr int kM = Model::kM;
  static constexpr int kL = Model::kL;
  static constexpr int kK = Model::kK;
  using Data = IlcData<Model>;
  using Row = typename Model::Row;
  using StepOutput = IlcStepOutput<Scalar, kM>;
  using Summary = TrialSummary<Scalar>;

  IlcTrainer(const Model& model, Data& data) noexcept : model_(model), data_(data) {}

  Status reset() noexcept { return data_.reset(model_); }
  Status set_row_weights(int k, const Row& w) noexcept { return ilc::set_row_weights(model_, data_, k, w); }
  Status begin_trial() noexcept { return ilc::begin_trial(model_, data_); }
  Status step(int k, const Vec<Scalar, kN>& x, StepOutput& out) noexcept { return ilc::step(model_, data_, k, x, out); }
  Status end_trial(Summary& summary) noexcept { return ilc::end_trial(model_, data_, summary); }

  const Model& model() const noexcept { return model_; }
  const Data& data() const noexcept { return data_; }
  int length() const noexcept { return data_.length(); }
  int segment_end() const noexcept { return data_.segment_end(); }
  const typename Model::Trajectory& desired() const noexcept { return model_.desired(); }
  std::uint64_t table_hash() const noexcept { return data_.table_hash(); }
  std::uint64_t state_hash() const noexcept { return data_.state_hash(model_); }
  std::uint64_t model_hash() const noexcept { return model_.hash(); }

 private:
  const Model& model_;
  Data& data_;
};

}  // namespace ilc
