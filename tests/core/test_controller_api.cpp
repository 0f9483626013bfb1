// Bad input never corrupts state: every rejected call returns a Status and
// leaves the table, the model and the training state bit-for-bit unchanged.
#include <cmath>

#include "test_support.hpp"

using namespace ilc_test;
using C = PlantController<>;

namespace {

struct Fingerprint {
  std::uint64_t state, model;
  int segment_end, trials, next;
  bool operator==(const Fingerprint&) const = default;
};

Fingerprint fingerprint(const C& c) {
  return {c.state_hash(), c.model_hash(), c.segment_end(), c.training().trials(), c.training().next_sample()};
}

class ControllerRejects : public ::testing::Test {
 protected:
  void SetUp() override {
    c = std::make_unique<C>();
    setup_on_plant(*c, plant, plant_params<C>());
    run_trial(*c, plant);  // some learned state, so "unchanged" means something
    ASSERT_EQ(c->begin_trial(), ilc::Status::kOk);
    x = plant.desired(0.0);
    ASSERT_EQ(c->step(0, x, out), ilc::Status::kOk);  // mid-trial, next sample 1
    before = fingerprint(*c);
  }
  void expect_unchanged() { EXPECT_EQ(fingerprint(*c), before); }

  SyntheticPlant plant{2.0};
  std::unique_ptr<C> c;
  Eigen::Vector2d x;
  C::StepOutput out;
  Fingerprint before{};
};

}  // namespace

TEST_F(ControllerRejects, NaNMeasurement) {
  EXPECT_EQ(c->step(1, Eigen::Vector2d(NAN, 0.0), out), ilc::Status::kNonFiniteInput);
  expect_unchanged();
}

TEST_F(ControllerRejects, InfMeasurement) {
  EXPECT_EQ(c->step(1, Eigen::Vector2d(0.0, -INFINITY), out), ilc::Status::kNonFiniteInput);
  expect_unchanged();
}

TEST_F(ControllerRejects, SampleIndexOutOfRange) {
  EXPECT_EQ(c->step(-1, x, out), ilc::Status::kSampleOutOfRange);
  EXPECT_EQ(c->step(kTestSamples, x, out), ilc::Status::kSampleOutOfRange);
  expect_unchanged();
}

TEST_F(ControllerRejects, SkippedOrRepeatedSample) {
  EXPECT_EQ(c->step(0, x, out), ilc::Status::kOutOfOrder);  // repeated
  EXPECT_EQ(c->step(2, x, out), ilc::Status::kOutOfOrder);  // skipped
  expect_unchanged();
}

TEST_F(ControllerRejects, CallsOutOfOrderBetweenTrials) {
  EXPECT_EQ(c->begin_trial(), ilc::Status::kOutOfOrder);  // already in a trial
  C::Params p = plant_params<C>();
  EXPECT_EQ(c->configure(p), ilc::Status::kOutOfOrder);  // configuration only between trials
  EXPECT_EQ(c->set_desired(3, x), ilc::Status::kOutOfOrder);
  EXPECT_EQ(c->set_row_weights(3, C::Row{}), ilc::Status::kOutOfOrder);
  expect_unchanged();
  C::Summary s;
  ASSERT_EQ(c->end_trial(s), ilc::Status::kOk);  // aborted trial
  EXPECT_TRUE(s.events & ilc::kEventTrialAborted);
  const Fingerprint idle = fingerprint(*c);
  EXPECT_EQ(c->step(0, x, out), ilc::Status::kOutOfOrder);  // no trial
  EXPECT_EQ(c->end_trial(s), ilc::Status::kOutOfOrder);
  EXPECT_EQ(fingerprint(*c), idle);
}

TEST_F(ControllerRejects, StepAfterTheTrialFinished) {
  C::Summary s;
  ASSERT_EQ(c->end_trial(s), ilc::Status::kOk);
  // a fresh trial, run to its end
  ASSERT_EQ(c->begin_trial(), ilc::Status::kOk);
  Eigen::Vector2d xs = plant.desired(0.0);
  int k = 0;
  for (;; ++k) {
    ASSERT_EQ(c->step(k, xs, out), ilc::Status::kOk);
    if (out.trial_finished) break;
    xs = plant.advance(k * kTau, xs, out.command, kTau);
  }
  const Fingerprint done = fingerprint(*c);
  EXPECT_NE(c->step(k + 1, xs, out), ilc::Status::kOk);
  EXPECT_EQ(fingerprint(*c), done);
}

