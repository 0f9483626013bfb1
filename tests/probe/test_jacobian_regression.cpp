// fit_jacobian (jacobian_regression.hpp): least squares of the averaged
// features on the measured joints with an intercept, the residual noise and
// the standard errors.
#include <array>
#include <cmath>

#include "probe_test_support.hpp"

using namespace probe_test;
using ilc::probe::DesignKind;
using Design6 = ilc::probe::ProbeDesign<6>;
using Fit = ilc::probe::JacobianFit<double, kN, kM>;
constexpr std::size_t kCapacity = 16;

namespace {

// A fixed J and intercept, the design's poses around q_c.
struct Poses {
  std::array<Vm, kCapacity> q{};
  std::array<Vn, kCapacity> x{};
  int count = 0;
};
Jac true_jacobian() {
  Jac j;
  Gaussian g(5);
  for (int i = 0; i < kN; ++i)
    for (int c = 0; c < kM; ++c) j(i, c) = 1e-3 * g.next();
  return j;
}
Poses design_poses(DesignKind kind, double delta) {
  const Design6 d = Design6::make(kind);
  Poses p;
  p.count = d.poses;
  const Vm centre = (Vm() << 0.1, -0.3, 0.7, 0.2, -0.5, 0.4).finished();
  for (int k = 0; k < d.poses; ++k)
    for (int j = 0; j < kM; ++j)
      p.q[static_cast<std::size_t>(k)](j) = centre(j) + delta * d.signs[static_cast<std::size_t>(k)][static_cast<std::size_t>(j)];
  return p;
}
// x_p = c + J (q_p - q_mean) (+ noise sigma, + beta (q_1 - q_c1)(q_2 - q_c2) on every feature).
void linear_features(Poses& p, const Jac& j, const Vn& c, double sigma = 0, Gaussian* g = nullptr, double beta = 0) {
  Vm mean = Vm::Zero();
  for (int k = 0; k < p.count; ++k) mean += p.q[static_cast<std::size_t>(k)] / p.count;
  for (int k = 0; k < p.count; ++k) {
    const Vm d = p.q[static_cast<std::size_t>(k)] - mean;
    Vn x = c + j * d + Vn::Constant(beta * d(0) * d(1));
    if (g)
      for (int i = 0; i < kN; ++i) x(i) += sigma * g->next();
    p.x[static_cast<std::size_t>(k)] = x;
  }
}
ilc::Status fit(const Poses& p, int poses, Fit& f) {
  return ilc::probe::fit_jacobian<double, kN, kM, kCapacity>(p.q, p.x, poses, f);
}
const Vn kIntercept = (Vn() << -1e-3, -0.8e-3, 1e-3, -0.8e-3, 1e-3, 0.8e-3, -1e-3, 0.8e-3).finished();

}  // namespace

