// The guard for weakly seen directions (IlcParams::correction_damping): the
// correction terms get a damped least-squares solve of their own,
//   u = G^+ v_ff + (G^T G + lambda I)^-1 G^T c,  lambda = damping trace(G^T G) / m,
// while the learned feed-forward keeps the undamped inverse.
#include <cmath>

#include "test_support.hpp"

using namespace ilc_test;
using C = PlantController<>;

namespace {

// x_d = 0, G_hat = diag(1, sigma), xdot_d_hat = (0.3, 0.002) on every row
// (the feed-forward at each sample) or zero, K2 = 1, no learning.
std::unique_ptr<C> damping_controller(double damping, double sigma, bool feed_forward = true) {
  C::Params p = hand_params<C>();
  p.correction_damping = damping;
  p.eps_f.setConstant(1e-4);
  p.k2 = 1.0;
  return identity_controller<C>(
      p, feed_forward ? [](int) { return Eigen::Vector2d(0.3, 0.002); } : static_cast<Eigen::Vector2d (*)(int)>(nullptr),
      nullptr, sigma);
}

}  // namespace

TEST(CorrectionDamping, DampsOnlyTheCorrectionInTheWeakDirection) {
  const double sigma = 0.01, damping = 1e-3;
  const Eigen::Vector2d v(0.3, 0.002), e(0.1, 0.001);
  auto c = damping_controller(damping, sigma);
  ASSERT_EQ(c->begin_trial(), ilc::Status::kOk);
  C::StepOutput o;
  ASSERT_EQ(c->step(0, -e, o), ilc::Status::kOk);
  const double lambda = damping * (1.0 + sigma * sigma) / 2.0;
  // feed-forward undamped: v / diag; correction K2 e damped per direction
  const double u0 = v(0) / 1.0 + 1.0 * e(0) / (1.0 + lambda);
  const double u1 = v(1) / sigma + sigma * e(1) / (sigma * sigma + lambda);
  EXPECT_NEAR(o.command(0), u0, 1e-12);
  EXPECT_NEAR(o.command(1), u1, 1e-9);
  // Undamped, the weak direction's correction would be e(1) / sigma = 0.1;
  // damped (lambda = 5e-4 against sigma^2 = 1e-4) it is a sixth of that.
  EXPECT_LT(o.command(1) - v(1) / sigma, 0.2 * e(1) / sigma);
}

// Zero damping in the split solve is the undamped inverse: the same command
// as the paper's single solve, up to rounding.
TEST(CorrectionDamping, ZeroDampingEqualsTheSingleSolve) {
  const Eigen::Vector2d e(0.1, 0.001);
  auto split = damping_controller(0.0, 0.01);
  auto single = damping_controller(-1.0, 0.01);
  ASSERT_EQ(split->begin_trial(), ilc::Status::kOk);
  ASSERT_EQ(single->begin_trial(), ilc::Status::kOk);
  C::StepOutput a, b;
  ASSERT_EQ(split->step(0, -e, a), ilc::Status::kOk);
  ASSERT_EQ(single->step(0, -e, b), ilc::Status::kOk);
  EXPECT_NEAR(a.command(0), b.command(0), 1e-12);
  EXPECT_NEAR(a.command(1), b.command(1), 1e-9);
}

TEST(CorrectionDampingRejects, NonFiniteDamping) {
  auto c = std::make_unique<C>();
  const std::uint64_t before = c->state_hash();
  C::Params p = plant_params<C>();
  for (double d : {static_cast<double>(NAN), static_cast<double>(INFINITY)}) {
    p.correction_damping = d;
    EXPECT_EQ(c->configure(p), ilc::Status::kInvalidParameter);
  }
  EXPECT_EQ(c->state_hash(), before);
}

namespace {

// One trial of regulation at x_d = 0 on x(k+1) = x(k) + tau G u(k) with
// G = G_hat = diag(1, 0.01) (the second direction is one the camera barely
// sees) and measurement noise of 1e-3: the mean |u_2| commanded, i.e. the
// joint motion that noise alone makes in the weak direction.
double mean_weak_command(double damping) {
  auto c = damping_controller(damping, 0.01, false);
  EXPECT_EQ(c->begin_trial(), ilc::Status::kOk);
  const DelayedNoisyCell cell{0, 1e-3, 5};
  std::uint64_t s = 99;
  Eigen::Vector2d x = Eigen::Vector2d::Zero();
  double sum = 0;
  int n = 0;
  C::StepOutput o;
  for (int k = 0; k < c->length(); ++k) {
    const Eigen::Vector2d measured = x + Eigen::Vector2d(cell.next_noise(s), cell.next_noise(s));
    EXPECT_EQ(c->step(k, measured, o), ilc::Status::kOk);
    if (o.trial_finished) break;
    sum += std::abs(o.command(1));
    ++n;
    x += kTau * Eigen::Vector2d(o.command(0), 0.01 * o.command(1));
  }
  C::Summary sum_;
  EXPECT_EQ(c->end_trial(sum_), ilc::Status::kOk);
  return sum / n;
}

}  // namespace

TEST(CorrectionDamping, NoiseMakesFarLessMotionInTheWeakDirection) {
  const double undamped = mean_weak_command(-1.0), damped = mean_weak_command(1e-3);
  std::printf("mean |u_2| from measurement noise: undamped %.3e, damped %.3e\n", undamped, damped);
  EXPECT_LT(damped, 0.2 * undamped);
}