TEST_F(ControllerRejects, SampleOutsideTheSegment) {
  C::Summary s;
  ASSERT_EQ(c->end_trial(s), ilc::Status::kOk);
  C::Params p = plant_params<C>();
  p.initial_segment_end = 10;
  ASSERT_EQ(c->configure(p), ilc::Status::kOk);
  ASSERT_EQ(c->begin_trial(), ilc::Status::kOk);
  Eigen::Vector2d xs = plant.desired(0.0);
  for (int k = 0; k <= 10; ++k) {
    ASSERT_EQ(c->step(k, xs, out), ilc::Status::kOk);
    xs = plant.advance(k * kTau, xs, out.command, kTau);
  }
  EXPECT_TRUE(out.trial_finished);
  const Fingerprint f = fingerprint(*c);
  EXPECT_EQ(c->step(11, xs, out), ilc::Status::kSampleOutsideSegment);
  EXPECT_EQ(fingerprint(*c), f);
}

class ControllerRejectsConfig : public ::testing::Test {
 protected:
  void SetUp() override {
    c = std::make_unique<C>();
    setup_on_plant(*c, plant, plant_params<C>());
    run_trial(*c, plant);
    before = fingerprint(*c);
    params_before = c->params();
  }
  void expect_unchanged() {
    EXPECT_EQ(fingerprint(*c), before);
    EXPECT_EQ(c->params().eps_m, params_before.eps_m);
    EXPECT_EQ(c->params().eps_f, params_before.eps_f);
    EXPECT_EQ(c->params().gains.velocity.gain, params_before.gains.velocity.gain);
  }
  SyntheticPlant plant{2.0};
  std::unique_ptr<C> c;
  Fingerprint before{};
  C::Params params_before;
};

TEST_F(ControllerRejectsConfig, NonFiniteOrOutOfRangeParameters) {
  auto expect_rejected = [&](auto mutate) {
    C::Params p = plant_params<C>();
    mutate(p);
    EXPECT_EQ(c->configure(p), ilc::Status::kInvalidParameter);
    expect_unchanged();
  };
  expect_rejected([](C::Params& p) { p.eps_m = NAN; });
  expect_rejected([](C::Params& p) { p.eps_d = INFINITY; });
  expect_rejected([](C::Params& p) { p.eps_f(1) = 0.0; });
  expect_rejected([](C::Params& p) { p.eps_f(0) = NAN; });
  expect_rejected([](C::Params& p) { p.eps_d = 2 * p.eps_m; });             // Omega_D must lie inside Omega_M
  expect_rejected([](C::Params& p) { p.eps_d = 0.5 * p.eps_f.norm(); });    // and be larger than the deadzone
  expect_rejected([](C::Params& p) { p.k2 = -1.0; });
  expect_rejected([](C::Params& p) { p.k1(0) = NAN; });
  expect_rejected([](C::Params& p) { p.gains.velocity.gain = NAN; });
  expect_rejected([](C::Params& p) { p.gains.g_weights.gain = -2.0; });
  expect_rejected([](C::Params& p) { p.generalisation_window = 0; });
  expect_rejected([](C::Params& p) { p.length = kTestSamples + 1; });
  expect_rejected([](C::Params& p) { p.length = 1; });
  expect_rejected([](C::Params& p) { p.initial_segment_end = kTestSamples; });
  expect_rejected([](C::Params& p) { p.solver_damping = -1.0; });
  expect_rejected([](C::Params& p) { p.innovation_pole = -0.1; });
  expect_rejected([](C::Params& p) { p.innovation_pole = 1.0; });  // b = 1 would learn only differences
  expect_rejected([](C::Params& p) { p.innovation_pole = NAN; });
}

TEST_F(ControllerRejectsConfig, InvertedOrNaNBounds) {
  C::Row lo = C::Row::constant(-1.0), hi = C::Row::constant(1.0);
  lo.W_l[1](2, 1) = 2.0;  // min > max in one element
  EXPECT_EQ(c->set_row_bounds(5, lo, hi), ilc::Status::kBoundsInverted);
  lo = C::Row::constant(-1.0);
  hi.W_f(0, 0) = NAN;
  EXPECT_EQ(c->set_row_bounds(5, lo, hi), ilc::Status::kBoundsInverted);
  EXPECT_EQ(c->set_row_bounds(kTestSamples, lo, C::Row::constant(1.0)), ilc::Status::kSampleOutOfRange);
  expect_unchanged();
}

