// The Broyden baseline: its update equals the secant formula by hand, its
// estimate stays inside the bounds (23), it is carried across trials, and it
// rejects bad input without changing state.
#include <cmath>
#include <memory>

#include <Eigen/LU>

#include <gtest/gtest.h>

#include "ilc/core/broyden_controller.hpp"

namespace {
constexpr int N = 3, M = 2, K = 20;
using B = ilc::BroydenController<double, N, M, K>;
using J = B::Jacobian;

std::unique_ptr<B> make(double lo = -INFINITY, double hi = INFINITY) {
  auto b = std::make_unique<B>();
  B::Params p;
  p.s = 0.01;
  p.gain = 13;
  p.tau = 0.02;
  EXPECT_EQ(b->configure(p), ilc::Status::kOk);
  for (int k = 0; k < K; ++k) {
    EXPECT_EQ(b->set_desired(k, Eigen::Vector3d(0.01 * k, -0.02 * k, 0.005 * k * k)), ilc::Status::kOk);
    EXPECT_EQ(b->set_bounds(k, J::Constant(lo), J::Constant(hi)), ilc::Status::kOk);
  }
  return b;
}
}  // namespace

TEST(Broyden, UpdateEqualsTheSecantFormulaByHand) {
  auto b = make();
  J J0;
  J0 << 1, 0.5, -0.2, 1, 0.3, 0.1;
  ASSERT_EQ(b->set_jacobian(J0), ilc::Status::kOk);
  ASSERT_EQ(b->begin_trial(), ilc::Status::kOk);
  B::StepOutput o;
  const Eigen::Vector3d x0(0, 0, 0), x1(0.011, -0.019, 0.0004);
  const Eigen::Vector2d q0(0.1, 0.2), q1(0.13, 0.18);
  ASSERT_EQ(b->step(0, x0, q0, o), ilc::Status::kOk);
  EXPECT_EQ(b->jacobian(), J0);  // no displacement yet: no update
  // control: u = J^+ (xdot_d + K e), xdot_d forward difference
  const Eigen::Vector3d xd_dot = (Eigen::Vector3d(0.01, -0.02, 0.005) - Eigen::Vector3d::Zero()) / 0.02;
  const Eigen::Vector2d u_ref = (J0.transpose() * J0).inverse() * J0.transpose() * (xd_dot + 13 * (Eigen::Vector3d::Zero() - x0));
  EXPECT_LT((o.command - u_ref).norm(), 1e-9);
  ASSERT_EQ(b->step(1, x1, q1, o), ilc::Status::kOk);
  const Eigen::Vector2d dq = q1 - q0;
  const Eigen::Vector3d dx = x1 - x0;
  const J J1 = J0 + (dx - J0 * dq) * dq.transpose() / (dq.dot(dq) + 0.01);
  EXPECT_LT((b->jacobian() - J1).norm(), 1e-14);
}

TEST(Broyden, EstimateStaysInsideTheBounds) {
  auto b = make(-0.5, 0.5);
  ASSERT_EQ(b->set_jacobian(J::Constant(0.1)), ilc::Status::kOk);
  ASSERT_EQ(b->begin_trial(), ilc::Status::kOk);
  B::StepOutput o;
  srand(3);
  for (int k = 0; k < K; ++k) {
    // large arbitrary measurements push the secant far outside
    const Eigen::Vector3d x = Eigen::Vector3d::Random() * 10;
    const Eigen::Vector2d q = Eigen::Vector2d::Random() * 0.1;
    ASSERT_EQ(b->step(k, x, q, o), ilc::Status::kOk);
    EXPECT_LE(b->jacobian().maxCoeff(), 0.5);
    EXPECT_GE(b->jacobian().minCoeff(), -0.5);
  }
  EXPECT_TRUE(o.trial_finished);
}

