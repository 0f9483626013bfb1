// The command line of the experiment's programs (ilc-demo, ilc-train, ilc-sim,
// ilc-scenario), parsed one way: a program declares its options, each a name
// with a handler; every other argument goes to the experiment options
// (ExperimentOptions: --config, --set and their shortcuts); --help and -h ask
// for the usage. One error style for all of them: "OPTION needs a value",
// "unknown option 'X' (see --help)", or the text a handler throws
// (std::exception: a value out of range, a choice that is not one of the
// choices), which the program prints after its name, exit 2.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "ilc/experiment/experiment_options.hpp"

namespace ilc::experiment {

class CommandLine {
 public:
  enum class Outcome { kRun, kHelp, kError };

  // An option without a value (--quiet).
  void flag(std::string name, std::function<void()> handle);
  // An option with a value (--log FILE): handle(value); it may throw std::exception with the reason.
  void option(std::string name, std::function<void(const std::string& value)> handle);

  // Reads argv[1..argc): kHelp at the first --help or -h, kError at the first
  // bad argument (error() says why), else kRun. `experiment` (may be null)
  // takes the arguments the program does not declare.
  Outcome parse(int argc, char** argv, ExperimentOptions* experiment);
  // parse() for a program's main: on kHelp calls usage() and returns 0, on
  // kError prints "PROGRAM: reason" on stderr and returns 2; -1: go on and run.
  int parse_for_main(int argc, char** argv, ExperimentOptions* experiment, const char* program,
                     const std::function<void()>& usage);
  [[nodiscard]] const std::string& error() const noexcept { return error_; }

 private:
  struct Declared {
    std::string name;
    bool takes_value;
    std::function<void()> flag;
    std::function<void(const std::string&)> option;
  };
  const Declared* find(const std::string& name) const;

  std::vector<Declared> declared_;
  std::string error_;
};

}  // namespace ilc::experiment
