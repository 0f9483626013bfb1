// Convergence (paper Lemma 1) and segmented training (section 4) on the
// synthetic repetitive plant (n = 2, m = 2, f != 0, time-varying f and G).
#include <algorithm>
#include <cstdio>
#include <utility>

#include "test_support.hpp"

using namespace ilc_test;

namespace {

// Runs 150 trials of controller C with no cuts (eps_m = 10: the
// single-segment Lemma) and returns max |e_j| of the first and the last trial.
template <typename C = PlantController<>>
std::pair<double, double> run_without_cuts(typename C::Params p) {
  SyntheticPlant plant{2.0};
  auto c = std::make_unique<C>();
  p.eps_m = 10.0;
  setup_on_plant(*c, plant, p);
  double first = 0, last = 0;
  for (int i = 0; i < 150; ++i) {
    const TrialRecord r = run_trial(*c, plant);
    EXPECT_EQ(r.summary.cut_at, -1);
    if (i == 0) first = max_component(r);
    last = max_component(r);
    if (i % 25 == 0 || i == 149) std::printf("trial %3d max|e_j| = %.3e\n", i, last);
  }
  return {first, last};
}

}  // namespace

// Lemma 1: with a permitted region wide enough that no cut happens, every
// sample's error converges into the deadzone |e_j| <= eps_fj. Tolerance: the
// sampled loop settles at the band's edge, not strictly inside it, so we
// accept |e_j| <= 1.2 eps_fj after 150 trials (measured: printed below).
TEST(Convergence, EverySampleConvergesIntoTheDeadzone) {
  const auto p = plant_params<PlantController<>>();
  const auto [first, last] = run_without_cuts(p);
  EXPECT_GT(first, 1e-2);             // the initial weights are poor
  EXPECT_LE(last, 1.2 * p.eps_f(0));  // and the error ends inside the deadzone
}

// With innovation learning (b = 0.5) every sample still converges into the
// deadzone: the learning input is a different signal, and Lemma 1's end point
// is kept. (A "still converges" check: it passes with b = 0 too; the tests in
// test_controller_api.cpp and tests/experiment show that b changes the law.)
TEST(Convergence, InnovationLearningConvergesIntoTheDeadzone) {
  auto p = plant_params<PlantController<>>();
  p.innovation_pole = 0.5;
  const auto [first, last] = run_without_cuts(p);
  EXPECT_GT(first, 1e-2);
  EXPECT_LE(last, 1.2 * p.eps_f(0));
}

// The W_f path is exercised: f != 0 and F_f > 0 make W_f move away from zero.
TEST(Convergence, FWeightsAreLearnedWhenFIsNonZero) {
  SyntheticPlant plant{2.0};
  using C = PlantController<>;
  auto c = std::make_unique<C>();
  auto p = plant_params<C>();
  p.eps_m = 10.0;
  setup_on_plant(*c, plant, p);
  for (int i = 0; i < 5; ++i) run_trial(*c, plant);
  double wf = 0;
  for (int k = 0; k < kTestSamples; ++k) wf = std::max(wf, c->table().W_f(k).cwiseAbs().maxCoeff());
  EXPECT_GT(wf, 0.0);
}

// The first-order kernel converges as well.
TEST(Convergence, FirstOrderKernelConverges) {
  using C = PlantController<ilc::FirstOrderKernel<double>>;
  auto p = plant_params<C>();
  p.gains.velocity.zero = 0.3;
  p.gains.f_weights.zero = 0.3;
  p.gains.g_weights.zero = 0.3;
  const double last = run_without_cuts<C>(p).second;
  std::printf("first-order kernel: max|e_j| after 150 trials = %.3e\n", last);
  EXPECT_LE(last, 1.2 * p.eps_f(0));
}

// Section 4: started with poor weights and a tight permitted region, no
// tracked sample is outside Omega_M except the one that triggers the cut, and
// the segments extend until the whole trajectory is inside Omega_D.
TEST(SegmentedTraining, BoundedTrainingUntilTheWholeTrajectoryIsInOmegaD) {
  SyntheticPlant plant{2.0};
  using C = PlantController<>;
  auto c = std::make_unique<C>();
  auto p = plant_params<C>();
  p.eps_m = 0.01;
  p.eps_d = 1e-3;
  setup_on_plant(*c, plant, p);
  int cuts = 0, extensions = 0, complete_at = -1;
  std::vector<int> ends;
  for (int i = 0; i < 200 && complete_at < 0; ++i) {
    const TrialRecord r = run_trial(*c, plant);
    const auto& s = r.summary;
    // independent check on the harness's own error measurements
    for (std::size_t k = 0; k < r.error_norms.size(); ++k) {
      const bool is_cut_sample = s.cut_at >= 0 && static_cast<int>(k) == s.cut_at;
      if (!is_cut_sample) {
        EXPECT_LE(r.error_norms[k], p.eps_m) << "trial " << i << " k " << k;
      }
    }
    if (s.cut_at >= 0) {
      ++cuts;
      EXPECT_EQ(static_cast<int>(r.error_norms.size()), s.cut_at + 1);
      EXPECT_GT(r.error_norms.back(), p.eps_m);
      EXPECT_EQ(s.segment_end_after, s.cut_at);
    }
    if (s.events & ilc::kEventSegmentExtended) {
      ++extensions;
      EXPECT_EQ(s.segment_end_after, kTestSamples - 1);
    }
    if (s.events & ilc::kEventTrajectoryComplete) complete_at = i;
    ends.push_back(s.segment_end_after);
  }
  std::printf("cuts %d, extensions %d, whole trajectory in Omega_D at trial %d\n", cuts, extensions, complete_at);
  EXPECT_GE(cuts, 1);        // the poor weights do leave Omega_M at first
  EXPECT_GE(extensions, 1);  // and segments are extended
  ASSERT_GE(complete_at, 0);
  EXPECT_EQ(c->segment_end(), kTestSamples - 1);
  EXPECT_TRUE(c->training().trajectory_complete());
}
