// Decreasing gains (learning_gain_schedule.hpp, IlcParams::gain_decay,
// correction_decay): per row, the laws' gains are scaled by
// 1 / (1 + decay n) and the correction terms, (K1 + K2) e and the
// one-step-ahead F(0) e_delta, by 1 / (1 + correction_decay n), n = trials the
// row has learned in (of the row whose feed-forward the command uses).
#include <cmath>

#include "test_support.hpp"

using namespace ilc_test;
using C = PlantController<>;

TEST(DecreasingGains, FactorHandValues) {
  EXPECT_EQ(ilc::decreasing_gain_factor(0.0, 7), 1.0);  // off: the paper's constant kernels
  EXPECT_EQ(ilc::decreasing_gain_factor(0.5, 0), 1.0);
  EXPECT_DOUBLE_EQ(ilc::decreasing_gain_factor(0.5, 2), 0.5);
  EXPECT_DOUBLE_EQ(ilc::decreasing_gain_factor(1.0, 3), 0.25);
}

namespace {

// x_d = 0, G_hat = I, only the velocity law (F = 2), k2 = 0, plain control.
std::unique_ptr<C> schedule_controller(double decay, double correction_decay) {
  C::Params p = hand_params<C>();
  p.gain_decay = decay;
  p.correction_decay = correction_decay;
  p.gains.velocity.gain = 2.0;
  return identity_controller<C>(p);
}

// One (aborted) trial of two samples with errors e0, e1.
void two_samples(C& c, double e0, double e1) {
  ASSERT_EQ(c.begin_trial(), ilc::Status::kOk);
  C::StepOutput o;
  ASSERT_EQ(c.step(0, Eigen::Vector2d(-e0, 0), o), ilc::Status::kOk);
  ASSERT_EQ(c.step(1, Eigen::Vector2d(-e1, 0), o), ilc::Status::kOk);
  C::Summary s;
  ASSERT_EQ(c.end_trial(s), ilc::Status::kOk);
}

}  // namespace

// Trial i (0-based) learns F / (1 + decay i) e_delta; the count is per row.
TEST(DecreasingGains, EachTrialLearnsWithTheRowsScheduledGain) {
  auto c = schedule_controller(1.0, 0.0);
  double expect = 0;
  for (int i = 0; i < 4; ++i) {
    two_samples(*c, 0.1, 0.2);
    expect += 2.0 / (1.0 + i) * (0.2 - 1e-9);
    EXPECT_NEAR(c->row(1).xdot_d_hat(0), expect, 1e-12) << "after trial " << i;
    EXPECT_EQ(c->trials_learned(1), i + 1);
    EXPECT_EQ(c->trials_learned(2), 0);  // rows that did not learn keep their count
  }
  // A row set anew learns at full gain again.
  ASSERT_EQ(c->set_row_weights(1, c->row(1)), ilc::Status::kOk);
  EXPECT_EQ(c->trials_learned(1), 0);
}

// The one-step-ahead term F(0) e_delta(k) of row k+1 is scaled by
// 1 / (1 + correction_decay n(k+1)).
TEST(DecreasingGains, CorrectionDecayScalesTheOneStepAheadTerm) {
  auto c = schedule_controller(0.0, 3.0);
  C::Params p = c->params();
  p.one_step_ahead = true;
  ASSERT_EQ(c->configure(p), ilc::Status::kOk);
  for (int i = 0; i < 2; ++i) {
    const double before = c->row(1).xdot_d_hat(0);
    ASSERT_EQ(c->begin_trial(), ilc::Status::kOk);
    C::StepOutput o;
    ASSERT_EQ(c->step(0, Eigen::Vector2d(-0.1, 0), o), ilc::Status::kOk);
    // u(0) = xdot_d_hat(1) + F(0)/(1 + 3 n(1)) e_delta(0); n(1) = i
    EXPECT_NEAR(o.command(0), before + 2.0 / (1.0 + 3.0 * i) * (0.1 - 1e-9), 1e-12) << i;
    ASSERT_EQ(c->step(1, Eigen::Vector2d(-0.2, 0), o), ilc::Status::kOk);
    C::Summary s;
    ASSERT_EQ(c->end_trial(s), ilc::Status::kOk);
  }
}

