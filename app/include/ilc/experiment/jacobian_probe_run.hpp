// The probe phase of a run (--probe FILE): before training, the robot
// measures its image Jacobian along the demonstration over the same cycle
// executor and hardware as the trials (ilc/probe/jacobian_probe.hpp), and the
// run trains from what it measured instead of the simulator's truth:
//
//   run_probe()          returns to the start (a return move through the
//                        drives, or the world node's reset with trial index
//                        kProbeTrialIndex) and runs the probe's cycles
//   probe_bounds_table() the bounds (23) for every sample k: the estimate
//                        J(k), linear between the two waypoints around k, -+
//                        max(bound_sigmas x standard error, bound_floor x
//                        the row's largest |J|); a version-2 bounds file
//   probe_quality()      in simulation, against the truth (ProbeTruth): per row the
//                        eigenvalues of G_hat^+ J (the six nonzero ones of
//                        J G_hat^+) and the weakest direction's error of
//                        G_hat^+
//   probe_report()       probe.txt: robot time, poses, margins, per waypoint,
//                        and the quality when there is a truth
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ilc/canopen/cell_hardware.hpp"
#include "ilc/canopen/return_move.hpp"
#include "ilc/experiment/bounds_file.hpp"
#include "ilc/experiment/experiment_config.hpp"
#include "ilc/experiment/experiment_runner.hpp"
#include "ilc/loop/cycle_record.hpp"
#include "ilc/loop/trial_sequencer.hpp"
#include "ilc/probe/jacobian_probe.hpp"
#include "ilc/experiment/trajectory.hpp"

namespace ilc::experiment {

inline constexpr int kMaxProbeWaypoints = 128;
// The world node's trial index of the probe (its own noise stream; trials count from 0).
inline constexpr int kProbeTrialIndex = 0xFFFF;

// The probe of N image features (8: one camera, 16: two); the functions
// below are defined for those two (jacobian_probe_run.cpp).
template <int N>
using JacobianProbeOf = probe::JacobianProbe<double, N, 6, kMaxProbeWaypoints, loop::ServoImage<N, 6>>;
using JacobianProbe = JacobianProbeOf<kFeatures>;

template <int N>
struct BasicProbeRun {
  bool ok = false;
  std::string failure;  // why it stopped (the waypoint, its time and the reason), "" when ok
  std::unique_ptr<JacobianProbeOf<N>> probe;
  std::uint64_t cycles = 0;         // the probe's own cycles
  std::uint64_t return_cycles = 0;  // the return to the start before it
  double period_s = 0.02;
};
using ProbeRun = BasicProbeRun<kFeatures>;

// The probe's settings and limits for `cfg` on the demonstration `trained`
// (its start, its waypoints' desired features, the sensor of the built-in
// camera).
probe::ProbeSettings<double> probe_settings(const ExperimentConfig& cfg, double period_s);
probe::ProbeLimits<double, 6> probe_limits(const ExperimentConfig& cfg);
// The waypoint samples: 0, s, 2s, ... and the last sample (s = spacing / tau),
// each inner one moved by up to s / 3 away from the sensor edge when its
// features lie near it.
template <int N>
std::vector<int> probe_waypoint_samples(const ExperimentConfig& cfg, const BasicTrajectory<N>& trained);
// What stopped it, in words.
template <int N>
std::string describe_probe_failure(const JacobianProbeOf<N>& probe, double period_s);
// Why --probe FILE cannot go with the other options a program was given, or ""
// when it can: not with --record-demo, not with given bounds (bounds.file),
// not with an existing learned state (it was trained with other bounds).
std::string probe_option_conflict(const ExperimentConfig& cfg, const std::string& probe_path,
                                  const std::string& record_path, const std::string& state_path);

template <int N, typename Hardware, typename Trigger>
BasicProbeRun<N> run_probe(const ExperimentConfig& cfg, const BasicTrajectory<N>& trained, Hardware& hw, Trigger& trigger,
                           const RunSetup& setup) {
  using Probe = JacobianProbeOf<N>;
  using Image = loop::ServoImage<N, 6>;
  BasicProbeRun<N> run;
  run.period_s = trained.tau();
  auto& image = hw.image();
  run.probe = std::make_unique<Probe>(image, probe_settings(cfg, run.period_s), probe_limits(cfg));
  run.probe->set_start(trained.start_joints());
  // The measured waypoints, and cfg.probe.guides guide waypoints evenly between each two.
  const std::vector<int> samples = probe_waypoint_samples<N>(cfg, trained);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (i > 0)
      for (int g = 1; g <= cfg.probe.guides; ++g) {
        const int k = samples[i - 1] + (samples[i] - samples[i - 1]) * g / (cfg.probe.guides + 1);
        if (k > samples[i - 1] && k < samples[i])
          (void)run.probe->add_waypoint(k, trained.x_d(static_cast<std::size_t>(k)), true);
      }
    (void)run.probe->add_waypoint(samples[i], trained.x_d(static_cast<std::size_t>(samples[i])));
  }
  canopen::ReturnMoveConfig move_config = setup.return_move;
  for (std::size_t j = 0; j < 6; ++j) move_config.target[j] = trained.start_joints()(static_cast<Eigen::Index>(j));
  move_config.period = setup.executor.period;
  canopen::ReturnMove<Image> mover(image, move_config);
  loop::ExecutorConfig executor = setup.executor;
  using Sequencer = loop::TrialSequencer<Hardware, Probe, canopen::ReturnMove<Image>, Trigger, 100>;
  auto sequencer = std::make_unique<Sequencer>(hw, *run.probe, mover, trigger, executor);
  if (setup.clear_fault) setup.clear_fault();
  loop::NoCycleLog log;
  const loop::TrialOutcome o = sequencer->run_trial(kProbeTrialIndex, static_cast<std::uint64_t>(cfg.probe.max_cycles),
                                                    setup.max_return_cycles, log);
  run.cycles = o.run.cycles;
  run.return_cycles = o.move.cycles;
  run.ok = o.stage == loop::TrialStage::kDone && run.probe->finished();
  if (run.ok) return run;
  const std::string why = setup.fault_text ? setup.fault_text() : std::string();
  if (run.probe->failure().reason != probe::ProbeFailure::kNone) {
    run.failure = describe_probe_failure<N>(*run.probe, run.period_s);
  } else if (o.stage == loop::TrialStage::kRunFailed && o.run.exit == loop::LoopExit::kCycleLimit) {
    run.failure = "the probe did not finish within probe.max_cycles = " + std::to_string(cfg.probe.max_cycles) +
                  " cycles (at waypoint " + std::to_string(run.probe->current_waypoint() + 1) + " of " +
                  std::to_string(run.probe->waypoint_count()) + ")";
  } else {
    run.failure = std::string("probe ") + loop::to_string(o.stage) + (o.stage == loop::TrialStage::kRunFailed
                                                                          ? std::string(" (") + loop::to_string(o.run.exit) + ")"
                                                                          : std::string()) +
                  (why.empty() ? "" : ": " + why);
  }
  return run;
}