TEST(Broyden, EstimateIsCarriedIntoTheNextTrial) {
  auto b = make();
  ASSERT_EQ(b->set_jacobian(J::Identity()), ilc::Status::kOk);
  B::StepOutput o;
  ASSERT_EQ(b->begin_trial(), ilc::Status::kOk);
  for (int k = 0; k < K; ++k) ASSERT_EQ(b->step(k, Eigen::Vector3d::Constant(0.01 * k), Eigen::Vector2d(0.02 * k, 0.0), o), ilc::Status::kOk);
  B::Summary s;
  ASSERT_EQ(b->end_trial(s), ilc::Status::kOk);
  const J end_of_trial = b->jacobian();
  EXPECT_NE(end_of_trial, J(J::Identity()));
  ASSERT_EQ(b->begin_trial(), ilc::Status::kOk);
  EXPECT_EQ(b->jacobian(), end_of_trial);
}

TEST(Broyden, RejectsBadInputWithoutChangingState) {
  auto b = make(-1, 1);
  ASSERT_EQ(b->set_jacobian(J::Constant(0.2)), ilc::Status::kOk);
  B::StepOutput o;
  EXPECT_EQ(b->step(0, Eigen::Vector3d::Zero(), Eigen::Vector2d::Zero(), o), ilc::Status::kOutOfOrder);
  ASSERT_EQ(b->begin_trial(), ilc::Status::kOk);
  ASSERT_EQ(b->step(0, Eigen::Vector3d::Zero(), Eigen::Vector2d::Zero(), o), ilc::Status::kOk);
  const auto h = b->state_hash();
  EXPECT_EQ(b->step(1, Eigen::Vector3d(NAN, 0, 0), Eigen::Vector2d::Zero(), o), ilc::Status::kNonFiniteInput);
  EXPECT_EQ(b->step(1, Eigen::Vector3d::Zero(), Eigen::Vector2d(0, INFINITY), o), ilc::Status::kNonFiniteInput);
  EXPECT_EQ(b->step(3, Eigen::Vector3d::Zero(), Eigen::Vector2d::Zero(), o), ilc::Status::kOutOfOrder);
  EXPECT_EQ(b->step(K, Eigen::Vector3d::Zero(), Eigen::Vector2d::Zero(), o), ilc::Status::kSampleOutOfRange);
  EXPECT_EQ(b->set_jacobian(J::Zero()), ilc::Status::kOutOfOrder);
  EXPECT_EQ(b->state_hash(), h);
  B::Summary s;
  ASSERT_EQ(b->end_trial(s), ilc::Status::kOk);
  EXPECT_TRUE(s.aborted);
  const auto h2 = b->state_hash();
  EXPECT_EQ(b->set_bounds(0, J::Constant(1), J::Constant(-1)), ilc::Status::kBoundsInverted);
  EXPECT_EQ(b->set_jacobian(J::Constant(5)), ilc::Status::kOutsideBounds);
  EXPECT_EQ(b->set_jacobian(J::Constant(NAN)), ilc::Status::kNonFiniteInput);
  B::Params p;
  p.s = 0;
  EXPECT_EQ(b->configure(p), ilc::Status::kInvalidParameter);
  p = B::Params{};
  p.tau = NAN;
  EXPECT_EQ(b->configure(p), ilc::Status::kInvalidParameter);
  EXPECT_EQ(b->state_hash(), h2);
}

// --- A call that returns kOk leaves finite state -------------------------------

namespace {
constexpr int K2 = 2;  // two samples: sample 1 is the last, where no solve follows the update
using B2 = ilc::BroydenController<double, N, M, K2>;

std::unique_ptr<B2> make_two_samples() {
  auto b = std::make_unique<B2>();
  EXPECT_EQ(b->configure(B2::Params{}), ilc::Status::kOk);
  for (int k = 0; k < K2; ++k) EXPECT_EQ(b->set_desired(k, Eigen::Vector3d::Zero()), ilc::Status::kOk);
  return b;
}
}  // namespace

