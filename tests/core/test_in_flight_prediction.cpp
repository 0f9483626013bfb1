// The in-flight prediction (IlcParams::predict_in_flight): the correction
// terms act on e_p(k) = e(k) - tau sum_{j=1..d} w(k-j), the error minus the
// corrections already commanded but not yet visible. Hand values, rejection.
#include <cmath>

#include "test_support.hpp"

using namespace ilc_test;
using C = PlantController<>;

namespace {

// x_d = 0, G_hat = I, xdot_d_hat = 0, no learning, no one-step-ahead term:
// the command is the correction u = K2 e_p, and w = u (G_hat = I, damping 0).
std::unique_ptr<C> prediction_controller(bool predict, double tau) {
  C::Params p = hand_params<C>();
  p.learning_lead = 2;
  p.predict_in_flight = predict;
  p.sample_period = tau;
  p.one_step_ahead = false;
  p.k2 = 4.0;
  return identity_controller<C>(p);
}

const Eigen::Vector2d kErrors[] = {{0.5, 0.0}, {0.2, 0.1}, {0.4, -0.2}, {0.1, 0.3}};

}  // namespace

TEST(InFlightPrediction, CorrectionActsOnTheErrorMinusTheCorrectionsInFlight) {
  const double tau = 0.02, k2 = 4.0;
  auto c = prediction_controller(true, tau);
  ASSERT_EQ(c->begin_trial(), ilc::Status::kOk);
  C::StepOutput o;
  Eigen::Vector2d w[4];
  for (int k = 0; k < 4; ++k) {
    ASSERT_EQ(c->step(k, -kErrors[k], o), ilc::Status::kOk);
    Eigen::Vector2d ep = kErrors[k];
    for (int j = 1; j <= 2; ++j)
      if (k - j >= 0) ep -= tau * w[k - j];
    w[k] = k2 * ep;
    EXPECT_NEAR(o.command(0), w[k](0), 1e-12) << "k=" << k;
    EXPECT_NEAR(o.command(1), w[k](1), 1e-12) << "k=" << k;
  }
}

TEST(InFlightPrediction, WithoutItTheCorrectionActsOnTheMeasuredError) {
  auto c = prediction_controller(false, 0.02);
  ASSERT_EQ(c->begin_trial(), ilc::Status::kOk);
  C::StepOutput o;
  for (int k = 0; k < 4; ++k) {
    ASSERT_EQ(c->step(k, -kErrors[k], o), ilc::Status::kOk);
    EXPECT_NEAR(o.command(0), 4.0 * kErrors[k](0), 1e-12);
  }
}

TEST(InFlightPredictionRejects, NeedsALeadAndTheSamplePeriod) {
  auto c = std::make_unique<C>();
  const std::uint64_t before = c->state_hash();
  C::Params p = plant_params<C>();
  p.predict_in_flight = true;
  p.sample_period = 0.02;
  p.learning_lead = 0;  // nothing is in flight
  EXPECT_EQ(c->configure(p), ilc::Status::kInvalidParameter);
  p.learning_lead = 2;
  p.sample_period = 0.0;
  EXPECT_EQ(c->configure(p), ilc::Status::kInvalidParameter);
  EXPECT_EQ(c->state_hash(), before);
}

namespace {

// One trial on the plant whose commands act 2 samples late, with a strong
// correction gain and no feed-forward learning: max |e_j| of the trial.
double one_trial_error(bool predict, double k2) {
  SyntheticPlant plant{2.0, true};
  auto c = std::make_unique<C>();
  C::Params p = plant_params<C>();
  p.eps_m = 10.0;
  p.sample_period = kTau;
  p.learning_lead = 2;
  p.predict_in_flight = predict;
  p.k2 = k2;
  p.gains.velocity.gain = 0.0;
  p.gains.f_weights.gain = 0.0;
  p.gains.g_weights.gain = 0.0;
  setup_on_plant(*c, plant, p);
  const TrialRecord r = run_trial(*c, plant, DelayedNoisyCell{2, 0.0, 1}, 0);
  return max_component(r);
}

}  // namespace

// The point of the prediction: a correction gain that makes the delayed loop
// oscillate without it stays well damped with it. tau K2 = 0.7 exceeds the
// 0.618 stability limit of a loop with 3 samples of delay (z^3 - z^2 + g).
TEST(InFlightPrediction, KeepsAStrongCorrectionStableUnderDelay) {
  const double without = one_trial_error(false, 35.0), with = one_trial_error(true, 35.0);
  std::printf("delay 2, K2 = 35, one trial: max|e_j| without prediction %.3e, with %.3e\n", without, with);
  EXPECT_GT(without, 10 * with);
  EXPECT_LT(with, 0.05);
}
