#include "ilc/sim/jacobian_bounds.hpp"

#include <cmath>
#include <stdexcept>

namespace ilc::sim {

JacobianBounds jacobian_bounds(const ImageJacobian& jacobian, double fraction) {
  if (!std::isfinite(fraction) || fraction < 0.0 || fraction >= 1.0) {
    throw std::invalid_argument("Jacobian bounds: fraction must satisfy 0 <= fraction < 1");
  }
  if (!jacobian.allFinite()) {
    throw std::invalid_argument("Jacobian bounds: Jacobian is not finite");
  }
  const ImageJacobian spread = fraction * jacobian.cwiseAbs();
  return JacobianBounds{jacobian - spread, jacobian + spread};
}

}  // namespace ilc::sim
