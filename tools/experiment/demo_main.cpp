// ilc-demo: the paper's experiment (section 5), ILC-NN against dynamic
// Broyden on the simulated arm and camera. tools/demo builds and runs it.
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "experiment_config.hpp"
#include "experiment_runner.hpp"
#include "ilc/sim/world.hpp"
#include "results_writer.hpp"
#include "sim_plant.hpp"

namespace ie = ilc::experiment;

namespace {

void usage(const ie::ExperimentConfig& defaults) {
  std::printf(
      "usage: ilc-demo [options]\n"
      "Runs the paper's experiment: a simulated 6-joint arm learns a 5 s demonstrated motion\n"
      "through an uncalibrated 16 mm camera, with ILC-NN (segmented training) and with the\n"
      "dynamic Broyden baseline, and writes the results to the output directory.\n\n"
      "options:\n"
      "  --config FILE     read settings from FILE ('key = value' lines, '#' comments)\n"
      "  --set KEY=VALUE   override one setting (repeatable; applied after --config)\n"
      "  --trials N        shortcut for --set trials=N\n"
      "  --out DIR         shortcut for --set out_dir=DIR\n"
      "  --noise-px X      shortcut for --set sim.noise_px=X\n"
      "  --latency N       shortcut for --set sim.latency_frames=N\n"
      "  --seed N          shortcut for --set sim.seed=N\n"
      "  --methods LIST    shortcut for --set methods=LIST (ilc,broyden)\n"
      "  --quiet           no per-trial progress lines\n"
      "  --help            this text\n\n"
      "settings (defaults = the paper's values):\n%s",
      ie::describe(defaults).c_str());
}

int fail(const std::string& msg) {
  std::fprintf(stderr, "ilc-demo: %s\n", msg.c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  ie::ExperimentConfig cfg;
  std::vector<std::pair<std::string, std::string>> overrides;
  std::string config_file;
  bool quiet = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* name) -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(std::string(name) + " needs a value");
      return argv[++i];
    };
    try {
      if (a == "--help" || a == "-h") {
        usage(cfg);
        return 0;
      } else if (a == "--config") {
        config_file = value("--config");
      } else if (a == "--set") {
        const std::string kv = value("--set");
        const auto eq = kv.find('=');
        if (eq == std::string::npos) return fail("--set expects KEY=VALUE, got '" + kv + "'");
        overrides.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
      } else if (a == "--trials") {
        overrides.emplace_back("trials", value("--trials"));
      } else if (a == "--out") {
        overrides.emplace_back("out_dir", value("--out"));
      } else if (a == "--noise-px") {
        overrides.emplace_back("sim.noise_px", value("--noise-px"));
      } else if (a == "--latency") {
        overrides.emplace_back("sim.latency_frames", value("--latency"));
      } else if (a == "--seed") {
        overrides.emplace_back("sim.seed", value("--seed"));
      } else if (a == "--methods") {
        overrides.emplace_back("methods", value("--methods"));
      } else if (a == "--quiet") {
        quiet = true;
      } else {
        return fail("unknown option '" + a + "' (see --help)");
      }
    } catch (const std::exception& e) {
      return fail(e.what());
    }
  }
  if (!config_file.empty()) {
    const std::string e = ie::load_config_file(cfg, config_file);
    if (!e.empty()) return fail(e);
  }
  for (const auto& [k, v] : overrides) {
    const std::string e = ie::apply_setting(cfg, k, v);
    if (!e.empty()) return fail(e);
  }
  if (const std::string e = ie::validate(cfg); !e.empty()) return fail(e);

  ilc::sim::WorldConfig wc;
  wc.sampling.noise_px = cfg.noise_px;
  wc.sampling.latency_frames = cfg.latency_frames;
  wc.drives.lag_time_constant = cfg.drive_lag_s;
  wc.seed = cfg.seed;
  wc.jacobian_bound_fraction = cfg.bound_fraction;
  try {
    ilc::sim::World world(wc);
    std::filesystem::create_directories(cfg.out_dir);
    ie::ExperimentRunner runner(cfg, world.demonstration(), world.model());
    ie::SimPlant plant(world);
    std::vector<ie::NamedRun> runs;
    for (const auto& m : cfg.methods) {
      ie::NamedRun nr{m, runner.run(m, plant, [&](const ie::TrialResult& r) {
                         if (!quiet) std::printf("%s\n", ie::progress_line(r, cfg.trials).c_str());
                         std::fflush(stdout);
                       })};
      for (int t : ie::trials_to_trace(nr.run))
        ie::write_errors_csv(cfg.out_dir + "/errors_" + m + "_" + std::to_string(t) + ".csv",
                             nr.run.trials[static_cast<std::size_t>(t - 1)]);
      runs.push_back(std::move(nr));
    }
    ie::write_trials_csv(cfg.out_dir + "/trials.csv", runs);
    ie::write_demonstration_csv(cfg.out_dir + "/demonstration.csv", world.demonstration(),
                                world.config().camera.pixel_pitch);
    const std::string summary = ie::summary_table(runs, cfg);
    {
      std::FILE* f = std::fopen((cfg.out_dir + "/summary.txt").c_str(), "w");
      if (!f) return fail("cannot write " + cfg.out_dir + "/summary.txt");
      std::fputs(summary.c_str(), f);
      std::fclose(f);
    }
    std::printf("\n%s\nresults: %s/trials.csv, %s/errors_*.csv, %s/summary.txt\n", summary.c_str(),
                cfg.out_dir.c_str(), cfg.out_dir.c_str(), cfg.out_dir.c_str());
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  return 0;
}