TEST_F(ControllerRejectsConfig, WeightsOutsideBoundsOrNonFinite) {
  C::Row w = c->row(7);
  w.W_l[0](0, 0) = 1e9;  // far outside the +-50 % bound
  EXPECT_EQ(c->set_row_weights(7, w), ilc::Status::kOutsideBounds);
  w = c->row(7);
  w.xdot_d_hat(0) = NAN;
  EXPECT_EQ(c->set_row_weights(7, w), ilc::Status::kNonFiniteInput);
  EXPECT_EQ(c->set_row_weights(-1, c->row(0)), ilc::Status::kSampleOutOfRange);
  expect_unchanged();
}

TEST_F(ControllerRejectsConfig, NonFiniteDesiredTrajectory) {
  EXPECT_EQ(c->set_desired(3, Eigen::Vector2d(NAN, 1.0)), ilc::Status::kNonFiniteInput);
  EXPECT_EQ(c->set_desired(kTestSamples, Eigen::Vector2d(0.0, 1.0)), ilc::Status::kSampleOutOfRange);
  expect_unchanged();
}

TEST(ControllerModel, BeginTrialNeedsTheWholeDesiredTrajectory) {
  auto c = std::make_unique<C>();
  ASSERT_EQ(c->configure(plant_params<C>()), ilc::Status::kOk);
  for (int k = 0; k < kTestSamples - 1; ++k) ASSERT_EQ(c->set_desired(k, Eigen::Vector2d(0, 0)), ilc::Status::kOk);
  EXPECT_EQ(c->begin_trial(), ilc::Status::kNotReady);
  ASSERT_EQ(c->set_desired(kTestSamples - 1, Eigen::Vector2d(0, 0)), ilc::Status::kOk);
  EXPECT_EQ(c->begin_trial(), ilc::Status::kOk);
}

TEST(ControllerModel, SettingBoundsProjectsTheCurrentWeights) {
  auto c = std::make_unique<C>();
  C::Row w = C::Row::constant(5.0);
  ASSERT_EQ(c->set_row_weights(2, w), ilc::Status::kOk);
  ASSERT_EQ(c->set_row_bounds(2, C::Row::constant(-1.0), C::Row::constant(1.0)), ilc::Status::kOk);
  EXPECT_EQ(c->row(2).W_l[1](3 - 1, 1), 1.0);
  EXPECT_EQ(c->row(2).xdot_d_hat(0), 1.0);
}

// The one-step-ahead control at sample k uses row k+1 from the previous trial
// (section 5); the plain form uses row k of this trial.
TEST(ControllerLaw, OneStepAheadUsesTheNextRowOfThePreviousTrial) {
  for (bool ahead : {true, false}) {
    auto c = std::make_unique<C>();
    C::Params p = plant_params<C>();
    p.one_step_ahead = ahead;
    p.k2 = 0.0;
    p.gains.f_weights.gain = 0.0;
    p.gains.g_weights.gain = 0.0;
    ASSERT_EQ(c->configure(p), ilc::Status::kOk);
    for (int k = 0; k < kTestSamples; ++k) {
      ASSERT_EQ(c->set_desired(k, Eigen::Vector2d(0, 0)), ilc::Status::kOk);
      C::Row w;
      w.xdot_d_hat << k, -k;  // row k's velocity estimate is (k, -k)
      w.W_l[0](0, 0) = 1.0;   // G_hat = I
      w.W_l[1](0, 1) = 1.0;
      ASSERT_EQ(c->set_row_weights(k, w), ilc::Status::kOk);
    }
    ASSERT_EQ(c->begin_trial(), ilc::Status::kOk);
    C::StepOutput o;
    ASSERT_EQ(c->step(0, Eigen::Vector2d(0, 0), o), ilc::Status::kOk);
    ASSERT_EQ(c->step(1, Eigen::Vector2d(0, 0), o), ilc::Status::kOk);  // e = 0
    const double expect = ahead ? 2.0 : 1.0;
    EXPECT_NEAR(o.command(0), expect, 1e-12);
    EXPECT_NEAR(o.command(1), -expect, 1e-12);
  }
}

