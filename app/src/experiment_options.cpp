#include "ilc/experiment/experiment_options.hpp"


#include <cerrno>
#include <cstdlib>
#include <stdexcept>

namespace ilc::experiment {

long parse_whole_number(const std::string& option, const std::string& text, long lo, long hi, const char* what) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno != 0 || v < lo || v > hi)
    throw std::invalid_argument(option + " expects " + what + " in " + std::to_string(lo) + ".." +
                                std::to_string(hi) + ", got '" + text + "'");
  return v;
}

bool ExperimentOptions::consume(int argc, char** argv, int& i) {
  const std::string a = argv[i];
  auto value = [&]() -> std::string {
    if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
    return argv[++i];
  };
  static const std::pair<const char*, const char*> kShortcuts[] = {
      {"--trials", "trials"},        {"--out", "out_dir"},  {"--noise-px", "sim.noise_px"},
      {"--latency", "sim.latency_frames"}, {"--seed", "sim.seed"}, {"--methods", "methods"},
      {"--demo", "demo.features"}, {"--bounds", "bounds.file"}};
  if (a == "--config") {
    config_file_ = value();
    return true;
  }
  if (a == "--set") {
    const std::string kv = value();
    const auto eq = kv.find('=');
    if (eq == std::string::npos) throw std::invalid_argument("--set expects KEY=VALUE, got '" + kv + "'");
    overrides_.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
    return true;
  }
  for (const auto& [option, key] : kShortcuts) {
    if (a == option) {
      overrides_.emplace_back(key, value());
      return true;
    }
  }
  return false;
}

std::string ExperimentOptions::build(ExperimentConfig& cfg, CellCheck check_cell) const {
  if (!config_file_.empty()) {
    if (std::string e = load_config_file(cfg, config_file_); !e.empty()) return e;
  }
  for (const auto& [k, v] : overrides_) {
    if (std::string e = apply_setting(cfg, k, v); !e.empty()) return e;
  }
  if (std::string e = validate(cfg); !e.empty()) return e;
  return check_cell != nullptr ? check_cell(cfg) : std::string();
}

const char* ExperimentOptions::help() {
  return "  --config FILE     read settings from FILE ('key = value' lines, '#' comments)\n"
         "  --set KEY=VALUE   override one setting (repeatable; applied after --config)\n"
         "  --trials N        shortcut for --set trials=N\n"
         "  --out DIR         shortcut for --set out_dir=DIR\n"
         "  --noise-px X      shortcut for --set sim.noise_px=X\n"
         "  --latency N       shortcut for --set sim.latency_frames=N\n"
         "  --seed N          shortcut for --set sim.seed=N\n"
         "  --methods LIST    shortcut for --set methods=LIST (ilc,broyden)\n"
         "  --demo FILE       shortcut for --set demo.features=FILE (train from a recorded demonstration)\n"
         "  --bounds FILE     shortcut for --set bounds.file=FILE (the bounds (23) from a file)\n";
}

}  // namespace ilc::experiment