// The bounds table of a finished probe for K samples (throws std::invalid_argument
// if the probe did not finish).
template <int N>
JacobianBoundsTable probe_bounds_table(const JacobianProbeOf<N>& probe, const ProbeSettings& settings, int samples,
                                       const std::string& file);

struct ProbeRowQuality {
  double min_real = 0, max_real = 0;  // of the six eigenvalues of G_hat^+ J
  double max_deviation = 0;           // max |lambda - 1|
  double max_phase_deg = 0;           // max |arg lambda|
  double weakest_error = 0;           // |G_hat^+ u_w - J^+ u_w| / |J^+ u_w|, u_w J's weakest image direction
};
struct ProbeQuality {
  std::vector<ProbeRowQuality> rows;
  int rows_real_in_range = 0;  // every Re lambda in [0.7, 1.3]
  int rows_within_02 = 0;      // every |lambda - 1| <= 0.2
  double min_real = 0, max_real = 0, max_deviation = 0, max_phase_deg = 0;
  double median_weakest_error = 0, max_weakest_error = 0;
};
// The truth at the probe's poses (simulation): the smallest margin of the
// true features to the sensor edge [px] and the smallest distance to a joint
// limit of the simulated arm [rad].
struct ProbePoseTruth {
  double min_margin_px = 0;
  double min_joint_clearance = 0;
  int poses = 0;
};

// What a simulated cell knows that the probe measures (the simulator's side:
// app/include/ilc/experiment/simulated/simulated_run.hpp). A real cell has none.
template <int N>
class BasicProbeTruth {
 public:
  using ImageJacobian = ImageJacobianOf<N>;
  virtual ~BasicProbeTruth() = default;
  [[nodiscard]] virtual std::size_t samples() const = 0;
  // The true J(k) at the pose the teacher showed at sample k (the seen pose), and that pose.
  [[nodiscard]] virtual const ImageJacobian& jacobian(std::size_t k) const = 0;
  [[nodiscard]] virtual Joints seen_pose(std::size_t k) const = 0;
  // The true J at any pose.
  [[nodiscard]] virtual ImageJacobian jacobian_at(const Joints& q) const = 0;
  [[nodiscard]] virtual ProbePoseTruth pose_truth(const JacobianProbeOf<N>& probe) const = 0;
};
using ProbeTruth = BasicProbeTruth<kFeatures>;

// The estimate of `table` against the truth's J(k).
template <int N>
ProbeQuality probe_quality(const JacobianBoundsTable& table, const BasicProbeTruth<N>& truth);
// max |lambda - 1| over the eigenvalues of g^+ j (g a model of the Jacobian j).
template <int N>
double max_eigen_deviation(const ImageJacobianOf<N>& g, const ImageJacobianOf<N>& j);

// probe.txt. `truth` null on a real cell (the figures that need it are said to be missing).
template <int N>
std::string probe_report(const BasicProbeRun<N>& run, const ExperimentConfig& cfg, const JacobianBoundsTable* table,
                         const BasicProbeTruth<N>* truth);

}  // namespace ilc::experiment
