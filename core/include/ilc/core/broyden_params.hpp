// Parameters of the dynamic Broyden baseline (paper eq. (22)-(23); Piepmeier
// et al.'s dynamic Broyden Jacobian estimation, bounded). Defaults are the
// paper's: s = 0.01, K = 13; tau = 20 ms.
#pragma once

#include "ilc/core/finite.hpp"
#include "ilc/core/least_norm_solver.hpp"
#include "ilc/core/status.hpp"

namespace ilc {

template <typename S>
struct BroydenParams {
  S s = S(0.01);      // regulariser of the secant update's denominator
  S gain = S(13);     // K, feedback gain in 1/s (see broyden_controller.hpp)
  S tau = S(0.02);    // sample period in s (desired velocity by forward difference)
  S eps_m = S(3e-4);  // permitted region: only reported (Broyden has no segments)
  int length = 0;     // samples in the trajectory (0: use K)
  S solver_damping = default_solver_damping<S>();

  Status validate(int max_length) const noexcept {
    if (!is_finite(s) || !(s > S(0))) return Status::kInvalidParameter;
    if (!is_finite(gain) || gain < S(0)) return Status::kInvalidParameter;
    if (!is_finite(tau) || !(tau > S(0))) return Status::kInvalidParameter;
    if (!is_finite(eps_m) || !(eps_m > S(0))) return Status::kInvalidParameter;
    const int len = length == 0 ? max_length : length;
    if (len < 2 || len > max_length) return Status::kInvalidParameter;
    if (!is_finite(solver_damping) || solver_damping < S(0)) return Status::kInvalidParameter;
    return Status::kOk;
  }
};

}  // namespace ilc
