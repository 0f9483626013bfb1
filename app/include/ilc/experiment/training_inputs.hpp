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
#include "ilc/experiment/trajectory.hpp"

namespace ilc::experiment {

// A zero-phase low-pass of each feature along the samples (demo.smoothing_hz:
// the filter of core/zero_phase_lowpass.hpp, ends started from the mean of
// half a cutoff period).
template <int N>
std::vector<FeaturesOf<N>> smoothed_features(std::vector<FeaturesOf<N>> x, double cutoff_hz, double tau);

// The trajectory a real cell trains on, from the teach alone: the recorded
// demonstration (demo.features, smoothed with demo.smoothing_hz), the start
// joints (sim.start_joints: where the teacher's motion began) and the bounds
// file or the probe's table (bounds.file; with its estimate). The simulator's
// recording and truth exist only in simulation (simulated/simulated_run.hpp).
// Throws std::invalid_argument naming what is missing: no demo.features, or
// no bounds.file when `need_bounds` (without: the path a probe follows to
// measure them, a trajectory without bounds), and for files of another
// camera count than N / 8.
template <int N = kFeatures>
BasicTrajectory<N> trajectory_from_teach(const ExperimentConfig& cfg, bool need_bounds = true);

// True when the bounds come from the simulator's truth (no bounds.file).
bool bounds_from_simulator(const ExperimentConfig& cfg);

// "desired trajectory: ...\nbounds (23): ...\n"
std::string training_inputs_text(const ExperimentConfig& cfg);

}  // namespace ilc::experiment
