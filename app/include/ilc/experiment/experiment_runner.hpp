// The paper's experiment (section 5): ILC-NN and dynamic Broyden, each for
// `trials` trials on the same cell, every trial from the demonstration's
// start. One runner, used by ilc-demo (in-process, over the bus or not),
// ilc-train (over SocketCAN) and the tests.
//
// Every trial runs in the cycle executor (ilc/loop): a TrialSequencer returns
// the arm to the start (a return move through the drives, when the cell has
// no world node), prepares the trial, runs its cycles - the hardware's read()
// (SYNC and the replies), the controller's step (loop::TrialStepUpdate), the
// hardware's write() (the set-points) - and ends it. Each cycle's record
// (measurement, command, timings) goes into a fixed ring; after the trial,
// outside the loop, loop::run_trial_loop (the trial loop the firmware images
// run too) drains the ring into the runner, which computes what it reports:
// image errors from the features the controller saw and, when it is given a
// ground truth (a simulated cell: ground_truth.hpp), the Cartesian errors of
// feature point 1 from the joint positions (for reporting only; the
// controllers never see it). On a real cell there is none, and those figures
// are NaN (TrialResult::has_cartesian false).
//
// N image features: 8 (one camera) or 16 (two, camera 1's first). The
// controllers are placed statically, once per N (one ILC-NN and two Broydens,
// the tuned and the paper's, sized for K = 251, in double): prepare() configures a
// method's controller afresh, O(K) work that must come before a real-time bus
// is brought up (the loop would not serve the bus meanwhile); run() uses it,
// and re-prepares when it was used already.
#pragma once

#include <Eigen/Core>
#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "ilc/canopen/cell_hardware.hpp"
#include "ilc/canopen/return_move.hpp"
#include "ilc/core/broyden_controller.hpp"
#include "ilc/core/constant_kernel.hpp"
#include "ilc/core/ilc_controller.hpp"
#include "ilc/core/taylor_basis.hpp"
#include "ilc/experiment/experiment_config.hpp"
#include "ilc/experiment/ground_truth.hpp"
#include "ilc/experiment/trajectory.hpp"
#include "ilc/loop/cycle_statistics.hpp"
#include "ilc/loop/spsc_ring.hpp"
#include "ilc/loop/trial_loop.hpp"
#include "ilc/loop/trial_sequencer.hpp"
#include "ilc/loop/trial_step_update.hpp"