TEST(Broyden, HugeJointPositionsAreRejectedNotTurnedIntoNaN) {
  auto b = make_two_samples();
  ASSERT_EQ(b->set_jacobian(B2::Jacobian::Constant(0.1)), ilc::Status::kOk);
  ASSERT_EQ(b->begin_trial(), ilc::Status::kOk);
  B2::StepOutput o;
  // q = -1e308 then +1e308: q - q_prev overflowed and step(1) returned kOk with J = NaN
  EXPECT_EQ(b->step(0, Eigen::Vector3d::Zero(), Eigen::Vector2d::Constant(-1e308), o), ilc::Status::kOutOfRange);
  ASSERT_EQ(b->step(0, Eigen::Vector3d::Zero(), Eigen::Vector2d::Zero(), o), ilc::Status::kOk);
  const auto h = b->state_hash();
  EXPECT_EQ(b->step(1, Eigen::Vector3d::Zero(), Eigen::Vector2d::Constant(1e308), o), ilc::Status::kOutOfRange);
  EXPECT_EQ(b->step(1, Eigen::Vector3d::Constant(1e200), Eigen::Vector2d::Zero(), o), ilc::Status::kOutOfRange);
  EXPECT_EQ(b->state_hash(), h);
  EXPECT_TRUE(b->jacobian().allFinite());
}

TEST(Broyden, LastSampleDoesNotCommitANonFiniteEstimate) {
  auto b = make_two_samples();
  B2::Params p;
  p.s = 1e-300;  // accepted: finite and > 0
  ASSERT_EQ(b->configure(p), ilc::Status::kOk);
  ASSERT_EQ(b->set_jacobian(B2::Jacobian::Constant(0.1)), ilc::Status::kOk);
  ASSERT_EQ(b->begin_trial(), ilc::Status::kOk);
  B2::StepOutput o;
  ASSERT_EQ(b->step(0, Eigen::Vector3d::Zero(), Eigen::Vector2d::Zero(), o), ilc::Status::kOk);
  const auto h = b->state_hash();
  // dx / (dq^T dq + s) = 1e150 / 2e-300 overflows; sample 1 is the last, so no
  // solve rejected it and step(1) returned kOk with J = NaN
  EXPECT_EQ(b->step(1, Eigen::Vector3d(1e150, 0, 0), Eigen::Vector2d(1e-150, 0), o), ilc::Status::kOverflow);
  EXPECT_EQ(b->state_hash(), h);
  EXPECT_TRUE(b->jacobian().allFinite());
  ASSERT_EQ(b->step(1, Eigen::Vector3d(1e-3, 0, 0), Eigen::Vector2d(1e-2, 0), o), ilc::Status::kOk);
  EXPECT_TRUE(o.trial_finished);
  EXPECT_TRUE(b->jacobian().allFinite());
  B2::Summary s;
  ASSERT_EQ(b->end_trial(s), ilc::Status::kOk);
  ASSERT_EQ(b->begin_trial(), ilc::Status::kOk);  // the next trial's step(0) works
  EXPECT_EQ(b->step(0, Eigen::Vector3d::Zero(), Eigen::Vector2d::Zero(), o), ilc::Status::kOk);
}

TEST(Broyden, InfiniteBoundsOnTheWrongSideAreRejected) {
  auto b = make_two_samples();
  const auto h = b->state_hash();
  EXPECT_EQ(b->set_bounds(0, B2::Jacobian::Constant(-INFINITY), B2::Jacobian::Constant(-INFINITY)),
            ilc::Status::kBoundsInverted);
  EXPECT_EQ(b->set_bounds(0, B2::Jacobian::Constant(INFINITY), B2::Jacobian::Constant(INFINITY)),
            ilc::Status::kBoundsInverted);
  EXPECT_EQ(b->set_bounds(1, B2::Jacobian::Constant(0), B2::Jacobian::Constant(-INFINITY)), ilc::Status::kBoundsInverted);
  EXPECT_EQ(b->state_hash(), h);
  // sample 0 keeps its unbounded box: the estimate stays finite
  ASSERT_EQ(b->set_jacobian(B2::Jacobian::Constant(0.1)), ilc::Status::kOk);
  ASSERT_EQ(b->begin_trial(), ilc::Status::kOk);
  B2::StepOutput o;
  EXPECT_EQ(b->step(0, Eigen::Vector3d::Zero(), Eigen::Vector2d::Zero(), o), ilc::Status::kOk);
  EXPECT_TRUE(b->jacobian().allFinite());
  EXPECT_EQ(b->set_bounds(0, B2::Jacobian::Constant(-INFINITY), B2::Jacobian::Constant(INFINITY)),
            ilc::Status::kOutOfOrder);
}
