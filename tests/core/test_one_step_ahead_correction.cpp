// IlcParams::one_step_ahead_correction: the one-step-ahead correction term
// is c F(0) e_delta (c = 1: the paper's); the feed-forward xdot_d_hat(k+1)
// and what the laws learn are not affected. Hand values, rejection, and
// c = 1 keeps the paper's bits.
#include <cmath>

#include "test_support.hpp"

using namespace ilc_test;
using C = PlantController<>;

namespace {

// x_d = 0, G_hat = I, xdot_d_hat(k) = (0.1 k, -0.1 k), F = 2, K2 = 3.
// split: the correction terms' own solve, as the closed-loop signal has it.
std::unique_ptr<C> correction_controller(double c, bool split) {
  C::Params p = hand_params<C>();
  p.one_step_ahead_correction = c;
  if (split) {
    p.learning_signal = ilc::LearningSignal::kClosedLoop;
    p.sample_period = 0.02;
  }
  p.k2 = 3.0;
  p.gains.velocity.gain = 2.0;
  return identity_controller<C>(p, [](int k) { return Eigen::Vector2d(0.1 * k, -0.1 * k); });
}

}  // namespace

// u(0) = xdot_d_hat(1) + c F(0) e_delta(0) + K2 e(0), in the paper's single
// solve and in the split solve; row 0 still learns F e_delta(0).
TEST(OneStepAheadCorrection, ScalesOnlyTheFZeroTerm) {
  const Eigen::Vector2d e(0.2, -0.05);
  for (const bool split : {false, true}) {
    for (const double c : {0.0, 0.25, 1.0}) {
      auto ctl = correction_controller(c, split);
      ASSERT_EQ(ctl->begin_trial(), ilc::Status::kOk);
      C::StepOutput o;
      ASSERT_EQ(ctl->step(0, -e, o), ilc::Status::kOk);
      const Eigen::Vector2d expected = Eigen::Vector2d(0.1, -0.1) + c * 2.0 * dz(e) + 3.0 * e;
      EXPECT_NEAR((o.command - expected).cwiseAbs().maxCoeff(), 0.0, 1e-15) << "c " << c << ", split " << split;
      EXPECT_NEAR((ctl->row(0).xdot_d_hat - 2.0 * dz(e)).cwiseAbs().maxCoeff(), 0.0, 1e-15) << c;
    }
  }
}

TEST(OneStepAheadCorrectionRejects, OutsideZeroToOne) {
  auto c = correction_controller(1.0, false);
  const std::uint64_t state = c->state_hash(), model = c->model_hash();
  for (const double bad : {-0.1, -1e-300, 1.0000001, 2.0, static_cast<double>(NAN), static_cast<double>(INFINITY),
                           -static_cast<double>(INFINITY)}) {
    C::Params p = c->params();
    p.one_step_ahead_correction = bad;
    EXPECT_EQ(c->configure(p), ilc::Status::kInvalidParameter) << bad;
    EXPECT_EQ(c->state_hash(), state);
    EXPECT_EQ(c->model_hash(), model);
  }
  C::Params p = c->params();
  p.one_step_ahead_correction = 0.0;  // the ends are accepted
  EXPECT_EQ(c->configure(p), ilc::Status::kOk);
}

namespace {

// A trial of the synthetic plant with the paper's parameters and c.
std::uint64_t plant_state_after(double c, int trials) {
  SyntheticPlant plant{2.0};
  auto ctl = std::make_unique<C>();
  C::Params p = plant_params<C>();
  p.one_step_ahead_correction = c;
  setup_on_plant(*ctl, plant, p);
  for (int i = 0; i < trials; ++i) (void)run_trial(*ctl, plant);
  return ctl->state_hash();
}

}  // namespace

// c = 1 skips the multiplication: the same bits as leaving the field alone
// (the pinned hashes of the paper's law before the option existed are in
// ParamsHash.DefaultsKeepTheBitsOfTheLawsBefore); a c just below 1 does change
// them.
TEST(OneStepAheadCorrection, OneKeepsThePapersBits) {
  const std::uint64_t paper = plant_state_after(C::Params{}.one_step_ahead_correction, 5);
  EXPECT_EQ(C::Params{}.one_step_ahead_correction, 1.0);
  EXPECT_EQ(plant_state_after(1.0, 5), paper);
  EXPECT_NE(plant_state_after(std::nextafter(1.0, 0.0), 5), paper);
}
