// The paper's visual-servoing configuration (section 5) as named types:
// n = 8 image coordinates (4 points), m = 6 joint velocities, first-order
// Taylor basis (L = 9), constant kernels, K = 251 samples (5 s at 20 ms).
#pragma once

#include "ilc/core/broyden_controller.hpp"
#include "ilc/core/constant_kernel.hpp"
#include "ilc/core/ilc_controller.hpp"
#include "ilc/core/taylor_basis.hpp"

namespace ilc::vs {

inline constexpr int kFeatures = 8;
inline constexpr int kJoints = 6;
inline constexpr int kSamples = 251;

template <typename S, int K = kSamples>
using IlcNn = IlcController<S, kFeatures, kJoints, K, TaylorBasis<S, kFeatures>, ConstantKernel<S>>;

template <typename S, int K = kSamples>
using Broyden = BroydenController<S, kFeatures, kJoints, K>;

}  // namespace ilc::vs
