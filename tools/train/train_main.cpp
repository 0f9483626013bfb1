// ilc-train: the controller process. Runs the paper's experiment (ILC-NN and
// dynamic Broyden, the runner and configuration of ilc-demo) in the cycle
// executor over the CANopen master - against ilc-sim on a SocketCAN
// interface, a real cell of six drives and a camera (--reset drives), or the
// simulated cell on a thread over an in-process loopback bus - and writes the
// same result files as ilc-demo. On a cell it cannot know to be simulated
// (--can with --reset drives) it builds no simulated world: it trains from the
// teach (demo.features, bounds.file or --probe), and its result files say
// which figures need the simulator's ground truth. With cell.cameras = 2 the
// cell has a second camera (node 0x12): the master brings up and collects
// both, and the runner, the probe and a recording use all 16 features.
#include <sys/prctl.h>

#include <algorithm>
#include <atomic>
#include <exception>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "ilc/canopen/cell_file.hpp"
#include "ilc/canopen/cell_hardware.hpp"
#include "ilc/canopen/describe.hpp"
#include "ilc/canopen/return_move.hpp"
#include "ilc/experiment/command_line.hpp"
#include "ilc/experiment/demonstration_recorder.hpp"
#include "ilc/experiment/experiment_options.hpp"
#include "ilc/experiment/experiment_session.hpp"
#include "ilc/experiment/learned_state_file.hpp"
#include "ilc/experiment/stop_signal.hpp"
#include "ilc/experiment/simulated/simulated_run.hpp"
#include "ilc/experiment/training_inputs.hpp"
#include "ilc/hal/clock.hpp"
#include "ilc/hal/logging_bus.hpp"
#include "ilc/hal/loopback_bus.hpp"
#include "ilc/hal/node_filters.hpp"
#include "ilc/hal/socketcan_bus.hpp"
#include "ilc/loop/clock_trigger.hpp"
#include "ilc/loop/immediate_trigger.hpp"
#include "ilc/sim/cell_thread.hpp"
#include "ilc/timing/monotonic_clock.hpp"

namespace ie = ilc::experiment;
namespace hal = ilc::hal;
namespace co = ilc::canopen;

