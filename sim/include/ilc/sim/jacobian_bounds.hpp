// The rough prior knowledge of the paper, eq. (23): every element of the image
// Jacobian along the demonstration is known only to within +-fraction of its
// magnitude, J_min = J - fraction |J| and J_max = J + fraction |J| (elementwise;
// the paper uses fraction = 0.5). Both controllers receive these bounds; the
// ILC starts from J_min.
#pragma once

#include "ilc/sim/types.hpp"

namespace ilc::sim {

struct JacobianBounds {
  ImageJacobian lower;
  ImageJacobian upper;
};

// Throws std::invalid_argument unless 0 <= fraction < 1 (fraction >= 1 would
// let an element change sign, which the bounded identification must exclude)
// and J is finite.
JacobianBounds jacobian_bounds(const ImageJacobian& jacobian, double fraction);

}  // namespace ilc::sim
