// The trial-boundary low-pass (IlcParams::trial_filter_hz): at end_trial()
// every row that learned in the trial keeps its xdot_d_hat from before the
// trial plus the zero-phase low-passed increments of the trial, projected on
// its bounds; each pass starts from the mean of half a cutoff period of
// increments. Hand values, rejection, the noise floor, and what it does to
// the W_f / W_l laws.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "test_support.hpp"

using namespace ilc_test;
using C = PlantController<>;

namespace {

constexpr double kFilterHz = 2.0;

// x_d = 0, G_hat = I, xdot_d_hat(k) = (0.01 k, -0.02 k), only the velocity
// law (F = 2), no feedback, the filter at `hz`.
std::unique_ptr<C> filter_controller(double hz, int lead) {
  C::Params p = hand_params<C>();
  p.sample_period = kTau;
  p.trial_filter_hz = hz;
  p.learning_lead = lead;
  p.gains.velocity.gain = 2.0;
  return identity_controller<C>(p, [](int k) { return Eigen::Vector2d(0.01 * k, -0.02 * k); });
}

// Errors in [-0.1, 0.1] from a fixed linear congruential sequence.
struct ErrorSequence {
  std::uint64_t s = 42;
  Eigen::Vector2d next() {
    auto u = [this] {
      s = s * 6364136223846793005ull + 1442695040888963407ull;
      return 0.2 * (static_cast<double>(s >> 11) * (1.0 / 9007199254740992.0)) - 0.1;
    };
    const double a = u();
    return Eigen::Vector2d(a, u());
  }
};

// What a trial does to the table, seen from outside: xdot_d_hat of every row
// before the trial, and the increment each row's own step learned (row k - d
// at sample k), recorded right after that step.
struct Recorded {
  std::vector<Eigen::Vector2d> before, increment;
  int first = -1, last = -1;  // the rows that learned
};

// One aborted trial of `samples` steps with errors from `errors`.
Recorded run_recorded(C& c, int samples, ErrorSequence& errors) {
  Recorded r;
  for (int k = 0; k < c.length(); ++k) r.before.push_back(c.row(k).xdot_d_hat);
  r.increment.assign(static_cast<std::size_t>(c.length()), Eigen::Vector2d::Zero());
  const int lead = c.params().learning_lead;
  EXPECT_EQ(c.begin_trial(), ilc::Status::kOk);
  C::StepOutput o;
  for (int k = 0; k < samples; ++k) {
    EXPECT_EQ(c.step(k, -errors.next(), o), ilc::Status::kOk);
    const int row = k - lead;
    if (row >= (lead > 0 ? 1 : 0)) {
      r.increment[static_cast<std::size_t>(row)] = c.row(row).xdot_d_hat - r.before[static_cast<std::size_t>(row)];
      if (r.first < 0) r.first = row;
      r.last = row;
    }
  }
  C::Summary s;
  EXPECT_EQ(c.end_trial(s), ilc::Status::kOk);
  return r;
}

// The documented result, computed here with zero_phase_lowpass itself on the
// recorded increments: the mean start over half a period of the cutoff in
// whole samples (0.5 / (f_c tau)), at most the rows there are.
std::vector<Eigen::Vector2d> filtered_expectation(const Recorded& r, double hz) {
  const int count = r.last - r.first + 1;
  const double half_period = 0.5 / (hz * kTau);
  const int edge = half_period < count ? static_cast<int>(half_period) : count;
  const auto f = ilc::ButterworthLowpass2<double>::design(hz, kTau);
  std::vector<double> channel(static_cast<std::size_t>(count));
  std::vector<Eigen::Vector2d> out = r.before;
  for (int j = 0; j < 2; ++j) {
    for (int i = 0; i < count; ++i) channel[static_cast<std::size_t>(i)] = r.increment[static_cast<std::size_t>(r.first + i)](j);
    ilc::zero_phase_lowpass(f, channel.data(), count, 1, edge);
    for (int i = 0; i < count; ++i) out[static_cast<std::size_t>(r.first + i)](j) += channel[static_cast<std::size_t>(i)];
  }
  return out;
}

// The code subtracts the increment from the learned value to get back the
// value before the trial (in place), which can differ from it in the last
// bit: a few ulps of the value.
void expect_rows(const C& c, const std::vector<Eigen::Vector2d>& expected, int from, int to) {
  for (int k = from; k <= to; ++k)
    for (int j = 0; j < 2; ++j) {
      const double e = expected[static_cast<std::size_t>(k)](j);
      EXPECT_NEAR(c.row(k).xdot_d_hat(j), e, 8 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(e)))
          << "row " << k << ", coordinate " << j;
    }
}

}  // namespace

