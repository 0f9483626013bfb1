// The joint-space learning signal (LearningSignal::kJointSpace):
//   dq(k) = G_hat(k)^+ e_delta(k)            (row k as it stands before the step)
//   eps   = G_hat(c) (dq(k) - dq(k-1)) + tau w(k-1-d),   row r = k - d learns,
//   c = r - 1 under the one-step-ahead form (its command used xdot_d_hat(r)), r otherwise,
// dq(k-1) left out where the previous error does not count (lead > 0 and r < 2).
// Hand values, rejection, the state it adds, and the noise floor on a plant
// whose Jacobian turns along the trajectory.
#include <cmath>

#include <Eigen/LU>

#include "test_support.hpp"

using namespace ilc_test;
using C = PlantController<>;

namespace {

// Row k's G_hat: phi-independent (only W_l's constant term), different on
// every row, invertible.
Eigen::Matrix2d row_jacobian(int k) {
  Eigen::Matrix2d g;
  g << 1.0 + 0.1 * k, 0.2, -0.1, 0.5 + 0.05 * k;
  return g;
}

// Hand parameters with the joint-space signal, F = 2 and K2 = k2.
C::Params joint_params(double k2) {
  C::Params p = hand_params<C>();
  p.sample_period = kTau;
  p.learning_signal = ilc::LearningSignal::kJointSpace;
  p.gains.velocity.gain = 2.0;
  p.k2 = k2;
  return p;
}

// x_d = 0, G_hat(k) = row_jacobian(k), xdot_d_hat = 0, F = 2, K2 = 3, no damping.
std::unique_ptr<C> joint_controller(int lead, bool one_step_ahead) {
  C::Params p = joint_params(3.0);
  p.learning_lead = lead;
  p.one_step_ahead = one_step_ahead;
  auto c = std::make_unique<C>();
  EXPECT_EQ(c->configure(p), ilc::Status::kOk);
  for (int k = 0; k < c->length(); ++k) {
    EXPECT_EQ(c->set_desired(k, Eigen::Vector2d::Zero()), ilc::Status::kOk);
    C::Row w;
    const Eigen::Matrix2d g = row_jacobian(k);
    for (int l = 0; l < 2; ++l)
      for (int j = 0; j < 2; ++j) w.W_l[l](0, j) = g(l, j);
    EXPECT_EQ(c->set_row_weights(k, w), ilc::Status::kOk);
  }
  return c;
}

const Eigen::Vector2d kErrors[] = {{0.5, 0.0}, {0.2, 0.1}, {0.4, -0.2}, {0.1, 0.3}, {-0.3, 0.2}, {0.25, -0.15}};
constexpr int kSteps = 6;

// The correction part of sample j's command in the image: w(j) = G u_c =
// K2 e + F(0) e_delta under the one-step-ahead form, K2 e under plain (9)
// (G_hat invertible, no damping: G G^+ = I); zero before the trial.
Eigen::Vector2d correction_velocity(int j, bool one_step_ahead) {
  if (j < 0) return Eigen::Vector2d::Zero();
  const Eigen::Vector2d feedback = 3.0 * kErrors[j];
  return one_step_ahead ? Eigen::Vector2d(feedback + 2.0 * dz(kErrors[j])) : feedback;
}
Eigen::Vector2d joint_error(int k) { return k < 0 ? Eigen::Vector2d::Zero() : Eigen::Vector2d(row_jacobian(k).inverse() * dz(kErrors[k])); }

}  // namespace

// Every row that learned holds F eps with eps computed here from the formula;
// the lead-0 and lead-2 cases, with and without the one-step-ahead form.
TEST(JointSpaceSignal, HandValuesUnderBothFormsAndLeads) {
  for (const int lead : {0, 2}) {
    for (const bool osa : {true, false}) {
      auto c = joint_controller(lead, osa);
      ASSERT_EQ(c->begin_trial(), ilc::Status::kOk);
      C::StepOutput o;
      for (int k = 0; k < kSteps; ++k) ASSERT_EQ(c->step(k, -kErrors[k], o), ilc::Status::kOk);
      for (int k = 0; k < kSteps; ++k) {
        const int r = k - lead;
        if (r < (lead > 0 ? 1 : 0)) continue;
        const bool previous_counts = lead == 0 || r >= 2;
        const int row = osa && r >= 1 ? r - 1 : r;
        const Eigen::Vector2d change = joint_error(k) - (previous_counts ? joint_error(k - 1) : Eigen::Vector2d::Zero());
        const Eigen::Vector2d eps = row_jacobian(row) * change + kTau * correction_velocity(k - 1 - lead, osa);
        EXPECT_NEAR((c->row(r).xdot_d_hat - 2.0 * eps).cwiseAbs().maxCoeff(), 0.0, 1e-12)
            << "lead " << lead << (osa ? " one-step-ahead" : " plain") << ", row " << r;
      }
      // Rows that have not learned yet (and row 0 under a lead) are untouched.
      if (lead > 0) {
        EXPECT_EQ(c->row(0).xdot_d_hat, Eigen::Vector2d::Zero());
      }
      EXPECT_EQ(c->row(kSteps - lead).xdot_d_hat, Eigen::Vector2d::Zero());
    }
  }
}