namespace ilc::experiment {

struct SampleError {
  double t = 0;                                         // [s]
  Eigen::Vector3d cartesian = Eigen::Vector3d::Zero();  // point 1, robot minus demonstration [m]; NaN without a truth
  double image_norm = 0;                                // ||x_d(k) - x(k)|| [m on the sensor]
};

// One cycle as the loop recorded it (for timing files).
struct CycleRow {
  int trial = 0;   // 1-based
  int sample = 0;  // k
  std::uint8_t sync_counter = 0;
  bool halted = false;
  loop::Nanos release = 0, wake_latency = 0, read_time = 0, update_time = 0, write_time = 0, work_time = 0;
  loop::Nanos sync_sent = 0, last_reply_rx = 0;
};

struct TrialResult {
  std::string method;  // "ilc", "broyden" or "broyden-paper"
  int trial = 0;       // 1-based
  int segment_end = 0;        // last sample of the segment this trial tracked
  double segment_end_s = 0;   // ... in seconds
  int samples_tracked = 0;
  bool has_cartesian = false;  // the Cartesian figures below were measured (a ground truth was given)
  double rms_mm = 0;           // point 1, over the tracked samples (NaN without a ground truth)
  double max_mm = 0;
  double max_feature_err = 0;  // largest image-error norm
  bool left_permitted_region = false;  // a tracked sample other than the cut one had ||e|| > eps_M
  int cut_at = -1;
  bool all_in_desired_region = false;
  std::uint8_t events = 0;     // ilc::TrainingEvent bits (ILC only)
  bool aborted = false;
  std::string abort_reason;
  std::vector<SampleError> samples;
  bool has_first_sample = false;  // what the cell reported at sample 0
  Eigen::VectorXd first_features;  // the N features (empty until has_first_sample)
  Joints first_joints = Joints::Zero();
  std::uint64_t return_cycles = 0;  // cycles of the return move before the trial (0: none)
};

inline constexpr std::uint32_t kStatisticsBins = 20000;  // 1 us bins: 20 ms, then overflow (max stays exact)
using LoopStatistics = loop::CycleStatistics<kStatisticsBins>;

struct MethodRun {
  std::vector<TrialResult> trials;
  int first_trial_all_in_omega_d = -1;  // 1-based; whole trajectory inside Omega_D (ILC)
  // The executors' own measurements: the trials' cycles and the return moves'.
  std::shared_ptr<const LoopStatistics> trial_loop;
  std::shared_ptr<const LoopStatistics> return_loop;
  std::vector<CycleRow> cycles;  // every trial cycle, when RunSetup::keep_cycles
};

using ProgressFn = std::function<void(const TrialResult&)>;

// How a cell is run: the executor's settings, the return move, and the
// program's view of the hardware's faults (text for the abort reasons).
struct RunSetup {
  loop::ExecutorConfig executor{};
  canopen::ReturnMoveConfig return_move{};  // its target: the demonstration's start (set by the runner)
  std::uint64_t max_return_cycles = 3000;   // 60 s at 20 ms
  std::function<std::string()> fault_text;  // why the hardware failed ("" if it does not know)
  std::function<void()> clear_fault;        // before each trial
  bool keep_cycles = false;                 // fill MethodRun::cycles
};

// N image features: 8 (one camera, canopen::CellImage) or 16 (two cameras);
// the class is defined for those two (experiment_runner.cpp).
template <int N>
class BasicExperimentRunner {
 public:
  static constexpr int kN = N;
  static constexpr int kM = 6;
  static constexpr int kMaxSamples = 251;
  using Trajectory = BasicTrajectory<N>;
  using Features = FeaturesOf<N>;
  // One camera: the paper's first-order Taylor basis (L = 9). Two cameras:
  // its constant term alone (L = 1, vs::two_camera::IlcNn): the first-order
  // terms would make a row's weights grow with n^2, and the real cell's
  // schedule (F_f = 0, F_J = 0) never moves their weights from zero, so they
  // change nothing there (docs/experiment.md, "Two cameras").
  using Basis = std::conditional_t<N == kFeatures, TaylorBasis<double, kN>, TaylorBasis<double, kN, 0>>;
  using Ilc = IlcController<double, kN, kM, kMaxSamples, Basis, ConstantKernel<double>>;
  using Broyden = BroydenController<double, kN, kM, kMaxSamples>;
  using Image = loop::ServoImage<N, kM>;  // canopen::CellImage for N = 8
  using Sample = loop::ServoSample<N, kM>;
  using Record = loop::CycleRecord<Sample>;
  using Ring = loop::SpscRing<Record, 512>;

  // Trains on `trajectory` (kept by reference, as `truth`). `truth` null: a
  // real cell, no Cartesian figures. Throws std::invalid_argument for a
  // trajectory of a length the controllers cannot hold.
  BasicExperimentRunner(const ExperimentConfig& config, const Trajectory& trajectory, const GroundTruth* truth = nullptr);

  // Configures the controller of `method` ("ilc", "broyden" or
  // "broyden-paper": Broyden with the paper's s and K whatever broyden.* says) afresh.
  // Throws std::runtime_error if the controller refuses the configuration,
  // std::invalid_argument for an unknown method.
  void prepare(const std::string& method);
  // prepare() for every method of the configuration.
  void prepare_all();

  // All trials of one method on `hardware` (loop::TrialHardware over a
  // canopen::CellImage) released by `trigger`.
  template <typename Hardware, typename Trigger>
  MethodRun run(const std::string& method, Hardware& hardware, Trigger& trigger, const RunSetup& setup,
                const ProgressFn& progress = {});

  // A flag (set by a SIGINT/SIGTERM handler) the executor checks before every
  // cycle: once set, the running trial ends as aborted ("interrupted") after
  // its current cycle, the hardware is stopped safely, and no further trial starts.
  void set_stop_flag(const std::atomic<bool>* stop) { stop_ = stop; }
  [[nodiscard]] bool stop_requested() const { return (stop_ != nullptr && stop_->load()) || !state_error_.empty(); }

