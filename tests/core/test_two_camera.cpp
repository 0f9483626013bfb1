// The two-camera configuration (visual_servo.hpp, vs::two_camera: n = 16,
// m = 6, L = 17, bounds on the 96 Jacobian weights W_l(0, c) per row): the
// bounded identification (23) holds for 16 x 6 as for 8 x 6, in the ILC-NN
// controller (Broyden.EstimateStaysInsideTheBounds and
// ModelData.CompactBoundsRejectWhatTheyCannotStoreAndChangeNothing are the
// one-camera and small-size versions), and the Broyden baseline's estimate
// stays inside its 16 x 6 bounds.
#include <cmath>
#include <cstdio>
#include <memory>

#include <gtest/gtest.h>

#include "ilc/core/visual_servo.hpp"

namespace {

namespace tc = ilc::vs::two_camera;
constexpr int K = 24;
using C = tc::IlcNn<double, K>;
using B = tc::Broyden<double, K>;
constexpr int N = C::kN, M = C::kM;
static_assert(N == 16 && M == 6 && C::kL == 17 && C::Model::kBounded == 96);

ilc::Vec<double, N> desired(int k) {
  ilc::Vec<double, N> x;
  for (int j = 0; j < N; ++j) x(j) = 1e-3 * std::sin(0.05 * k + 0.7 * j) + 1e-4 * j;
  return x;
}

// A 16 x 6 Jacobian-like pattern of rank 6, smooth in k.
ilc::Mat<double, N, M> jacobian(int k) {
  ilc::Mat<double, N, M> J;
  for (int r = 0; r < N; ++r)
    for (int c = 0; c < M; ++c) J(r, c) = 2e-3 * std::cos(0.4 * r + 1.1 * c + 0.01 * k) + (r % M == c ? 3e-3 : 0.0);
  return J;
}

// Measurements far from x_d (many deadzones wide, inside a wide Omega_M):
// every step learns a large correction that pushes the estimate around.
ilc::Vec<double, N> measurement(int trial, int k) {
  ilc::Vec<double, N> x = desired(k);
  for (int j = 0; j < N; ++j) x(j) += 2e-4 * std::sin(1.7 * k + 0.9 * j + 2.3 * trial);
  return x;
}

}  // namespace

// Every W_l(0, c) of every row stays inside its bounds (J +- 10 %) over
// trials whose errors drive the laws hard; the bounds are used (elements end
// on them), and the unbounded weights (W_f, the first-order terms) move
// freely beyond any such box, so the learning was not simply small.
TEST(TwoCamera, IlcJacobianTermStaysInsideItsBoundsWhileLearning) {
  auto c = std::make_unique<C>();
  C::Params p;
  p.eps_m = 1.0;  // never cut: every sample learns
  p.set_constant_gains(200.0, 50.0, 50.0);
  ASSERT_EQ(c->configure(p), ilc::Status::kOk);
  std::array<ilc::Mat<double, N, M>, K> lo, hi;
  for (int k = 0; k < K; ++k) {
    ASSERT_EQ(c->set_desired(k, desired(k)), ilc::Status::kOk);
    const ilc::Mat<double, N, M> J = jacobian(k);
    lo[static_cast<std::size_t>(k)] = J - 0.1 * J.cwiseAbs();
    hi[static_cast<std::size_t>(k)] = J + 0.1 * J.cwiseAbs();
    C::Row rlo = C::Row::constant(-INFINITY), rhi = C::Row::constant(INFINITY), w;
    for (int l = 0; l < N; ++l)
      for (int m = 0; m < M; ++m) {
        rlo.W_l[l](0, m) = lo[static_cast<std::size_t>(k)](l, m);
        rhi.W_l[l](0, m) = hi[static_cast<std::size_t>(k)](l, m);
        w.W_l[l](0, m) = J(l, m);
      }
    ASSERT_EQ(c->set_row_bounds(k, rlo, rhi), ilc::Status::kOk);
    ASSERT_EQ(c->set_row_weights(k, w), ilc::Status::kOk);
  }
  int on_bound = 0, moved_unbounded = 0;
  for (int trial = 0; trial < 6; ++trial) {
    ASSERT_EQ(c->begin_trial(), ilc::Status::kOk);
    C::StepOutput out;
    for (int k = 0; k < K; ++k) {
      ASSERT_EQ(c->step(k, measurement(trial, k), out), ilc::Status::kOk) << "trial " << trial << " k " << k;
      if (out.trial_finished) break;
    }
    C::Summary s;
    ASSERT_EQ(c->end_trial(s), ilc::Status::kOk);
    on_bound = moved_unbounded = 0;
    for (int k = 0; k < K; ++k) {
      const double* row = c->table().row(k);
      for (int l = 0; l < N; ++l)
        for (int m = 0; m < M; ++m) {
          const double v = row[C::Layout::wl_offset(l) + m * C::kL];
          const double a = lo[static_cast<std::size_t>(k)](l, m), b = hi[static_cast<std::size_t>(k)](l, m);
          ASSERT_GE(v, a) << "trial " << trial << " k " << k << " W_" << l << "(0, " << m << ")";
          ASSERT_LE(v, b) << "trial " << trial << " k " << k << " W_" << l << "(0, " << m << ")";
          on_bound += (v == a || v == b) ? 1 : 0;
          // W_l(1, m): the first-order term next to it, unbounded
          moved_unbounded += std::abs(row[C::Layout::wl_offset(l) + m * C::kL + 1]) > 0.2 * std::abs(b - a) ? 1 : 0;
        }
    }
  }
  std::printf("two-camera ILC-NN: %d of %d Jacobian weights on a bound after 6 trials, %d first-order terms moved\n",
              on_bound, K * C::Model::kBounded, moved_unbounded);
  EXPECT_GT(on_bound, K * C::Model::kBounded / 10);
  EXPECT_GT(moved_unbounded, 0);
}