namespace {

void usage(const ie::ExperimentConfig& defaults) {
  std::printf(
      "usage: ilc-train (--can IFACE | --loopback) [options]\n"
      "The controller process of the experiment: runs the trials of ILC-NN and dynamic Broyden\n"
      "(the same runner and configuration as ilc-demo) in the cycle executor over the CANopen\n"
      "master, against the cell on CAN (start `ilc-sim --can IFACE` with the same configuration\n"
      "first, or in any order: this program waits for the nodes), and writes trials.csv,\n"
      "errors_*.csv, demonstration.csv and summary.txt to the output directory. With\n"
      "cell.cameras = 2 the cell has a second camera, node 0x12 (ilc-sim needs the same setting):\n"
      "the master waits for both cameras every SYNC and the controllers use their 16 features.\n\n"
      "bus:\n"
      "  --can IFACE          SocketCAN interface (vcan0, can0, ...)\n"
      "  --loopback           no kernel CAN: the simulated cell on a thread over an in-process\n"
      "                       loopback bus, in real time (what tools/hil-bench compares with vcan)\n"
      "  --reset world|drives how the arm returns to the start between trials: world (default):\n"
      "                       the simulator's world node 0x11 resets it; drives: the master moves\n"
      "                       it back through the drives (a real cell: six drives and a camera;\n"
      "                       run ilc-sim with --no-world-node)\n"
      "  --period MS          SYNC period: 0 = lockstep, the next SYNC as soon as a cycle is\n"
      "                       complete (default; tests), 20 = real time with absolute deadlines\n"
      "  --reply-timeout MS   how long a SYNC's replies may take (default 200)\n"
      "  --bringup-timeout S  how long to wait for the nodes' first heartbeats (default 10)\n"
      "  --cell FILE          the cell file: the devices expected at the nodes and what the master\n"
      "                       writes to them over SDO after the NMT reset, before the start\n"
      "                       (hal/cells/ilc-sim.cell; format: docs/can.md); without it no SDO.\n"
      "                       A file with [camera2] (hal/cells/ilc-sim-two-cameras.cell) needs\n"
      "                       cell.cameras = 2, one without it cell.cameras = 1 (else exit 2)\n"
      "  --log FILE           candump -L format log of every frame this process sent or received\n"
      "  --timing FILE        the loop's per-cycle records as CSV (SYNC -> replies, read, update,\n"
      "                       write, wake-up, jitter; tools/hil-bench)\n"
      "  --sim-timing FILE    with --loopback: the drives' view, SYNC -> last set-point, CSV\n"
      "  --record-demo FILE   record a demonstration instead of training (docs/teach.md): with the\n"
      "                       world node the cell plays the teacher (TrialControl PlayDemonstration),\n"
      "                       on a real cell (--reset drives) the teacher moves the cube meanwhile;\n"
      "                       the camera's features at the SYNC rate for K samples go to FILE\n"
      "                       (t_s,u1_px,...,v4_px; with cell.cameras = 2 both cameras', then\n"
      "                       c2u1_px,...,c2v4_px); train from it with --demo FILE\n"
      "  --probe FILE         before training, the robot measures its image Jacobian along the\n"
      "                       demonstration over this bus (small joint offsets at waypoints; settings\n"
      "                       probe.*), writes FILE (a version-2 bounds file: the bounds (23) and the\n"
      "                       estimate), and trains from it; probe.txt in the output directory says\n"
      "                       what it measured. Works with --reset drives and no world node; reuse\n"
      "                       FILE with --bounds. A probe that cannot keep a limit stops (exit 1)\n"
      "%s"
      "  --quiet              no per-trial progress lines\n"
      "  --help               this text\n\n"
      "experiment (as ilc-demo):\n%s\n"
      "The output directory is locked while a run uses it (a second run on it is refused), and\n"
      "its result files are replaced only by a complete new set (written aside, then renamed).\n"
      "SIGINT/SIGTERM stop the run cleanly: the trial in progress is aborted after its cycle,\n"
      "the drives are stopped and the network put to pre-operational, the log is completed,\n"
      "the results are not written (the directory keeps what it had). During bring-up the\n"
      "signal takes effect when bring-up ends (at most --bringup-timeout).\n\n"
      "exit status: 0 done, 1 the bus failed during the run (trials aborted, timeouts, a recording\n"
      "cut short) or the cell runs another world configuration than this one (checked at every\n"
      "trial's start), 2 bad option or configuration or a refused --state file, 3 the network\n"
      "could not be brought up, 4 the results, the recording, the log, a timing file or the\n"
      "--state file could not be written or the output directory is in use, 128+N stopped by\n"
      "signal N.\n\n"
      "settings (defaults = the paper's values):\n%s",
      ie::state_option_help(), ie::ExperimentOptions::help(), ie::describe(defaults).c_str());
}

constexpr int kExitOutput = 4;

constexpr ie::Program kProgram{"ilc-train"};

// f(trigger) with the trigger --period selects: absolute deadlines every
// period, or lockstep (0: the next cycle as soon as one is complete).
template <typename F>
auto with_trigger(hal::Nanos period, ilc::timing::MonotonicClock& clock, F&& f) {
  if (period > 0) {
    ilc::loop::ClockTrigger<ilc::timing::MonotonicClock> trigger(clock);
    return f(trigger);
  }
  ilc::loop::ImmediateTrigger<ilc::timing::MonotonicClock> trigger(clock);
  return f(trigger);
}

// The features every camera of `world` reports now, camera 1's first (N of them).
template <int N>
ie::FeaturesOf<N> camera_features(const ilc::sim::World& world) {
  ie::FeaturesOf<N> x;
  for (int c = 0; c < N / ie::kFeaturesPerCamera; ++c)
    x.template segment<ie::kFeaturesPerCamera>(c * ie::kFeaturesPerCamera) = world.camera_features(static_cast<std::size_t>(c));
  return x;
}
// What every camera of `world` sees of the cube at joints q (no noise), camera 1's first.
template <int N>
ie::FeaturesOf<N> model_features(const ilc::sim::World& world, const ie::Joints& q) {
  ie::FeaturesOf<N> x;
  for (int c = 0; c < N / ie::kFeaturesPerCamera; ++c)
    x.template segment<ie::kFeaturesPerCamera>(c * ie::kFeaturesPerCamera) = world.model(static_cast<std::size_t>(c)).features(q).image;
  return x;
}

// Trials that started from another state than this configuration gives (the
// cell runs another --config/--set, or another teach). With the world node the
// start is this configuration's exactly, within the codec's rounding.
// Returned through the drives, the joints must be at the trajectory's start
// within the move's tolerance, and the cameras must see there what this
// configuration's simulated cameras see (within their image noise, plus what
// the joints' tolerance moves) - or, on a cell with no simulator in this
// process (`reference` null), what the teach showed at its start, within
// Omega_M. With two cameras all 16 features are compared: a second camera
// placed elsewhere (another sim.camera2) is another configuration too.
template <int N>
int count_mismatches(const std::vector<ie::NamedRun>& runs, const ie::ExperimentConfig& cfg, bool world_node,
                     double tolerance, const ilc::sim::World* reference, const ie::BasicTrajectory<N>& trained) {
  std::optional<ilc::sim::World> probe;
  if (reference != nullptr) probe.emplace(ie::world_config_for(cfg));
  const double pitch = ie::builtin_teach_geometry().sensor.pixel_pitch;
  int mismatches = 0;
  for (const auto& nr : runs)
    for (const auto& t : nr.run.trials) {
      if (!t.has_first_sample) continue;
      double dq = 0, df = 0;
      bool ok = false;
      if (world_node && probe) {
        probe->reset_trial(static_cast<std::uint64_t>(t.trial - 1));
        dq = (t.first_joints - probe->joint_positions()).cwiseAbs().maxCoeff();
        df = (t.first_features - camera_features<N>(*probe)).cwiseAbs().maxCoeff();
        ok = df <= 0.6 * hal::dict::kImageCoordinateResolution && dq <= 0.6 * hal::dict::kPositionResolution;
      } else if (probe) {
        dq = (t.first_joints - probe->demonstration().theta_d(0)).cwiseAbs().maxCoeff();
        df = (t.first_features - model_features<N>(*probe, t.first_joints)).cwiseAbs().maxCoeff();
        ok = dq <= tolerance + hal::dict::kPositionResolution && df <= 1e-7 + 6.0 * cfg.noise_px * pitch;
      } else {
        dq = (t.first_joints - trained.start_joints()).cwiseAbs().maxCoeff();
        df = (t.first_features - trained.x_d(0)).norm();
        ok = dq <= tolerance + hal::dict::kPositionResolution && df <= cfg.ilc.eps_m;
      }
      if (!ok && mismatches++ == 0)
        std::fprintf(stderr,
                     "ilc-train: the cell's start of %s trial %d differs from this configuration's (features by %.3g "
                     "m, joints by %.3g rad): is ilc-sim running with the same --config/--set?\n",
                     nr.method.c_str(), t.trial, df, dq);
    }
  return mismatches;
}

// What main() read besides the configuration, for the run.
struct TrainRun {
  std::string iface, log_path, timing_path, sim_timing_path, record_path, state_path, probe_path, cell_path;
  bool loopback = false, quiet = false, world_node = true;
  bool simulated = true;  // a world node or the loopback cell: the simulator's reference exists here
  hal::Nanos period = 0;
  co::MasterConfig mc;  // its bringup_timeout (the slaves come from the cell file or the camera count)
  co::CellConfig cc;
  std::optional<co::CellFile> cell_file;
  ie::OutputDirectory* out = nullptr;  // locked; null for --record-demo
  std::FILE* log = nullptr;            // --log, owned by main()
};

// The run with N image features: one camera's 8 (nodes 0x10) or two cameras'
// 16 (0x10 and 0x12): the master, the loop's hardware and image, the runner,
// the probe and the recording all follow N.
template <int N>
int train(ie::ExperimentConfig& cfg, TrainRun& r) {
  constexpr std::size_t kCameras = static_cast<std::size_t>(N / ie::kFeaturesPerCamera);
  using Runner = ie::BasicExperimentRunner<N>;
  using Trajectory = ie::BasicTrajectory<N>;
  const bool loopback = r.loopback, quiet = r.quiet, world_node = r.world_node;
  const hal::Nanos period = r.period;
  const std::string &log_path = r.log_path, &timing_path = r.timing_path, &sim_timing_path = r.sim_timing_path,
                    &record_path = r.record_path, &state_path = r.state_path, &probe_path = r.probe_path,
                    &cell_path = r.cell_path;
  std::string& iface = r.iface;
  ie::OutputDirectory* out = r.out;
  try {
    // Everything slow is done before any socket is open: the controllers' O(K)
    // configuration would keep the loop from serving the bus.
    // In simulation, the reference: the demonstrations and the kinematics the
    // ground truth comes from. None on a real cell.
    std::optional<ilc::sim::World> reference;
    if (r.simulated) reference.emplace(ie::world_config_for(cfg));
    // The runner is made and prepared from what it trains with: before the
    // bus, or, with --probe, once the probe has measured the bounds. In
    // simulation it keeps references to the training demonstrations (one per
    // camera) and to `reference`; on a real cell to the teach's trajectory.
    std::vector<ilc::sim::Demonstration> trained_demonstrations;
    std::optional<Trajectory> teach_trajectory;
    std::unique_ptr<ie::SimulatedRunnerOf<N>> simulated_runner;
    std::unique_ptr<Runner> teach_runner;
    Runner* runner = nullptr;
    if (!state_path.empty() && !record_path.empty())
      return kProgram.fail("--state and --record-demo exclude each other: a recording trains nothing");
    if (!state_path.empty() && std::find(cfg.methods.begin(), cfg.methods.end(), "ilc") == cfg.methods.end())
      return kProgram.fail("--state keeps ILC-NN's learned state, but the methods do not include ilc");
    auto make_runner = [&]() -> int {
      if (reference) {
        trained_demonstrations = ie::training_demonstrations(cfg, *reference);
        simulated_runner = ie::make_simulated_runner<N>(cfg, trained_demonstrations, *reference);
        runner = simulated_runner.get();
      } else {
        teach_trajectory.emplace(ie::trajectory_from_teach<N>(cfg));  // a real cell: the teach alone (docs/teach.md)
        teach_runner = std::make_unique<Runner>(cfg, *teach_trajectory, nullptr);
        runner = teach_runner.get();
      }
      runner->set_stop_flag(&ie::stop_flag());
      if (!state_path.empty()) {
        try {
          runner->set_state_file(state_path);
        } catch (const ie::StateFileError& e) {
          return kProgram.fail(e.what(), kExitOutput);
        }
      }
      runner->prepare_all();  // with --state: ILC-NN resumes from the file, or the file is refused (nothing runs)
      return 0;
    };
    if (record_path.empty() && probe_path.empty())
      if (const int e = make_runner(); e != 0) return e;

    // The bus: SocketCAN, or a real-time loopback medium with the cell on a thread.
    const auto master_filters = hal::consumed_filters(hal::NodeRole::Master, 0, kCameras);
    if (!master_filters)
      return kProgram.fail("the master's CAN filters: " + std::string(hal::to_string(master_filters.status())), 3);
    const hal::FilterList& filters = master_filters.value();
    std::optional<hal::SocketCanBus> socket_bus;
    std::shared_ptr<hal::LoopbackMedium> medium;
    std::optional<hal::LoopbackBus> loop_bus;
    std::unique_ptr<ilc::sim::BasicCellThread<kCameras>> cell_thread;
    hal::CanBus* raw = nullptr;
    if (loopback) {
      medium = hal::LoopbackMedium::create();
      loop_bus.emplace(medium, "master");
      if (const hal::Status s = loop_bus->set_filters(filters.view()); s != hal::Status::kOk)
        return kProgram.fail("the loopback bus refused the master's filters: " + std::string(hal::to_string(s)), 3);
      co::SlaveCellConfig so;
      so.world_node = world_node;
      cell_thread = std::make_unique<ilc::sim::BasicCellThread<kCameras>>(medium, ie::world_config_for(cfg), so);
      raw = &*loop_bus;
      iface = "loopback";
    } else {
      hal::SocketCanOptions so;
      so.interface = iface;
      so.filters.assign(filters.view().begin(), filters.view().end());
      socket_bus.emplace(so);
      if (const hal::Status s = socket_bus->open(); s != hal::Status::kOk)
        return kProgram.fail(hal::describe_open_failure(iface, s), 3);
      raw = &*socket_bus;
    }
    std::optional<hal::CandumpWriter> log_writer;  // whole records only
    if (r.log != nullptr) log_writer.emplace(r.log, iface);
    hal::LoggingBus bus(*raw, log_writer ? &*log_writer : nullptr, hal::wall_clock_offset());

    // The master and the cell as the loop's hardware: the master supervises
    // and collects as many cameras as the image holds (the cell file's count
    // was checked against cell.cameras in main()).
    const co::MasterConfig mc = [&] {
      co::MasterConfig m = r.cell_file ? r.cell_file->master : co::MasterConfig::cell(world_node, kCameras);
      m.bringup_timeout = r.mc.bringup_timeout;
      return m;
    }();
    co::CellConfig cc = r.cc;
    cc.world_node = world_node;
    ilc::timing::MonotonicClock clock;
    auto master = std::make_unique<co::Master>(bus, mc);
    co::CellImageOf<kCameras> image;
    co::CellHardware<ilc::timing::MonotonicClock, kCameras> hardware(*master, clock, image, cc);
    if (!quiet) std::printf("ilc-train: waiting for the cell's nodes on %s ...\n", iface.c_str());
    std::fflush(stdout);
    if (!hardware.bring_up()) return kProgram.fail("network bring-up failed: " + co::describe(master->fault()), 3);
    if (!quiet && r.cell_file)
      std::printf("ilc-train: %zu SDO steps of %s done (identity checked, configuration written)\n",
                  mc.boot.count, cell_path.c_str());
    if (!quiet)
      std::printf("ilc-train: drives 1-6, camera 0x10%s%s operational; period %s\n", kCameras == 2 ? ", camera 0x12" : "",
                  world_node ? ", world 0x11" : " (reset through the drives)",
                  period > 0 ? (std::to_string(period / ilc::loop::kNanosPerMilli) + " ms").c_str() : "lockstep");

    if (!record_path.empty()) {  // teach: record, write, done
      master->clear_fault();
      std::vector<ie::FeaturesOf<N>> features;
      try {
        features = ie::record_demonstration_paced(hardware, clock, period, ie::builtin_teach_geometry().samples, &ie::stop_flag(),
                                                  [&] { return co::describe(master->fault()); });
      } catch (const std::runtime_error& e) {
        hardware.shut_down();
        if (cell_thread) cell_thread->stop();
        if (ie::stop_signal() != 0) {
          std::fprintf(stderr, "ilc-train: stopped by %s: %s; nothing written\n", ie::stop_signal_name(), e.what());
          return 128 + ie::stop_signal();
        }
        return kProgram.fail(std::string(e.what()) + "; nothing written", 1);
      }
      hardware.shut_down();
      if (cell_thread) cell_thread->stop();
      const ie::TeachGeometry teach = ie::builtin_teach_geometry();
      ie::write_demonstration_file<N>(record_path, features, teach.tau, teach.sensor);
      bus.finish_log();
      if (log_writer && (!log_writer->flush() || log_writer->lines_lost() > 0 || bus.frames_dropped() > 0))
        return kProgram.fail("the demonstration is written, the log " + log_path + " is not complete", kExitOutput);
      if (!quiet) std::printf("ilc-train: recorded %zu samples of the demonstration to %s\n", features.size(), record_path.c_str());
      return 0;
    }
    ie::RunSetup setup;
    setup.executor.period = period > 0 ? period : hal::dict::kControlPeriod;  // lockstep: the nominal period
    setup.executor.start_delay = period > 0 ? period : 0;
    setup.executor.histogram_bin = ilc::loop::kNanosPerMicro;
    setup.fault_text = [&] { return co::describe(master->fault()); };
    setup.clear_fault = [&] { master->clear_fault(); };
    setup.keep_cycles = !timing_path.empty();

    // --probe: the robot measures the Jacobian over this bus, then the run trains from it.
    std::string probe_text;
    if (!probe_path.empty()) {
      // The path the probe follows: the simulator's recordings, or the teach (its bounds are what the probe measures).
      const Trajectory to_probe = reference ? ie::simulated_trajectory<N>(cfg, ie::training_demonstrations(cfg, *reference))
                                            : ie::trajectory_from_teach<N>(cfg, false);
      ie::BasicProbeRun<N> probe;
      probe = with_trigger(period, clock, [&](auto& trigger) { return ie::run_probe(cfg, to_probe, hardware, trigger, setup); });
      if (!probe.ok) {
        hardware.shut_down();
        if (cell_thread) cell_thread->stop();
        if (ie::stop_signal() != 0) {
          std::fprintf(stderr, "ilc-train: stopped by %s during the probe; nothing written\n", ie::stop_signal_name());
          return 128 + ie::stop_signal();
        }
        return kProgram.fail(probe.failure, 1);
      }
      // What follows the measurement - the bounds table and its file, the
      // report (against the truth in simulation: 251 eigen-decompositions),
      // the controllers' O(K) configuration from it - takes tens of ms here
      // and more on a slow machine. It runs on a thread of its own while this
      // one keeps serving the bus: the network waits in pre-operational, the
      // master's heartbeat goes on, and the first trial starts the network again.
      hardware.shut_down();
      std::atomic<bool> prepared{false};
      int prepare_result = 0;
      std::exception_ptr prepare_error;
      std::thread preparing([&] {
        try {
          ie::adopt_probe<N>(cfg, probe, probe_path, static_cast<int>(to_probe.samples()));
          // A real cell has no truth: then the report says which figures need the simulator.
          std::unique_ptr<ie::BasicProbeTruth<N>> probe_truth;
          if (reference) probe_truth = ie::simulated_probe_truth<N>(*reference);
          probe_text = ie::probe_report<N>(probe, cfg, cfg.bounds_table.get(), probe_truth.get());
          prepare_result = make_runner();
        } catch (...) {
          prepare_error = std::current_exception();
        }
        prepared = true;
      });
      while (!prepared) hardware.idle_for(ilc::loop::milliseconds(5));
      preparing.join();
      if (prepare_error) std::rethrow_exception(prepare_error);
      if (prepare_result != 0) return prepare_result;
      if (!quiet)
        std::printf("ilc-train: the probe measured the Jacobian at %d waypoints (and passed %d guides) in %llu cycles (%.1f s of "
                    "robot time); wrote %s\n",
                    probe.probe->waypoint_count() - probe.probe->guide_count(), probe.probe->guide_count(),
                    static_cast<unsigned long long>(probe.cycles), static_cast<double>(probe.cycles) * probe.period_s,
                    probe_path.c_str());
    }
    Runner& run = *runner;
    const Trajectory& trained = run.trajectory();
    if (!quiet) std::printf("%s", ie::training_inputs_text(cfg).c_str());

    bool bus_failed = false;
    auto on_trial = [&](const ie::TrialResult& t) {
      if (t.aborted) bus_failed = true;
      if (!quiet || t.aborted) std::printf("%s\n", ie::progress_line(t, cfg.trials).c_str());
      std::fflush(stdout);
    };
    std::vector<ie::NamedRun> runs;
    runs = with_trigger(period, clock, [&](auto& trigger) { return ie::run_methods(run, hardware, trigger, setup, on_trial); });
    hardware.shut_down();
    if (cell_thread) cell_thread->stop();
    std::string log_error;
    bus.finish_log();  // every frame still in the log ring to the writer, before its last flush
    if (log_writer && (!log_writer->flush() || log_writer->lines_lost() > 0))
      log_error = std::to_string(log_writer->lines_lost()) + " of " +
                  std::to_string(log_writer->lines_written() + log_writer->lines_lost()) + " lines could not be written";
    if (log_writer && bus.frames_dropped() > 0)
      log_error += (log_error.empty() ? "" : "; ") + std::to_string(bus.frames_dropped()) +
                   " frames were not logged (the log ring was full: the writer fell behind)";
    if (r.log != nullptr) {
      std::FILE* log = r.log;
      r.log = nullptr;  // closed here: main() must not close it again
      if (std::fclose(log) != 0 && log_error.empty()) log_error = std::string("close: ") + std::strerror(errno);
    }
    if (!log_error.empty()) std::fprintf(stderr, "ilc-train: cannot write the log %s: %s\n", log_path.c_str(), log_error.c_str());
    if (ie::stop_signal() != 0) {
      int complete = 0;
      for (const auto& nr : runs)
        for (const auto& t : nr.run.trials) complete += t.aborted ? 0 : 1;
      std::fprintf(stderr,
                   "ilc-train: stopped by %s: the trial in progress was aborted, the drives stopped and the network "
                   "put to pre-operational; %d trial(s) were complete; their results are not written (%s keeps what it "
                   "had)%s\n",
                   ie::stop_signal_name(), complete, cfg.out_dir.c_str(),
                   log_path.empty() || !log_error.empty() ? "" : ("; the log " + log_path + " is complete").c_str());
      return 128 + ie::stop_signal();
    }
    if (!probe_text.empty()) out->add("probe.txt", probe_text);
    const std::string summary = ie::write_outputs<N>(*out, cfg, runs, trained);
    if (!timing_path.empty()) ie::OutputDirectory::write_file_atomically(timing_path, ie::cycles_csv(runs, period));
    if (cell_thread && !sim_timing_path.empty()) {
      std::string csv = "counter,setpoints,sync_to_last_setpoint_us\n";
      for (const co::SlaveCellSample& s : cell_thread->records()) {
        if (s.previous_counter == 0) continue;
        char line[96];
        std::snprintf(line, sizeof line, s.previous_setpoints > 0 ? "%u,%u,%.3f\n" : "%u,%u,\n",
                      static_cast<unsigned>(s.previous_counter), static_cast<unsigned>(s.previous_setpoints),
                      ilc::loop::to_microseconds(s.previous_sync_to_last_setpoint));
        csv += line;
      }
      ie::OutputDirectory::write_file_atomically(sim_timing_path, csv);
    }
    std::printf("\n%s\n", summary.c_str());
    for (const auto& nr : runs) std::printf("%s", ie::loop_report(nr).c_str());
    const co::CellCounters& cells = hardware.counters();
    std::printf("bus: %llu complete cycles, %llu reply timeouts, %llu safe stops; %s; tx %llu frames, rx %llu (%llu dropped)\n",
                (unsigned long long)cells.cycles_complete, (unsigned long long)cells.reply_timeouts,
                (unsigned long long)cells.safe_stops, co::describe(master->counters()).c_str(),
                (unsigned long long)bus.statistics().tx_frames, (unsigned long long)bus.statistics().rx_frames,
                (unsigned long long)bus.statistics().rx_dropped);
    std::printf("results: %s/trials.csv, %s/errors_*.csv, %s/summary.txt\n", cfg.out_dir.c_str(),
                cfg.out_dir.c_str(), cfg.out_dir.c_str());
    if (!state_path.empty() && run.state_trial() >= 0)
      std::printf("learned state: %s holds ILC-NN after trial %d, table hash %016llx\n", state_path.c_str(),
                  run.state_trial(), static_cast<unsigned long long>(run.state_table_hash()));
    if (!run.state_error().empty()) return kProgram.fail(run.state_error(), kExitOutput);  // never silent
    const int mismatches = count_mismatches<N>(runs, cfg, world_node, co::ReturnMoveConfig{}.tolerance,
                                               reference ? &*reference : nullptr, trained);
    if (mismatches > 0)
      return kProgram.fail(std::to_string(mismatches) +
                      " trial(s) started from another state than this configuration gives: the cell runs another "
                      "configuration, the results do not describe this one",
                  1);
    if (!log_error.empty()) return kProgram.fail("the results are complete, the log is not (see above)", kExitOutput);
    const co::MasterCounters& c = master->counters();
    if (bus_failed || cells.reply_timeouts > 0 || c.ack_timeouts > 0 || c.send_failures > 0 || c.nodes_lost > 0)
      return kProgram.fail("the bus failed during the run (see the counters above)", 1);
  } catch (const ie::OutputError& e) {
    return kProgram.fail(e.what(), kExitOutput);
  } catch (const std::exception& e) {
    return kProgram.fail(e.what());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  ie::ExperimentConfig cfg;
  ie::ExperimentOptions experiment_options;
  std::string iface, log_path, timing_path, sim_timing_path, record_path, state_path, probe_path, cell_path;
  bool loopback = false, quiet = false, world_node = true;
  hal::Nanos period = 0;
  co::MasterConfig mc = co::MasterConfig::cell(true);
  co::CellConfig cc;
  ie::CommandLine cl;
  cl.option("--can", [&](const std::string& v) { iface = v; });
  cl.flag("--loopback", [&] { loopback = true; });
  cl.option("--reset", [&](const std::string& r) {
    if (r != "world" && r != "drives") throw std::invalid_argument("--reset expects world or drives, got '" + r + "'");
    world_node = r == "world";
  });
  cl.option("--period", [&](const std::string& v) {
    period = hal::milliseconds(ie::parse_whole_number("--period", v, 0, 10'000));
  });
  cl.option("--reply-timeout", [&](const std::string& v) {
    cc.reply_budget = hal::milliseconds(ie::parse_whole_number("--reply-timeout", v, 1, 60'000));
  });
  cl.option("--bringup-timeout", [&](const std::string& v) {
    mc.bringup_timeout = hal::seconds(ie::parse_whole_number("--bringup-timeout", v, 1, 3600));
  });
  cl.option("--cell", [&](const std::string& v) { cell_path = v; });
  cl.option("--log", [&](const std::string& v) { log_path = v; });
  cl.option("--timing", [&](const std::string& v) { timing_path = v; });
  cl.option("--sim-timing", [&](const std::string& v) { sim_timing_path = v; });
  cl.option("--record-demo", [&](const std::string& v) { record_path = v; });
  cl.option("--state", [&](const std::string& v) { state_path = v; });
  cl.option("--probe", [&](const std::string& v) { probe_path = v; });
  cl.flag("--quiet", [&] { quiet = true; });
  if (const int rc = cl.parse_for_main(argc, argv, &experiment_options, kProgram, [&] { usage(cfg); }); rc >= 0) return rc;
  if (iface.empty() == !loopback) return kProgram.fail("give exactly one of --can IFACE and --loopback (see --help)");
  // The cell file is read before anything else happens: a bad one is refused at once (exit 2).
  std::optional<co::CellFile> cell_file;
  if (!cell_path.empty()) {
    cell_file = co::load_cell_file(cell_path, world_node);
    if (!cell_file->ok()) return kProgram.fail(cell_file->error);
  }
  if (!sim_timing_path.empty() && !loopback) return kProgram.fail("--sim-timing needs --loopback (ilc-sim has its own --timing)");
  // A cell this process cannot know to be simulated: a real one for all it knows
  // (--can with --reset drives; ilc-sim --no-world-node looks the same). Then no
  // simulated world is built here, and the training comes from the teach.
  const bool simulated = world_node || loopback;
  if (std::string e = experiment_options.build(cfg, simulated ? ie::check_world : nullptr); !e.empty()) return kProgram.fail(e);
  // The cell file names the cameras the master brings up ([camera2]: two); the
  // runner's feature count comes from cell.cameras. A file of the other count
  // would bring up a cell the controller cannot train with: refused here (exit 2).
  if (cell_file && static_cast<int>(cell_file->master.cameras) != cfg.cameras)
    return kProgram.fail(cell_path + (cell_file->master.cameras == 2 ? " has [camera2], a cell of two cameras"
                                                                     : " has no [camera2], a cell of one camera") +
                         ", but cell.cameras is " + std::to_string(cfg.cameras) +
                         ": give the cell file of the cell this configuration describes, or --set cell.cameras=" +
                         std::to_string(cell_file->master.cameras));
  if (!record_path.empty() && (!timing_path.empty() || !sim_timing_path.empty()))
    return kProgram.fail("--record-demo does not take --timing or --sim-timing");
  if (const std::string e = ie::probe_option_conflict(cfg, probe_path, record_path, state_path); !e.empty()) return kProgram.fail(e);
  // A real cell trains from its teach: the simulator's recording and truth exist only in simulation (docs/teach.md).
  if (!simulated && record_path.empty()) {
    if (cfg.demo_features_file.empty())
      return kProgram.fail("a cell without a world node (--reset drives) trains from a taught demonstration: give demo.features "
                  "= FILE (--demo FILE; record it with --record-demo FILE); the simulator's recording exists only in "
                  "simulation");
    if (ie::bounds_from_simulator(cfg) && probe_path.empty())
      return kProgram.fail("demo.features on a cell without a world node (--reset drives): give the bounds (23) with "
                  "bounds.file = FILE or measure them with --probe FILE; the simulator's truth exists only in simulation");
  }
  if (period > 0) (void)prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);  // ns wake-ups

  // Locked from here to the end: a second run on the same directory is refused now.
  std::unique_ptr<ie::OutputDirectory> out;
  try {
    if (record_path.empty()) out = std::make_unique<ie::OutputDirectory>(cfg.out_dir);  // a recording writes FILE only
  } catch (const ie::OutputError& e) {
    return kProgram.fail(e.what(), kExitOutput);
  }
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> log(nullptr, &std::fclose);
  if (!log_path.empty()) {
    log.reset(std::fopen(log_path.c_str(), "w"));
    if (!log) return kProgram.fail("cannot write " + log_path + ": " + std::strerror(errno), kExitOutput);
  }
  ie::install_stop_handlers();
  TrainRun run;
  run.iface = iface;
  run.log_path = log_path;
  run.timing_path = timing_path;
  run.sim_timing_path = sim_timing_path;
  run.record_path = record_path;
  run.state_path = state_path;
  run.probe_path = probe_path;
  run.cell_path = cell_path;
  run.loopback = loopback;
  run.quiet = quiet;
  run.world_node = world_node;
  run.simulated = simulated;
  run.period = period;
  run.mc = mc;
  run.cc = cc;
  run.cell_file = std::move(cell_file);
  run.out = out.get();
  run.log = log.get();
  const int rc = cfg.cameras == 2 ? train<ie::kTwoCameraFeatures>(cfg, run) : train<ie::kFeatures>(cfg, run);
  if (run.log == nullptr) (void)log.release();  // train() closed it
  return rc;
}
