// The data of the ILC neural-network controller: everything a trial changes
// (Pinocchio's Model/Data split; the model is ilc_model.hpp). It holds
//   - the local-network table (local_network_table.hpp, with its spare row),
//   - the segmented-training state machine (segmented_training.hpp),
//   - u(k-1), e_delta(k-1) and the last samples' history (sample_history.hpp),
//   - per row: the trials it has learned in (the decreasing-gain count),
//   - per row: what its xdot_d_hat learned in the current trial (for the
//     trial-boundary low-pass, IlcScalarParams::trial_filter_hz).
// The algorithms that change it take the model as a const reference
// (ilc_algorithm.hpp): ilc::begin_trial(model, data), ilc::step(model, data,
// k, x, out), ilc::end_trial(model, data, summary), ilc::set_row_weights(...).
// Several data objects can train against one model; a data object belongs to
// one model at a time: reset(model) binds it (between trials), and the calls
// that take the model check they get a model of the same length.
//
// Size (a compile-time formula, tests/core/test_sizes.cpp):
//   table       (K + 1) * kRowScalars * sizeof(S) + (K + 1) * sizeof(Slot)
//   per row     K * sizeof(std::uint16_t) + K * n * sizeof(S)
//   history     (kMaxLearningLead + 2) * (m + L + n) * sizeof(S)
//   and about 100 bytes of training state.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "ilc/core/ilc_params.hpp"
#include "ilc/core/local_network_table.hpp"
#include "ilc/core/sample_history.hpp"
#include "ilc/core/segmented_training.hpp"
#include "ilc/core/state_hash.hpp"
#include "ilc/core/status.hpp"

namespace ilc {

template <typename Model>
struct IlcAlgorithm;
template <typename Model>
struct LearnedStateCodec;

template <typename Model>
class IlcData {
 public:
  using Scalar = typename Model::Scalar;
  using S = Scalar;
  static constexpr int kN = Model::kN;
  static constexpr int kM = Model::kM;
  static constexpr int kL = Model::kL;
  static constexpr int kK = Model::kK;
  using Kernel = typename Model::KernelType;
  using Table = LocalNetworkTable<S, kN, kM, kL, kK, Kernel::kStatePerElement>;
  using Training = SegmentedTraining<S>;
  using History = SampleHistory<S, kN, kM, kL, kMaxLearningLead + 2>;
  using Row = typename Model::Row;

  // A zero table, not bound to a model yet: reset(model) before the first trial.
  IlcData() noexcept { training_.reset(kK, kK - 1); }
  explicit IlcData(const Model& model) noexcept : IlcData() { (void)reset(model); }

  // Binds the data to `model` and starts its segmented training anew (segment
  // = the model's initial segment end, no trial) while keeping the table and
  // the per-row counts, as IlcController::configure does. Only between trials.
  Status reset(const Model& model) noexcept {
    if (training_.phase() != Training::Phase::kIdle) return Status::kOutOfOrder;
    training_.reset(model.length(), model.initial_segment_end());
    clear_trial();
    return Status::kOk;
  }

  const Table& table() const noexcept { return table_; }
  const Training& training() const noexcept { return training_; }
  int length() const noexcept { return training_.length(); }
  int segment_end() const noexcept { return training_.segment_end(); }
  // Trials row k has learned in since it was last initialised (the decreasing-gain count).
  int trials_learned(int k) const noexcept { return trials_learned_[static_cast<std::size_t>(k)]; }
  Row row(int k) const { return table_.weights(k); }

  // Hash of the learned table (weights and kernel state).
  std::uint64_t table_hash() const noexcept { return table_.hash(); }
  // Hash of everything that changes while training (table, training state,
  // u(k-1), e_delta(k-1); and, when the model uses more than the paper's law,
  // the history and the per-row counts).
  std::uint64_t state_hash(const Model& model) const noexcept {
    std::uint64_t h = table_hash();
    const int words[] = {training_.segment_end(), training_.trials(), training_.next_sample(),
                         static_cast<int>(training_.phase()), training_.trajectory_complete() ? 1 : 0};
    h = fnv1a64(words, sizeof(words), h);
    const Vec<S, kM> u_prev = history_.command(history_.newest());  // u(k-1); zero before the first step
    h = fnv1a64(u_prev.data(), sizeof(S) * kM, h);
    h = fnv1a64(ed_prev_.data(), sizeof(S) * kN, h);
    if (!model.extended_state()) return h;  // the paper's configuration: as before
    h = fnv1a64(history_.bytes(), History::size_bytes(), h);
    h = fnv1a64(trials_learned_.data(), sizeof(trials_learned_), h);
    h = fnv1a64(&last_learned_, sizeof(last_learned_), h);
    if (model.params().learning_signal == LearningSignal::kJointSpace)
      h = fnv1a64(dq_prev_.data(), sizeof(S) * kM, h);
    if (!(model.params().trial_filter_hz > S(0))) return h;
    return fnv1a64(trial_increments_.data(), sizeof(trial_increments_), h);
  }

  static constexpr std::size_t table_bytes() noexcept { return Table::kBytes; }
  static constexpr std::size_t per_row_state_bytes() noexcept {
    return static_cast<std::size_t>(kK) * sizeof(std::uint16_t) + static_cast<std::size_t>(kK * kN) * sizeof(S);
  }
  static constexpr std::size_t history_bytes() noexcept { return History::size_bytes(); }

 private:
  friend struct IlcAlgorithm<Model>;
  friend struct LearnedStateCodec<Model>;  // learned_state_codec.hpp: saves and restores the data
  static constexpr int kMaxTrialsLearned = 65535;

  void clear_trial() noexcept {
    ed_prev_.setZero();
    dq_prev_.setZero();
    history_.clear();
    last_learned_ = -1;
    trial_increments_.fill(S(0));
  }

  Table table_{};
  Training training_{};
  Vec<S, kN> ed_prev_ = Vec<S, kN>::Zero();  // e_delta(k-1, i) for the innovation
  Vec<S, kM> dq_prev_ = Vec<S, kM>::Zero();  // G_hat(k-1)^+ e_delta(k-1, i) (LearningSignal::kJointSpace)
  History history_{};                        // the last samples' u, phi, w (lead, prediction)
  int last_learned_ = -1;                    // the highest row that learned in this trial
  std::array<std::uint16_t, kK> trials_learned_{};  // per row, for the decreasing gains
  // Row r's xdot_d_hat(r, i) - xdot_d_hat(r, i-1) of the current trial, at
  // [r * n, (r + 1) * n) (kept only with trial_filter_hz > 0; zero otherwise).
  std::array<S, static_cast<std::size_t>(kK * kN)> trial_increments_{};
};

}  // namespace ilc
