// The repetitive segmented-training ILC neural-network controller, the simple
// common-case type: one model and one data object with one API.
//
//   IlcController<S, N, M, K, Basis, Kernel[, Pattern]>
//     S       float or double
//     N       state/feature dimension n       (visual servoing: 8 image coordinates)
//     M       input dimension m                (6 joint velocities)
//     K       maximum samples per trajectory   (5 s at 20 ms: 251)
//     Basis   phi(t,x) policy, e.g. TaylorBasis<S,N> (L = N+1) or GaussianRbfBasis
//     Kernel  learning-kernel policy, ConstantKernel<S> (paper) or FirstOrderKernel<S>
//     Pattern which row elements carry bounds (bound_pattern.hpp); default: all
//
// Underneath it is Pinocchio's Model/Data split:
//   model()  IlcModel (ilc_model.hpp): parameters, desired trajectory x_d(k),
//            per-row parameter bounds; fixed while training;
//   data()   IlcData (ilc_data.hpp): the local-network table, the kernels'
//            per-element state, the segmented-training bookkeeping and the
//            trial cursor;
// and the per-sample work is ilc::step(model, data, ...) (ilc_algorithm.hpp,
// which documents what a step computes). To keep the model const (in flash)
// or to train several data objects against one model, use those directly (or
// IlcTrainer); this class is for a model built at run time, next to its data.
//
// Per trial:   begin_trial();  for k = 0, 1, ...: step(k, x(k), out) until
//              out.trial_finished;  end_trial(summary).
// Configuration (configure, set_desired, set_row_bounds, set_row_weights)
// only between trials. Every rejected call returns a Status and leaves all
// state (state_hash, model_hash) bit-for-bit unchanged; every call that
// returns kOk leaves finite state and finite outputs (ilc_algorithm.hpp).
#pragma once

#include <cstddef>
#include <cstdint>

#include "ilc/core/bound_pattern.hpp"
#include "ilc/core/ilc_algorithm.hpp"
#include "ilc/core/ilc_data.hpp"
#include "ilc/core/ilc_model.hpp"
#include "ilc/core/ilc_params.hpp"
#include "ilc/core/learned_state_codec.hpp"
#include "ilc/core/status.hpp"
#include "ilc/core/training_events.hpp"

namespace ilc {

template <typename S, int N, int M, int K, typename Basis, typename Kernel,
          typename Pattern = AllElementsBounded<N, M, Basis::kLength>>
  requires ControllerScalar<S> && std::is_same_v<typename Basis::Scalar, S> &&
           std::is_same_v<typename Kernel::Scalar, S> && (Basis::kStateDim == N)
class IlcController {
 public:
  using Model = IlcModel<S, N, M, K, Basis, Kernel, Pattern>;
  using Data = IlcData<Model>;
  static constexpr int kN = N;
  static constexpr int kM = M;
  static constexpr int kL = Basis::kLength;
  static constexpr int kK = K;
  using Scalar = S;
  using Layout = typename Model::Layout;
  using Params = IlcParams<S, N, Kernel>;
  using BasisParams = typename Basis::Params;
  using Row = RowWeights<S, N, M, kL>;
  using Table = typename Data::Table;
  using Bounds = typename Model::Bounds;
  using Trajectory = typename Model::Trajectory;
  using StepOutput = IlcStepOutput<S, M>;
  using Summary = TrialSummary<S>;
  using Training = SegmentedTraining<S>;
  static constexpr int kWeights = Layout::kWeights;
  using History = typename Data::History;

  IlcController() noexcept { (void)data_.reset(model_); }

  // --- configuration (only between trials) --------------------------------

  // Validates and applies parameters; resets the segmented training (segment
  // = initial_segment_end) but keeps the table. Rejected -> nothing changes.
  Status configure(const Params& p, const BasisParams& bp = BasisParams{}) noexcept {
    if (!idle()) return Status::kOutOfOrder;
    const Status s = model_.configure(p, bp);
    if (!ok(s)) return s;
    params_ = p;
    return data_.reset(model_);
  }

  Status set_desired(int k, const Vec<S, N>& x_d) noexcept {
    if (!idle()) return Status::kOutOfOrder;
    return model_.set_desired(k, x_d);
  }

