// ilc-demo: the paper's experiment (section 5), ILC-NN against dynamic
// Broyden on the simulated arm and camera. tools/demo builds and runs it.
//
// By default the controller runs in the cycle executor over the CANopen
// master, exactly as ilc-train does over SocketCAN, with the simulated cell on
// an in-process loopback bus (sim::InProcessCell: one thread, deterministic).
// --reset drives leaves the world node out: the master brings the arm back to
// the start through the drives, as on a real cell. --plant direct runs the
// same loop on the simulator directly (no bus, no quantisation).
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "ilc/canopen/describe.hpp"
#include "ilc/experiment/command_line.hpp"
#include "ilc/experiment/demonstration_recorder.hpp"
#include "ilc/experiment/experiment_options.hpp"
#include "ilc/experiment/experiment_session.hpp"
#include "ilc/experiment/learned_state_file.hpp"
#include "ilc/experiment/stop_signal.hpp"
#include "ilc/experiment/simulated/simulated_cells.hpp"
#include "ilc/experiment/simulated/simulated_run.hpp"
#include "ilc/experiment/training_inputs.hpp"

namespace ie = ilc::experiment;

namespace {

void usage(const ie::ExperimentConfig& defaults) {
  std::printf(
      "usage: ilc-demo [options]\n"
      "Runs the paper's experiment: a simulated 6-joint arm learns a 5 s demonstrated motion\n"
      "through an uncalibrated 16 mm camera, with ILC-NN (segmented training) and with the\n"
      "dynamic Broyden baseline, and writes the results to the output directory.\n\n"
      "options:\n"
      "%s"
      "  --plant bus|direct  bus: the controller's loop over the CANopen master to the simulated\n"
      "                    drives and camera on an in-process loopback bus (default; what ilc-train\n"
      "                    does over SocketCAN); direct: the same loop on the simulator, no bus\n"
      "  --reset world|drives  with --plant bus, how the arm returns to the start between trials:\n"
      "                    world: the simulator's world node resets it (default); drives: the master\n"
      "                    moves it back through the drives, as on a real cell (no world node)\n"
      "  --log FILE        with --plant bus: candump -L format log of all bus traffic (whole\n"
      "                    records only, also when the run is interrupted)\n"
      "  --probe FILE      before training, the robot measures its image Jacobian along the\n"
      "                    demonstration (small joint offsets at waypoints, over the same bus and\n"
      "                    loop as the trials; settings probe.*), writes FILE (a version-2 bounds\n"
      "                    file: the bounds (23) and the estimate), and trains from it; probe.txt in\n"
      "                    the output directory says what it measured. --bounds FILE reuses it.\n"
      "                    A probe that cannot keep a limit stops the run: exit 2, nothing written\n"
      "  --record-demo FILE  record a demonstration instead of training (docs/teach.md): the\n"
      "                    in-process cell plays the teacher (world node PlayDemonstration), the\n"
      "                    controller records the camera's features from the bus at the SYNC rate\n"
      "                    and writes FILE (t_s,u1_px,...,v4_px); train from it with --demo FILE\n"
      "%s"
      "  --quiet           no per-trial progress lines\n"
      "  --help            this text\n\n"
      "The output directory is locked while a run uses it (a second run on it is refused), and\n"
      "its result files are replaced only by a complete new set (written aside, then renamed).\n"
      "SIGINT/SIGTERM stop the run cleanly: the trial in progress is aborted, the log is\n"
      "completed, the results are not written (the directory keeps what it had).\n\n"
      "exit status: 0 done, 2 bad option or configuration, a refused --state file (or the run\n"
      "failed), 4 the results, the log or the --state file could not be written or the output\n"
      "directory is in use, 128+N stopped by signal N.\n\n"
      "settings (defaults = the paper's values):\n%s",
      ie::ExperimentOptions::help(), ie::state_option_help(), ie::describe(defaults).c_str());
}

constexpr int kExitOutput = 4;

constexpr ie::Program kProgram{"ilc-demo"};


// --record-demo FILE: the teach through the cell's `Cameras` cameras.
template <std::size_t Cameras>
int record(const ie::ExperimentConfig& cfg, const std::string& record_path, bool quiet) {
  try {
    const ilc::sim::WorldConfig wc = ie::world_config_for(cfg);
    ilc::sim::BasicInProcessCell<Cameras> cell(wc);
    if (!cell.bring_up()) return kProgram.fail("in-process bus: " + ilc::canopen::describe(cell.master().fault()));
    const auto features = ie::record_demonstration_in_process(cell, wc.samples, &ie::stop_flag());
    cell.shut_down();
    ie::write_demonstration_file<static_cast<int>(Cameras) * ie::kFeaturesPerCamera>(record_path, features, wc.tau,
                                                                                   ie::builtin_teach_geometry().sensor);
    if (!quiet) std::printf("ilc-demo: recorded %zu samples of the demonstration to %s\n", features.size(), record_path.c_str());
  } catch (const ie::OutputError& e) {
    return kProgram.fail(e.what(), kExitOutput);
  } catch (const std::exception& e) {
    return kProgram.fail(ie::stop_signal() != 0 ? std::string("stopped by ") + ie::stop_signal_name() + ": " + e.what() : e.what(),
                         ie::stop_signal() != 0 ? 128 + ie::stop_signal() : 2);
  }
  return 0;
}

// What a training run was asked for besides the configuration.
struct RunOptions {
  bool quiet = false, over_bus = true, world_node = true;
  std::string log_path, state_path, probe_path;
};

// The run with N image features: one camera (8) or two (16).
template <int N>
int train(ie::ExperimentConfig& cfg, const RunOptions& run, ie::OutputDirectory& out_dir) {
  const bool quiet = run.quiet, over_bus = run.over_bus, world_node = run.world_node;
  const std::string& log_path = run.log_path;
  const std::string& state_path = run.state_path;
  const std::string& probe_path = run.probe_path;
  ie::OutputDirectory* out = &out_dir;
  try {
    const ilc::sim::WorldConfig wc = ie::world_config_for(cfg);
    ilc::sim::World world(wc);  // the reference: demonstration and kinematics; with --plant direct also the plant
    int complete_trials = 0;
    auto on_trial = [&](const ie::TrialResult& r) {
      if (!r.aborted) ++complete_trials;
      if (!quiet || r.aborted) std::printf("%s\n", ie::progress_line(r, cfg.trials).c_str());
      std::fflush(stdout);
    };
    std::FILE* log = nullptr;
    if (!log_path.empty()) {
      log = std::fopen(log_path.c_str(), "w");
      if (log == nullptr) return kProgram.fail("cannot write " + log_path + ": " + std::strerror(errno), kExitOutput);
    }
    std::optional<ilc::sim::BasicInProcessCell<static_cast<std::size_t>(N / ie::kFeaturesPerCamera)>> cell;
    if (over_bus) {
      ilc::sim::InProcessCellOptions co;
      co.world_node = world_node;
      co.log = log;
      cell.emplace(wc, co);
      if (!cell->bring_up()) return kProgram.fail("in-process bus: " + ilc::canopen::describe(cell->master().fault()));
    }
    // --probe: the robot measures the Jacobian first; the run trains from what it measured.
    std::string probe_text;
    if (!probe_path.empty()) {
      const ie::BasicTrajectory<N> to_probe = ie::simulated_trajectory<N>(cfg, ie::training_demonstrations(cfg, world));
      const ie::BasicProbeRun<N> probe = over_bus ? ie::run_probe_in_process(cfg, to_probe, *cell)
                                                  : ie::run_probe_direct(cfg, to_probe, world);
      if (!probe.ok) {
        if (ie::stop_signal() != 0) return kProgram.fail(std::string("stopped by ") + ie::stop_signal_name() + " during the probe; nothing written", 128 + ie::stop_signal());
        return kProgram.fail(probe.failure);
      }
      ie::adopt_probe<N>(cfg, probe, probe_path, static_cast<int>(to_probe.samples()));
      const auto truth = ie::simulated_probe_truth<N>(world);
      probe_text = ie::probe_report<N>(probe, cfg, cfg.bounds_table.get(), truth.get());
      if (!quiet)
        std::printf("ilc-demo: the probe measured the Jacobian at %d waypoints (and passed %d guides) in %llu cycles (%.1f s of "
                    "robot time); wrote %s\n",
                    probe.probe->waypoint_count() - probe.probe->guide_count(), probe.probe->guide_count(),
                    static_cast<unsigned long long>(probe.cycles), static_cast<double>(probe.cycles) * probe.period_s,
                    probe_path.c_str());
    }
    const std::vector<ilc::sim::Demonstration> trained = ie::training_demonstrations(cfg, world);  // docs/teach.md
    if (!quiet) std::printf("%s", ie::training_inputs_text(cfg).c_str());
    const auto runner_storage = ie::make_simulated_runner<N>(cfg, trained, world);
    ie::BasicExperimentRunner<N>& runner = *runner_storage;
    runner.set_stop_flag(&ie::stop_flag());
    if (!state_path.empty()) {
      if (std::find(cfg.methods.begin(), cfg.methods.end(), "ilc") == cfg.methods.end())
        return kProgram.fail("--state keeps ILC-NN's learned state, but the methods do not include ilc");
      try {
        runner.set_state_file(state_path);
      } catch (const ie::StateFileError& e) {
        return kProgram.fail(e.what(), kExitOutput);
      }
    }
    // O(K) configuration before anything runs; with --state ILC-NN resumes from the file, or
    // the file is refused and nothing runs.
    runner.prepare_all();
    std::vector<ie::NamedRun> runs;
    std::string log_error;
    if (over_bus) {
      runs = ie::run_methods_in_process(runner, *cell, on_trial);
      cell->shut_down();
      if (!cell->finish_log())
        log_error = std::to_string(cell->log_lines_lost()) + " of " +
                    std::to_string(cell->log_lines() + cell->log_lines_lost()) + " lines could not be written";
      cell.reset();  // the cell, and with it the log's writer, ends before the stream is closed
      if (log != nullptr && std::fclose(log) != 0 && log_error.empty())
        log_error = std::string("close: ") + std::strerror(errno);
    } else {
      runs = ie::run_methods_direct(runner, world, on_trial);
    }
    if (!log_error.empty()) std::fprintf(stderr, "ilc-demo: cannot write the log %s: %s\n", log_path.c_str(), log_error.c_str());
    if (ie::stop_signal() != 0) {
      std::fprintf(stderr,
                   "ilc-demo: stopped by %s: the trial in progress was aborted and the drives stopped; %d trial(s) "
                   "were complete; their results are not written (%s keeps what it had)%s\n",
                   ie::stop_signal_name(), complete_trials, cfg.out_dir.c_str(),
                   log_path.empty() || !log_error.empty() ? "" : ("; the log " + log_path + " is complete").c_str());
      return 128 + ie::stop_signal();
    }
    if (!probe_text.empty()) out->add("probe.txt", probe_text);
    const std::string summary = ie::write_outputs<N>(*out, cfg, runs, runner.trajectory());
    std::printf("\n%s\nresults: %s/trials.csv, %s/errors_*.csv, %s/summary.txt%s\n", summary.c_str(),
                cfg.out_dir.c_str(), cfg.out_dir.c_str(), cfg.out_dir.c_str(),
                probe_text.empty() ? "" : (", " + cfg.out_dir + "/probe.txt").c_str());
    if (!state_path.empty() && runner.state_trial() >= 0)
      std::printf("learned state: %s holds ILC-NN after trial %d, table hash %016llx\n", state_path.c_str(),
                  runner.state_trial(), static_cast<unsigned long long>(runner.state_table_hash()));
    if (!runner.state_error().empty()) return kProgram.fail(runner.state_error(), kExitOutput);  // never silent
    if (!log_error.empty()) return kExitOutput;  // the results are complete, the log is not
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
  ie::ExperimentOptions options;
  bool quiet = false, over_bus = true, world_node = true;
  std::string log_path, record_path, state_path, probe_path;
  ie::CommandLine cl;
  cl.flag("--quiet", [&] { quiet = true; });
  cl.option("--plant", [&](const std::string& p) {
    if (p != "bus" && p != "direct") throw std::invalid_argument("--plant expects bus or direct, got '" + p + "'");
    over_bus = p == "bus";
  });
  cl.option("--reset", [&](const std::string& r) {
    if (r != "world" && r != "drives") throw std::invalid_argument("--reset expects world or drives, got '" + r + "'");
    world_node = r == "world";
  });
  cl.option("--log", [&](const std::string& v) { log_path = v; });
  cl.option("--record-demo", [&](const std::string& v) { record_path = v; });
  cl.option("--state", [&](const std::string& v) { state_path = v; });
  cl.option("--probe", [&](const std::string& v) { probe_path = v; });
  if (const int rc = cl.parse_for_main(argc, argv, &options, kProgram, [&] { usage(cfg); }); rc >= 0) return rc;
  if (const std::string e = options.build(cfg, ie::check_world); !e.empty()) return kProgram.fail(e);
  if (!log_path.empty() && !over_bus) return kProgram.fail("--log needs --plant bus");
  if (const std::string e = ie::probe_option_conflict(cfg, probe_path, record_path, state_path); !e.empty()) return kProgram.fail(e);
  if (!record_path.empty()) {  // teach: record, write, done (no training, no output directory)
    if (!over_bus || !world_node)
      return kProgram.fail("--record-demo needs --plant bus --reset world: the simulated cell plays the teacher through its world node");
    if (!log_path.empty()) return kProgram.fail("--record-demo does not take --log");
    if (!state_path.empty()) return kProgram.fail("--state and --record-demo exclude each other: a recording trains nothing");
    ie::install_stop_handlers();
    return cfg.cameras == 2 ? record<2>(cfg, record_path, quiet) : record<1>(cfg, record_path, quiet);
  }

  // Locked from here to the end: a second run on the same directory is refused now.
  std::unique_ptr<ie::OutputDirectory> out;
  try {
    out = std::make_unique<ie::OutputDirectory>(cfg.out_dir);
  } catch (const ie::OutputError& e) {
    return kProgram.fail(e.what(), kExitOutput);
  }
  ie::install_stop_handlers();

  const RunOptions run{quiet, over_bus, world_node, log_path, state_path, probe_path};
  return cfg.cameras == 2 ? train<ie::kTwoCameraFeatures>(cfg, run, *out) : train<ie::kFeatures>(cfg, run, *out);
}
