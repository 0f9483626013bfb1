// ilc-scenario: writes a suite of random human-like teachers (sim/random_teacher.hpp)
// as sim.demonstration CSV files, every one executable in the scenario the
// experiment options describe, and prints how many candidates were discarded and why.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>

#include "ilc/experiment/command_line.hpp"
#include "ilc/experiment/experiment_config.hpp"
#include "ilc/experiment/experiment_options.hpp"
#include "ilc/experiment/simulated/simulated_run.hpp"
#include "ilc/sim/random_teacher.hpp"
#include "ilc/sim/teacher_csv.hpp"

namespace ie = ilc::experiment;
namespace sim = ilc::sim;
namespace fs = std::filesystem;

namespace {

void usage(const ie::ExperimentConfig& defaults) {
  std::printf(
      "usage: ilc-scenario --count N --seed S --out DIR [--config FILE] [--set KEY=VALUE ...] [options]\n"
      "Draws random human-like teachers (4 overlapping minimum-jerk sub-movements over 5 s, like the\n"
      "built-in preset) from seed S until N of them are executable in the scenario given by the\n"
      "experiment settings (camera distance, drive limits, start pose, margins), and writes them to DIR:\n"
      "  DIR/teacher_001.csv ...  one per teacher, the sim.demonstration format\n"
      "                           (start_s,duration_s,d1,d2,d3,d4,d5,d6); earlier DIR/teacher_*.csv are removed\n"
      "  DIR/teachers.csv         index: file,seed,candidate (candidate = the generator's draw number)\n"
      "Run a teacher with the same settings:  ilc-demo [--config FILE --set ...] --set sim.demonstration=DIR/teacher_001.csv\n"
      "(the start pose is sim.start_joints of those settings; the files carry none). The same S and\n"
      "settings give the same files on every machine, and a larger N keeps the first teachers.\n\n"
      "output (stdout, one line each, stable):\n"
      "  ilc-scenario: seed S: N valid teachers in D candidates (X discarded) -> DIR\n"
      "  discarded REASON COUNT   for REASON in joint_limit not_in_front off_sensor_margin\n"
      "                           face_turned_away too_fast_velocity too_fast_acceleration\n"
      "                           (each discarded candidate counted under its first problem)\n"
      "  teacher FILE candidate I (unless --quiet)\n\n"
      "options:\n"
      "  --count N        teachers to write, 1..100000 (required)\n"
      "  --seed S         seed of the generator, 0..%ld (required; the noise seed is --set sim.seed)\n"
      "  --out DIR        output directory, created if missing (required)\n"
      "  --max-draws M    give up after M candidates (default 1000 x N)\n"
      "  --quiet          no per-teacher lines\n"
      "  --help           this text\n"
      "  --config FILE    experiment settings ('key = value' lines), as for ilc-demo\n"
      "  --set KEY=VALUE  override one setting (repeatable; applied after --config)\n"
      "  (ilc-demo's shortcuts --trials --noise-px --latency --methods are accepted; they do not change\n"
      "  which teachers are valid)\n\n"
      "exit status: 0 written; 1 fewer than N valid teachers within --max-draws (nothing written);\n"
      "2 bad option or configuration; 3 a file could not be written.\n\n"
      "settings (as ilc-demo; sim.demonstration must stay empty):\n%s",
      std::numeric_limits<long>::max(), ie::describe(defaults).c_str());
}

constexpr ie::Program kProgram{"ilc-scenario"};

}  // namespace

int main(int argc, char** argv) {
  ie::ExperimentConfig cfg;
  ie::ExperimentOptions options;
  long count = 0, seed = -1, max_draws = 0;
  std::string out;
  bool quiet = false;
  ie::CommandLine cl;
  cl.option("--count", [&](const std::string& v) { count = ie::parse_whole_number("--count", v, 1, 100'000); });
  cl.option("--seed", [&](const std::string& v) {
    seed = ie::parse_whole_number("--seed", v, 0, std::numeric_limits<long>::max());
  });
  cl.option("--out", [&](const std::string& v) { out = v; });
  cl.option("--max-draws", [&](const std::string& v) {
    max_draws = ie::parse_whole_number("--max-draws", v, 1, std::numeric_limits<long>::max());
  });
  cl.flag("--quiet", [&] { quiet = true; });
  if (const int rc = cl.parse_for_main(argc, argv, &options, kProgram, [&] { usage(cfg); }); rc >= 0) return rc;
  if (count == 0 || seed < 0 || out.empty()) return kProgram.fail("--count, --seed and --out are required (see --help)");
  if (std::string e = options.build(cfg); !e.empty()) return kProgram.fail(e);
  if (!cfg.demonstration_file.empty()) return kProgram.fail("sim.demonstration is what ilc-scenario draws: leave it empty");
  const std::uint64_t draws = max_draws > 0 ? static_cast<std::uint64_t>(max_draws) : 1000u * static_cast<std::uint64_t>(count);

  sim::ValidTeachers suite;
  try {
    suite = sim::draw_valid_teachers(ie::world_config_for(cfg), static_cast<std::size_t>(count),
                                     static_cast<std::uint64_t>(seed), sim::RandomTeacherParameters{}, draws);
  } catch (const std::exception& e) {
    return kProgram.fail(e.what());
  }
  std::printf("ilc-scenario: seed %ld: %zu valid teachers in %llu candidates (%llu discarded) -> %s\n", seed,
              suite.teachers.size(), static_cast<unsigned long long>(suite.drawn),
              static_cast<unsigned long long>(suite.discarded_total()), out.c_str());
  for (sim::DemonstrationFault f : sim::kAllDemonstrationFaults)
    std::printf("discarded %s %llu\n", sim::key(f), static_cast<unsigned long long>(suite.discarded_for(f)));
  if (suite.teachers.size() < static_cast<std::size_t>(count))
    return kProgram.fail("only " + std::to_string(suite.teachers.size()) + " of " + std::to_string(count) +
                    " valid teachers within " + std::to_string(draws) + " candidates; nothing written",
                1);

  try {
    fs::create_directories(out);
    for (const fs::directory_entry& entry : fs::directory_iterator(out)) {
      const std::string name = entry.path().filename().string();
      if (entry.is_regular_file() && name.rfind("teacher_", 0) == 0 && entry.path().extension() == ".csv")
        fs::remove(entry.path());
    }
    const std::size_t width = std::max<std::size_t>(3, std::to_string(count).size());
    std::string index = "file,seed,candidate\n";
    for (std::size_t i = 0; i < suite.teachers.size(); ++i) {
      std::string number = std::to_string(i + 1);
      number.insert(0, width - number.size(), '0');
      const std::string name = "teacher_" + number + ".csv";
      sim::write_teacher_csv((fs::path(out) / name).string(), suite.teachers[i].submovements);
      const std::string candidate = std::to_string(suite.candidate_index[i]);
      index += name + "," + std::to_string(seed) + "," + candidate + "\n";
      if (!quiet) std::printf("teacher %s candidate %s\n", (fs::path(out) / name).string().c_str(), candidate.c_str());
    }
    const std::string index_path = (fs::path(out) / "teachers.csv").string();
    std::FILE* f = std::fopen(index_path.c_str(), "w");
    if (f == nullptr) return kProgram.fail("cannot write " + index_path, 3);
    const bool ok = std::fputs(index.c_str(), f) >= 0;
    if (std::fclose(f) != 0 || !ok) return kProgram.fail("cannot write " + index_path, 3);
  } catch (const std::exception& e) {
    return kProgram.fail(e.what(), 3);
  }
  return 0;
}
