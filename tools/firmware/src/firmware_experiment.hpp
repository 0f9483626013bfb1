// The firmware example's workload: the paper's visual-servoing ILC controller (float, n = 8,
// m = 6, first-order Taylor basis L = 9, constant kernels) learning to replay a demonstrated
// motion on a plant model compiled into the image, for a fixed number of trials.
//
// This file and firmware_experiment.cpp are compiled unchanged into the bare-metal image and
// into the host twin (tests/firmware), so the test can demand that both print the same lines:
// same float operations in the same order (-ffp-contract=off, Eigen's scalar paths, no libm
// calls besides sqrt, which IEEE-754 requires to be correctly rounded). There is no I/O here:
// every output line goes to a LineSink the caller provides.
#pragma once

#include "ilc/core/visual_servo.hpp"

namespace ilc::firmware {

// Receives one complete output line (ending in '\n'). Called synchronously; the text is only
// valid during the call.
using LineSink = void (*)(const char* line);

// Table sizes. The controller's RAM is table + bounds + desired trajectory:
//   K * (n + nL + nLm) * 4 B * 3 + K * (4n + 1) B  =  K * 6177 B  (float, n=8, m=6, L=9).
// kSmall fits, with stack, a Cortex-M4 part with 192 KB of RAM; kPaper is the paper's
// 5 s demonstration at 20 ms, 1.55 MB, which needs external RAM (mps2-an386 has 4 MB).
struct SmallProfile {
  static constexpr const char* kName = "small";
  static constexpr int kSamples = 26;  // 0.5 s at 20 ms
  static constexpr int kTrials = 25;
};
struct PaperProfile {
  static constexpr const char* kName = "paper";
  static constexpr int kSamples = 251;  // 5 s at 20 ms
  static constexpr int kTrials = 25;    // the paper's Fig. 6 shows 25 trials
};

template <typename Profile>
using ExperimentController = vs::IlcNn<float, Profile::kSamples>;

// Configures `controller` (which must be freshly constructed), runs Profile::kTrials trials and
// prints, through `sink`: a header line, one line per trial (RMS error, segment, events), the
// FNV-1a hashes of the learned table and of the whole training state, and a verdict line.
// Returns 0 when every controller call succeeded, every value stayed finite, the last trial's
// RMS error is below the first one's and the whole trajectory reached the desired region
// Omega_D (the controller learned); 1 otherwise.
// `controller` is a parameter so the caller decides where the large table lives (statically).
template <typename Profile>
int run_experiment(ExperimentController<Profile>& controller, LineSink sink);

extern template int run_experiment<SmallProfile>(ExperimentController<SmallProfile>&, LineSink);
extern template int run_experiment<PaperProfile>(ExperimentController<PaperProfile>&, LineSink);

}  // namespace ilc::firmware
