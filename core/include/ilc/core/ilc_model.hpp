// The model of the ILC neural-network controller: everything that is fixed
// while it trains (Pinocchio's Model/Data split). It holds
//   - the parameters (ilc_params.hpp, in their stored form IlcModelParams),
//   - the basis parameters,
//   - the desired trajectory x_d(k) (desired_trajectory.hpp),
//   - the parameter bounds of the pattern's elements (parameter_bounds.hpp),
// and nothing that a step changes. The learned table and the training state
// are the data (ilc_data.hpp); the algorithms (ilc_algorithm.hpp) take a
// const model and a data object, so several data objects can train against
// one model, and IlcController (ilc_controller.hpp) is one model plus one
// data with the familiar API.
//
// A model is a literal type when its basis parameters are (TaylorBasis: yes):
// every member function except the Eigen/RowWeights overloads is constexpr,
// so a model known at compile time can be a constant-initialised object,
//   constinit const Model g_model = make_model();   // consteval/constexpr
// which the compiler emits as data in .rodata (flash on a microcontroller)
// and whose validation runs at compile time (a failing Status in a consteval
// builder is a compile error). tools/firmware's Cortex-M7 image does this.
// A model built at run time (the host, or RAM on a part) works the same way.
//
// Sizes (compile-time formulas, tests/core/test_sizes.cpp):
//   bounds      K * 2 * Pattern::kCount * sizeof(S)
//   trajectory  K * n * sizeof(S) + K, rounded up to alignof(S)
//   parameters  sizeof(IlcModelParams) + sizeof(BasisParams) + a few words
#pragma once

#include <array>
#include <cstdint>
#include <type_traits>

#include "ilc/core/bound_pattern.hpp"
#include "ilc/core/desired_trajectory.hpp"
#include "ilc/core/ilc_params.hpp"
#include "ilc/core/local_network_layout.hpp"
#include "ilc/core/parameter_bounds.hpp"
#include "ilc/core/row_weights.hpp"
#include "ilc/core/state_hash.hpp"
#include "ilc/core/status.hpp"

namespace ilc {

template <typename S, int N, int M, int K, typename Basis, typename Kernel,
          typename Pattern = AllElementsBounded<N, M, Basis::kLength>>
  requires ControllerScalar<S> && std::is_same_v<typename Basis::Scalar, S> &&
           std::is_same_v<typename Kernel::Scalar, S> && (Basis::kStateDim == N)
class IlcModel {
 public:
  static constexpr int kN = N;
  static constexpr int kM = M;
  static constexpr int kL = Basis::kLength;
  static constexpr int kK = K;
  using Scalar = S;
  using BasisType = Basis;
  using KernelType = Kernel;
  using BoundPattern = Pattern;
  using Layout = LocalNetworkLayout<N, M, kL>;
  static constexpr int kWeights = Layout::kWeights;
  using Params = IlcParams<S, N, Kernel>;
  using StoredParams = IlcModelParams<S, N, Kernel>;
  using BasisParams = typename Basis::Params;
  using Row = RowWeights<S, N, M, kL>;
  using Bounds = ParameterBounds<S, N, M, kL, K, Pattern>;
  using Trajectory = DesiredTrajectory<S, N, K>;
  static constexpr int kBounded = Bounds::kStored;

  // The paper's parameters, the whole table's length, no trajectory yet (not
  // ready()), every bound (-Inf, +Inf).
  constexpr IlcModel() noexcept { derive(); }

  // --- building the model (all validated; a rejected call changes nothing) ---

  Status configure(const Params& p, const BasisParams& bp = BasisParams{}) noexcept {
    return configure(StoredParams(p), bp);  // the same fields, the same validation
  }
  constexpr Status configure(const StoredParams& p, const BasisParams& bp = BasisParams{}) noexcept {
    const Status s = p.validate(K);
    if (!ok(s)) return s;
    if (!Basis::valid(bp)) return Status::kInvalidParameter;
    params_ = p;
    basis_ = bp;
    derive();
    return Status::kOk;
  }

  Status set_desired(int k, const Vec<S, N>& x_d) noexcept { return trajectory_.set(k, x_d); }
  constexpr Status set_desired(int k, const std::array<S, N>& x_d) noexcept { return trajectory_.set(k, x_d.data()); }

  // Row k's bounds as whole rows (elements outside the pattern must be
  // (-Inf, +Inf), else kUnboundedElement), or as the pattern's elements only.
  Status set_row_bounds(int k, const Row& lower, const Row& upper) noexcept { return bounds_.set(k, lower, upper); }
  constexpr Status set_row_bounds(int k, const std::array<S, kBounded>& lower,
                                  const std::array<S, kBounded>& upper) noexcept {
    return bounds_.set_stored(k, lower.data(), upper.data());
  }

  // --- read access -------------------------------------------------------------

  constexpr const StoredParams& params() const noexcept { return params_; }
  constexpr const BasisParams& basis() const noexcept { return basis_; }
  constexpr const Trajectory& desired() const noexcept { return trajectory_; }
  constexpr const Bounds& bounds() const noexcept { return bounds_; }
  // Samples in the trajectory, and the first segment's last sample.
  constexpr int length() const noexcept { return length_; }
  constexpr int initial_segment_end() const noexcept { return initial_end_; }
  // The whole trajectory 0 .. length-1 is set: trials can run.
  constexpr bool ready() const noexcept { return trajectory_.complete(length_); }