// With one G_hat on every row the joint-space signal is the closed-loop
// signal: G (G^-1 e_delta(k) - G^-1 e_delta(k-1)) = e_delta(k) - e_delta(k-1).
TEST(JointSpaceSignal, WithAConstantJacobianItIsTheClosedLoopSignal) {
  C::Params p = joint_params(3.0);
  auto joint = identity_controller<C>(p, nullptr, nullptr, 0.5);
  p.learning_signal = ilc::LearningSignal::kClosedLoop;
  auto closed = identity_controller<C>(p, nullptr, nullptr, 0.5);
  ASSERT_EQ(joint->begin_trial(), ilc::Status::kOk);
  ASSERT_EQ(closed->begin_trial(), ilc::Status::kOk);
  C::StepOutput a, b;
  for (int k = 0; k < kSteps; ++k) {
    ASSERT_EQ(joint->step(k, -kErrors[k], a), ilc::Status::kOk);
    ASSERT_EQ(closed->step(k, -kErrors[k], b), ilc::Status::kOk);
    EXPECT_NEAR((a.command - b.command).cwiseAbs().maxCoeff(), 0.0, 1e-12) << k;
    EXPECT_NEAR((joint->row(k).xdot_d_hat - closed->row(k).xdot_d_hat).cwiseAbs().maxCoeff(), 0.0, 1e-12) << k;
  }
}

TEST(JointSpaceSignalRejects, NeedsTheSamplePeriod) {
  auto c = joint_controller(0, true);
  const std::uint64_t state = c->state_hash(), model = c->model_hash();
  C::Params p = c->params();
  for (double tau : {0.0, -0.02, static_cast<double>(NAN), static_cast<double>(INFINITY)}) {
    p.sample_period = tau;
    EXPECT_EQ(c->configure(p), ilc::Status::kInvalidParameter) << tau;
    EXPECT_EQ(c->state_hash(), state);
    EXPECT_EQ(c->model_hash(), model);
  }
}

// dq(k-1) is part of the state: state_hash is the hash of the same data
// without it (the closed-loop model: the same extended state otherwise)
// continued over dq(k-1) = G_hat(k-1)^+ e_delta(k-1). With G_hat = diag(1,
// 0.5) and no damping the solve is exact, so dq = (e_delta_1, 2 e_delta_2)
// to the bit.
TEST(JointSpaceSignal, StateHashCoversTheLastJointSpaceError) {
  C::Params p = joint_params(0.0);
  auto c = identity_controller<C>(p, nullptr, nullptr, 0.5);
  p.learning_signal = ilc::LearningSignal::kClosedLoop;
  C closed;
  ASSERT_EQ(closed.configure(p), ilc::Status::kOk);
  ASSERT_EQ(c->begin_trial(), ilc::Status::kOk);
  C::StepOutput o;
  for (int k = 0; k < 3; ++k) {
    ASSERT_EQ(c->step(k, -kErrors[k], o), ilc::Status::kOk);
    const Eigen::Vector2d ed = dz(kErrors[k]);
    const Eigen::Vector2d dq(ed(0), 2.0 * ed(1));
    const std::uint64_t without = c->data().state_hash(closed.model());
    EXPECT_EQ(c->state_hash(), ilc::fnv1a64(dq.data(), sizeof(double) * 2, without)) << k;
    EXPECT_NE(c->state_hash(), without);
  }
}

