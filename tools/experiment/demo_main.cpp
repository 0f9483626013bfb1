// ilc-demo: the paper's experiment (section 5), ILC-NN against dynamic
// Broyden on the simulated arm and camera. tools/demo builds and runs it.
//
// By default the controller reaches the simulated cell through the CAN
// dictionary, exactly as ilc-train does over SocketCAN: the BusPlant and the
// simulated drive/camera/world nodes on an in-process loopback bus, one thread,
// deterministic (train::InProcessCell). --plant direct calls the simulator
// directly instead (no bus, no quantisation by the codec).
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "experiment_config.hpp"
#include "experiment_options.hpp"
#include "experiment_runner.hpp"
#include "experiment_session.hpp"
#include "stop_signal.hpp"
#include "ilc/sim/world.hpp"
#include "sim_plant.hpp"
#ifdef ILC_DEMO_HAS_BUS
#include "in_process_cell.hpp"
#endif

namespace ie = ilc::experiment;

namespace {

#ifdef ILC_DEMO_HAS_BUS
constexpr bool kHasBus = true;
#else
constexpr bool kHasBus = false;
#endif

void usage(const ie::ExperimentConfig& defaults) {
  std::printf(
      "usage: ilc-demo [options]\n"
      "Runs the paper's experiment: a simulated 6-joint arm learns a 5 s demonstrated motion\n"
      "through an uncalibrated 16 mm camera, with ILC-NN (segmented training) and with the\n"
      "dynamic Broyden baseline, and writes the results to the output directory.\n\n"
      "options:\n"
      "%s"
      "  --plant bus|direct  bus: through the CAN dictionary to simulated drive/camera nodes on an\n"
      "                    in-process loopback bus (default; what ilc-train does over SocketCAN);\n"
      "                    direct: the simulator called in-process, no bus\n"
      "  --log FILE        with --plant bus: candump -L format log of all bus traffic (whole\n"
      "                    records only, also when the run is interrupted)\n"
      "  --quiet           no per-trial progress lines\n"
      "  --help            this text\n\n"
      "The output directory is locked while a run uses it (a second run on it is refused), and\n"
      "its result files are replaced only by a complete new set (written aside, then renamed).\n"
      "SIGINT/SIGTERM stop the run cleanly: the trial in progress is aborted, the log is\n"
      "completed, the results are not written (the directory keeps what it had).\n\n"
      "exit status: 0 done, 2 bad option or configuration (or the run failed), 4 the results or\n"
      "the log could not be written or the output directory is in use, 128+N stopped by signal N.\n\n"
      "settings (defaults = the paper's values):\n%s",
      ie::ExperimentOptions::help(), ie::describe(defaults).c_str());
}

constexpr int kExitOutput = 4;

int fail(const std::string& msg, int code = 2) {
  std::fprintf(stderr, "ilc-demo: %s\n", msg.c_str());
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  ie::ExperimentConfig cfg;
  ie::ExperimentOptions options;
  bool quiet = false;
  bool over_bus = kHasBus;
  std::string log_path;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    try {
      if (a == "--help" || a == "-h") {
        usage(cfg);
        return 0;
      } else if (a == "--quiet") {
        quiet = true;
      } else if (a == "--plant") {
        if (i + 1 >= argc) return fail("--plant needs a value (bus or direct)");
        const std::string p = argv[++i];
        if (p == "direct") {
          over_bus = false;
        } else if (p == "bus") {
          if (!kHasBus) return fail("--plant bus: this build has no hal/ (configure with ILC_BUILD_HAL=ON)");
          over_bus = true;
        } else {
          return fail("--plant expects bus or direct, got '" + p + "'");
        }
      } else if (a == "--log") {
        if (i + 1 >= argc) return fail("--log needs a value");
        log_path = argv[++i];
      } else if (!options.consume(argc, argv, i)) {
        return fail("unknown option '" + a + "' (see --help)");
      }
    } catch (const std::exception& e) {
      return fail(e.what());
    }
  }
  if (const std::string e = options.build(cfg); !e.empty()) return fail(e);
  if (!log_path.empty() && !over_bus) return fail("--log needs --plant bus");