namespace {

// A controller with x_d = 0 and G_hat = I on every row (on row 1, with
// singular_row_1, G_hat = 0: with no damping step(1) fails with
// kRankDeficient). k2 = 0 and only the velocity law may learn (gain
// velocity_gain), so with velocity_gain = 0 an error leaves a trace only in
// e_delta(k-1).
std::unique_ptr<C> innovation_controller(double pole, bool singular_row_1, double velocity_gain = 0.0) {
  C::Params p = hand_params<C>();
  p.innovation_pole = pole;
  p.gains.velocity.gain = velocity_gain;
  return identity_controller<C>(p, nullptr,
                                singular_row_1 ? [](int k) { return k == 1; } : static_cast<bool (*)(int)>(nullptr));
}

}  // namespace

// Innovation learning: row k learns from e_delta(k) - b e_delta(k-1), with
// e_delta(-1) = 0 at the start of every trial; b = 0 is the paper's law.
TEST(ControllerLaw, InnovationPoleSubtractsThePreviousSamplesError) {
  for (double b : {0.0, 0.6}) {
    auto c = innovation_controller(b, false, 2.0);
    for (int trial = 0; trial < 2; ++trial) {  // e_delta(k-1) is forgotten between trials
      const double before0 = c->row(0).xdot_d_hat(0), before1 = c->row(1).xdot_d_hat(0);
      ASSERT_EQ(c->begin_trial(), ilc::Status::kOk);
      C::StepOutput o;
      // x = x_d - e: e(0) = (0.5, 0), e(1) = (0.2, 0)
      ASSERT_EQ(c->step(0, Eigen::Vector2d(-0.5, 0), o), ilc::Status::kOk);
      ASSERT_EQ(c->step(1, Eigen::Vector2d(-0.2, 0), o), ilc::Status::kOk);
      const double ed0 = 0.5 - 1e-9, ed1 = 0.2 - 1e-9;
      EXPECT_NEAR(c->row(0).xdot_d_hat(0) - before0, 2.0 * ed0, 1e-12) << "b=" << b;
      EXPECT_NEAR(c->row(1).xdot_d_hat(0) - before1, 2.0 * (ed1 - b * ed0), 1e-12) << "b=" << b;
      C::Summary s;
      ASSERT_EQ(c->end_trial(s), ilc::Status::kOk);  // aborted mid-trial on purpose
    }
  }
}

// A rejected step() leaves e_delta(k-1) as it was: it is committed with the row,
// after the least-norm solve has succeeded.
TEST(ControllerRejectsInnovation, RankDeficientStepLeavesThePreviousErrorUnchanged) {
  auto c = innovation_controller(0.6, true);
  ASSERT_EQ(c->begin_trial(), ilc::Status::kOk);
  C::StepOutput o;
  ASSERT_EQ(c->step(0, Eigen::Vector2d(-0.5, 0.25), o), ilc::Status::kOk);  // e_delta(0) != 0
  const Fingerprint before = fingerprint(*c);
  EXPECT_EQ(c->step(1, Eigen::Vector2d(-0.1, 0.3), o), ilc::Status::kRankDeficient);
  EXPECT_EQ(fingerprint(*c), before);
}

// state_hash covers e_delta(k-1): two controllers that differ only there hash
// differently (with zero gains and k2 = 0 the table and the command do not
// depend on the error).
TEST(ControllerModel, StateHashCoversThePreviousError) {
  auto a = innovation_controller(0.6, false), b = innovation_controller(0.6, false);
  ASSERT_EQ(a->begin_trial(), ilc::Status::kOk);
  ASSERT_EQ(b->begin_trial(), ilc::Status::kOk);
  C::StepOutput oa, ob;
  ASSERT_EQ(a->step(0, Eigen::Vector2d(-0.5, 0.0), oa), ilc::Status::kOk);
  ASSERT_EQ(b->step(0, Eigen::Vector2d(-0.2, 0.0), ob), ilc::Status::kOk);
  EXPECT_EQ(oa.command, ob.command);
  EXPECT_EQ(a->table_hash(), b->table_hash());
  EXPECT_NE(a->state_hash(), b->state_hash());
}