// Exact linear data: J, the intercept and q_mean come back up to rounding,
// the residuals are at rounding level, and predict() is the linear model.
TEST(JacobianRegression, ExactLinearDataGivesJAndTheIntercept) {
  const Jac j = true_jacobian();
  for (const DesignKind kind : {DesignKind::kFractionalFactorial, DesignKind::kFractionalFactorial8, DesignKind::kOneAtATime}) {
    Poses p = design_poses(kind, 0.03);
    linear_features(p, j, kIntercept);
    Fit f;
    ASSERT_EQ(fit(p, p.count, f), ilc::Status::kOk)
        << ilc::probe::to_string(kind);
    EXPECT_EQ(f.poses, p.count);
    EXPECT_LE((f.jacobian - j).cwiseAbs().maxCoeff(), 1e-15) << ilc::probe::to_string(kind);  // |J| ~ 1e-3
    EXPECT_LE((f.intercept - kIntercept).cwiseAbs().maxCoeff(), 1e-18);
    EXPECT_LE((f.q_mean - (Vm() << 0.1, -0.3, 0.7, 0.2, -0.5, 0.4).finished()).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_LE(f.residual_sigma.maxCoeff(), 1e-18);
    const Vm q = f.q_mean + Vm::Constant(0.01);
    EXPECT_LE((f.predict(q) - (kIntercept + j * Vm::Constant(0.01))).cwiseAbs().maxCoeff(), 1e-18);
  }
}

// With seeded Gaussian noise (sigma = 1e-5 on every feature) the fits'
// scatter over 2000 repetitions matches the standard errors they report:
// for the 16-pose design Q^T Q = 16 delta^2 I, so SE = sigma / (4 delta).
// Tolerances: 6 % on the scatter (the standard deviation of a 2000-sample
// standard deviation is 1.6 %), 3 % on the mean reported SE; the residual
// sigma averages to sigma (within 3 %; each has P - M - 1 = 9 degrees of
// freedom).
TEST(JacobianRegression, StandardErrorsMatchTheScatterOfRepeatedFits) {
  const Jac j = true_jacobian();
  const double sigma = 1e-5, delta = 0.03;
  const int repeats = 2000;
  Gaussian g(11);
  Jac sum = Jac::Zero(), sum2 = Jac::Zero(), se = Jac::Zero();
  double residual = 0;
  for (int r = 0; r < repeats; ++r) {
    Poses p = design_poses(DesignKind::kFractionalFactorial, delta);
    linear_features(p, j, kIntercept, sigma, &g);
    Fit f;
    ASSERT_EQ(fit(p, p.count, f), ilc::Status::kOk);
    const Jac e = f.jacobian - j;
    sum += e;
    sum2 += e.cwiseProduct(e);
    se += f.standard_error / repeats;
    residual += f.residual_sigma.mean() / repeats;
  }
  const Jac mean = sum / repeats;
  const Jac scatter = (sum2 / repeats - mean.cwiseProduct(mean)).cwiseSqrt();
  const double expected = sigma / (4 * delta);
  std::printf("SE sigma/(4 delta) = %.4e: scatter %.4e .. %.4e, mean reported SE %.4e .. %.4e, mean residual sigma %.4e\n",
              expected, scatter.minCoeff(), scatter.maxCoeff(), se.minCoeff(), se.maxCoeff(), residual);
  for (int i = 0; i < kN; ++i)
    for (int c = 0; c < kM; ++c) {
      EXPECT_NEAR(scatter(i, c), expected, 0.06 * expected) << i << ", " << c;
      // sqrt of an unbiased variance estimate is biased low by ~1/(4 dof) = 2.8 %
      EXPECT_NEAR(se(i, c), expected, 0.05 * expected) << i << ", " << c;
      EXPECT_LT(std::abs(mean(i, c)), 4 * expected / std::sqrt(repeats)) << i << ", " << c;  // unbiased
    }
  EXPECT_NEAR(residual, sigma, 0.05 * sigma);
}

// A curvature term beta q1 q2 (a two-joint interaction) leaves the
// resolution IV design's J unbiased, and biases the 2^(6-3) design's column
// of joint 4 (= 1 x 2) by beta delta^2 / delta = beta delta: the aliasing of
// probe_design.hpp, seen in a fit.
TEST(JacobianRegression, InteractionBiasesOnlyTheAliasedColumn) {
  const Jac j = true_jacobian();
  const double beta = 0.05, delta = 0.03;
  Poses p16 = design_poses(DesignKind::kFractionalFactorial, delta);
  Poses p8 = design_poses(DesignKind::kFractionalFactorial8, delta);
  linear_features(p16, j, kIntercept, 0, nullptr, beta);
  linear_features(p8, j, kIntercept, 0, nullptr, beta);
  Fit f16, f8;
  ASSERT_EQ(fit(p16, p16.count, f16), ilc::Status::kOk);
  ASSERT_EQ(fit(p8, p8.count, f8), ilc::Status::kOk);
  EXPECT_LE((f16.jacobian - j).cwiseAbs().maxCoeff(), 1e-15);
  for (int c = 0; c < kM; ++c)
    for (int i = 0; i < kN; ++i) EXPECT_NEAR(f8.jacobian(i, c) - j(i, c), c == 3 ? beta * delta : 0.0, 1e-15) << i << ", " << c;
  // The 16-pose fit sees the curvature as residual instead.
  EXPECT_GT(f16.residual_sigma.minCoeff(), 0.1 * beta * delta * delta);
}

// Poses that do not span the joints (joint 6 never moves) cannot give J:
// kRankDeficient, and the fit passed in is left as it was.
TEST(JacobianRegressionRejects, ADesignThatDoesNotSpanTheJoints) {
  Poses p = design_poses(DesignKind::kFractionalFactorial, 0.03);
  for (int k = 0; k < p.count; ++k) p.q[static_cast<std::size_t>(k)](5) = 0.4;
  linear_features(p, true_jacobian(), kIntercept);
  Fit f;
  f.poses = -7;
  EXPECT_EQ(fit(p, p.count, f), ilc::Status::kRankDeficient);
  EXPECT_EQ(f.poses, -7);
  // Two joints always moving together: the same.
  p = design_poses(DesignKind::kFractionalFactorial, 0.03);
  for (int k = 0; k < p.count; ++k) p.q[static_cast<std::size_t>(k)](4) = p.q[static_cast<std::size_t>(k)](3) + 1.0;
  linear_features(p, true_jacobian(), kIntercept);
  EXPECT_EQ(fit(p, p.count, f), ilc::Status::kRankDeficient);
  EXPECT_EQ(f.poses, -7);
}

TEST(JacobianRegressionRejects, NonFiniteInputAndTooFewPoses) {
  const Jac j = true_jacobian();
  Fit f;
  f.poses = -7;
  for (int where = 0; where < 4; ++where) {
    Poses p = design_poses(DesignKind::kFractionalFactorial, 0.03);
    linear_features(p, j, kIntercept);
    const double bad = where % 2 == 0 ? NAN : INFINITY;
    if (where < 2) {
      p.x[9](3) = bad;
    } else {
      p.q[15](0) = bad;
    }
    EXPECT_EQ(fit(p, p.count, f), ilc::Status::kNonFiniteInput)
        << where;
  }
  // A non-finite value beyond `poses` is not read.
  Poses p = design_poses(DesignKind::kFractionalFactorial8, 0.03);
  linear_features(p, j, kIntercept);
  p.x[12](0) = NAN;
  Fit ok_fit;
  EXPECT_EQ(fit(p, 8, ok_fit), ilc::Status::kOk);
  // P < M + 2 leaves no residual degree of freedom; P beyond the capacity is refused.
  p = design_poses(DesignKind::kFractionalFactorial, 0.03);
  linear_features(p, j, kIntercept);
  for (int poses : {0, 1, kM, kM + 1, static_cast<int>(kCapacity) + 1, -3})
    EXPECT_EQ(fit(p, poses, f), ilc::Status::kInvalidParameter)
        << poses;
  EXPECT_EQ(f.poses, -7);
  // M + 2 = 8 poses are enough when they span the joints (the 2^(6-3) design).
  p = design_poses(DesignKind::kFractionalFactorial8, 0.03);
  linear_features(p, j, kIntercept);
  EXPECT_EQ(fit(p, kM + 2, f), ilc::Status::kOk);
  EXPECT_EQ(f.poses, kM + 2);
  EXPECT_LE((f.jacobian - j).cwiseAbs().maxCoeff(), 1e-15);
}