  // Locked from here to the end: a second run on the same directory is refused now.
  std::unique_ptr<ie::OutputDirectory> out;
  try {
    out = std::make_unique<ie::OutputDirectory>(cfg.out_dir);
  } catch (const ie::OutputError& e) {
    return fail(e.what(), kExitOutput);
  }
  ilc::train::install_stop_handlers();

  try {
    const ilc::sim::WorldConfig wc = ie::world_config_for(cfg);
    ilc::sim::World world(wc);  // the reference: demonstration and kinematics; with --plant direct also the plant
    ie::ExperimentRunner runner(cfg, world.demonstration(), world.model());
    runner.set_stop_flag(&ilc::train::stop_flag());
    std::string plant_error;
    int complete_trials = 0;
    auto on_trial = [&](const ie::TrialResult& r) {
      if (!r.aborted) ++complete_trials;
      if (!quiet) std::printf("%s\n", ie::progress_line(r, cfg.trials).c_str());
      if (r.aborted && !plant_error.empty()) std::printf("        bus: %s\n", plant_error.c_str());
      std::fflush(stdout);
    };
    std::vector<ie::NamedRun> runs;
    std::string log_error;
    if (over_bus) {
#ifdef ILC_DEMO_HAS_BUS
      std::FILE* log = nullptr;
      if (!log_path.empty()) {
        log = std::fopen(log_path.c_str(), "w");
        if (log == nullptr) return fail("cannot write " + log_path + ": " + std::strerror(errno), kExitOutput);
      }
      {
        ilc::train::InProcessCellOptions co;
        co.log = log;
        ilc::train::InProcessCell cell(wc, co);
        ilc::train::BusPlant& plant = cell.plant();
        if (!plant.start_network()) return fail("in-process bus: " + plant.last_error());
        runs = ie::run_methods(runner, plant, cfg, [&](const ie::TrialResult& r) {
          plant_error = plant.last_error();
          on_trial(r);
          plant.clear_error();
        });
        plant.stop_network();
        if (!cell.finish_log())
          log_error = std::to_string(cell.log_lines_lost()) + " of " +
                      std::to_string(cell.log_lines() + cell.log_lines_lost()) + " lines could not be written";
      }  // the cell, and with it the log's writer, ends before the stream is closed
      if (log != nullptr && std::fclose(log) != 0 && log_error.empty())
        log_error = std::string("close: ") + std::strerror(errno);
#endif
    } else {
      ie::SimPlant plant(world);
      runs = ie::run_methods(runner, plant, cfg, on_trial);
    }
    if (!log_error.empty()) std::fprintf(stderr, "ilc-demo: cannot write the log %s: %s\n", log_path.c_str(), log_error.c_str());
    if (ilc::train::stop_signal() != 0) {
      std::fprintf(stderr,
                   "ilc-demo: stopped by %s: the trial in progress was aborted and the drives stopped; %d trial(s) "
                   "were complete; their results are not written (%s keeps what it had)%s\n",
                   ilc::train::stop_signal_name(), complete_trials, cfg.out_dir.c_str(),
                   log_path.empty() || !log_error.empty() ? "" : ("; the log " + log_path + " is complete").c_str());
      return 128 + ilc::train::stop_signal();
    }
    const std::string summary = ie::write_outputs(*out, cfg, runs, world);
    std::printf("\n%s\nresults: %s/trials.csv, %s/errors_*.csv, %s/summary.txt\n", summary.c_str(),
                cfg.out_dir.c_str(), cfg.out_dir.c_str(), cfg.out_dir.c_str());
    if (!log_error.empty()) return kExitOutput;  // the results are complete, the log is not
  } catch (const ie::OutputError& e) {
    return fail(e.what(), kExitOutput);
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  return 0;
}