// --- A call that returns kOk leaves finite state -------------------------------
// (regressions of an outside bad-input run: these calls returned kOk and left
// non-finite weights before the bounds rule, the magnitude limit and the
// commit check of the last sample existed)

namespace {

bool table_finite(const C& c) {
  for (int k = 0; k < C::kK; ++k) {
    const double* p = c.table().row(k);
    for (int i = 0; i < C::Table::kRowScalars; ++i)
      if (!std::isfinite(p[i])) return false;
  }
  return true;
}

// x_d = 0, G_hat = I on every row, two samples (so sample 1 is the segment's last).
std::unique_ptr<C> two_sample_controller(double eps_m, double velocity_gain) {
  C::Params p = plant_params<C>();
  p.length = 2;
  p.eps_m = eps_m;
  p.gains.velocity.gain = velocity_gain;
  return identity_controller<C>(p);
}

}  // namespace

TEST_F(ControllerRejectsConfig, InfiniteBoundsOnTheWrongSideAreRejected) {
  const double inf = INFINITY;
  // lower = upper = -Inf used to return kOk and project row 7 to -Inf.
  EXPECT_EQ(c->set_row_bounds(7, C::Row::constant(-inf), C::Row::constant(-inf)), ilc::Status::kBoundsInverted);
  EXPECT_EQ(c->set_row_bounds(7, C::Row::constant(inf), C::Row::constant(inf)), ilc::Status::kBoundsInverted);
  EXPECT_EQ(c->set_row_bounds(7, C::Row::constant(inf), C::Row::constant(-inf)), ilc::Status::kBoundsInverted);
  C::Row lo = C::Row::constant(-1.0), hi = C::Row::constant(1.0);
  lo.W_f(1, 0) = inf;  // one element's lower bound +Inf
  EXPECT_EQ(c->set_row_bounds(7, lo, hi), ilc::Status::kBoundsInverted);
  lo = C::Row::constant(-1.0);
  hi.xdot_d_hat(1) = -inf;  // one element's upper bound -Inf
  EXPECT_EQ(c->set_row_bounds(7, lo, hi), ilc::Status::kBoundsInverted);
  expect_unchanged();
  EXPECT_TRUE(table_finite(*c));
}

TEST(ControllerBounds, UnboundedAndHalfBoundedRowsAreAcceptedAndProjectFinite) {
  auto c = std::make_unique<C>();
  ASSERT_EQ(c->set_row_weights(2, C::Row::constant(5.0)), ilc::Status::kOk);
  // (-Inf, +Inf): unbounded, the weights stay as they are
  ASSERT_EQ(c->set_row_bounds(2, C::Row::constant(-INFINITY), C::Row::constant(INFINITY)), ilc::Status::kOk);
  EXPECT_EQ(c->row(2).xdot_d_hat(0), 5.0);
  // (-Inf, 1]: projected onto the finite side
  ASSERT_EQ(c->set_row_bounds(2, C::Row::constant(-INFINITY), C::Row::constant(1.0)), ilc::Status::kOk);
  EXPECT_EQ(c->row(2).W_l[0](0, 0), 1.0);
  // [3, +Inf)
  ASSERT_EQ(c->set_row_bounds(2, C::Row::constant(3.0), C::Row::constant(INFINITY)), ilc::Status::kOk);
  EXPECT_EQ(c->row(2).W_f(0, 0), 3.0);
  // a point box
  ASSERT_EQ(c->set_row_bounds(2, C::Row::constant(-2.0), C::Row::constant(-2.0)), ilc::Status::kOk);
  EXPECT_EQ(c->row(2).xdot_d_hat(1), -2.0);
  EXPECT_TRUE(table_finite(*c));
}

// The last sample of a segment learns its row without a solve after it; the
// row must still be checked before it is committed.
TEST(ControllerOverflow, LastSampleOfTheSegmentDoesNotCommitANonFiniteRow) {
  auto c = two_sample_controller(1e300, 1e300);  // F = 1e300: F e overflows for |e| > ~1.8e8
  ASSERT_EQ(c->begin_trial(), ilc::Status::kOk);
  C::StepOutput out;
  ASSERT_EQ(c->step(0, Eigen::Vector2d(0, 0), out), ilc::Status::kOk);  // e = 0: nothing learned
  const std::uint64_t state = c->state_hash();
  EXPECT_EQ(c->step(1, Eigen::Vector2d(-1e10, 0), out), ilc::Status::kOverflow);
  EXPECT_EQ(c->state_hash(), state);
  EXPECT_TRUE(table_finite(*c));
  // the same sample with a sane measurement goes through
  ASSERT_EQ(c->step(1, Eigen::Vector2d(-1e-3, 0), out), ilc::Status::kOk);
  EXPECT_TRUE(out.trial_finished);
  EXPECT_TRUE(table_finite(*c));
}