  // The desired trajectory's own velocity for row k's feed-forward: the row's
  // xdot_d_hat is used at sample k-1 (one-step-ahead) or k, its command acts
  // d samples later, so v_d(k) = (x_d(k+s) - x_d(k+s-1)) / tau with
  // s = d (one-step-ahead) or d + 1, indices clamped to the trajectory. The
  // natural prior for xdot_d_hat (set it with set_row_weights) and what
  // Generalisation::kDesiredVelocityOffset extrapolates with. Zero when
  // sample_period is 0.
  Vec<S, N> desired_velocity(int k) const noexcept {
    if (!(params_.sample_period > S(0))) return Vec<S, N>::Zero();
    const int n = length_ - 1;
    const int shift = params_.learning_lead + (params_.one_step_ahead ? 0 : 1);
    int a = k + shift;
    int b = a - 1;
    a = a < 0 ? 0 : (a > n ? n : a);
    b = b < 0 ? 0 : (b > n ? n : b);
    return (trajectory_.at(a) - trajectory_.at(b)) / params_.sample_period;
  }

  // Hash of the bounds and the desired trajectory (the configuration tables).
  std::uint64_t tables_hash() const noexcept { return trajectory_.hash(bounds_.hash()); }
  // ... and of the parameters, field by field (no padding bytes).
  std::uint64_t hash() const noexcept { return hash_params(tables_hash()); }
  // Hash of the parameters alone (the fields hash() covers after the tables)
  // and of the basis parameters: what the persisted learned state's header
  // carries (learned_state_codec.hpp), next to tables_hash(). Of the host's
  // representation: the same on every little-endian target (x86-64, aarch64,
  // Cortex-M).
  std::uint64_t params_hash() const noexcept {
    std::uint64_t h = hash_params(kFnv1a64Offset);
    // The bases' parameters are arrays of scalars (no padding); an empty
    // Params (TaylorBasis) contributes nothing.
    if constexpr (!std::is_empty_v<BasisParams>) h = fnv1a64(&basis_, sizeof(BasisParams), h);
    return h;
  }

  // --- what the step reads, derived once when the parameters are set -----------

  // K1(j) + K2 of (6), per coordinate (the same sum the step formed each time).
  constexpr const std::array<S, N>& correction_gains() const noexcept { return k12_; }
  // The correction terms get a solve of their own (needed for w, which the
  // closed-loop and joint-space signals learn from).
  constexpr bool split_solve() const noexcept { return split_solve_; }
  // Anything beyond the paper's law configured (state_hash then covers the
  // history and the per-row counts; the paper's configuration keeps its hash).
  constexpr bool extended_state() const noexcept { return extended_; }

  static constexpr std::size_t bounds_bytes() noexcept { return Bounds::kBytes; }
  static constexpr std::size_t trajectory_bytes() noexcept { return Trajectory::kBytes; }

 private:
  std::uint64_t hash_params(std::uint64_t h) const noexcept {
    const StoredParams& p = params_;
    // S(-1), S(0) and the 0 below: the removed options (correction damping,
    // gain floor, in-flight prediction) at the values they had when off, so
    // every model keeps the hash it had (and its learned-state files).
    const S scalars[] = {p.eps_m, p.eps_d, p.k2, p.solver_damping, p.innovation_pole, p.sample_period,
                         S(-1), p.gain_decay, S(0), p.correction_decay};
    h = fnv1a64(scalars, sizeof(scalars), h);
    h = fnv1a64(p.eps_f.data(), sizeof(S) * N, h);
    h = fnv1a64(p.k1.data(), sizeof(S) * N, h);
    const int words[] = {p.one_step_ahead ? 1 : 0,
                         static_cast<int>(p.generalisation),
                         p.generalisation_window,
                         length_,
                         initial_end_,
                         p.learning_lead,
                         static_cast<int>(p.learning_signal),
                         0};
    h = fnv1a64(words, sizeof(words), h);
    // Fields added later enter the hash only when they are used, so a model
    // without them keeps the hash it had (and its learned-state files).
    if (p.trial_filter_hz > S(0)) h = fnv1a64(&p.trial_filter_hz, sizeof(S), h);
    if (p.one_step_ahead_correction != S(1)) h = fnv1a64(&p.one_step_ahead_correction, sizeof(S), h);
    h = hash_gains(p.gains.velocity, h);
    h = hash_gains(p.gains.f_weights, h);
    return hash_gains(p.gains.g_weights, h);
  }

  template <typename KP>
  static std::uint64_t hash_gains(const KP& g, std::uint64_t h) noexcept {
    if constexpr (requires { g.zero; }) {
      const S v[] = {g.gain, g.zero};
      return fnv1a64(v, sizeof(v), h);
    } else {
      return fnv1a64(&g.gain, sizeof(S), h);
    }
  }

  constexpr void derive() noexcept {
    length_ = params_.length == 0 ? K : params_.length;
    initial_end_ = params_.initial_segment_end == -1 ? length_ - 1 : params_.initial_segment_end;
    for (int j = 0; j < N; ++j) k12_[static_cast<std::size_t>(j)] = params_.k1(j) + params_.k2;
    split_solve_ = params_.learning_signal != LearningSignal::kInnovationPole;
    extended_ = params_.learning_lead != 0 || split_solve_ || params_.gain_decay > S(0) ||
                params_.correction_decay > S(0) || params_.trial_filter_hz > S(0);
  }

  StoredParams params_{};
  BasisParams basis_{};
  Trajectory trajectory_{};
  Bounds bounds_{};
  std::array<S, N> k12_{};
  int length_ = K;
  int initial_end_ = K - 1;
  bool split_solve_ = false;
  bool extended_ = false;
};

}  // namespace ilc
