// The command line of the programs, parsed one way: a program declares its
// options, each a name with a handler, and optionally what it does with an
// argument that is not an option (a file); every other argument goes to the
// experiment options (ExperimentOptions: --config, --set and their shortcuts)
// when the program has them; --help and -h ask for the usage. One error style for all of them: "OPTION needs a value",
// "unknown option 'X' (see --help)", or the text a handler throws
// (std::exception: a value out of range, a choice that is not one of the
// choices), which the program prints after its name, exit 2.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "ilc/experiment/experiment_options.hpp"

namespace ilc::experiment {

// A program's name and its way of saying why it stops: "NAME: reason" on
// stderr, one line; returns the exit status to return from main.
struct Program {
  constexpr Program(const char* program_name) noexcept : name(program_name) {}  // NOLINT: "ilc-demo" is a Program
  const char* name;
  int fail(const std::string& reason, int status = 2) const;
};

class CommandLine {
 public:
  enum class Outcome { kRun, kHelp, kError };

  // An option without a value (--quiet).
  void flag(std::string name, std::function<void()> handle);
  // An option with a value (--log FILE): handle(value); it may throw std::exception with the reason.
  void option(std::string name, std::function<void(const std::string& value)> handle);
  // An argument that is not an option ("-" counts as one: standard input):
  // handle(argument), which may throw. Without it such an argument is an error.
  void positional(std::function<void(const std::string& argument)> handle);

  // Reads argv[1..argc): kHelp at the first --help or -h, kError at the first
  // bad argument (error() says why), else kRun. `experiment` (may be null)
  // takes the arguments the program does not declare.
  Outcome parse(int argc, char** argv, ExperimentOptions* experiment);
  // parse() for a program's main: on kHelp calls usage() and returns 0, on
  // kError prints "PROGRAM: reason" on stderr and returns 2; -1: go on and run.
  int parse_for_main(int argc, char** argv, ExperimentOptions* experiment, const Program& program,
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
  std::function<void(const std::string&)> positional_;
  std::string error_;
};

}  // namespace ilc::experiment
