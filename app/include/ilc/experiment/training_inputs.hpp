// What a run trains with (docs/teach.md): the desired trajectory x_d(k) and
// the bounds (23) on the Jacobian weights, each from one of two sources.
//
//   desired trajectory   the simulator's internal recording of the teacher
//                        (default), or a recorded demonstration file
//                        (demo.features = FILE / --demo FILE)
//   bounds (23)          the simulator's truth, J(k) -+ bounds.fraction |J(k)|
//                        at the demonstration's poses (default; simulation
//                        only: a real cell has no truth), or a bounds file
//                        (bounds.file = FILE)
// The run prints which (its header) and writes it to training_inputs.txt.
#pragma once

#include <string>

#include "ilc/experiment/experiment_config.hpp"
#include "ilc/sim/demonstration.hpp"

namespace ilc::experiment {

// The demonstration the controllers are configured from: `simulator` (the
// world's recording, whose ground truth stays for reporting) with the
// configured files' desired features and bounds in place of its own. Its
// desired trajectory: a recorded demonstration file (demo.features), or with
// sim.demonstration_noise = camera the world's teach through its camera
// (the noise and latency of a trial, its own noise stream: what
// --record-demo records, unquantised), else the exact recording; then, with
// demo.smoothing_hz, a zero-phase low-pass along the samples (the filter of
// core/zero_phase_lowpass.hpp, ends started from the mean of half a cutoff
// period). Throws std::invalid_argument if a file does not fit (its checks
// normally ran when the setting was read).
sim::Demonstration training_demonstration(const ExperimentConfig& cfg, const sim::Demonstration& simulator);

// True when the bounds come from the simulator's truth (no bounds.file).
bool bounds_from_simulator(const ExperimentConfig& cfg);

// "desired trajectory: ...\nbounds (23): ...\n"
std::string training_inputs_text(const ExperimentConfig& cfg);

}  // namespace ilc::experiment