// Lead 0: rows 0 .. 29 learned in a trial aborted after 30 samples; each ends
// at its value before the trial plus the low-passed increments; rows 30 ..
// K-1 did not learn and keep their bits.
TEST(TrialFilter, LearnedRowsGetTheZeroPhaseLowPassedIncrements) {
  auto c = filter_controller(kFilterHz, 0);
  ErrorSequence errors;
  const Recorded r = run_recorded(*c, 30, errors);
  ASSERT_EQ(r.first, 0);
  ASSERT_EQ(r.last, 29);
  const std::vector<Eigen::Vector2d> expected = filtered_expectation(r, kFilterHz);
  expect_rows(*c, expected, 0, 29);
  for (int k = 30; k < c->length(); ++k) EXPECT_EQ(c->row(k).xdot_d_hat, r.before[static_cast<std::size_t>(k)]) << k;
  // The filter changed something: the raw increments are not what was kept.
  double change = 0;
  for (int k = 0; k <= 29; ++k)
    change = std::max(change, (c->row(k).xdot_d_hat - r.before[static_cast<std::size_t>(k)] - r.increment[static_cast<std::size_t>(k)])
                                  .cwiseAbs()
                                  .maxCoeff());
  EXPECT_GT(change, 0.05);
  // Only xdot_d_hat: the other weights are as set (no law learns them here).
  EXPECT_EQ(c->row(5).W_l[0](0, 0), 1.0);
  EXPECT_EQ(c->row(5).W_f.norm(), 0.0);
}

// Under a lead of 2, rows 1 .. 27 learn (row 0 never does): the filter runs
// over exactly those, row 0 and rows 28 .. keep their bits. A second trial
// starts from the filtered values.
TEST(TrialFilter, UnderALeadOnlyTheRowsThatLearnedAreFiltered) {
  auto c = filter_controller(kFilterHz, 2);
  ErrorSequence errors;
  for (int trial = 0; trial < 2; ++trial) {
    const Recorded r = run_recorded(*c, 30, errors);
    ASSERT_EQ(r.first, 1);
    ASSERT_EQ(r.last, 27);
    expect_rows(*c, filtered_expectation(r, kFilterHz), 1, 27);
    EXPECT_EQ(c->row(0).xdot_d_hat, r.before[0]);
    for (int k = 28; k < c->length(); ++k) EXPECT_EQ(c->row(k).xdot_d_hat, r.before[static_cast<std::size_t>(k)]) << k;
  }
}

// The filtered value is projected on the row's bounds of xdot_d_hat: rows
// 10 .. 15 may move by at most 0.002, so the law already clipped their own
// increments, but the filter mixes in their neighbours' larger ones.
TEST(TrialFilter, FilteredValuesStayInsideTheBounds) {
  auto c = filter_controller(kFilterHz, 0);
  const double half_width = 0.002;
  for (int k = 10; k <= 15; ++k) {
    C::Row lo = C::Row::constant(-INFINITY), hi = C::Row::constant(INFINITY);
    lo.xdot_d_hat = c->row(k).xdot_d_hat - Eigen::Vector2d::Constant(half_width);
    hi.xdot_d_hat = c->row(k).xdot_d_hat + Eigen::Vector2d::Constant(half_width);
    ASSERT_EQ(c->set_row_bounds(k, lo, hi), ilc::Status::kOk);
  }
  ErrorSequence errors;
  const Recorded r = run_recorded(*c, 40, errors);
  std::vector<Eigen::Vector2d> expected = filtered_expectation(r, kFilterHz);
  int clipped = 0;
  for (int k = 10; k <= 15; ++k) {
    const Eigen::Vector2d& b = r.before[static_cast<std::size_t>(k)];
    Eigen::Vector2d& e = expected[static_cast<std::size_t>(k)];
    for (int j = 0; j < 2; ++j) {
      const double lo = b(j) - half_width, hi = b(j) + half_width;
      if (e(j) < lo || e(j) > hi) ++clipped;
      e(j) = std::clamp(e(j), lo, hi);
    }
  }
  EXPECT_GT(clipped, 0);  // the bounds mattered
  expect_rows(*c, expected, r.first, r.last);
}

// A cutoff whose half period is longer than the trial starts each pass from
// the mean of all the increments (0.5 / (f_c tau) is far beyond an int here:
// 2.5e13 samples).
TEST(TrialFilter, AVeryLowCutoffStartsFromTheMeanOfAllIncrements) {
  const double hz = 1e-12;
  auto c = filter_controller(hz, 0);
  ErrorSequence errors;
  const Recorded r = run_recorded(*c, 30, errors);
  const std::vector<Eigen::Vector2d> expected = filtered_expectation(r, hz);
  // Nearly nothing passes such a filter but the mean: every row gets it.
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (int k = 0; k <= 29; ++k) mean += r.increment[static_cast<std::size_t>(k)] / 30.0;
  for (int k = 0; k <= 29; ++k)
    EXPECT_NEAR((expected[static_cast<std::size_t>(k)] - r.before[static_cast<std::size_t>(k)] - mean).cwiseAbs().maxCoeff(),
                0.0, 1e-9);
  expect_rows(*c, expected, 0, 29);
}

