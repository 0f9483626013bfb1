// The fixed-work least-norm solver against Eigen's SVD pseudo-inverse (the
// test may use JacobiSVD; the controller may not: it iterates to converge).
#include <cmath>

#include <Eigen/SVD>
#include <gtest/gtest.h>

#include "ilc/core/least_norm_solver.hpp"

namespace {
template <int R, int C>
Eigen::Matrix<double, C, 1> svd_pinv_solve(const Eigen::Matrix<double, R, C>& G, const Eigen::Matrix<double, R, 1>& v) {
  Eigen::JacobiSVD<Eigen::Matrix<double, R, C>> svd(G, Eigen::ComputeFullU | Eigen::ComputeFullV);
  svd.setThreshold(1e-10);
  return svd.solve(v);
}
}  // namespace

TEST(LeastNormSolver, TallFullRankEqualsPseudoInverse) {
  srand(1);
  for (int t = 0; t < 20; ++t) {
    const Eigen::Matrix<double, 8, 6> G = Eigen::Matrix<double, 8, 6>::Random();
    const Eigen::Matrix<double, 8, 1> v = Eigen::Matrix<double, 8, 1>::Random();
    Eigen::Matrix<double, 6, 1> u;
    ASSERT_EQ((ilc::least_norm_solve<double, 8, 6>(G, v, 0.0, u)), ilc::Status::kOk);
    EXPECT_LT((u - svd_pinv_solve<8, 6>(G, v)).norm(), 1e-9 * (1 + u.norm()));
  }
}

TEST(LeastNormSolver, WideFullRankIsTheLeastNormSolution) {
  const Eigen::Matrix<double, 3, 5> G = Eigen::Matrix<double, 3, 5>::Random();
  const Eigen::Vector3d v(1, -2, 0.5);
  Eigen::Matrix<double, 5, 1> u;
  ASSERT_EQ((ilc::least_norm_solve<double, 3, 5>(G, v, 0.0, u)), ilc::Status::kOk);
  EXPECT_LT((G * u - v).norm(), 1e-10);  // exact solution
  EXPECT_LT((u - svd_pinv_solve<3, 5>(G, v)).norm(), 1e-10);  // of least norm
}

TEST(LeastNormSolver, DefaultDampingIsCloseToThePseudoInverse) {
  const Eigen::Matrix<float, 8, 6> G = Eigen::Matrix<float, 8, 6>::Random() * 5e-3f;
  const Eigen::Matrix<float, 8, 1> v = Eigen::Matrix<float, 8, 1>::Random() * 1e-3f;
  Eigen::Matrix<float, 6, 1> u;
  ASSERT_EQ((ilc::least_norm_solve<float, 8, 6>(G, v, ilc::default_solver_damping<float>(), u)), ilc::Status::kOk);
  const Eigen::Matrix<double, 6, 1> ref = svd_pinv_solve<8, 6>(G.cast<double>(), v.cast<double>());
  EXPECT_LT((u.cast<double>() - ref).norm(), 1e-3 * ref.norm());
}

// Rank deficient: with damping the result is bounded by ||v|| / (2 sqrt(lambda))
// and approaches the pseudo-inverse solution as the damping shrinks.
TEST(LeastNormSolver, RankDeficientIsBoundedAndTendsToPseudoInverse) {
  Eigen::Matrix<double, 4, 3> G = Eigen::Matrix<double, 4, 3>::Random();
  G.col(2) = G.col(0) + G.col(1);  // rank 2
  const Eigen::Vector4d v(0.3, -0.1, 0.7, 0.2);
  const Eigen::Vector3d ref = svd_pinv_solve<4, 3>(G, v);
  double prev = INFINITY;
  for (double damping : {1e-2, 1e-4, 1e-6, 1e-8}) {
    Eigen::Vector3d u;
    ASSERT_EQ((ilc::least_norm_solve<double, 4, 3>(G, v, damping, u)), ilc::Status::kOk);
    const double lambda = damping * (G.transpose() * G).trace() / 3;
    EXPECT_LE(u.norm(), v.norm() / (2 * std::sqrt(lambda)) + 1e-12);
    const double err = (u - ref).norm();
    EXPECT_LT(err, prev);
    prev = err;
  }
  EXPECT_LT(prev, 1e-5);
}

