// The desired trajectory's own velocity per row (IlcController::desired_velocity)
// and the generalisation that extrapolates with it
// (Generalisation::kDesiredVelocityOffset).
#include <cmath>

#include "test_support.hpp"

using namespace ilc_test;
using C = PlantController<>;

namespace {

// x_d(k) = (k^2, -k) / 100; G_hat = I.
std::unique_ptr<C> trajectory_controller(int lead, bool one_step_ahead, double tau) {
  auto c = std::make_unique<C>();
  C::Params p = plant_params<C>();
  p.learning_lead = lead;
  p.one_step_ahead = one_step_ahead;
  p.sample_period = tau;
  p.eps_m = 10.0;
  EXPECT_EQ(c->configure(p), ilc::Status::kOk);
  for (int k = 0; k < kTestSamples; ++k) {
    EXPECT_EQ(c->set_desired(k, Eigen::Vector2d(k * k / 100.0, -k / 100.0)), ilc::Status::kOk);
    C::Row w;
    w.W_l[0](0, 0) = 1.0;
    w.W_l[1](0, 1) = 1.0;
    EXPECT_EQ(c->set_row_weights(k, w), ilc::Status::kOk);
  }
  return c;
}

double xd0(int k) { return k * k / 100.0; }

}  // namespace

TEST(DesiredVelocity, IsTheFiniteDifferenceTheRowsCommandMustProduce) {
  const double tau = 0.02;
  // one-step-ahead, no lead: row k feeds the command of sample k-1, over [k-1, k]
  auto a = trajectory_controller(0, true, tau);
  EXPECT_NEAR(a->desired_velocity(5)(0), (xd0(5) - xd0(4)) / tau, 1e-12);
  EXPECT_NEAR(a->desired_velocity(5)(1), (-0.05 + 0.04) / tau, 1e-12);
  EXPECT_NEAR(a->desired_velocity(0)(0), 0.0, 1e-12);  // clamped at the start
  // lead 2: the command acts two samples later
  auto b = trajectory_controller(2, true, tau);
  EXPECT_NEAR(b->desired_velocity(5)(0), (xd0(7) - xd0(6)) / tau, 1e-12);
  // plain control: row k feeds sample k itself, over [k, k+1]
  auto c = trajectory_controller(0, false, tau);
  EXPECT_NEAR(c->desired_velocity(5)(0), (xd0(6) - xd0(5)) / tau, 1e-12);
  EXPECT_NEAR(c->desired_velocity(kTestSamples - 1)(0), 0.0, 1e-12);  // clamped at the end
  // unknown sample period: zero
  auto z = trajectory_controller(0, true, 0.0);
  EXPECT_EQ(z->desired_velocity(5)(0), 0.0);
}

// On a segment extension the new rows get v_d(r) + the mean over the
// window of (xdot_d_hat - v_d) at the trained end.
TEST(DesiredVelocity, OffsetGeneralisationKeepsTheDemonstrationsShape) {
  const double tau = 0.02;
  auto c = trajectory_controller(0, true, tau);
  C::Params p = c->params();
  p.generalisation = ilc::Generalisation::kDesiredVelocityOffset;
  p.generalisation_window = 3;
  p.initial_segment_end = 10;
  p.eps_d = 1e3;  // every trial is "inside Omega_D": the segment is extended after one trial
  p.eps_m = 1e4;
  p.eps_f.setConstant(1e-4);
  p.gains.velocity.gain = 0.0;
  p.gains.f_weights.gain = 0.0;
  p.gains.g_weights.gain = 0.0;
  ASSERT_EQ(c->configure(p), ilc::Status::kOk);
  // the trained rows 8..10 hold v_d + (0.3, -0.1)
  for (int k = 8; k <= 10; ++k) {
    C::Row w = c->row(k);
    w.xdot_d_hat = c->desired_velocity(k) + Eigen::Vector2d(0.3, -0.1);
    ASSERT_EQ(c->set_row_weights(k, w), ilc::Status::kOk);
  }
  ASSERT_EQ(c->begin_trial(), ilc::Status::kOk);
  C::StepOutput o;
  for (int k = 0; k <= 10; ++k) ASSERT_EQ(c->step(k, Eigen::Vector2d(xd0(k), -k / 100.0), o), ilc::Status::kOk);
  C::Summary s;
  ASSERT_EQ(c->end_trial(s), ilc::Status::kOk);
  ASSERT_TRUE(s.events & ilc::kEventSegmentExtended);
  for (int r : {11, 40, kTestSamples - 1}) {
    const Eigen::Vector2d expect = c->desired_velocity(r) + Eigen::Vector2d(0.3, -0.1);
    EXPECT_NEAR(c->row(r).xdot_d_hat(0), expect(0), 1e-9) << r;
    EXPECT_NEAR(c->row(r).xdot_d_hat(1), expect(1), 1e-9) << r;
  }
}

TEST(DesiredVelocityRejects, OffsetGeneralisationNeedsTheSamplePeriod) {
  auto c = std::make_unique<C>();
  const std::uint64_t before = c->state_hash();
  C::Params p = plant_params<C>();
  p.generalisation = ilc::Generalisation::kDesiredVelocityOffset;
  p.sample_period = 0.0;
  EXPECT_EQ(c->configure(p), ilc::Status::kInvalidParameter);
  p.generalisation = static_cast<ilc::Generalisation>(9);
  p.sample_period = 0.02;
  EXPECT_EQ(c->configure(p), ilc::Status::kInvalidParameter);
  EXPECT_EQ(c->state_hash(), before);
}
