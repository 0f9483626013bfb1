// The Cortex-M7 image's workload: the paper-size experiment (n = 8, m = 6, L = 9, K = 251, float,
// the paper's parameters, 25 trials against the in-image cell of paper_cell.hpp, stepped
// directly: this image shows the model in flash, the M4 image shows the loop over the CANopen
// master), with the model constant and in flash (paper_model.hpp) and only the data (table,
// training state) in RAM, trained through ilc::IlcTrainer.
//
// Compiled unchanged into the image and into its host twin (tests/firmware); the output has the
// M4 example's format (tests/firmware/firmware_output.py) with profile=m7_paper. Its lines equal
// those of the same experiment on a model built at run time (the host twin's m7_paper_runtime).
#pragma once

#include "line_sink.hpp"
#include "paper_model.hpp"

namespace ilc::firmware {

// Initialises `data` for `model` (the initial weights: the Jacobian weights at their lower
// bounds, everything else zero), runs the 25 trials and prints, through `sink`, a header, one
// line per trial, the FNV-1a hashes of the learned table and of the training state, and a
// verdict. Returns 0 when the controller learned (as run_experiment), 1 otherwise.
int run_m7_experiment(const PaperModel& model, PaperData& data, LineSink sink);

}  // namespace ilc::firmware
