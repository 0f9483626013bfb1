// The paper's visual-servoing configuration (section 5) as named types:
// n = 8 image coordinates (4 points), m = 6 joint velocities, first-order
// Taylor basis (L = 9), constant kernels, K = 251 samples (5 s at 20 ms), and
// bounds on the Jacobian term only (JacobianTermBounded: the 48 weights
// W_l(0, c) per row that the experiment bounds by (23); everything else is
// unbounded, as in the paper).
//   IlcNn<S>       the controller (one model + one data)
//   IlcNnModel<S>  its model alone (parameters, desired trajectory, bounds)
//   IlcNnData<S>   its data alone (table, training state)
//   IlcNnConstantBasis<S>  the same n, m, K with the constant basis (L = 1),
//                  only to compare the two-camera one like for like
// and, in vs::two_camera, a second static camera: n = 16 image coordinates
// (two cameras x four points x (u, v)), the same m, K and laws, and bounds on
// the 96 Jacobian weights W_l(0, c) per row:
//   IlcNn<S>, IlcNnModel<S>, IlcNnData<S>   the constant basis (L = 1), the
//                  application's two-camera controller
//   IlcNnTaylor<S>, IlcNnTaylorModel<S>, IlcNnTaylorData<S>   the paper's
//                  first-order basis over all 16 coordinates (L = 17)
//
// Why two cameras use L = 1. A row holds n + n L + n L m weights (x_d-dot,
// W_f, the W_l); with the first-order basis L = n + 1, so a row grows with
// n^2: 1920 weights for n = 16 against 512 for n = 8 (3.75x), and step()
// costs 2.9x the one-camera step (docs/timing.md, section 3). With L = 1 a
// row is 16 + 16 + 96 = 128 weights. The first-order weights (W_f's columns
// 1..n, W_l's rows 1..n) are only ever moved by the W_f law (gain F_f) and
// the W_l law (gain F_J); a schedule with F_f = 0 and F_J = 0, the real
// cell's (tools/experiment/real-cell-2cam.conf), leaves them at zero, where
// their products add zeros to every sum, and the constant basis gives the same
// commands bit for bit (tests/core/test_two_camera.cpp,
// TwoCamera.ConstantBasisGivesTheSameCommandsWhenNothingFirstOrderIsLearned).
// With F_J > 0 or F_f > 0 the constant basis loses the first-order
// correction (x_d - x)^T J'_l of G_hat and the state-dependent part of
// f_hat = W_f phi: what it learns is the Jacobian and f along x_d alone.
// The one-camera names are the paper's and do not change.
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

// One camera with the constant basis (L = 1, 8 + 8 + 48 = 64 weights a row):
// not used by the application; the like-for-like reference for the
// two-camera IlcNn in the step-cost and benchmark tables.
inline constexpr int kConstantBasisLength = 1;
using ConstantBasisJacobianBounds = JacobianTermBounded<kFeatures, kJoints, kConstantBasisLength>;
template <typename S, int K = kSamples>
using IlcNnConstantBasis = IlcController<S, kFeatures, kJoints, K, TaylorBasis<S, kFeatures, 0>, ConstantKernel<S>,
                                         ConstantBasisJacobianBounds>;

namespace two_camera {

inline constexpr int kCameras = 2;
inline constexpr int kFeatures = kCameras * vs::kFeatures;  // [u1 v1 .. u4 v4 | u1 v1 .. u4 v4], camera 1 first
inline constexpr int kJoints = vs::kJoints;
inline constexpr int kSamples = vs::kSamples;

// The application's controller: the constant basis (L = 1; see the top of
// the file for why and for what it loses when F_f > 0 or F_J > 0).
inline constexpr int kBasisLength = 1;
using JacobianBounds = JacobianTermBounded<kFeatures, kJoints, kBasisLength>;

template <typename S, int K = kSamples>
using IlcNn = IlcController<S, kFeatures, kJoints, K, TaylorBasis<S, kFeatures, 0>, ConstantKernel<S>, JacobianBounds>;
template <typename S, int K = kSamples>
using IlcNnModel = typename IlcNn<S, K>::Model;
template <typename S, int K = kSamples>
using IlcNnData = typename IlcNn<S, K>::Data;

// The paper's first-order basis over all 16 coordinates (L = 17, 1920
// weights a row), kept for comparison: what the constant basis saves, and
// what it gives up when the first-order weights are learned.
inline constexpr int kTaylorBasisLength = kFeatures + 1;
using TaylorJacobianBounds = JacobianTermBounded<kFeatures, kJoints, kTaylorBasisLength>;

template <typename S, int K = kSamples>
using IlcNnTaylor =
    IlcController<S, kFeatures, kJoints, K, TaylorBasis<S, kFeatures>, ConstantKernel<S>, TaylorJacobianBounds>;
template <typename S, int K = kSamples>
using IlcNnTaylorModel = typename IlcNnTaylor<S, K>::Model;
template <typename S, int K = kSamples>
using IlcNnTaylorData = typename IlcNnTaylor<S, K>::Data;

template <typename S, int K = kSamples>
using Broyden = BroydenController<S, kFeatures, kJoints, K>;

}  // namespace two_camera

}  // namespace ilc::vs
