// The Cortex-M7 image's workload: the paper's experiment (as firmware_experiment.hpp's paper
// profile: n = 8, m = 6, L = 9, K = 251, float, the paper's parameters, 25 trials against the
// in-image cell), with the model constant and in flash (paper_model.hpp) and only the data
// (table, training state) in RAM, trained through ilc::IlcTrainer.
//
// Compiled unchanged into the image and into its host twin (tests/firmware); the output has the
// M4 example's format (tests/firmware/firmware_output.py) with profile=m7_paper, and its trial
// and hash lines equal the M4 paper image's: same cell, same parameters, same arithmetic.
#pragma once

#include "firmware_experiment.hpp"  // LineSink
#include "paper_model.hpp"

namespace ilc::firmware {

// Initialises `data` for `model` (the initial weights: the Jacobian weights at their lower
// bounds, everything else zero), runs the 25 trials and prints, through `sink`, a header, one
// line per trial, the FNV-1a hashes of the learned table and of the training state, and a
// verdict. Returns 0 when the controller learned (as run_experiment), 1 otherwise.
int run_m7_experiment(const PaperModel& model, PaperData& data, LineSink sink);

}  // namespace ilc::firmware
