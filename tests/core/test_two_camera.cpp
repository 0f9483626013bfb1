// The two-camera configuration (visual_servo.hpp, vs::two_camera: n = 16,
// m = 6, bounds on the 96 Jacobian weights W_l(0, c) per row), both bases:
// IlcNnTaylor (the paper's first-order basis, L = 17) and IlcNn (the
// constant basis, L = 1, the application's). The bounded identification (23)
// holds for 16 x 6 as for 8 x 6, in the ILC-NN controller
// (Broyden.EstimateStaysInsideTheBounds and
// ModelData.CompactBoundsRejectWhatTheyCannotStoreAndChangeNothing are the
// one-camera and small-size versions), and the Broyden baseline's estimate
// stays inside its 16 x 6 bounds. The constant basis gives the same commands
// as the first-order one, bit for bit, when neither W_f nor W_l is learned
// (F_f = F_J = 0), and different ones when W_l is (F_J > 0).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "ilc/core/visual_servo.hpp"

namespace {

namespace tc = ilc::vs::two_camera;
constexpr int K = 24;
using C = tc::IlcNnTaylor<double, K>;
using C1 = tc::IlcNn<double, K>;
using B = tc::Broyden<double, K>;
constexpr int N = C::kN, M = C::kM;
static_assert(N == 16 && M == 6 && C::kL == 17 && C::Model::kBounded == 96);
static_assert(C1::kN == 16 && C1::kM == 6 && C1::kL == 1 && C1::Model::kBounded == 96);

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

// TaylorBasis<S, N, Terms>: phi = [1, (x_d - x)_0 .. (x_d - x)_{Terms-1}],
// L = Terms + 1; Terms = N is the paper's basis, Terms = 0 the constant one.
TEST(TwoCamera, TaylorBasisKeepsTheFirstTermsFeaturesOnly) {
  using B16 = ilc::TaylorBasis<double, 16>;
  using B5 = ilc::TaylorBasis<double, 16, 5>;
  using B0 = ilc::TaylorBasis<double, 16, 0>;
  static_assert(B16::kLength == 17 && B5::kLength == 6 && B0::kLength == 1);
  static_assert(C::Model::BasisType::kLength == C::kL && C1::Model::BasisType::kLength == C1::kL);
  ilc::Vec<double, 16> xd, x;
  for (int j = 0; j < 16; ++j) {
    xd(j) = 0.25 * j - 1.5;
    x(j) = 0.125 * j * j - 0.75;
  }
  ilc::Vec<double, 17> p16;
  ilc::Vec<double, 6> p5;
  ilc::Vec<double, 1> p0;
  p5.setConstant(NAN);  // every element is written
  p0.setConstant(NAN);
  B16::evaluate({}, xd, x, p16);
  B5::evaluate({}, xd, x, p5);
  B0::evaluate({}, xd, x, p0);
  EXPECT_EQ(p16(0), 1.0);
  EXPECT_EQ(p5(0), 1.0);
  EXPECT_EQ(p0(0), 1.0);
  for (int j = 0; j < 16; ++j) EXPECT_EQ(p16(j + 1), xd(j) - x(j)) << j;
  for (int j = 0; j < 5; ++j) EXPECT_EQ(p5(j + 1), xd(j) - x(j)) << j;
}

namespace {

// A 16-feature servo plant (two cameras on one 6-joint arm), like
// sim/.../synthetic_servo_plant.hpp: x(k+1) = x(k) + tau (J(k, x) u + d(k)),
// J(k, x) = J(k) + (1/2) diag-like (x - x_d(k)) (what the first-order terms
// can learn), the desired motion and the drift d = J w made of joint motions,
// so the trajectory is trackable.
constexpr int KP = 40;
constexpr double kTau = 0.02;

ilc::Mat<double, N, M> plant_jacobian(int k) {
  const double s = double(k) / (KP - 1);
  ilc::Mat<double, N, M> J;
  for (int r = 0; r < N; ++r)
    for (int c = 0; c < M; ++c) {
      const int q = (3 * r + 5 * c) % 7;
      J(r, c) = (q - 3) / 20.0 + (r % M == c ? 1.0 : 0.0) + s * ((r + 2 * c) % 5 - 2) / 10.0 +
                s * s * ((2 * r + c) % 3 - 1) / 10.0;
    }
  return J;
}

ilc::Vec<double, M> plant_velocity(int k) {
  const double s = double(k) / (KP - 1), dh = 30 * s * s * (1 - s) * (1 - s) / ((KP - 1) * kTau);
  ilc::Vec<double, M> v;
  for (int c = 0; c < M; ++c) v(c) = ((c * 3) % 5 - 2) / 20.0 * dh + (c % 2) / 100.0 * dh;
  return v;
}

ilc::Vec<double, M> plant_drift(int k) {
  const double s = double(k) / (KP - 1);
  ilc::Vec<double, M> w;
  for (int c = 0; c < M; ++c) w(c) = ((c % 3) - 1) / 200.0 * (1 - s) + (c % 2) / 400.0 * s * s;
  return w;
}

struct Plant16 {
  std::array<ilc::Vec<double, N>, KP> xd{};
  Plant16() {
    ilc::Vec<double, N> x;
    for (int j = 0; j < N; ++j) x(j) = (j % 2 == 0 ? 1 : -1) * (2 + j) / 10.0;
    for (int k = 0; k < KP; ++k) {
      xd[static_cast<std::size_t>(k)] = x;
      x += kTau * (plant_jacobian(k) * plant_velocity(k));
    }
  }
  ilc::Vec<double, N> advance(int k, const ilc::Vec<double, N>& x, const ilc::Vec<double, M>& u) const {
    ilc::Mat<double, N, M> J = plant_jacobian(k);
    const ilc::Vec<double, N> dx = x - xd[static_cast<std::size_t>(k)];
    for (int r = 0; r < N; ++r) J(r, r % M) += 0.5 * dx(r);
    return x + kTau * (J * u + plant_jacobian(k) * plant_drift(k));
  }
  ilc::Vec<double, N> initial(int trial) const {
    ilc::Vec<double, N> x = xd[0];
    for (int j = 0; j < N; ++j) x(j) += 2e-3 * std::sin(1.3 * trial + 0.7 * j);  // a weak reset
    return x;
  }
};

// Configures a 16-feature controller as the paper initialises it (bounds
// +-50 % around the plant's Jacobian along x_d, W_l(0, c) at the lower
// bound, everything else zero), whatever its basis.
template <typename Ctl>
void setup16(Ctl& c, const Plant16& plant, double f_f, double f_j) {
  typename Ctl::Params p;
  p.eps_f.setConstant(2e-5);
  p.eps_d = 2e-4;
  p.eps_m = 1.0;  // no cuts: every trial runs all KP samples
  p.k2 = 3.0;
  p.set_constant_gains(10.0, f_f, f_j);
  ASSERT_EQ(c.configure(p), ilc::Status::kOk);
  for (int k = 0; k < KP; ++k) {
    ASSERT_EQ(c.set_desired(k, plant.xd[static_cast<std::size_t>(k)]), ilc::Status::kOk);
    const ilc::Mat<double, N, M> J = plant_jacobian(k);
    typename Ctl::Row lo = Ctl::Row::constant(-INFINITY), hi = Ctl::Row::constant(INFINITY), w;
    for (int l = 0; l < N; ++l)
      for (int m = 0; m < M; ++m) {
        lo.W_l[l](0, m) = J(l, m) - 0.5 * std::abs(J(l, m));
        hi.W_l[l](0, m) = J(l, m) + 0.5 * std::abs(J(l, m));
        w.W_l[l](0, m) = lo.W_l[l](0, m);
      }
    ASSERT_EQ(c.set_row_bounds(k, lo, hi), ilc::Status::kOk);
    ASSERT_EQ(c.set_row_weights(k, w), ilc::Status::kOk);
  }
}

// Runs `trials` closed-loop trials; returns every command u(k) in order and
// the max ||e|| of the first and last trial.
template <typename Ctl>
std::vector<ilc::Vec<double, M>> run16(Ctl& c, const Plant16& plant, int trials, double& first, double& last) {
  std::vector<ilc::Vec<double, M>> commands;
  for (int trial = 0; trial < trials; ++trial) {
    EXPECT_EQ(c.begin_trial(), ilc::Status::kOk);
    ilc::Vec<double, N> x = plant.initial(trial);
    typename Ctl::StepOutput out;
    for (int k = 0; k < KP; ++k) {
      EXPECT_EQ(c.step(k, x, out), ilc::Status::kOk) << trial << " " << k;
      commands.push_back(out.command);
      if (out.trial_finished) break;
      x = plant.advance(k, x, out.command);
    }
    typename Ctl::Summary s;
    EXPECT_EQ(c.end_trial(s), ilc::Status::kOk);
    EXPECT_EQ(s.cut_at, -1);
    if (trial == 0) first = s.max_error_norm;
    last = s.max_error_norm;
  }
  return commands;
}

int differing_commands(const std::vector<ilc::Vec<double, M>>& a, const std::vector<ilc::Vec<double, M>>& b) {
  EXPECT_EQ(a.size(), b.size());
  int n = 0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
    n += std::memcmp(a[i].data(), b[i].data(), sizeof(double) * M) != 0 ? 1 : 0;
  return n;
}

}  // namespace

// The claim behind the application's two-camera controller: with F_f = 0 and
// F_J = 0 the first-order weights never leave zero, so the constant basis
// (IlcNn, L = 1) and the first-order one (IlcNnTaylor, L = 17) give the same
// command u(k) at every sample of every trial, bit for bit, while the
// velocity law (F > 0) learns and the error falls. With F_J > 0 the
// first-order terms of W_l learn the plant's state dependence and the
// commands part (the same initial weights, bounds and x_d in both).
TEST(TwoCamera, ConstantBasisGivesTheSameCommandsWhenNothingFirstOrderIsLearned) {
  constexpr int kTrials = 6;
  Plant16 plant;
  using CT = tc::IlcNnTaylor<double, KP>;
  using CC = tc::IlcNn<double, KP>;
  static_assert(CT::kL == 17 && CC::kL == 1);
  auto taylor = std::make_unique<CT>();
  auto constant = std::make_unique<CC>();
  setup16(*taylor, plant, 0.0, 0.0);
  setup16(*constant, plant, 0.0, 0.0);
  double t_first = 0, t_last = 0, c_first = 0, c_last = 0;
  const auto ut = run16(*taylor, plant, kTrials, t_first, t_last);
  const auto uc = run16(*constant, plant, kTrials, c_first, c_last);
  ASSERT_EQ(ut.size(), std::size_t(kTrials * KP));
  EXPECT_EQ(differing_commands(ut, uc), 0);
  EXPECT_EQ(std::memcmp(&t_last, &c_last, sizeof t_last), 0);
  EXPECT_LT(t_last, 0.5 * t_first);  // the velocity law did learn: not a vacuous equality
  std::printf("F_f = F_J = 0: %zu commands identical; max||e|| trial 0 %.3e, trial %d %.3e\n", ut.size(), t_first,
              kTrials - 1, t_last);

  // F_J = 2: the Taylor controller's first-order W_l weights move, the commands part.
  auto taylor_j = std::make_unique<CT>();
  auto constant_j = std::make_unique<CC>();
  setup16(*taylor_j, plant, 0.0, 2.0);
  setup16(*constant_j, plant, 0.0, 2.0);
  const auto utj = run16(*taylor_j, plant, kTrials, t_first, t_last);
  const auto ucj = run16(*constant_j, plant, kTrials, c_first, c_last);
  const int differ = differing_commands(utj, ucj);
  std::printf("F_J = 2: %d of %zu commands differ; max||e|| last trial %.3e (L = 17) vs %.3e (L = 1)\n", differ,
              utj.size(), t_last, c_last);
  EXPECT_GT(differ, kTrials * KP / 2);
  // The first trial's first sample is the same (nothing learned yet); so is the
  // untouched F_f = F_J = 0 Taylor table's first-order part: exactly zero.
  EXPECT_EQ(std::memcmp(utj[0].data(), ucj[0].data(), sizeof(double) * M), 0);
  double moved = 0, still = 0;
  for (int k = 0; k < KP; ++k) {
    const double* rj = taylor_j->table().row(k);
    const double* r0 = taylor->table().row(k);
    for (int j = 1; j < CT::kL; ++j) {
      for (int i = 0; i < N; ++i) still = std::max(still, std::abs(r0[CT::Layout::kWfOffset + j * N + i]));
      for (int l = 0; l < N; ++l)
        for (int m = 0; m < M; ++m) {
          moved = std::max(moved, std::abs(rj[CT::Layout::wl_offset(l) + m * CT::kL + j]));
          still = std::max(still, std::abs(r0[CT::Layout::wl_offset(l) + m * CT::kL + j]));
        }
    }
  }
  EXPECT_EQ(still, 0.0);
  EXPECT_GT(moved, 0.0);
}