  // Sets row k's bounds and projects the row's current weights into them.
  Status set_row_bounds(int k, const Row& lower, const Row& upper) noexcept {
    if (!idle()) return Status::kOutOfOrder;
    const Status s = model_.set_row_bounds(k, lower, upper);
    if (!ok(s)) return s;
    return ilc::project_row(model_, data_, k);
  }

  // Sets row k's weights (must be finite and inside the row's bounds) and
  // clears its kernel state.
  Status set_row_weights(int k, const Row& w) noexcept { return ilc::set_row_weights(model_, data_, k, w); }

  // --- trials ---------------------------------------------------------------

  Status begin_trial() noexcept { return ilc::begin_trial(model_, data_); }
  // The per-sample step (ilc_algorithm.hpp).
  Status step(int k, const Vec<S, N>& x, StepOutput& out) noexcept { return ilc::step(model_, data_, k, x, out); }
  // Closes the trial; segment cut or extension and generalisation happen here.
  Status end_trial(Summary& summary) noexcept { return ilc::end_trial(model_, data_, summary); }

  // --- read access ------------------------------------------------------------

  const Model& model() const noexcept { return model_; }
  const Data& data() const noexcept { return data_; }
  const Params& params() const noexcept { return params_; }
  const Table& table() const noexcept { return data_.table(); }
  const Bounds& bounds() const noexcept { return model_.bounds(); }
  const Trajectory& desired() const noexcept { return model_.desired(); }
  const Training& training() const noexcept { return data_.training(); }
  int length() const noexcept { return data_.length(); }
  // Trials row k has learned in since it was last initialised (the decreasing-gain count).
  int trials_learned(int k) const noexcept { return data_.trials_learned(k); }
  // The desired trajectory's own velocity for row k's feed-forward (IlcModel::desired_velocity).
  Vec<S, N> desired_velocity(int k) const noexcept { return model_.desired_velocity(k); }
  int segment_end() const noexcept { return data_.segment_end(); }
  Row row(int k) const { return data_.row(k); }

  // G_hat(k) at state x (for inspection and tests).
  Mat<S, N, M> input_matrix_estimate(int k, const Vec<S, N>& x) const noexcept {
    Vec<S, kL> phi;
    Basis::evaluate(model_.basis(), model_.desired().at(k), x, phi);
    Mat<S, N, M> G;
    input_matrix<S, N, M, kL>(phi, data_.table().row(k), G);
    return G;
  }

  // Hash of the learned table (weights and kernel state).
  std::uint64_t table_hash() const noexcept { return data_.table_hash(); }
  // Hash of everything that changes while training (table, training state,
  // u(k-1), e_delta(k-1)).
  std::uint64_t state_hash() const noexcept { return data_.state_hash(model_); }
  // Hash of the model: bounds, desired trajectory and parameters.
  std::uint64_t model_hash() const noexcept { return model_.hash(); }

  static constexpr std::size_t table_bytes() noexcept { return Table::kBytes; }
  static constexpr std::size_t bounds_bytes() noexcept { return Bounds::kBytes; }
  static constexpr std::size_t trajectory_bytes() noexcept { return Trajectory::kBytes; }
  // Per-row state beyond the table (the decreasing-gain count), and the few
  // samples of history.
  static constexpr std::size_t per_row_state_bytes() noexcept { return Data::per_row_state_bytes(); }
  static constexpr std::size_t history_bytes() noexcept { return Data::history_bytes(); }

  // --- the persisted learned state (learned_state_codec.hpp) --------------------

  // Bytes of an encoding, at compile time (to size the caller's buffer).
  static constexpr std::size_t learned_state_size() noexcept { return LearnedStateCodec<Model>::encoded_size(); }
  // Writes the learned state (table, kernel state, segment, trial count, per-row
  // counts) with a header naming this model; between trials.
  LearnedStateStatus save_learned_state(unsigned char* buffer, std::size_t capacity, std::size_t& size) const noexcept {
    return LearnedStateCodec<Model>::encode(model_, data_, buffer, capacity, size);
  }
  // Loads a state saved by a controller with the same sizes, parameters,
  // trajectory and bounds; between trials. Rejected: nothing changes.
  LearnedStateStatus load_learned_state(const unsigned char* buffer, std::size_t size) noexcept {
    return LearnedStateCodec<Model>::decode(model_, data_, buffer, size);
  }

 private:
  bool idle() const noexcept { return data_.training().phase() == Training::Phase::kIdle; }

  Params params_{};
  Model model_{};
  Data data_{};
};

}  // namespace ilc
