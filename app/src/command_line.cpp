#include "ilc/experiment/command_line.hpp"

#include <cstdio>
#include <exception>
#include <utility>

namespace ilc::experiment {

void CommandLine::flag(std::string name, std::function<void()> handle) {
  declared_.push_back({std::move(name), false, std::move(handle), {}});
}

void CommandLine::option(std::string name, std::function<void(const std::string& value)> handle) {
  declared_.push_back({std::move(name), true, {}, std::move(handle)});
}

const CommandLine::Declared* CommandLine::find(const std::string& name) const {
  for (const Declared& d : declared_)
    if (d.name == name) return &d;
  return nullptr;
}

CommandLine::Outcome CommandLine::parse(int argc, char** argv, ExperimentOptions* experiment) {
  error_.clear();
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    try {
      if (a == "--help" || a == "-h") return Outcome::kHelp;
      if (const Declared* d = find(a)) {
        if (!d->takes_value) {
          d->flag();
        } else {
          if (i + 1 >= argc) {
            error_ = a + " needs a value";
            return Outcome::kError;
          }
          d->option(argv[++i]);
        }
      } else if (positional_ && (a == "-" || a.empty() || a[0] != '-')) {
        positional_(a);
      } else if (experiment == nullptr || !experiment->consume(argc, argv, i)) {
        error_ = "unknown option '" + a + "' (see --help)";
        return Outcome::kError;
      }
    } catch (const std::exception& e) {
      error_ = e.what();
      return Outcome::kError;
    }
  }
  return Outcome::kRun;
}

int Program::fail(const std::string& reason, int status) const {
  std::fprintf(stderr, "%s: %s\n", name, reason.c_str());
  return status;
}

void CommandLine::positional(std::function<void(const std::string& argument)> handle) {
  positional_ = std::move(handle);
}

int CommandLine::parse_for_main(int argc, char** argv, ExperimentOptions* experiment, const Program& program,
                                const std::function<void()>& usage) {
  switch (parse(argc, argv, experiment)) {
    case Outcome::kHelp: usage(); return 0;
    case Outcome::kError: return program.fail(error_);
    case Outcome::kRun: break;
  }
  return -1;
}

}  // namespace ilc::experiment
