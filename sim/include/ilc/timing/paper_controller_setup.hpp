// Configuration of the paper-sized controllers (ilc::vs::IlcNn<S>,
// ilc::vs::Broyden<S>, the one-camera constant basis
// ilc::vs::IlcNnConstantBasis<S>, and the two-camera ilc::vs::two_camera::IlcNn<S>
// (constant basis), IlcNnTaylor<S>, Broyden<S> on SyntheticServoPlant<S, 16>:
// the feature count and the basis are the controller's) on the synthetic
// plant, as the paper initialises them
// (section 5): bounds +-50 % around the true input matrix along the desired
// trajectory (eq. (23)), the input-matrix weights at their lower bounds, the
// first-order terms (if the basis has them), W_f and the desired velocity at
// zero.
#pragma once

#include <cmath>

#include "ilc/core/jacobian_prior.hpp"
#include "ilc/core/status.hpp"
#include "ilc/core/visual_servo.hpp"
#include "ilc/timing/synthetic_servo_plant.hpp"

namespace ilc::timing {

// The scenario's thresholds, scaled to the plant (features of order 0.1-1).
template <typename C>
typename C::Params scenario_ilc_params() {
  using S = typename C::Scalar;
  typename C::Params p;
  p.eps_f.setConstant(S(2) / S(100000));  // 2e-5
  p.eps_d = S(2) / S(10000);             // 2e-4
  p.eps_m = S(15) / S(10000);            // 1.5e-3: untrained parts leave it and are cut
  p.k2 = S(3);
  p.set_constant_gains(S(10), S(2), S(2));
  return p;
}

// Configures c on the plant; returns the first failing Status (kOk if all fine).
template <typename C>
Status setup_ilc_on_plant(C& c, const SyntheticServoPlant<typename C::Scalar, C::kN>& plant,
                          const typename C::Params& p) {
  using S = typename C::Scalar;
  using Plant = SyntheticServoPlant<S, C::kN>;
  static_assert(C::kN == Plant::N && C::kM == Plant::M && C::kK == Plant::K);
  Status s = c.configure(p);
  if (!ok(s)) return s;
  for (int k = 0; k < Plant::K; ++k) {
    if (!ok(s = c.set_desired(k, plant.desired(k)))) return s;
    const typename Plant::Jacobian J = Plant::jacobian(k);
    typename C::Row lo = C::Row::constant(-INFINITY), hi = C::Row::constant(INFINITY), w;
    set_input_matrix(lo, [&](int l, int m) { return paper_element_prior(J(l, m), S(1) / S(2)).lower; });
    set_input_matrix(hi, [&](int l, int m) { return paper_element_prior(J(l, m), S(1) / S(2)).upper; });
    set_input_matrix(w, [&](int l, int m) { return paper_element_prior(J(l, m), S(1) / S(2)).start; });
    if (!ok(s = c.set_row_bounds(k, lo, hi))) return s;
    if (!ok(s = c.set_row_weights(k, w))) return s;
  }
  return Status::kOk;
}

template <typename S>
BroydenParams<S> scenario_broyden_params() {
  BroydenParams<S> p;
  p.s = S(1) / S(1000000);  // 1e-6: of the order of |dq|^2 here, so the secant update does work
  p.eps_m = S(2) / S(1000);
  return p;
}

template <typename S, int N>
Status setup_broyden_on_plant(BroydenController<S, N, ilc::vs::kJoints, ilc::vs::kSamples>& b,
                              const SyntheticServoPlant<S, N>& plant, const BroydenParams<S>& p) {
  using Plant = SyntheticServoPlant<S, N>;
  Status s = b.configure(p);
  if (!ok(s)) return s;
  for (int k = 0; k < Plant::K; ++k) {
    if (!ok(s = b.set_desired(k, plant.desired(k)))) return s;
    const typename Plant::Jacobian J = Plant::jacobian(k);
    const typename Plant::Jacobian half = J.cwiseAbs() / S(2);
    if (!ok(s = b.set_bounds(k, J - half, J + half))) return s;
  }
  const typename Plant::Jacobian J0 = Plant::jacobian(0);
  return b.set_jacobian(J0 - J0.cwiseAbs() / S(2));
}

}  // namespace ilc::timing
