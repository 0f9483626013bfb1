// Learning laws (9)/(11)/(13) and their bounded forms (18)/(19)/(20) against
// hand-computed values on a tiny row: n = 2, m = 2, L = 3.
#include <cmath>

#include <gtest/gtest.h>

#include "ilc/core/constant_kernel.hpp"
#include "ilc/core/learning_laws.hpp"
#include "ilc/core/row_weights.hpp"

namespace {
constexpr int N = 2, M = 2, L = 3;
using K = ilc::ConstantKernel<double>;
using Row = ilc::RowWeights<double, N, M, L>;
using Layout = ilc::LocalNetworkLayout<N, M, L>;

struct Flat {
  double w[Layout::kWeights];
  double lo[Layout::kWeights];
  double hi[Layout::kWeights];
};

Flat make_flat(const Row& w, double lo = -INFINITY, double hi = INFINITY) {
  Flat f{};
  w.to_flat(f.w);
  for (int e = 0; e < Layout::kWeights; ++e) {
    f.lo[e] = lo;
    f.hi[e] = hi;
  }
  return f;
}
}  // namespace

TEST(LearningLaws, UnboundedLawsMatchHandComputation) {
  ilc::LearningGains<K> g;
  g.velocity.gain = 10;
  g.f_weights.gain = 3;
  g.g_weights.gain = 2;
  Row w0;
  w0.xdot_d_hat << 1.0, -1.0;
  w0.W_f << 0.1, 0.2, 0.3, 0.4, 0.5, 0.6;
  w0.W_l[0] << 1, 2, 3, 4, 5, 6;
  w0.W_l[1] << -1, -2, -3, -4, -5, -6;
  Flat f = make_flat(w0);
  const Eigen::Vector2d ed(0.5, -0.25);
  const Eigen::Vector3d phi(1.0, 0.2, -0.4);
  const Eigen::Vector2d u(2.0, -1.0);
  ilc::apply_learning_laws<K, N, M, L>(g, ed, phi, u, f.lo, f.hi, f.w, nullptr);
  Row w1;
  w1.from_flat(f.w);
  // (9): xdot_d_hat += F e_delta
  EXPECT_DOUBLE_EQ(w1.xdot_d_hat(0), 1.0 + 10 * 0.5);
  EXPECT_DOUBLE_EQ(w1.xdot_d_hat(1), -1.0 + 10 * -0.25);
  // (11): W_f -= F_f e_delta phi^T
  for (int j = 0; j < N; ++j)
    for (int c = 0; c < L; ++c) EXPECT_NEAR(w1.W_f(j, c), w0.W_f(j, c) - 3 * ed(j) * phi(c), 1e-15);
  // (13): W_l -= F_l e_delta_l phi u^T
  for (int l = 0; l < N; ++l)
    for (int j = 0; j < L; ++j)
      for (int c = 0; c < M; ++c)
        EXPECT_NEAR(w1.W_l[l](j, c), w0.W_l[l](j, c) - 2 * ed(l) * phi(j) * u(c), 1e-14);
  // one element by hand: W_1(2,1) = 6 - 2 * 0.5 * (-0.4) * (-1.0) = 5.6
  EXPECT_NEAR(w1.W_l[0](2, 1), 5.6, 1e-14);
}

TEST(LearningLaws, BoundedLawsStayOnTheBoundWhenPushedOutward) {
  ilc::LearningGains<K> g;
  g.velocity.gain = 10;
  g.f_weights.gain = 1;
  g.g_weights.gain = 1;
  Row w0 = Row::constant(1.0);
  Flat f = make_flat(w0, 0.0, 1.0);  // every element sits on its upper bound
  const Eigen::Vector2d ed(0.5, -0.5);
  const Eigen::Vector3d phi(1.0, 1.0, 1.0);
  const Eigen::Vector2d u(1.0, 1.0);
  ilc::apply_learning_laws<K, N, M, L>(g, ed, phi, u, f.lo, f.hi, f.w, nullptr);
  Row w1;
  w1.from_flat(f.w);
  // (18): e_delta_0 > 0 pushes xdot_d_hat_0 above its max: it stays on it.
  EXPECT_EQ(w1.xdot_d_hat(0), 1.0);
  // e_delta_1 < 0 moves xdot_d_hat_1 inward: 1 - 5 = -4, projected to the min 0.
  EXPECT_EQ(w1.xdot_d_hat(1), 0.0);
  // (19): row 0 of W_f has -e phi < 0: moves inward to 0.5; row 1 has +: stays at 1.
  for (int c = 0; c < L; ++c) {
    EXPECT_DOUBLE_EQ(w1.W_f(0, c), 0.5);
    EXPECT_EQ(w1.W_f(1, c), 1.0);
  }
  // (20): the same for each W_l.
  EXPECT_DOUBLE_EQ(w1.W_l[0](0, 0), 0.5);
  EXPECT_EQ(w1.W_l[1](0, 0), 1.0);
}

TEST(LearningLaws, ZeroDeadzoneErrorLearnsNothing) {
  ilc::LearningGains<K> g;
  g.velocity.gain = 10;
  g.f_weights.gain = 1;
  g.g_weights.gain = 1;
  Row w0 = Row::constant(0.3);
  Flat f = make_flat(w0);
  ilc::apply_learning_laws<K, N, M, L>(g, Eigen::Vector2d::Zero(), Eigen::Vector3d(1, 2, 3), Eigen::Vector2d(4, 5),
                                       f.lo, f.hi, f.w, nullptr);
  Row w1;
  w1.from_flat(f.w);
  EXPECT_EQ(w1.xdot_d_hat, w0.xdot_d_hat);
  EXPECT_EQ(w1.W_f, w0.W_f);
  EXPECT_EQ(w1.W_l[1], w0.W_l[1]);
}

TEST(RowWeights, FlatRoundTrip) {
  Row a;
  a.xdot_d_hat << 1, 2;
  a.W_f.setRandom();
  a.W_l[0].setRandom();
  a.W_l[1].setRandom();
  double flat[Layout::kWeights];
  a.to_flat(flat);
  Row b;
  b.from_flat(flat);
  EXPECT_EQ(a.xdot_d_hat, b.xdot_d_hat);
  EXPECT_EQ(a.W_f, b.W_f);
  EXPECT_EQ(a.W_l[0], b.W_l[0]);
  EXPECT_EQ(a.W_l[1], b.W_l[1]);
  EXPECT_EQ(Layout::kWeights, N + N * L + N * L * M);
}