  // --state FILE (learned_state_file.hpp, docs/persistence.md), before
  // prepare(): checks that FILE can be written (throws StateFileError).
  // prepare("ilc") then resumes the ILC-NN controller from FILE if it exists
  // (or throws StateFileError: refused, nothing trained), its trials are
  // numbered on from the state's trial count (the world's trial index with
  // them), and after every ILC-NN trial that completed FILE is replaced
  // atomically. A failed save ends the run after that trial (no further
  // trial or method starts) and is reported by state_error(). Broyden is not
  // affected: it keeps no learned state and runs trials 1..N afresh.
  void set_state_file(std::string path);
  [[nodiscard]] const std::string& state_file() const { return state_file_; }
  // ILC-NN trials the state file held when the controller was prepared (0: none, or no file).
  [[nodiscard]] int resumed_trials() const { return ilc_resumed_trials_; }
  // What the state file holds: the ILC-NN trial it was saved after (or
  // loaded with; -1: neither happened in this run) and that table's hash.
  [[nodiscard]] int state_trial() const { return state_trial_; }
  [[nodiscard]] std::uint64_t state_table_hash() const { return state_table_hash_; }
  // Why the last save failed ("" if none did).
  [[nodiscard]] const std::string& state_error() const { return state_error_; }
  [[nodiscard]] const ExperimentConfig& config() const { return config_; }
  [[nodiscard]] const Trajectory& trajectory() const { return trajectory_; }
  [[nodiscard]] bool has_ground_truth() const { return truth_ != nullptr; }

 private:
  template <typename Controller, typename Hardware, typename Trigger>
  MethodRun run_with(Controller& c, const char* method, Hardware& hw, Trigger& trigger, const RunSetup& setup,
                     const ProgressFn& progress);
  SampleError measure(int k, const std::vector<Joints>& joints, const Features& features) const;
  void finish(TrialResult& r) const;
  std::string abort_reason(const loop::TrialOutcome& o, int sample, ilc::Status status, const RunSetup& setup) const;
  bool take_prepared(const std::string& method);