// Both correction terms, (K1 + K2) e and F(0) e_delta, are scaled by
// 1 / (1 + correction_decay n), n the count of the row whose feed-forward the
// command uses: row k+1 under the one-step-ahead form (xdot_d_hat(k+1)), row
// k under plain (9). Two-sample trials: rows 0 and 1 learn, row 2 does not,
// so at sample 1 the two forms read different counts (n(1) = i, n(2) = 0).
// G_hat = I, K1 = (0.5, 1), K2 = 3, F = 2; the single solve and the split
// solve (which the closed-loop signal uses) scale the same way.
TEST(DecreasingGains, CorrectionDecayScalesBothCorrectionTerms) {
  const double decay = 3.0;
  const Eigen::Vector2d e0(0.1, -0.04), e1(0.2, 0.05), k12(3.5, 4.0);
  for (const bool one_step_ahead : {true, false}) {
    for (const bool split : {false, true}) {
      auto c = schedule_controller(0.0, decay);
      C::Params p = c->params();
      p.k2 = 3.0;
      p.k1 << 0.5, 1.0;
      p.one_step_ahead = one_step_ahead;
      if (split) {
        p.learning_signal = ilc::LearningSignal::kClosedLoop;
        p.sample_period = 0.02;
      }
      ASSERT_EQ(c->configure(p), ilc::Status::kOk);
      for (int i = 0; i < 3; ++i) {
        const Eigen::Vector2d next1 = c->row(1).xdot_d_hat, next2 = c->row(2).xdot_d_hat;
        ASSERT_EQ(c->begin_trial(), ilc::Status::kOk);
        C::StepOutput o0, o1;
        ASSERT_EQ(c->step(0, -e0, o0), ilc::Status::kOk);
        ASSERT_EQ(c->step(1, -e1, o1), ilc::Status::kOk);
        const double n_i = 1.0 / (1.0 + decay * i);  // rows 0, 1: i trials learned; row 2: none
        Eigen::Vector2d u0, u1;
        if (one_step_ahead) {  // feed-forward rows 1 and 2
          u0 = next1 + n_i * (2.0 * dz(e0) + k12.cwiseProduct(e0));
          u1 = next2 + 1.0 * (2.0 * dz(e1) + k12.cwiseProduct(e1));
        } else {  // feed-forward rows 0 and 1, as just learned
          u0 = c->row(0).xdot_d_hat + n_i * k12.cwiseProduct(e0);
          u1 = c->row(1).xdot_d_hat + n_i * k12.cwiseProduct(e1);
        }
        const char* form = one_step_ahead ? "one-step-ahead" : "plain";
        EXPECT_NEAR((o0.command - u0).cwiseAbs().maxCoeff(), 0.0, 1e-12) << form << " split " << split << " trial " << i;
        EXPECT_NEAR((o1.command - u1).cwiseAbs().maxCoeff(), 0.0, 1e-12) << form << " split " << split << " trial " << i;
        C::Summary s;
        ASSERT_EQ(c->end_trial(s), ilc::Status::kOk);
      }
    }
  }
}

TEST(DecreasingGainsRejects, BadScheduleParameters) {
  auto c = std::make_unique<C>();
  const std::uint64_t before = c->state_hash();
  const double bad[][2] = {{-1, 0}, {NAN, 0}, {INFINITY, 0}, {0, -2}, {0, NAN}, {0, INFINITY}};
  for (const auto& b : bad) {
    C::Params p = plant_params<C>();
    p.gain_decay = b[0];
    p.correction_decay = b[1];
    EXPECT_EQ(c->configure(p), ilc::Status::kInvalidParameter) << b[0] << " " << b[1];
    EXPECT_EQ(c->state_hash(), before);
  }
}

namespace {

// 150 trials on the synthetic plant with measurement noise of 1e-3; the
// mean over the last 20 trials of max |e_j| (true, noise-free error).
double noisy_floor(double decay, double correction_decay) {
  SyntheticPlant plant{2.0};
  auto c = std::make_unique<C>();
  C::Params p = plant_params<C>();
  p.eps_m = 10.0;
  p.gain_decay = decay;
  p.correction_decay = correction_decay;
  setup_on_plant(*c, plant, p);
  return noise_floor(*c, plant, DelayedNoisyCell{0, 1e-3, 7}, 150, 20);
}

}  // namespace

// With a constant gain every trial learns its noise and the error settles
// at a floor; decreasing gains average the noise out over the trials, and
// weakening the correction where the feed-forward is learned feeds back less
// of it. correction_decay scales both correction terms, (K1 + K2) e and
// F(0) e_delta (it scaled only the latter before df6418d), so a strong decay
// now also removes the feedback that holds the learned feed-forward's own
// noise down: at 1.0 the factor is 1/151 of K after 150 trials. This test used
// correction_decay = 1.0 (then: 1.44e-3, 7.64e-4, 5.45e-4); with the K term
// scaled too that gives 7.35e-4 (seeds 1-3: 6.6e-4 .. 9.6e-4, the last above
// gain decay alone), so the mild decay 0.1 is the one compared now, with the
// same 0.8 margin. Measured (seed 7): constant 1.442e-3, gain decay 7.640e-4,
// + correction decay 0.1 4.845e-4 (seeds 1-3: 4.4e-4 .. 4.8e-4), + correction
// decay 3.0 1.638e-3: the decay is a trade-off, not "the more the better".
TEST(DecreasingGains, LowerTheNoiseFloor) {
  const double constant = noisy_floor(0.0, 0.0), decaying = noisy_floor(0.5, 0.0), both = noisy_floor(0.5, 0.1);
  const double strong = noisy_floor(0.5, 3.0);
  std::printf("noise 1e-3: mean max|e_j| over trials 130-149: constant %.3e, gain decay %.3e, + correction decay 0.1 "
              "%.3e, + correction decay 3.0 %.3e\n",
              constant, decaying, both, strong);
  EXPECT_LT(decaying, 0.8 * constant);
  EXPECT_LT(both, 0.8 * decaying);
  EXPECT_GT(strong, 2.0 * both);  // too strong a decay loses the feedback
}