// The filter's increments are part of the state while a trial runs:
// state_hash is the hash without them (a model beyond the paper's law but
// without the filter: gain_decay makes it one) continued over the K x n
// increments, of which only row 0's is not zero after the first step.
TEST(TrialFilter, StateHashCoversTheTrialsIncrements) {
  auto c = filter_controller(kFilterHz, 0);
  const Eigen::Vector2d before = c->row(0).xdot_d_hat;
  ASSERT_EQ(c->begin_trial(), ilc::Status::kOk);
  C::StepOutput o;
  ASSERT_EQ(c->step(0, Eigen::Vector2d(-0.1, 0.05), o), ilc::Status::kOk);
  std::array<double, 2 * kTestSamples> increments{};
  increments[0] = c->row(0).xdot_d_hat(0) - before(0);
  increments[1] = c->row(0).xdot_d_hat(1) - before(1);
  ASSERT_NE(increments[0], 0.0);
  C::Params unfiltered = c->params();
  unfiltered.trial_filter_hz = 0.0;
  unfiltered.gain_decay = 1.0;
  C other;
  ASSERT_EQ(other.configure(unfiltered), ilc::Status::kOk);
  ASSERT_TRUE(other.model().extended_state());
  const std::uint64_t without = c->data().state_hash(other.model());
  EXPECT_EQ(c->state_hash(), ilc::fnv1a64(increments.data(), sizeof(increments), without));
}

TEST(TrialFilterRejects, BadCutoffSamplePeriodOrKernel) {
  auto c = filter_controller(kFilterHz, 0);
  ErrorSequence errors;
  (void)run_recorded(*c, 10, errors);  // some learned state to keep
  const std::uint64_t state = c->state_hash(), model = c->model_hash();
  struct Case {
    double hz, tau;
  };
  // 0.25 / tau = 12.5 Hz at 20 ms is the first cutoff refused (half the Nyquist frequency).
  for (const Case bad : {Case{-1.0, kTau}, Case{NAN, kTau}, Case{INFINITY, kTau}, Case{12.5, kTau}, Case{13.0, kTau},
                         Case{1e300, kTau}, Case{2.0, 0.0}}) {
    C::Params p = c->params();
    p.trial_filter_hz = bad.hz;
    p.sample_period = bad.tau;
    EXPECT_EQ(c->configure(p), ilc::Status::kInvalidParameter) << bad.hz << " Hz, tau " << bad.tau;
    EXPECT_EQ(c->state_hash(), state);
    EXPECT_EQ(c->model_hash(), model);
  }
  C::Params p = c->params();
  p.trial_filter_hz = 12.4;  // just below the limit: accepted
  EXPECT_EQ(c->configure(p), ilc::Status::kOk);
  // A kernel with state would see values the filter changed afterwards.
  using FirstOrder = PlantController<ilc::FirstOrderKernel<double>>;
  FirstOrder f;
  const std::uint64_t before = f.state_hash();
  FirstOrder::Params fp = plant_params<FirstOrder>();
  fp.sample_period = kTau;
  fp.trial_filter_hz = kFilterHz;
  EXPECT_EQ(f.configure(fp), ilc::Status::kInvalidParameter);
  EXPECT_EQ(f.state_hash(), before);
  fp.trial_filter_hz = 0.0;
  EXPECT_EQ(f.configure(fp), ilc::Status::kOk);
}

namespace {

// The synthetic plant, only xdot_d_hat learning (F_f = F_J = 0 unless given),
// the filter at `hz` (0: off).
std::unique_ptr<C> plant_controller(const SyntheticPlant& plant, double hz, double f_l = 0.0) {
  auto c = std::make_unique<C>();
  C::Params p = plant_params<C>();
  p.eps_m = 10.0;
  p.sample_period = kTau;
  p.trial_filter_hz = hz;
  p.gains.f_weights.gain = 0.0;
  p.gains.g_weights.gain = f_l;
  setup_on_plant(*c, plant, p);
  return c;
}

// max |e_j| of one trial over the samples before `split` and from it on.
constexpr int kEndSplit = 85;  // the last 0.3 s of the 2 s trajectory
std::pair<double, double> split_error(const TrialRecord& r) {
  double inner = 0, end = 0;
  for (std::size_t k = 0; k < r.errors.size(); ++k) {
    const double m = r.errors[k].cwiseAbs().maxCoeff();
    if (static_cast<int>(k) < kEndSplit) {
      inner = std::max(inner, m);
    } else {
      end = std::max(end, m);
    }
  }
  return {inner, end};
}

struct Floor {
  double inner = 0, end = 0;
};
// The mean over trials 280 .. 299 of the trial's max |e_j|, away from the
// end and at it, with measurement noise of 1e-3.
Floor noisy_floor(double hz) {
  SyntheticPlant plant{2.0, true};
  auto c = plant_controller(plant, hz);
  const DelayedNoisyCell cell{0, 1e-3, 7};
  Floor f;
  for (int i = 0; i < 300; ++i) {
    const auto [inner, end] = split_error(run_trial(*c, plant, cell, i));
    if (i >= 280) {
      f.inner += inner / 20;
      f.end += end / 20;
    }
  }
  return f;
}

}  // namespace