  ExperimentConfig config_;
  const Trajectory& trajectory_;
  const GroundTruth* truth_ = nullptr;
  const std::atomic<bool>* stop_ = nullptr;
  std::string state_file_;
  std::string state_error_;
  int ilc_resumed_trials_ = 0;
  int state_trial_ = -1;
  std::uint64_t state_table_hash_ = 0;
  void save_state_after_trial(int trial);
  bool ilc_prepared_ = false;
  bool broyden_prepared_ = false;
  bool broyden_paper_prepared_ = false;
  std::unique_ptr<Ring> ring_;
};

using ExperimentRunner = BasicExperimentRunner<kFeatures>;
using TwoCameraExperimentRunner = BasicExperimentRunner<kTwoCameraFeatures>;
extern template class BasicExperimentRunner<kFeatures>;
extern template class BasicExperimentRunner<kTwoCameraFeatures>;

// Trials whose per-sample errors are written out (paper Figs. 7-9): the first,
// the first of each new segment, and the last.
std::vector<int> trials_to_trace(const MethodRun& run);

// The statically placed controllers of N features (experiment_runner.cpp):
// each is placed once for the program, as on a controller board.
template <int N = kFeatures>
typename BasicExperimentRunner<N>::Ilc& ilc_storage();
template <int N = kFeatures>
typename BasicExperimentRunner<N>::Broyden& broyden_storage();
template <int N = kFeatures>
typename BasicExperimentRunner<N>::Broyden& broyden_paper_storage();  // "broyden-paper": the paper's s and K

// ---------------------------------------------------------------- run()

template <int N>
template <typename Hardware, typename Trigger>
MethodRun BasicExperimentRunner<N>::run(const std::string& method, Hardware& hardware, Trigger& trigger, const RunSetup& setup,
                                const ProgressFn& progress) {
  if (!take_prepared(method)) prepare(method);
  (void)take_prepared(method);
  if (method == "broyden") return run_with(broyden_storage<N>(), "broyden", hardware, trigger, setup, progress);
  if (method == "broyden-paper")
    return run_with(broyden_paper_storage<N>(), "broyden-paper", hardware, trigger, setup, progress);
  return run_with(ilc_storage<N>(), "ilc", hardware, trigger, setup, progress);
}

template <int N>
template <typename Controller, typename Hardware, typename Trigger>
MethodRun BasicExperimentRunner<N>::run_with(Controller& c, const char* method, Hardware& hw, Trigger& trigger,
                                     const RunSetup& setup, const ProgressFn& progress) {
  constexpr bool kIsIlc = !std::is_same_v<Controller, Broyden>;
  const int K = static_cast<int>(trajectory_.samples());
  Image& image = hw.image();
  loop::TrialStepUpdate<Controller, Image> update(c, image);
  canopen::ReturnMoveConfig move_config = setup.return_move;
  for (std::size_t j = 0; j < 6; ++j) move_config.target[j] = trajectory_.start_joints()(static_cast<Eigen::Index>(j));
  move_config.period = setup.executor.period;
  canopen::ReturnMove<Image> mover(image, move_config);
  loop::ExecutorConfig executor = setup.executor;
  executor.stop_flag = stop_;
  using Sequencer = loop::TrialSequencer<Hardware, decltype(update), decltype(mover), Trigger, kStatisticsBins>;
  auto sequencer = std::make_unique<Sequencer>(hw, update, mover, trigger, executor);

  MethodRun run;
  // A resumed ILC-NN run numbers its trials on (a simulated world's trial index too);
  // Broyden always runs trials 1..N.
  const int first = kIsIlc ? ilc_resumed_trials_ : 0;
  for (int i = 0; i < config_.trials && !stop_requested(); ++i) {
    TrialResult r;
    r.method = method;
    r.trial = first + i + 1;
    if constexpr (kIsIlc) {
      r.segment_end = c.segment_end();
    } else {
      r.segment_end = K - 1;
    }
    r.segment_end_s = trajectory_.time(static_cast<std::size_t>(r.segment_end));
    if (setup.clear_fault) setup.clear_fault();
    // The trial, then its records outside the loop (the one trial loop of every
    // program, host and firmware: loop/trial_loop.hpp).
    std::vector<Joints> joints;  // this trial's joint positions, for the Cartesian ground truth
    joints.reserve(trajectory_.samples());
    const auto report = loop::run_trial_loop(
        *sequencer, first + i, static_cast<std::uint64_t>(K) + 1, setup.max_return_cycles, *ring_,
        [&](const Record& rec) {
          const Sample& p = rec.payload;
          Features x;
          Joints q;
          for (int e = 0; e < kN; ++e) x(e) = p.features[static_cast<std::size_t>(e)];
          for (int j = 0; j < kM; ++j) q(j) = p.joints[static_cast<std::size_t>(j)];
          if (!r.has_first_sample) {
            r.has_first_sample = true;
            r.first_features = x;
            r.first_joints = q;
          }
          joints.push_back(q);
          r.samples.push_back(measure(p.sample, joints, x));
          if (setup.keep_cycles) {
            CycleRow row;
            row.trial = r.trial;
            row.sample = p.sample;
            row.sync_counter = p.sync_counter;
            row.halted = p.halted != 0;
            row.release = rec.release;
            row.wake_latency = rec.wake_latency;
            row.read_time = rec.read_time;
            row.update_time = rec.update_time;
            row.write_time = rec.write_time;
            row.work_time = rec.work_time;
            row.sync_sent = p.sync_sent;
            row.last_reply_rx = p.last_reply_rx;
            run.cycles.push_back(row);
          }
        });
    const loop::TrialOutcome& o = report.outcome;
    r.return_cycles = o.move.cycles;
    if (o.stage != loop::TrialStage::kDone) {
      r.aborted = true;
      r.abort_reason = abort_reason(o, update.next_sample(), update.last_status(), setup);
    }
    const typename Controller::Summary& sum = report.summary;
    if constexpr (kIsIlc) {
      r.events = sum.events;
      r.cut_at = sum.cut_at;
      r.all_in_desired_region = sum.all_in_desired_region && sum.segment_end_before == K - 1;
      finish(r);  // after cut_at: the cut sample does not count as leaving Omega_M
    } else {
      finish(r);
      bool all_in = !r.aborted && r.samples_tracked == K;
      for (const auto& e : r.samples) all_in = all_in && e.image_norm <= config_.ilc.eps_d;
      r.all_in_desired_region = all_in;
    }
    if (r.all_in_desired_region && run.first_trial_all_in_omega_d < 0) run.first_trial_all_in_omega_d = r.trial;
    // Only a completed trial's state is kept: after an interrupted one the
    // file still holds the state before it, and a resume runs it again.
    if constexpr (kIsIlc) {
      if (!r.aborted && !state_file_.empty()) save_state_after_trial(r.trial);
    }
    if (progress) progress(r);
    run.trials.push_back(std::move(r));
  }
  run.trial_loop = std::make_shared<LoopStatistics>(sequencer->executor().statistics());
  run.return_loop = std::make_shared<LoopStatistics>(sequencer->mover_executor().statistics());
  return run;
}

}  // namespace ilc::experiment
