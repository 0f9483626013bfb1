// The paper's visual-servoing configuration (section 5) as named types:
// n = 8 image coordinates (4 points), m = 6 joint velocities, first-order
// Taylor basis (L = 9), constant kernels, K = 251 samples (5 s at 20 ms), and
// bounds on the Jacobian term only (JacobianTermBounded: the 48 weights
// W_l(0, c) per row that the experiment bounds by (23); everything else is
// unbounded, as in the paper).
//   IlcNn<S>       the controller (one model + one data)
//   IlcNnModel<S>  its model alone (parameters, desired trajectory, bounds)
//   IlcNnData<S>   its data alone (table, training state)
// and, in vs::two_camera, the same with a second static camera: n = 16 image
// coordinates (two cameras x four points x (u, v)), the same m, K and laws,
// the Taylor basis over all 16 coordinates (L = 17) and bounds on the 96
// Jacobian weights W_l(0, c) per row. The one-camera names above are the
// paper's and do not change.
#pragma once

#include "ilc/core/broyden_controller.hpp"
#include "ilc/core/constant_kernel.hpp"
#include "ilc/core/ilc_controller.hpp"
#include "ilc/core/taylor_basis.hpp"

namespace ilc::vs {

inline constexpr int kFeatures = 8;
inline constexpr int kJoints = 6;
inline constexpr int kSamples = 251;

inline constexpr int kBasisLength = kFeatures + 1;
using JacobianBounds = JacobianTermBounded<kFeatures, kJoints, kBasisLength>;

template <typename S, int K = kSamples>
using IlcNn = IlcController<S, kFeatures, kJoints, K, TaylorBasis<S, kFeatures>, ConstantKernel<S>, JacobianBounds>;
template <typename S, int K = kSamples>
using IlcNnModel = typename IlcNn<S, K>::Model;
template <typename S, int K = kSamples>
using IlcNnData = typename IlcNn<S, K>::Data;

template <typename S, int K = kSamples>
using Broyden = BroydenController<S, kFeatures, kJoints, K>;

namespace two_camera {

inline constexpr int kCameras = 2;
inline constexpr int kFeatures = kCameras * vs::kFeatures;  // [u1 v1 .. u4 v4 | u1 v1 .. u4 v4], camera 1 first
inline constexpr int kJoints = vs::kJoints;
inline constexpr int kSamples = vs::kSamples;

inline constexpr int kBasisLength = kFeatures + 1;
using JacobianBounds = JacobianTermBounded<kFeatures, kJoints, kBasisLength>;

template <typename S, int K = kSamples>
using IlcNn = IlcController<S, kFeatures, kJoints, K, TaylorBasis<S, kFeatures>, ConstantKernel<S>, JacobianBounds>;
template <typename S, int K = kSamples>
using IlcNnModel = typename IlcNn<S, K>::Model;
template <typename S, int K = kSamples>
using IlcNnData = typename IlcNn<S, K>::Data;

template <typename S, int K = kSamples>
using Broyden = BroydenController<S, kFeatures, kJoints, K>;

}  // namespace two_camera

}  // namespace ilc::vs