// The noise floor with measurement noise of 1e-3 (plant at rest at both
// ends, no delay): the filter (2 Hz) keeps the learned noise out of the
// feed-forward and lowers the floor over the trajectory up to its last
// 0.3 s. Measured over trials 281-300, max |e_j| before sample 85: 6.99e-4
// with the filter, 1.25e-3 without.
// At the segment's end the filter is worse: the rows of the last ~0.3 s need
// increments that change fast along the rows (the last sample's command is
// zero, the rows before it carry the stop), and the backward pass starts
// from the mean of the last half cutoff period of increments, so what they
// need is averaged away trial after trial. Measured: 9.73e-3 at samples 85 ..
// 100 with the filter, 1.06e-3 without (starting the passes from the end
// value itself, edge = 1, was measured to give 2.2e-3). Asserted as measured,
// so that a change of the end handling shows here.
TEST(TrialFilter, LowersTheNoiseFloorAwayFromTheSegmentsEndButNotAtIt) {
  const Floor with = noisy_floor(kFilterHz), without = noisy_floor(0.0);
  std::printf("noise 1e-3, mean max|e_j| over trials 281-300: before sample %d: filter %.3e, none %.3e; from it: "
              "filter %.3e, none %.3e\n",
              kEndSplit, with.inner, without.inner, with.end, without.end);
  EXPECT_LT(with.inner, 0.7 * without.inner);
  EXPECT_GT(with.end, 4.0 * without.end);
}

namespace {

// 400 noise-free trials with the filter at 2 Hz; max |e_j| before sample 85
// per trial.
std::vector<double> inner_errors(double f_l) {
  SyntheticPlant plant{2.0};
  auto c = plant_controller(plant, kFilterHz, f_l);
  std::vector<double> e;
  std::vector<double> end;
  for (int i = 0; i < 400; ++i) {
    const auto [inner, at_end] = split_error(run_trial(*c, plant, DelayedNoisyCell{}, i));
    e.push_back(inner);
    end.push_back(at_end);
  }
  std::printf("filter 2 Hz, F_f = 0, F_J = %.0f, no noise: max|e_j| before sample %d at trials 20/100/200/300/400: "
              "%.2e %.2e %.2e %.2e %.2e; from it at trial 400: %.2e\n",
              f_l, kEndSplit, e[19], e[99], e[199], e[299], e[399], end[399]);
  return e;
}

}  // namespace

// The project found that with the filter the W_f and W_l laws integrate the
// filter's residual: the error converged, then drifted to 1e-2. It still
// holds for W_l (F_J = 2): noise-free, the error before sample 85 falls to
// 2.8e-4 (trial 300) and then drifts, to 6.0e-3 at trial 400 (with F_f = 2
// it diverges to 1e2 within 200 trials, not run here: its steps overflow).
// With F_J = F_f = 0 only xdot_d_hat learns, and nothing integrates the
// residual: the error keeps falling over 400 trials, 9.7e-4 (20), 3.7e-4
// (100), 2.4e-4 (200), 2.0e-4 (300), 1.7e-4 (400). (The last 0.3 s stay at
// about 1e-2 in both cases: the end rows, see the test above; that is not a
// drift, it falls slowly, 1.4e-2 at trial 20 to 1.0e-2 at 400.)
TEST(TrialFilter, WithoutWfAndWlLearningTheFiltersResidualDoesNotDrift) {
  const std::vector<double> only_velocity = inner_errors(0.0);
  const double worst_late = *std::max_element(only_velocity.begin() + 100, only_velocity.end());
  EXPECT_LE(worst_late, only_velocity[99]);      // never above its level at trial 100
  EXPECT_LT(only_velocity[399], 0.6 * only_velocity[99]);  // and still falling

  const std::vector<double> with_jacobian = inner_errors(2.0);
  const double best = *std::min_element(with_jacobian.begin(), with_jacobian.end());
  EXPECT_LT(best, 5e-4);                          // it converged
  EXPECT_GT(with_jacobian[399], 10.0 * best);     // then drifted
}