// A step rejected in the joint-space solve leaves everything unchanged, dq(k-1)
// included: row 3's G_hat = diag(1, 1 + e_2) is singular at e_2 = -1. After
// the rejected step, the same sample with a good measurement and the next one
// give exactly what they give without the rejected step before them.
TEST(JointSpaceSignalRejects, RankDeficientStepLeavesTheStateAndTheNextStepsUnchanged) {
  const C::Params p = joint_params(3.0);
  auto make = [&] {
    auto c = identity_controller<C>(p);
    C::Row w = c->row(3);
    w.W_l[1](2, 1) = 1.0;  // G_hat(3)_22 = 1 + (x_d - x)_2
    EXPECT_EQ(c->set_row_weights(3, w), ilc::Status::kOk);
    return c;
  };
  auto a = make(), b = make();
  ASSERT_EQ(a->begin_trial(), ilc::Status::kOk);
  ASSERT_EQ(b->begin_trial(), ilc::Status::kOk);
  C::StepOutput oa, ob;
  for (int k = 0; k < 3; ++k) {
    ASSERT_EQ(a->step(k, -kErrors[k], oa), ilc::Status::kOk);
    ASSERT_EQ(b->step(k, -kErrors[k], ob), ilc::Status::kOk);
  }
  const std::uint64_t before = a->state_hash(), table = a->table_hash();
  EXPECT_EQ(a->step(3, Eigen::Vector2d(0.1, 1.0), oa), ilc::Status::kRankDeficient);  // e = (-0.1, -1)
  EXPECT_EQ(a->state_hash(), before);
  EXPECT_EQ(a->table_hash(), table);
  for (int k = 3; k < 5; ++k) {
    ASSERT_EQ(a->step(k, -kErrors[k], oa), ilc::Status::kOk);
    ASSERT_EQ(b->step(k, -kErrors[k], ob), ilc::Status::kOk);
    EXPECT_EQ(oa.command, ob.command) << k;
    EXPECT_EQ(a->state_hash(), b->state_hash()) << k;
  }
}

namespace {

// A two-joint arm seen by a camera that barely sees one direction, and that
// direction turns along the trajectory (the depth of a visual-servoing cell):
//   x = h(q) = D exp(q1) (cos c q2, sin c q2),  D = diag(1, sigma),
//   J(q) = D exp(q1) R(c q2) diag(1, c):
// J is ill-conditioned (the camera sees the second image coordinate sigma
// times less) and its weak joint direction turns with the angle c q2; q2
// moves 2 rad, so that angle turns by 2c rad, up to 0.19 rad per sample at
// c = 6. The drives integrate the command exactly (q' = u), `delay` periods late.
struct TurningArm {
  double sigma = 0.02, c = 6.0;
  Eigen::Vector2d h(const Eigen::Vector2d& q) const {
    const double e = std::exp(q(0));
    return Eigen::Vector2d(e * std::cos(c * q(1)), sigma * e * std::sin(c * q(1)));
  }
  Eigen::Matrix2d jacobian(const Eigen::Vector2d& q) const {
    const double e = std::exp(q(0)), a = c * q(1);
    Eigen::Matrix2d j;
    j << e * std::cos(a), -c * e * std::sin(a), sigma * e * std::sin(a), sigma * c * e * std::cos(a);
    return j;
  }
  static Eigen::Vector2d desired_joints(double t) {
    const double pi = 3.14159265358979323846, period = 2.0;
    return Eigen::Vector2d(0.2 * std::sin(2 * pi * t / period), 1.0 - std::cos(pi * t / period));
  }
};

struct ArmFloor {
  double image = 0, joints = 0;  // mean over the last 20 trials of max |e| over the reachable samples
};

// 150 trials of `signal` on the arm behind `cell`; G_hat is the true J along
// the desired joints (as a probe would measure it), xdot_d_hat starts at the
// desired velocity, only xdot_d_hat learns (F_f = F_J = 0).
ArmFloor arm_floor(ilc::LearningSignal signal, const DelayedNoisyCell& cell) {
  const TurningArm arm;
  auto c = std::make_unique<C>();
  C::Params p = plant_params<C>();
  p.eps_m = 10.0;
  p.sample_period = kTau;
  p.learning_signal = signal;
  p.learning_lead = cell.delay;
  p.gains.f_weights.gain = 0.0;
  p.gains.g_weights.gain = 0.0;
  EXPECT_EQ(c->configure(p), ilc::Status::kOk);
  for (int k = 0; k < kTestSamples; ++k)
    EXPECT_EQ(c->set_desired(k, arm.h(TurningArm::desired_joints(k * kTau))), ilc::Status::kOk);
  for (int k = 0; k < kTestSamples; ++k) {
    const Eigen::Matrix2d g = arm.jacobian(TurningArm::desired_joints(k * kTau));
    C::Row w;
    w.xdot_d_hat = c->desired_velocity(k);
    for (int l = 0; l < 2; ++l)
      for (int j = 0; j < 2; ++j) w.W_l[l](0, j) = g(l, j);
    EXPECT_EQ(c->set_row_weights(k, w), ilc::Status::kOk);
  }
  ArmFloor floor;
  constexpr int kTrials = 150, kWindow = 20;
  for (int i = 0; i < kTrials; ++i) {
    EXPECT_EQ(c->begin_trial(), ilc::Status::kOk);
    Eigen::Vector2d q = TurningArm::desired_joints(0.0);
    std::vector<Eigen::Vector2d> pending(static_cast<std::size_t>(cell.delay) + 1, Eigen::Vector2d::Zero());
    std::uint64_t s = cell.seed * 1000003ull + static_cast<std::uint64_t>(i);
    double image = 0, joints = 0;
    for (int k = 0; k < c->length(); ++k) {
      const Eigen::Vector2d qd = TurningArm::desired_joints(k * kTau), x = arm.h(q);
      if (k > cell.delay) {
        image = std::max(image, (arm.h(qd) - x).cwiseAbs().maxCoeff());
        joints = std::max(joints, (qd - q).cwiseAbs().maxCoeff());
      }
      C::StepOutput o;
      const ilc::Status st = c->step(k, x + Eigen::Vector2d(cell.next_noise(s), cell.next_noise(s)), o);
      EXPECT_EQ(st, ilc::Status::kOk) << "trial " << i << ", k " << k;
      if (st != ilc::Status::kOk || o.trial_finished) break;
      for (int j = 0; j < cell.delay; ++j) pending[static_cast<std::size_t>(j)] = pending[static_cast<std::size_t>(j) + 1];
      pending[static_cast<std::size_t>(cell.delay)] = o.command;
      q += kTau * pending[0];
    }
    C::Summary sum;
    EXPECT_EQ(c->end_trial(sum), ilc::Status::kOk);
    if (i >= kTrials - kWindow) {
      floor.image += image / kWindow;
      floor.joints += joints / kWindow;
    }
  }
  return floor;
}

}  // namespace