// The compact 16 x 6 pattern stores exactly the W_l(0, c): a bound on any
// other element is refused and changes nothing.
TEST(TwoCamera, IlcCompactBoundsStoreOnlyThe96JacobianWeights) {
  auto c = std::make_unique<C>();
  ASSERT_EQ(c->configure(C::Params{}), ilc::Status::kOk);
  C::Row lo = C::Row::constant(-INFINITY), hi = C::Row::constant(INFINITY);
  lo.W_l[15](0, 5) = -1.0;  // the last Jacobian element: stored
  hi.W_l[15](0, 5) = 2.0;
  ASSERT_EQ(c->set_row_bounds(3, lo, hi), ilc::Status::kOk);
  EXPECT_EQ(c->bounds().lower(3, C::Layout::wl_offset(15) + 5 * C::kL), -1.0);
  EXPECT_EQ(c->bounds().upper(3, C::Layout::wl_offset(15) + 5 * C::kL), 2.0);
  const std::uint64_t model = c->model_hash();
  C::Row hi2 = hi;
  hi2.W_l[15](16, 5) = 1.0;  // the last first-order term: not in the pattern
  EXPECT_EQ(c->set_row_bounds(3, lo, hi2), ilc::Status::kUnboundedElement);
  EXPECT_EQ(c->model_hash(), model);
}

// Broyden's 16 x 6 estimate stays inside its bounds under secant updates
// that push it far outside.
TEST(TwoCamera, BroydenEstimateStaysInsideItsBounds) {
  auto b = std::make_unique<B>();
  B::Params p;
  p.s = 1e-6;
  p.eps_m = 1.0;
  ASSERT_EQ(b->configure(p), ilc::Status::kOk);
  for (int k = 0; k < K; ++k) {
    ASSERT_EQ(b->set_desired(k, desired(k)), ilc::Status::kOk);
    const ilc::Mat<double, N, M> J = jacobian(k);
    ASSERT_EQ(b->set_bounds(k, J - 0.1 * J.cwiseAbs(), J + 0.1 * J.cwiseAbs()), ilc::Status::kOk);
  }
  ASSERT_EQ(b->set_jacobian(jacobian(0)), ilc::Status::kOk);
  ASSERT_EQ(b->begin_trial(), ilc::Status::kOk);
  B::StepOutput out;
  int on_bound = 0;
  for (int k = 0; k < K; ++k) {
    ilc::Vec<double, M> q;
    for (int j = 0; j < M; ++j) q(j) = 0.01 * std::sin(0.9 * k + j);
    ASSERT_EQ(b->step(k, measurement(0, k) * 20.0, q, out), ilc::Status::kOk) << k;
    const ilc::Mat<double, N, M> J = jacobian(k);
    const ilc::Mat<double, N, M> lo = J - 0.1 * J.cwiseAbs(), hi = J + 0.1 * J.cwiseAbs();
    EXPECT_TRUE((b->jacobian().array() >= lo.array()).all()) << k;
    EXPECT_TRUE((b->jacobian().array() <= hi.array()).all()) << k;
    on_bound += static_cast<int>((b->jacobian().array() == lo.array()).count() + (b->jacobian().array() == hi.array()).count());
  }
  EXPECT_TRUE(out.trial_finished);
  EXPECT_GT(on_bound, 0);  // the updates did reach the bounds: the projection was at work
}
