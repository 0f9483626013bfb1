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
// The demonstration is the paper experiment's (firmware_experiment.cpp, paper profile): the
// teacher's motion played through the in-image cell (paper_cell.hpp), bounds (23) within
// +-50 % of the true J(x_d(t)), the paper's parameters.
//
// For a real cell the demonstration is recorded, not computed; the same builder then reads it
// from a constexpr table (a header generated from the recording), so that it is still
// validated and placed in flash at build time.
#pragma once

#include <array>

#include "ilc/core/visual_servo.hpp"
#include "paper_cell.hpp"

namespace ilc::firmware {

inline constexpr int kPaperSamples = 251;  // 5 s at 20 ms
using PaperModel = vs::IlcNnModel<float, kPaperSamples>;
using PaperData = vs::IlcNnData<float, kPaperSamples>;

namespace detail {
// Not constexpr: reaching it during constant evaluation makes the build fail.
void reject(const char* what);
}  // namespace detail

// `margin` is the bounds' half-width relative to |J| (the paper's experiment: 0.5). A parameter so
// that a host program can also build the model at run time, from a value the compiler cannot see
// (tests/firmware compares the two).
constexpr PaperModel make_paper_model(float margin_ratio = 0.5f) {
  PaperModel model;
  PaperModel::StoredParams params;  // the paper's values (ilc_params.hpp)
  params.length = kPaperSamples;
  if (model.configure(params) != Status::kOk) detail::reject("configure");

  cell::Features xd = cell::start();
  for (int k = 0; k < kPaperSamples; ++k) {
    if (model.set_desired(k, xd) != Status::kOk) detail::reject("set_desired");
    // Bounded identification (23): the zeroth-order Jacobian weights W_l(0, c) within +-50 % of
    // the true J(x_d(t)), in the bound pattern's order (l * m + c); everything else unbounded.
    const cell::Jacobian J = cell::jacobian(k);
    std::array<float, PaperModel::kBounded> lower{}, upper{};
    for (int l = 0; l < cell::kN; ++l) {
      for (int c = 0; c < cell::kM; ++c) {
        const float j = cell::at(J, l, c);
        const float margin = margin_ratio * cell::magnitude(j);
        lower[static_cast<std::size_t>(l * cell::kM + c)] = j - margin;
        upper[static_cast<std::size_t>(l * cell::kM + c)] = j + margin;
      }
    }
    if (model.set_row_bounds(k, lower, upper) != Status::kOk) detail::reject("set_row_bounds");
    xd = cell::advance(k, xd, cell::teacher_velocity(k, kPaperSamples));
  }
  return model;
}

}  // namespace ilc::firmware
