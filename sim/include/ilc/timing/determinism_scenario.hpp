// The fixed scenario of ilc-determinism: the paper-sized ILC-NN controller
// (double and float) and the Broyden baseline (double and float) on the
// synthetic plant (synthetic_servo_plant.hpp), several trials with segment
// cuts and extensions, reduced to FNV-1a 64-bit hashes of the bytes of every
// command sent, of the learned table and of the controller state.
//
// The same source is compiled at several optimisation levels (tools/timing/
// CMakeLists.txt) and for several architectures; every build must print the
// same report (tests/loop/expected_hashes.txt holds the x86-64 one).
#pragma once

#include <cstdint>
#include <string>

namespace ilc::timing {

struct IlcScenarioOutcome {
  std::uint64_t commands = 0;  // hash over u(k) of every step of every trial, in order
  std::uint64_t table = 0;     // table_hash() after the last trial
  std::uint64_t state = 0;     // state_hash() after the last trial
  std::uint64_t errors = 0;    // hash over the error norms the controller reported
  int trials = 0;
  int cuts = 0;             // trials stopped because ||e|| > eps_M
  int extensions = 0;       // trials after which the segment was extended
  int completed_at = -1;    // trial after which the whole trajectory was inside Omega_D (-1: never)
  int segment_end = 0;      // segment end after the last trial
  int status_failures = 0;  // calls that did not return kOk (must be 0)
};

struct BroydenScenarioOutcome {
  std::uint64_t commands = 0;
  std::uint64_t jacobian = 0;  // state_hash() after the last trial (J, x, q, counters)
  std::uint64_t errors = 0;
  int trials = 0;
  int status_failures = 0;
};

inline constexpr int kScenarioTrials = 16;
inline constexpr int kBroydenTrials = 3;

IlcScenarioOutcome run_ilc_scenario_double(int trials = kScenarioTrials);
IlcScenarioOutcome run_ilc_scenario_float(int trials = kScenarioTrials);
BroydenScenarioOutcome run_broyden_scenario_double(int trials = kBroydenTrials);
BroydenScenarioOutcome run_broyden_scenario_float(int trials = kBroydenTrials);

// The whole report, one "key value" line per quantity (see ilc-determinism).
std::string determinism_report();

}  // namespace ilc::timing
