// The experiment's command-line options, shared by ilc-demo, ilc-train and
// ilc-sim so that all three read one configuration the same way:
//   --config FILE, --set KEY=VALUE (repeatable, applied after --config) and the
//   shortcuts --trials, --out, --noise-px, --latency, --seed, --methods, --demo, --bounds.
// A program offers its own options first and hands every other argument to
// consume(); build() then yields the configuration: built-in defaults (the
// paper's values) <- the file <- the overrides in command-line order, validated.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "ilc/experiment/experiment_config.hpp"

namespace ilc::experiment {

// A program option's whole-number value in lo..hi; throws std::invalid_argument
// naming the option and what it expects (`what`, e.g. "milliseconds")
// otherwise. Shared by ilc-sim and ilc-train.
long parse_whole_number(const std::string& option, const std::string& text, long lo, long hi,
                        const char* what = "a whole number");

class ExperimentOptions {
 public:
  // If argv[i] is an experiment option, consumes it and its value (advancing i)
  // and returns true. Throws std::invalid_argument for a missing value or a
  // --set without '='.
  bool consume(int argc, char** argv, int& i);
  // Empty string on success, else the reason (file:line, key, cross-field
  // check, or what `check_cell` says: the cell's own check of the
  // configuration, e.g. a simulated cell's check_world(), why its
  // demonstration cannot be executed; none on a real cell).
  using CellCheck = std::string (*)(const ExperimentConfig&);
  [[nodiscard]] std::string build(ExperimentConfig& cfg, CellCheck check_cell = nullptr) const;
  // The option lines for --help.
  [[nodiscard]] static const char* help();

 private:
  std::string config_file_;
  std::vector<std::pair<std::string, std::string>> overrides_;
};

}  // namespace ilc::experiment
