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
      "  --log FILE        with --plant bus: candump -L format log of all bus traffic\n"
      "  --quiet           no per-trial progress lines\n"
      "  --help            this text\n\n"
      "settings (defaults = the paper's values):\n%s",
      ie::ExperimentOptions::help(), ie::describe(defaults).c_str());
}

int fail(const std::string& msg) {
  std::fprintf(stderr, "ilc-demo: %s\n", msg.c_str());
  return 2;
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

  try {
    const ilc::sim::WorldConfig wc = ie::world_config_for(cfg);
    ilc::sim::World world(wc);  // the reference: demonstration and kinematics; with --plant direct also the plant
    ie::ExperimentRunner runner(cfg, world.demonstration(), world.model());
    std::string plant_error;
    auto on_trial = [&](const ie::TrialResult& r) {
      if (!quiet) std::printf("%s\n", ie::progress_line(r, cfg.trials).c_str());
      if (r.aborted && !plant_error.empty()) std::printf("        bus: %s\n", plant_error.c_str());
      std::fflush(stdout);
    };
    std::vector<ie::NamedRun> runs;
    if (over_bus) {
#ifdef ILC_DEMO_HAS_BUS
      std::unique_ptr<std::FILE, int (*)(std::FILE*)> log(nullptr, &std::fclose);
      if (!log_path.empty()) {
        log.reset(std::fopen(log_path.c_str(), "w"));
        if (!log) return fail("cannot write " + log_path + ": " + std::strerror(errno));
      }
      ilc::train::InProcessCellOptions co;
      co.log = log.get();
      ilc::train::InProcessCell cell(wc, co);
      ilc::train::BusPlant& plant = cell.plant();
      if (!plant.start_network()) return fail("in-process bus: " + plant.last_error());
      runs = ie::run_methods(runner, plant, cfg, [&](const ie::TrialResult& r) {
        plant_error = plant.last_error();
        on_trial(r);
        plant.clear_error();
      });
      plant.stop_network();
      cell.flush_log();
#endif
    } else {
      ie::SimPlant plant(world);
      runs = ie::run_methods(runner, plant, cfg, on_trial);
    }
    const std::string summary = ie::write_outputs(cfg, runs, world);
    std::printf("\n%s\nresults: %s/trials.csv, %s/errors_*.csv, %s/summary.txt\n", summary.c_str(),
                cfg.out_dir.c_str(), cfg.out_dir.c_str(), cfg.out_dir.c_str());
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  return 0;
}