TEST(ControllerOverflow, MeasurementsBeyondTheMagnitudeLimitAreRejected) {
  auto c = two_sample_controller(1e300, 10.0);
  ASSERT_EQ(c->begin_trial(), ilc::Status::kOk);
  C::StepOutput out;
  ASSERT_EQ(c->step(0, Eigen::Vector2d(0, 0), out), ilc::Status::kOk);
  const std::uint64_t state = c->state_hash();
  // the outside run's example (eps_M = 1e300 accepted, x = (-1.3e154, 0) at the last sample)
  EXPECT_EQ(c->step(1, Eigen::Vector2d(-1.3e154, 0), out), ilc::Status::kOutOfRange);
  // ||e|| of a finite measurement around 1e200 used to overflow to +Inf and stop the trial with kOk
  EXPECT_EQ(c->step(1, Eigen::Vector2d(1e200, 1e200), out), ilc::Status::kOutOfRange);
  EXPECT_EQ(c->step(1, Eigen::Vector2d(0, -std::numeric_limits<double>::max()), out), ilc::Status::kOutOfRange);
  EXPECT_EQ(c->state_hash(), state);
  // at the limit the norm is finite and exact
  ASSERT_EQ(c->step(1, Eigen::Vector2d(ilc::magnitude_limit<double>(), 0), out), ilc::Status::kOk);
  EXPECT_EQ(out.error_norm, ilc::magnitude_limit<double>());
  EXPECT_TRUE(table_finite(*c));
}

TEST_F(ControllerRejectsConfig, DesiredValuesBeyondTheMagnitudeLimitAreRejected) {
  EXPECT_EQ(c->set_desired(3, Eigen::Vector2d(2e150, 0.0)), ilc::Status::kOutOfRange);
  EXPECT_EQ(c->set_desired(3, Eigen::Vector2d(0.0, -1e300)), ilc::Status::kOutOfRange);
  expect_unchanged();
}

// end_trial's generalisation averages xdot_d_hat over the last trained rows:
// rows near the largest double used to sum to +Inf.
TEST(ControllerGeneralisation, MeanOfHugeVelocityEstimatesStaysFinite) {
  auto c = std::make_unique<C>();
  C::Params p = plant_params<C>();
  p.length = 6;
  p.initial_segment_end = 3;
  p.generalisation_window = 3;
  p.k2 = 0.0;
  p.solver_damping = 0.0;
  ASSERT_EQ(c->configure(p), ilc::Status::kOk);
  const double big = 0.9 * std::numeric_limits<double>::max();
  for (int k = 0; k < 6; ++k) {
    ASSERT_EQ(c->set_desired(k, Eigen::Vector2d(0, 0)), ilc::Status::kOk);
    C::Row w;
    w.xdot_d_hat << big, -big;
    w.W_l[0](0, 0) = 1.0;
    w.W_l[1](0, 1) = 1.0;
    ASSERT_EQ(c->set_row_weights(k, w), ilc::Status::kOk);
  }
  ASSERT_EQ(c->begin_trial(), ilc::Status::kOk);
  C::StepOutput out;
  for (int k = 0; k <= 3; ++k) ASSERT_EQ(c->step(k, Eigen::Vector2d(0, 0), out), ilc::Status::kOk) << k;  // e = 0
  ASSERT_TRUE(out.trial_finished);
  C::Summary s;
  ASSERT_EQ(c->end_trial(s), ilc::Status::kOk);
  ASSERT_TRUE(s.events & ilc::kEventSegmentExtended);
  EXPECT_TRUE(table_finite(*c));
  EXPECT_DOUBLE_EQ(c->row(5).xdot_d_hat(0), big);  // the mean of three equal rows
  EXPECT_DOUBLE_EQ(c->row(5).xdot_d_hat(1), -big);
}
