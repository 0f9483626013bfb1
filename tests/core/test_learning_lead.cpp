// Delay-aware learning (IlcParams::learning_lead): with a loop delay of d
// samples, row k-d learns at sample k from e(k), with its own phi(k-d) and
// u(k-d-1). Hand values, rejection, and convergence on a delayed plant.
#include <cmath>

#include "test_support.hpp"

using namespace ilc_test;
using C = PlantController<>;

namespace {

// x_d = 0, G_hat = I, row k's xdot_d_hat = (0.1 k, -0.1 k), plain (not
// one-step-ahead) control, so u(k) = xdot_d_hat(k) exactly and the learning
// leaves clear traces.
std::unique_ptr<C> lead_controller(int lead, double velocity_gain, double jacobian_gain, bool singular_row_3 = false) {
  C::Params p = hand_params<C>();
  p.learning_lead = lead;
  p.one_step_ahead = false;
  p.gains.velocity.gain = velocity_gain;
  p.gains.g_weights.gain = jacobian_gain;
  return identity_controller<C>(
      p, [](int k) { return Eigen::Vector2d(0.1 * k, -0.1 * k); },
      singular_row_3 ? [](int k) { return k == 3; } : static_cast<bool (*)(int)>(nullptr));
}

const Eigen::Vector2d kErrors[] = {{0.5, 0.0}, {0.2, 0.1}, {0.4, -0.2}, {0.1, 0.3}, {-0.3, 0.2}};

}  // namespace

// Row k-2 learns at sample k from e_delta(k); rows learn nothing before their
// error has arrived, and row 0 never (e(2) comes before any command acts);
// the velocity law adds F e_delta(k).
TEST(LearningLead, RowKMinusDLearnsFromTheErrorAtK) {
  auto c = lead_controller(2, 2.0, 0.0);
  ASSERT_EQ(c->begin_trial(), ilc::Status::kOk);
  C::StepOutput o;
  for (int k = 0; k < 5; ++k) {
    ASSERT_EQ(c->step(k, -kErrors[k], o), ilc::Status::kOk);
    for (int r = 0; r < 5; ++r) {
      const double learned = c->row(r).xdot_d_hat(0) - 0.1 * r;
      const double expect = (r >= 1 && r <= k - 2) ? 2.0 * dz(kErrors[r + 2](0)) : 0.0;
      EXPECT_NEAR(learned, expect, 1e-12) << "after step " << k << ", row " << r;
    }
  }
}

// The Jacobian law (13) of row r uses phi(r) and u(r-1), the ones of the
// sample whose command the error shows, not those of sample k.
TEST(LearningLead, JacobianLawPairsTheRowsOwnBasisAndCommand) {
  const double g = 3.0;
  auto c = lead_controller(2, 0.0, g);
  const double w00 = c->row(2).W_l[0](0, 0), w10 = c->row(2).W_l[0](1, 0);
  ASSERT_EQ(c->begin_trial(), ilc::Status::kOk);
  C::StepOutput o;
  for (int k = 0; k < 5; ++k) ASSERT_EQ(c->step(k, -kErrors[k], o), ilc::Status::kOk);
  // Row 2 learned at sample 4: u(1) = xdot_d_hat(1) = (0.1, -0.1),
  // phi(2) = [1, x_d(2) - x(2)] = [1, e(2)].
  const double u1 = 0.1, ed4 = dz(kErrors[4](0));
  EXPECT_NEAR(c->row(2).W_l[0](0, 0) - w00, -g * ed4 * 1.0 * u1, 1e-12);
  EXPECT_NEAR(c->row(2).W_l[0](1, 0) - w10, -g * ed4 * kErrors[2](0) * u1, 1e-12);
}

// lead = 0 is the paper's pairing: row k learns at sample k.
TEST(LearningLead, ZeroLeadIsThePapersPairing) {
  auto c = lead_controller(0, 2.0, 0.0);
  ASSERT_EQ(c->begin_trial(), ilc::Status::kOk);
  C::StepOutput o;
  ASSERT_EQ(c->step(0, -kErrors[0], o), ilc::Status::kOk);
  EXPECT_NEAR(c->row(0).xdot_d_hat(0), 2.0 * dz(kErrors[0](0)), 1e-12);
}

TEST(LearningLeadRejects, LeadOutsideItsRange) {
  for (int lead : {-1, ilc::kMaxLearningLead + 1}) {
    auto c = std::make_unique<C>();
    const std::uint64_t before = c->state_hash();
    C::Params p = plant_params<C>();
    p.learning_lead = lead;
    EXPECT_EQ(c->configure(p), ilc::Status::kInvalidParameter) << lead;
    EXPECT_EQ(c->state_hash(), before);
  }
  auto c = std::make_unique<C>();
  C::Params p = plant_params<C>();
  p.length = 4;
  p.learning_lead = 3;  // no row could learn before the trajectory ends
  EXPECT_EQ(c->configure(p), ilc::Status::kInvalidParameter);
}

// A rejected step leaves the sample history as it was (it is part of
// state_hash): with row 3 singular and no damping, step(3) fails.
TEST(LearningLeadRejects, RankDeficientStepLeavesTheHistoryUnchanged) {
  auto c = lead_controller(2, 2.0, 1.0, true);
  ASSERT_EQ(c->begin_trial(), ilc::Status::kOk);
  C::StepOutput o;
  for (int k = 0; k < 3; ++k) ASSERT_EQ(c->step(k, -kErrors[k], o), ilc::Status::kOk);
  const std::uint64_t before = c->state_hash();
  const std::uint64_t table = c->table_hash();
  EXPECT_EQ(c->step(3, -kErrors[3], o), ilc::Status::kRankDeficient);
  EXPECT_EQ(c->state_hash(), before);
  EXPECT_EQ(c->table_hash(), table);
}

namespace {

// 300 trials without cuts (the single-segment Lemma) on the synthetic plant
// whose commands act `delay` samples late.
double last_trial_error(int delay, int lead) {
  SyntheticPlant plant{2.0};
  auto c = std::make_unique<C>();
  C::Params p = plant_params<C>();
  p.eps_m = 10.0;
  p.learning_lead = lead;
  // W_f(k) enters the command of sample k itself (the paper's pairing), so
  // under a lead it would learn from an error its term does not reach; the
  // velocity law absorbs f on its own (as in visual servoing, F_f = 0).
  p.gains.f_weights.gain = 0.0;
  setup_on_plant(*c, plant, p);
  return reachable_error_after(*c, plant, DelayedNoisyCell{delay, 0.0, 1}, 300);
}

}  // namespace

// With two samples of loop delay the paper's pairing learns each row from an
// error its command did not cause and diverges; with the lead every
// reachable sample converges into the deadzone (tolerance as in
// Convergence.EverySampleConvergesIntoTheDeadzone).
TEST(LearningLead, ConvergesOnADelayedPlantWhereThePapersPairingDiverges) {
  const double eps_f = plant_params<C>().eps_f(0);
  const double without = last_trial_error(2, 0);
  const double with = last_trial_error(2, 2);
  std::printf("delay 2: max|e_j| after 300 trials: lead 0 %.3e, lead 2 %.3e\n", without, with);
  EXPECT_GT(without, 100 * eps_f);
  EXPECT_LE(with, 1.2 * eps_f);
}
