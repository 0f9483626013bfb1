// Shared set-up for the core tests: a controller on the synthetic plant with
// the paper's initialisation (input-matrix weights at their lower bounds,
// first-order terms and desired velocity zero) and bounds +-50 % around the
// true input matrix along the desired trajectory (paper eq. (23)).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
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

// Configure c on plant: desired trajectory, bounds, initial weights. A plant
// is anything with desired(t), jacobian(t, x) and advance(t, x, u, tau) (see
// SyntheticPlant). The input-matrix weights start at G + start |G| (-0.5:
// the lower bounds, the paper's initialisation; 0: the true G, as a measured
// Jacobian would give).
template <typename C, typename Plant = SyntheticPlant>
void setup_on_plant(C& c, const Plant& plant, const typename C::Params& p, double start = -0.5) {
  ASSERT_EQ(c.configure(p), ilc::Status::kOk);
  for (int k = 0; k < kTestSamples; ++k) {
    const double t = k * kTau;
    const Eigen::Vector2d xd = plant.desired(t);
    ASSERT_EQ(c.set_desired(k, xd), ilc::Status::kOk);
    const Eigen::Matrix2d G = plant.jacobian(t, xd);
    typename C::Row lo = C::Row::constant(-INFINITY), hi = C::Row::constant(INFINITY), w;
    for (int l = 0; l < 2; ++l) {
      for (int c2 = 0; c2 < 2; ++c2) {
        const double gv = G(l, c2);
        lo.W_l[l](0, c2) = gv - 0.5 * std::abs(gv);
        hi.W_l[l](0, c2) = gv + 0.5 * std::abs(gv);
        w.W_l[l](0, c2) = gv + start * std::abs(gv);
      }
    }
    ASSERT_EQ(c.set_row_bounds(k, lo, hi), ilc::Status::kOk);
    ASSERT_EQ(c.set_row_weights(k, w), ilc::Status::kOk);
  }
}

// Parameters for hand-value tests: a deadzone of 1e-9, no cuts, no
// feedback, no damping, nothing learned; each test switches on what it checks.
template <typename C>
typename C::Params hand_params() {
  typename C::Params p = plant_params<C>();
  p.eps_f.setConstant(1e-9);
  p.eps_m = 10.0;
  p.k2 = 0.0;
  p.solver_damping = 0.0;
  p.gains.velocity.gain = 0.0;
  p.gains.f_weights.gain = 0.0;
  p.gains.g_weights.gain = 0.0;
  return p;
}

// A controller with x_d = 0 and G_hat = diag(1, g1) on every row, except the
// rows where `singular(k)` holds (G_hat = 0 there), and row k's xdot_d_hat =
// velocity(k): known commands and learning traces for hand-value tests.
template <typename C>
std::unique_ptr<C> identity_controller(const typename C::Params& p, Eigen::Vector2d (*velocity)(int) = nullptr,
                                       bool (*singular)(int) = nullptr, double g1 = 1.0) {
  auto c = std::make_unique<C>();
  EXPECT_EQ(c->configure(p), ilc::Status::kOk);
  for (int k = 0; k < c->length(); ++k) {
    EXPECT_EQ(c->set_desired(k, Eigen::Vector2d(0, 0)), ilc::Status::kOk);
    typename C::Row w;
    if (velocity) w.xdot_d_hat = velocity(k);
    if (!(singular && singular(k))) {
      w.W_l[0](0, 0) = 1.0;
      w.W_l[1](0, 1) = g1;
    }
    EXPECT_EQ(c->set_row_weights(k, w), ilc::Status::kOk);
  }
  return c;
}

// The deadzone (4) of eps_f = 1e-9, for expected values.
inline double dz(double e) { return std::abs(e) <= 1e-9 ? 0.0 : e - std::copysign(1e-9, e); }
inline Eigen::Vector2d dz(const Eigen::Vector2d& e) { return Eigen::Vector2d(dz(e(0)), dz(e(1))); }

