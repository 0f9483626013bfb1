// The paper-size model (n = 8, m = 6, L = 9, K = 251, float) built at compile time, for an
// image that keeps its model in flash (firmware_m7_main.cpp):
//
//   constinit const PaperModel g_model = make_paper_model();
//
// is constant-initialised: the compiler evaluates make_paper_model() and emits the whole model
// (parameters, desired trajectory, the bounds of the 48 Jacobian elements per row: 104 kB) as
// data in .rodata, which the linker script places in ROM. Nothing of it is in RAM, nothing runs
// at start-up, and a parameter set or demonstration that does not validate is a compile error
// (a rejected call reaches reject(), which cannot be evaluated at compile time).
//
// The configuration is the Cortex-M4 paper profile's (demonstration.hpp, which
// firmware_experiment.cpp's prepare() uses at run time): the paper's parameters with the
// regions scaled to the plant, the teacher's motion played through the cell's true plant
// (sim::PolynomialServoPlant), bounds (23) within +-50 % of its Jacobian. So the M7 image,
// training this model, prints the M4 paper image's lines (firmware_m7_matches_m4_paper).
//
// For a real cell the demonstration is recorded, not computed; the same builder then reads it
// from a constexpr table (a header generated from the recording), so that it is still
// validated and placed in flash at build time.
#pragma once

#include "demonstration.hpp"
#include "ilc/core/visual_servo.hpp"

namespace ilc::firmware {

inline constexpr int kPaperSamples = 251;  // 5 s at 20 ms
using PaperModel = vs::IlcNnModel<float, kPaperSamples>;
using PaperData = vs::IlcNnData<float, kPaperSamples>;
static_assert(PaperModel::kBounded == DemonstrationSample::kBounded, "the model bounds W_l(0, c) only");

namespace detail {
// Not constexpr: reaching it during constant evaluation makes the build fail.
void reject(const char* what);
}  // namespace detail

// `margin_ratio` is the bounds' half-width relative to |J| (the paper's experiment: 0.5). A
// parameter so that a host program can also build the model at run time, from a value the
// compiler cannot see (tests/firmware compares the two).
constexpr PaperModel make_paper_model(float margin_ratio = kBoundMarginRatio) {
  PaperModel model;
  if (model.configure(experiment_params<PaperModel::StoredParams>(kPaperSamples)) != Status::kOk)
    detail::reject("configure");
  const bool built = for_each_demonstration_sample(kPaperSamples, margin_ratio, [&](int k, const DemonstrationSample& d) {
    if (model.set_desired(k, d.desired) != Status::kOk) detail::reject("set_desired");
    if (model.set_row_bounds(k, d.lower, d.upper) != Status::kOk) detail::reject("set_row_bounds");
    return true;
  });
  if (!built || !model.ready()) detail::reject("demonstration");
  return model;
}

}  // namespace ilc::firmware
