// Shared set-up for the core tests: a controller on the synthetic plant with
// the paper's initialisation (input-matrix weights at their lower bounds,
// first-order terms and desired velocity zero) and bounds +-50 % around the
// true input matrix along the desired trajectory (paper eq. (23)).
#pragma once

#include <cmath>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "ilc/core/ilc.hpp"
#include "synthetic_plant.hpp"

namespace ilc_test {

constexpr int kTestSamples = 101;  // 2 s at 20 ms
constexpr double kTau = 0.02;

template <typename Kernel = ilc::ConstantKernel<double>>
using PlantController = ilc::IlcController<double, 2, 2, kTestSamples, ilc::TaylorBasis<double, 2>, Kernel>;

template <typename C>
typename C::Params plant_params() {
  typename C::Params p;
  p.eps_f.setConstant(1e-4);
  p.eps_d = 1e-3;
  p.eps_m = 0.05;
  p.k2 = 3.0;
  p.gains.velocity.gain = 10.0;
  p.gains.f_weights.gain = 2.0;
  p.gains.g_weights.gain = 2.0;
  return p;
}

// Configure c on plant: desired trajectory, bounds, initial weights.
template <typename C>
void setup_on_plant(C& c, const SyntheticPlant& plant, const typename C::Params& p) {
  ASSERT_EQ(c.configure(p), ilc::Status::kOk);
  for (int k = 0; k < kTestSamples; ++k) {
    const double t = k * kTau;
    const Eigen::Vector2d xd = plant.desired(t);
    ASSERT_EQ(c.set_desired(k, xd), ilc::Status::kOk);
    const Eigen::Matrix2d G = SyntheticPlant::g(t, xd, plant.period);
    typename C::Row lo = C::Row::constant(-INFINITY), hi = C::Row::constant(INFINITY), w;
    for (int l = 0; l < 2; ++l) {
      for (int c2 = 0; c2 < 2; ++c2) {
        const double gv = G(l, c2);
        lo.W_l[l](0, c2) = gv - 0.5 * std::abs(gv);
        hi.W_l[l](0, c2) = gv + 0.5 * std::abs(gv);
        w.W_l[l](0, c2) = lo.W_l[l](0, c2);
      }
    }
    ASSERT_EQ(c.set_row_bounds(k, lo, hi), ilc::Status::kOk);
    ASSERT_EQ(c.set_row_weights(k, w), ilc::Status::kOk);
  }
}

struct TrialRecord {
  ilc::TrialSummary<double> summary;
  std::vector<double> error_norms;  // measured by the harness, independently of the controller
  std::vector<Eigen::Vector2d> errors;
};

// Run one trial of c on the plant. The plant starts at x_d(0).
template <typename C>
TrialRecord run_trial(C& c, const SyntheticPlant& plant) {
  TrialRecord rec;
  EXPECT_EQ(c.begin_trial(), ilc::Status::kOk);
  Eigen::Vector2d x = plant.desired(0.0);
  for (int k = 0; k < c.length(); ++k) {
    const double t = k * kTau;
    const Eigen::Vector2d e = plant.desired(t) - x;
    rec.errors.push_back(e);
    rec.error_norms.push_back(e.norm());
    typename C::StepOutput out;
    const ilc::Status s = c.step(k, x, out);
    EXPECT_EQ(s, ilc::Status::kOk) << "k=" << k;
    if (s != ilc::Status::kOk || out.trial_finished) break;
    x = plant.advance(t, x, out.command, kTau);
  }
  EXPECT_EQ(c.end_trial(rec.summary), ilc::Status::kOk);
  return rec;
}

}  // namespace ilc_test
