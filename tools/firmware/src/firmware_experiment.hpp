// The firmware examples' workload: the paper's visual-servoing ILC controller (float, n = 8,
// m = 6, first-order Taylor basis L = 9, constant kernels) learning to replay a demonstrated
// motion, run the way a controller board runs it:
//
//   - the controller's step inside the cycle executor (ilc/loop: run_trial_loop over a
//     TrialSequencer over a CycleExecutor, 20 ms period; the host's experiment runner runs the
//     same trial loop),
//   - the executor's hardware is the CANopen master (ilc::canopen::CellHardware: SYNC, the ten
//     TPDOs of six drives and a camera, six RPDO set-points), with the return to the start
//     between trials done through the drives (no world node: a real cell's bus),
//   - the cell is simulated in the image: the drive and camera slaves of ilc::canopen around a
//     polynomial camera-robot plant (sim::PolynomialServoPlant), driven by SYNC through their
//     own executor, over a static in-image bus (hal::StaticMedium) in a co-simulation with a
//     manual clock (canopen::CoSimulatedCell, the same template the host's in-process cell is
//     wired with).
//
// Three profiles: SmallProfile and PaperProfile (the Cortex-M4 images) hold an IlcController
// whose model run_experiment() builds at run time from demonstration.hpp; M7PaperProfile (the
// Cortex-M7 image) holds an IlcTrainer over a model the compiler built from the same
// demonstration.hpp (paper_model.hpp, constant, in flash) and a data object in RAM. The paper
// and m7_paper runs therefore print the same lines apart from the profile name.
//
// This file and firmware_experiment.cpp are compiled unchanged into the bare-metal images and
// into the host twins (tests/firmware), so the tests can demand that both print the same lines:
// same float and double operations in the same order (-ffp-contract=off, Eigen's scalar paths,
// no libm calls besides sqrt and round, which IEEE-754 requires to be exact or correctly
// rounded). There is no I/O here: every output line goes to a LineSink the caller provides.
#pragma once

#include <cstdint>

#include "ilc/canopen/cell_hardware.hpp"
#include "ilc/canopen/co_simulated_cell.hpp"
#include "ilc/canopen/master.hpp"
#include "ilc/canopen/return_move.hpp"
#include "ilc/core/visual_servo.hpp"
#include "ilc/hal/static_bus.hpp"
#include "ilc/loop/clock_trigger.hpp"
#include "ilc/loop/cycle_record.hpp"
#include "ilc/loop/spsc_ring.hpp"
#include "ilc/loop/trial_loop.hpp"
#include "ilc/loop/trial_sequencer.hpp"
#include "ilc/loop/trial_step_update.hpp"
#include "ilc/sim/polynomial_servo_plant.hpp"
#include "line_sink.hpp"
#include "paper_model.hpp"

namespace ilc::firmware {

// Table sizes. The controller as one object (IlcController: model and data in RAM) takes
// about 2 480 B per sample (float, n=8, m=6, L=9; the formulas are in docs/firmware.md and
// tests/core/test_sizes.cpp). kSmall fits, with the rig and the stack, a Cortex-M4 part with
// 192 KB of RAM; kPaper is the paper's 5 s demonstration at 20 ms, 623 kB, more than such a
// part has (mps2-an386 has 4 MB). M7PaperProfile keeps the model (105 kB) in flash and only
// the data (518 kB) in RAM.
struct SmallProfile {
  static constexpr const char* kName = "small";
  static constexpr int kSamples = 26;  // 0.5 s at 20 ms
  static constexpr int kTrials = 25;
  static constexpr std::uint32_t kRingRecords = 32;  // > kSamples: one trial's cycles
  using Controller = vs::IlcNn<float, kSamples>;     // model built at run time, in RAM
};
struct PaperProfile {
  static constexpr const char* kName = "paper";
  static constexpr int kSamples = kPaperSamples;  // 251: 5 s at 20 ms
  static constexpr int kTrials = 25;              // the paper's Fig. 6 shows 25 trials
  static constexpr std::uint32_t kRingRecords = 256;
  using Controller = vs::IlcNn<float, kSamples>;
};
struct M7PaperProfile {
  static constexpr const char* kName = "m7_paper";
  static constexpr int kSamples = kPaperSamples;
  static constexpr int kTrials = PaperProfile::kTrials;
  static constexpr std::uint32_t kRingRecords = PaperProfile::kRingRecords;
  using Controller = IlcTrainer<PaperModel>;  // a const model (make_paper_model()) + its data
};

template <typename Profile>
using ExperimentController = typename Profile::Controller;

// The payload of a cycle record: the sample and its squared image error, all the per-trial
// report needs (the records are drained after each trial, outside the loop).
struct SampleError {
  std::int32_t sample = -1;
  float error_sq = 0.0f;  // ||x_d(k) - x(k)||^2 of the features the controller stepped with
};

// The update step: the controller's step (loop::TrialStepUpdate) plus the error it saw.
// Controller: an IlcController or an IlcTrainer (both have the per-trial API, length() and
// desired()).
template <typename Controller>
class RecordingUpdate {
 public:
  using Inner = loop::TrialStepUpdate<Controller, canopen::CellImage>;
  using Summary = typename Inner::Summary;
  RecordingUpdate(Controller& c, canopen::CellImage& image) noexcept : c_(c), image_(image), inner_(c, image) {}
  bool begin_trial() noexcept { return inner_.begin_trial(); }
  bool end_trial() noexcept { return inner_.end_trial(); }
  loop::UpdateResult update(loop::Nanos t, loop::Nanos p) noexcept {
    sample_ = inner_.next_sample();
    return inner_.update(t, p);
  }
  void annotate(SampleError& e) const noexcept;
  // What the controller's end_trial() summarised (loop::run_trial_loop reports it).
  [[nodiscard]] const Summary& summary() const noexcept { return inner_.summary(); }

