// The determinism scenario in-process: it exercises what it claims (segment
// cuts and extensions, no rejected call), repeated runs are bit-identical,
// and the hashes do see a change of the input (fewer trials).
// Cross-build and cross-optimisation-level comparisons are CTest tests on
// the ilc-determinism programs (tests/timing/CMakeLists.txt).
#include <gtest/gtest.h>

#include "ilc/timing/determinism_scenario.hpp"

using namespace ilc::timing;

TEST(DeterminismScenario, ExercisesCutsAndExtensions) {
  for (const auto& o : {run_ilc_scenario_double(), run_ilc_scenario_float()}) {
    EXPECT_EQ(o.status_failures, 0);
    EXPECT_EQ(o.trials, kScenarioTrials);
    EXPECT_GE(o.cuts, 2);
    EXPECT_GE(o.extensions, 2);
  }
  EXPECT_EQ(run_broyden_scenario_double().status_failures, 0);
  EXPECT_EQ(run_broyden_scenario_float().status_failures, 0);
}

TEST(DeterminismScenario, RepeatedRunsAreBitIdentical) {
  const std::string a = determinism_report();
  const std::string b = determinism_report();
  EXPECT_EQ(a, b);
  std::printf("%s", a.c_str());
}

TEST(DeterminismScenario, HashesSeeADifferentHistory) {
  const auto full = run_ilc_scenario_double();
  const auto shorter = run_ilc_scenario_double(kScenarioTrials - 1);
  EXPECT_NE(full.commands, shorter.commands);
  EXPECT_NE(full.table, shorter.table);
  EXPECT_NE(run_ilc_scenario_float().table, run_ilc_scenario_float(kScenarioTrials - 1).table);
  EXPECT_NE(run_broyden_scenario_double().jacobian, run_broyden_scenario_double(kBroydenTrials - 1).jacobian);
}