// Image noise of 1e-3, one period of delay (lead 1). The closed-loop signal
// learns e_delta(k) - e_delta(k-1) in the image; mapped into the joints by a
// G_hat^+ that turns from row to row, the noise of every earlier sample is
// left in the joint motion (summation by parts: sum (G^+(j) - G^+(j-1)) n(j)),
// which the joint-space signal cancels row by row. Measured (mean max |e| of
// trials 131-150; seed 7, and seed 1 in brackets): image closed-loop 1.631e-2
// (1.753e-2), joint-space 1.325e-2 (1.488e-2): 0.81 (0.85); joints 3.595e-2
// / 3.491e-2: 0.97 (0.96). The joint floor is set mostly by the noise that
// each sample's own correction maps through G^+ (1e-3 / sigma), which both
// signals share; what the joint-space signal removes is the part integrated
// along the rows. Without delay the difference is smaller (image 0.90 -
// 0.91, joints 1.00), and with c = 1 (the weak direction turning 6 times
// slower) it is 0.93 - 1.00 in the image.
TEST(JointSpaceSignal, LowerNoiseFloorWhereTheJacobianTurnsAlongTheTrajectory) {
  const DelayedNoisyCell cell{1, 1e-3, 7};
  const ArmFloor closed = arm_floor(ilc::LearningSignal::kClosedLoop, cell);
  const ArmFloor joint = arm_floor(ilc::LearningSignal::kJointSpace, cell);
  std::printf("turning arm, noise 1e-3, delay 1: mean max|e| trials 131-150: image closed-loop %.3e joint-space %.3e; "
              "joints closed-loop %.3e joint-space %.3e\n",
              closed.image, joint.image, closed.joints, joint.joints);
  EXPECT_LT(joint.image, 0.9 * closed.image);
  EXPECT_LT(joint.joints, closed.joints);
  // Both converged, to a floor the noise sets (the deadzone is 1e-4; the
  // first trials start from the desired velocity).
  EXPECT_LT(closed.image, 3e-2);
  EXPECT_GT(joint.image, 1e-3);
}
