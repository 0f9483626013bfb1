// The programs' command line (app/include/ilc/experiment/command_line.hpp): declared
// options and flags, the experiment options after them, --help, and the one error style.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "ilc/experiment/command_line.hpp"

namespace {

namespace ie = ilc::experiment;

struct Argv {
  explicit Argv(std::vector<std::string> a) : args(std::move(a)) {
    args.insert(args.begin(), "prog");
    for (auto& s : args) ptrs.push_back(s.data());
  }
  int argc() const { return static_cast<int>(ptrs.size()); }
  char** argv() { return ptrs.data(); }
  std::vector<std::string> args;
  std::vector<char*> ptrs;
};

struct Parsed {
  bool quiet = false;
  std::string log;
  long count = 0;
};

ie::CommandLine::Outcome parse(std::vector<std::string> args, Parsed& p, ie::ExperimentOptions* options,
                               std::string* error = nullptr) {
  ie::CommandLine cl;
  cl.flag("--quiet", [&] { p.quiet = true; });
  cl.option("--log", [&](const std::string& v) { p.log = v; });
  cl.option("--count", [&](const std::string& v) { p.count = ie::parse_whole_number("--count", v, 1, 10); });
  Argv a(std::move(args));
  const auto outcome = cl.parse(a.argc(), a.argv(), options);
  if (error) *error = cl.error();
  return outcome;
}

TEST(CommandLine, DeclaredOptionsAndTheExperimentOptionsInAnyOrder) {
  Parsed p;
  ie::ExperimentOptions options;
  std::string error;
  ASSERT_EQ(parse({"--set", "trials=3", "--log", "x.log", "--quiet", "--count", "7", "--seed", "5"}, p, &options, &error),
            ie::CommandLine::Outcome::kRun)
      << error;
  EXPECT_TRUE(p.quiet);
  EXPECT_EQ(p.log, "x.log");
  EXPECT_EQ(p.count, 7);
  ie::ExperimentConfig cfg;
  ASSERT_EQ(options.build(cfg), "");
  EXPECT_EQ(cfg.trials, 3);
  EXPECT_EQ(cfg.seed, 5u);
}

TEST(CommandLine, HelpWinsWhereverItIs) {
  Parsed p;
  EXPECT_EQ(parse({"--log", "a", "--help", "--bogus"}, p, nullptr), ie::CommandLine::Outcome::kHelp);
  EXPECT_EQ(parse({"-h"}, p, nullptr), ie::CommandLine::Outcome::kHelp);
}

TEST(CommandLine, EveryErrorInOneStyle) {
  Parsed p;
  ie::ExperimentOptions options;
  std::string error;
  EXPECT_EQ(parse({"--bogus"}, p, &options, &error), ie::CommandLine::Outcome::kError);
  EXPECT_EQ(error, "unknown option '--bogus' (see --help)");
  EXPECT_EQ(parse({"--quiet", "--log"}, p, &options, &error), ie::CommandLine::Outcome::kError);
  EXPECT_EQ(error, "--log needs a value");
  EXPECT_EQ(parse({"--count", "11"}, p, &options, &error), ie::CommandLine::Outcome::kError);
  EXPECT_NE(error.find("--count"), std::string::npos) << error;  // the handler's own reason
  EXPECT_EQ(parse({"--set", "no-equals-sign"}, p, &options, &error), ie::CommandLine::Outcome::kError);
  EXPECT_FALSE(error.empty());
  // Without experiment options, theirs are unknown too.
  EXPECT_EQ(parse({"--seed", "1"}, p, nullptr, &error), ie::CommandLine::Outcome::kError);
  EXPECT_EQ(error, "unknown option '--seed' (see --help)");
}

TEST(CommandLine, AHandlerThatThrowsStopsTheParse) {
  ie::CommandLine cl;
  int after = 0;
  cl.option("--mode", [](const std::string& v) {
    if (v != "a") throw std::invalid_argument("--mode expects a, got '" + v + "'");
  });
  cl.flag("--after", [&] { ++after; });
  Argv a({"--mode", "b", "--after"});
  EXPECT_EQ(cl.parse(a.argc(), a.argv(), nullptr), ie::CommandLine::Outcome::kError);
  EXPECT_EQ(cl.error(), "--mode expects a, got 'b'");
  EXPECT_EQ(after, 0);
}

}  // namespace

namespace {

TEST(CommandLine, ParseForMainGivesTheExitStatusOrRun) {
  int usages = 0;
  auto status = [&](std::vector<std::string> args) {
    ie::CommandLine cl;
    cl.flag("--quiet", [] {});
    Argv a(std::move(args));
    return cl.parse_for_main(a.argc(), a.argv(), nullptr, "prog", [&] { ++usages; });
  };
  EXPECT_EQ(status({"--quiet"}), -1);
  EXPECT_EQ(usages, 0);
  EXPECT_EQ(status({"--help"}), 0);
  EXPECT_EQ(usages, 1);
  EXPECT_EQ(status({"--bogus"}), 2);  // "prog: unknown option '--bogus' (see --help)" on stderr
  EXPECT_EQ(usages, 1);
}

}  // namespace