 private:
  Controller& c_;
  canopen::CellImage& image_;
  Inner inner_;
  int sample_ = 0;
};

// The co-simulated cell's hooks in a profile's rig: the cell loop alone (canopen::CellLoopOnly),
// but a type of each profile's own, so each profile instantiates its own CoSimulatedCell, as
// when each rig wired its own cell. All three profiles are compiled into every image (and
// twin): with one instantiation shared by the three, the cell's, the co-simulation's and
// CellHardware's functions had three callers each and GCC inlined them differently, which cost
// several kB of text in every image (4.7 kB in the M7's) and grew the M7's run_experiment frame
// from 2 552 to 4 448 B. The lines printed are the same either way.
template <typename Profile>
struct RigHooks : canopen::CellLoopOnly {};

// Everything the loop runs on, wired once and placed statically by the caller (no heap):
// the in-image bus and cell, the master, the executors.
template <typename Profile>
class ExperimentRig {
 public:
  static constexpr std::size_t kQueueDepth = 32;  // frames per endpoint; a cycle is ~20
  static constexpr std::uint32_t kBins = 32;      // 1 ms histogram bins of the loop statistics
  using Controller = ExperimentController<Profile>;
  using Medium = hal::StaticMedium<kQueueDepth, 2>;
  // The hooks: the cell loop alone, as a type of this profile's own (see RigHooks).
  using Cell = canopen::CoSimulatedCell<Medium, sim::PolynomialServoPlant, kBins, RigHooks<Profile>>;
  using Hardware = typename Cell::Hardware;
  using Trigger = typename Cell::Trigger;
  using Update = RecordingUpdate<Controller>;
  using Mover = canopen::ReturnMove<canopen::CellImage>;
  using Sequencer = loop::TrialSequencer<Hardware, Update, Mover, Trigger, kBins>;
  using Ring = loop::SpscRing<loop::CycleRecord<SampleError>, Profile::kRingRecords>;

  explicit ExperimentRig(Controller& controller) noexcept;

  Medium medium{{"master", "cell"}};
  hal::CanBus& master_bus = medium.endpoint(0);
  hal::CanBus& cell_bus = medium.endpoint(1);
  sim::PolynomialServoPlant plant;
  Cell cell;  // the cell's loop, the co-simulation and the master's side, on the medium's clock
  Update update;
  Mover mover;
  Sequencer sequencer;
  Ring ring;
};

// Prepares `controller` (freshly constructed; an IlcController is configured from
// demonstration.hpp, an IlcTrainer's data is initialised for its ready model: the Jacobian
// weights at their lower bounds, everything else zero), brings the in-image network up, runs
// Profile::kTrials trials and prints, through `sink`: a header line, one line per trial (RMS
// error, segment, events), the loop's and the bus's counts, the FNV-1a hashes of the learned
// table and of the whole training state, and a verdict line. Returns 0 when every controller
// call and every trial succeeded, every value stayed finite, the last trial's RMS error is
// below the first one's and the whole trajectory reached the desired region Omega_D (the
// controller learned); 1 otherwise.
template <typename Profile>
int run_experiment(ExperimentController<Profile>& controller, ExperimentRig<Profile>& rig, LineSink sink);

extern template class ExperimentRig<SmallProfile>;
extern template class ExperimentRig<PaperProfile>;
extern template class ExperimentRig<M7PaperProfile>;
extern template int run_experiment<SmallProfile>(ExperimentController<SmallProfile>&, ExperimentRig<SmallProfile>&,
                                                 LineSink);
extern template int run_experiment<PaperProfile>(ExperimentController<PaperProfile>&, ExperimentRig<PaperProfile>&,
                                                 LineSink);
extern template int run_experiment<M7PaperProfile>(ExperimentController<M7PaperProfile>&,
                                                   ExperimentRig<M7PaperProfile>&, LineSink);

}  // namespace ilc::firmware