TEST(LeastNormSolver, ZeroMatrixAndNonFiniteAreRejectedWithZeroOutput) {
  Eigen::Matrix<double, 8, 6> G = Eigen::Matrix<double, 8, 6>::Zero();
  Eigen::Matrix<double, 8, 1> v = Eigen::Matrix<double, 8, 1>::Ones();
  Eigen::Matrix<double, 6, 1> u = Eigen::Matrix<double, 6, 1>::Ones();
  EXPECT_EQ((ilc::least_norm_solve<double, 8, 6>(G, v, 1e-6, u)), ilc::Status::kRankDeficient);
  EXPECT_EQ(u, (Eigen::Matrix<double, 6, 1>::Zero()));
  G.setIdentity();
  G(3, 3) = NAN;
  u.setOnes();
  EXPECT_EQ((ilc::least_norm_solve<double, 8, 6>(G, v, 1e-6, u)), ilc::Status::kNonFiniteInput);
  EXPECT_EQ(u, (Eigen::Matrix<double, 6, 1>::Zero()));
  G.setIdentity();
  v(0) = INFINITY;
  EXPECT_EQ((ilc::least_norm_solve<double, 8, 6>(G, v, 1e-6, u)), ilc::Status::kNonFiniteInput);
}

TEST(LeastNormSolver, ExactlySingularWithoutDampingIsReported) {
  Eigen::Matrix<double, 3, 2> G;
  G << 1, 2, 2, 4, 3, 6;  // rank 1
  Eigen::Vector2d u;
  EXPECT_EQ((ilc::least_norm_solve<double, 3, 2>(G, Eigen::Vector3d(1, 1, 1), 0.0, u)), ilc::Status::kRankDeficient);
}

// One factorisation, several right-hand sides: every result and status is
// least_norm_solve's, bit for bit, for tall, square and wide G.
template <int N, int M>
void expect_factor_equals_solve(double damping) {
  Eigen::Matrix<double, N, M, Eigen::RowMajor> G;
  for (int r = 0; r < N; ++r)
    for (int c = 0; c < M; ++c) G(r, c) = std::sin(1.0 + 3.7 * r + 1.3 * c) + (r == c ? 2.0 : 0.0);
  const ilc::LeastNormFactor<double, N, M> f(G, damping);
  for (int t = 0; t < 3; ++t) {
    ilc::Vec<double, N> v;
    for (int r = 0; r < N; ++r) v(r) = std::cos(0.3 + t + 0.9 * r);
    ilc::Vec<double, M> a, b;
    ASSERT_EQ(f.solve(v, a), ilc::least_norm_solve(G, v, damping, b));
    for (int c = 0; c < M; ++c) EXPECT_EQ(a(c), b(c)) << N << "x" << M << " rhs " << t << " c " << c;
  }
}

TEST(LeastNormFactor, EveryRightHandSideGivesLeastNormSolvesBits) {
  expect_factor_equals_solve<8, 6>(0.0);
  expect_factor_equals_solve<8, 6>(3e-6);
  expect_factor_equals_solve<4, 4>(1e-9);
  expect_factor_equals_solve<2, 5>(1e-3);
}

TEST(LeastNormFactor, RejectsWhatLeastNormSolveRejects) {
  Eigen::Matrix<double, 3, 2, Eigen::RowMajor> G;
  G << 1, 2, 2, 4, 3, 6;  // rank 1
  Eigen::Vector2d u(5, 5);
  const ilc::LeastNormFactor<double, 3, 2> rank1(G, 0.0);
  EXPECT_EQ(rank1.solve(Eigen::Vector3d(1, 1, 1), u), ilc::Status::kRankDeficient);
  EXPECT_EQ(rank1.solve(Eigen::Vector3d(NAN, 1, 1), u), ilc::Status::kNonFiniteInput);
  EXPECT_EQ(u, Eigen::Vector2d::Zero());
  G(0, 0) = INFINITY;
  const ilc::LeastNormFactor<double, 3, 2> bad(G, 0.0);
  EXPECT_EQ(bad.solve(Eigen::Vector3d(1, 1, 1), u), ilc::Status::kNonFiniteInput);
}