struct TrialRecord {
  ilc::TrialSummary<double> summary;
  std::vector<double> error_norms;  // measured by the harness, independently of the controller
  std::vector<Eigen::Vector2d> errors;
};

// Run one trial of c on the plant. The plant starts at x_d(0).
template <typename C, typename Plant>
TrialRecord run_trial(C& c, const Plant& plant) {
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

// A cell with loop delay and measurement noise around the synthetic plant:
// the command of sample k acts `delay` samples later (held over one period,
// zero before the trial's first commands arrive), and the controller sees
// x + noise, noise uniform in [-noise, +noise] per component from a fixed
// linear congruential sequence (the same on every platform). The harness
// records the true, noise-free error.
struct DelayedNoisyCell {
  int delay = 0;
  double noise = 0.0;
  std::uint64_t seed = 1;

  double next_noise(std::uint64_t& s) const {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    const double u = static_cast<double>(s >> 11) * (1.0 / 9007199254740992.0);  // [0, 1)
    return noise * (2.0 * u - 1.0);
  }
};

template <typename C, typename Plant>
TrialRecord run_trial(C& c, const Plant& plant, const DelayedNoisyCell& cell, int trial_index) {
  TrialRecord rec;
  EXPECT_EQ(c.begin_trial(), ilc::Status::kOk);
  Eigen::Vector2d x = plant.desired(0.0);
  std::vector<Eigen::Vector2d> pending(static_cast<std::size_t>(cell.delay) + 1, Eigen::Vector2d::Zero());
  std::uint64_t s = cell.seed * 1000003ull + static_cast<std::uint64_t>(trial_index);
  for (int k = 0; k < c.length(); ++k) {
    const double t = k * kTau;
    const Eigen::Vector2d e = plant.desired(t) - x;
    rec.errors.push_back(e);
    rec.error_norms.push_back(e.norm());
    const Eigen::Vector2d measured = x + Eigen::Vector2d(cell.next_noise(s), cell.next_noise(s));
    typename C::StepOutput out;
    const ilc::Status st = c.step(k, measured, out);
    EXPECT_EQ(st, ilc::Status::kOk) << "k=" << k;
    if (st != ilc::Status::kOk || out.trial_finished) break;
    for (int j = 0; j < cell.delay; ++j) pending[static_cast<std::size_t>(j)] = pending[static_cast<std::size_t>(j) + 1];
    pending[static_cast<std::size_t>(cell.delay)] = out.command;
    x = plant.advance(t, x, pending[0], kTau);
  }
  EXPECT_EQ(c.end_trial(rec.summary), ilc::Status::kOk);
  return rec;
}

inline double max_component(const TrialRecord& r) {
  double m = 0;
  for (const auto& e : r.errors) m = std::max(m, e.cwiseAbs().maxCoeff());
  return m;
}

// `trials` trials of c on the plant behind `cell`; returns max |e_j| of the
// last trial over the samples a command can reach (k > cell.delay: the first
// ones are set by the plant before any command acts).
template <typename C, typename Plant>
double reachable_error_after(C& c, const Plant& plant, const DelayedNoisyCell& cell, int trials) {
  double m = 0;
  for (int i = 0; i < trials; ++i) {
    const TrialRecord r = run_trial(c, plant, cell, i);
    m = 0;
    for (std::size_t k = static_cast<std::size_t>(cell.delay) + 1; k < r.errors.size(); ++k)
      m = std::max(m, r.errors[k].cwiseAbs().maxCoeff());
  }
  return m;
}

// The noise floor: `trials` trials of c on the plant behind `cell`; the mean
// of max |e_j| (true, noise-free error) over the last `window` trials.
template <typename C, typename Plant>
double noise_floor(C& c, const Plant& plant, const DelayedNoisyCell& cell, int trials, int window) {
  double sum = 0;
  for (int i = 0; i < trials; ++i) {
    const TrialRecord r = run_trial(c, plant, cell, i);
    if (i >= trials - window) sum += max_component(r);
  }
  return sum / window;
}

}  // namespace ilc_test
