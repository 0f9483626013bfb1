// The closed-loop learning signal (LearningSignal::kClosedLoop):
//   eps(k) = e_delta(k) - e_delta(k-1) + tau w(k-1-d),
// w = G_hat u_c, the nominal image velocity of the correction part of the
// command that first reaches e(k). Hand values, rejection, convergence.
#include <cmath>

#include "test_support.hpp"

using namespace ilc_test;
using C = PlantController<>;

namespace {

// x_d = 0, G_hat = I, xdot_d_hat = 0, velocity gain F = 2 (F(0) = 2 in the
// one-step-ahead term), K2 = 3: the correction is c = 3 e + 2 e_delta, and
// with G_hat = I, w = c (no damping).
std::unique_ptr<C> signal_controller(int lead, double tau) {
  C::Params p = hand_params<C>();
  p.learning_signal = ilc::LearningSignal::kClosedLoop;
  p.sample_period = tau;
  p.learning_lead = lead;
  p.k2 = 3.0;
  p.gains.velocity.gain = 2.0;
  return identity_controller<C>(p);
}

const Eigen::Vector2d kErrors[] = {{0.5, 0.0}, {0.2, 0.1}, {0.4, -0.2}, {0.1, 0.3}, {-0.3, 0.2}};
Eigen::Vector2d correction(const Eigen::Vector2d& e) { return 3.0 * e + 2.0 * dz(e); }

}  // namespace

TEST(LearningSignal, ClosedLoopSignalSubtractsWhatTheCorrectionsExplain) {
  const double tau = 0.02;
  auto c = signal_controller(0, tau);
  ASSERT_EQ(c->begin_trial(), ilc::Status::kOk);
  C::StepOutput o;
  for (int k = 0; k < 5; ++k) {
    ASSERT_EQ(c->step(k, -kErrors[k], o), ilc::Status::kOk);
    // d = 0: row k learns F * (e_delta(k) - e_delta(k-1) + tau w(k-1)).
    Eigen::Vector2d eps = dz(kErrors[k]);
    if (k >= 1) eps += -dz(kErrors[k - 1]) + tau * correction(kErrors[k - 1]);
    EXPECT_NEAR(c->row(k).xdot_d_hat(0), 2.0 * eps(0), 1e-12) << "k=" << k;
    EXPECT_NEAR(c->row(k).xdot_d_hat(1), 2.0 * eps(1), 1e-12) << "k=" << k;
  }
}

// Under a lead d the correction that first reaches e(k) is the one of sample
// k-1-d; row k-d learns.
TEST(LearningSignal, ClosedLoopSignalUnderALeadUsesTheCorrectionThatReachesTheError) {
  const double tau = 0.02;
  auto c = signal_controller(1, tau);
  ASSERT_EQ(c->begin_trial(), ilc::Status::kOk);
  C::StepOutput o;
  for (int k = 0; k < 5; ++k) ASSERT_EQ(c->step(k, -kErrors[k], o), ilc::Status::kOk);
  // Row 3 learned at sample 4: e_delta(4) - e_delta(3) + tau w(2).
  const Eigen::Vector2d eps = dz(kErrors[4]) - dz(kErrors[3]) + tau * correction(kErrors[2]);
  EXPECT_NEAR(c->row(3).xdot_d_hat(0), 2.0 * eps(0), 1e-12);
  EXPECT_NEAR(c->row(3).xdot_d_hat(1), 2.0 * eps(1), 1e-12);
  // Row 1 is the first that learns (row 0's error e(1) precedes every
  // command): its signal has no previous error to subtract.
  const Eigen::Vector2d eps1 = dz(kErrors[2]) + tau * correction(kErrors[0]);
  EXPECT_NEAR(c->row(1).xdot_d_hat(0), 2.0 * eps1(0), 1e-12);
  EXPECT_EQ(c->row(0).xdot_d_hat(0), 0.0);
}

TEST(LearningSignalRejects, ClosedLoopNeedsTheSamplePeriod) {
  auto c = std::make_unique<C>();
  const std::uint64_t before = c->state_hash();
  C::Params p = plant_params<C>();
  p.learning_signal = ilc::LearningSignal::kClosedLoop;
  for (double tau : {0.0, -0.02, static_cast<double>(NAN), static_cast<double>(INFINITY)}) {
    p.sample_period = tau;
    EXPECT_EQ(c->configure(p), ilc::Status::kInvalidParameter) << tau;
    EXPECT_EQ(c->state_hash(), before);
  }
  p.learning_signal = static_cast<ilc::LearningSignal>(7);
  p.sample_period = 0.02;
  EXPECT_EQ(c->configure(p), ilc::Status::kInvalidParameter);
}

namespace {

double last_trial_error(int delay, int trials) {
  SyntheticPlant plant{2.0, true};
  auto c = std::make_unique<C>();
  C::Params p = plant_params<C>();
  p.eps_m = 10.0;
  p.sample_period = kTau;
  p.learning_lead = delay;
  p.gains.f_weights.gain = 0.0;  // see LearningLead.ConvergesOnADelayedPlant...
  p.learning_signal = ilc::LearningSignal::kClosedLoop;
  setup_on_plant(*c, plant, p);
  return reachable_error_after(*c, plant, DelayedNoisyCell{delay, 0.0, 1}, trials);
}

}  // namespace

// Without delay every sample converges into the deadzone (Lemma 1's end
// point, tolerance as in Convergence.EverySampleConvergesIntoTheDeadzone).
TEST(LearningSignal, ClosedLoopSignalConvergesIntoTheDeadzone) {
  const double eps_f = plant_params<C>().eps_f(0);
  const double last = last_trial_error(0, 150);
  std::printf("closed-loop signal, no delay: max|e_j| after 150 trials %.3e\n", last);
  EXPECT_LE(last, 1.2 * eps_f);
}

// With two samples of loop delay it converges, not into the deadzone: it
// learns only what the corrections do not explain, so the transient the
// corrections make out of the first, uncorrectable samples' error (the
// trajectory moves before the first command acts) stays. Measured 8.3e-4
// after 150 trials, where the paper's pairing diverges (~1e1).
TEST(LearningSignal, ClosedLoopSignalUnderALeadConvergesOnADelayedPlant) {
  const double with = last_trial_error(2, 150);
  std::printf("closed-loop signal, delay 2, lead 2: max|e_j| after 150 trials %.3e\n", with);
  EXPECT_LE(with, 1.5e-3);
}
