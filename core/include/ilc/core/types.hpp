// Fixed-size Eigen aliases used throughout core/.
//
// All storage in core/ is fixed at compile time. Eigen is configured by the
// ilc::eigen_config CMake target (scalar code paths, no over-alignment,
// -ffp-contract=off); building core/ without it would silently change the
// arithmetic and the ABI, so it is an error.
#pragma once

#if !defined(ILC_EIGEN_CONFIGURED)
#error "ilc/core requires the ilc::eigen_config settings (link ilc::core, or define EIGEN_DONT_VECTORIZE EIGEN_MAX_ALIGN_BYTES=0 EIGEN_MAX_STATIC_ALIGN_BYTES=0 ILC_EIGEN_CONFIGURED=1 and compile with -ffp-contract=off)"
#endif

#include <Eigen/Core>
#include <type_traits>

namespace ilc {

template <typename S, int R>
using Vec = Eigen::Matrix<S, R, 1>;

template <typename S, int R, int C>
using Mat = Eigen::Matrix<S, R, C>;

template <typename S>
concept ControllerScalar = std::is_same_v<S, float> || std::is_same_v<S, double>;

}  // namespace ilc
