// JointMove (joint_move.hpp): a trapezoidal velocity profile per joint,
// scaled to its displacement, planned once; the set-points add up to the
// displacement / tau exactly and keep the velocity and acceleration limits.
#include <cmath>
#include <vector>

#include "probe_test_support.hpp"

using namespace probe_test;
using Move = ilc::probe::JointMove<double, kM>;

namespace {

struct Profile {
  std::vector<Vm> setpoints;
  Vm sum = Vm::Zero();
  double peak = 0, largest_change = 0;
};

// Every set-point of a planned move, and the zero after it.
Profile play(Move& m) {
  Profile p;
  Vm previous = Vm::Zero();
  for (int c = 0; c < m.periods(); ++c) {
    EXPECT_FALSE(m.done());
    const Vm v = m.next();
    p.setpoints.push_back(v);
    p.sum += v;
    p.peak = std::max(p.peak, v.cwiseAbs().maxCoeff());
    p.largest_change = std::max(p.largest_change, (v - previous).cwiseAbs().maxCoeff());
    previous = v;
  }
  EXPECT_TRUE(m.done());
  const Vm after = m.next();
  EXPECT_EQ(after, Vm::Zero());
  p.largest_change = std::max(p.largest_change, previous.cwiseAbs().maxCoeff());  // back to zero
  return p;
}

}  // namespace

// Seeded random moves of 1e-4 .. 2 rad under several limits: sum * tau is
// the displacement (to rounding), no set-point above the velocity limit, no
// change between periods (from and back to standstill included) above
// acceleration x tau.
TEST(JointMove, SetPointsAddUpToTheDisplacementWithinTheLimits) {
  Gaussian g(3);
  const double tau = 0.02;
  int planned = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const double vmax = 0.1 + 0.9 * g.uniform(), amax = 1.0 + 9.0 * g.uniform();
    const double scale = std::pow(10.0, -4.0 + 4.3 * g.uniform());  // 1e-4 .. 2 rad
    Vm from, to;
    for (int j = 0; j < kM; ++j) {
      from(j) = g.next();
      to(j) = from(j) + scale * (2.0 * g.uniform() - 1.0);
    }
    Move m;
    ASSERT_TRUE(m.plan(from, to, vmax, amax, tau)) << trial;
    ++planned;
    const Profile p = play(m);
    EXPECT_LE(((p.sum * tau) - (to - from)).cwiseAbs().maxCoeff(), 1e-12 * std::max(1.0, scale)) << trial;
    EXPECT_LE(p.peak, vmax * (1 + 1e-12)) << trial;
    EXPECT_LE(p.largest_change, amax * tau * (1 + 1e-12)) << trial;
    // Every joint follows the same shape: the set-points are proportional to
    // the joint's displacement.
    const int widest = [&] {
      int w = 0;
      for (int j = 1; j < kM; ++j)
        if (std::abs(to(j) - from(j)) > std::abs(to(w) - from(w))) w = j;
      return w;
    }();
    for (const Vm& v : p.setpoints)
      for (int j = 0; j < kM; ++j)
        EXPECT_NEAR(v(j) * (to(widest) - from(widest)), v(widest) * (to(j) - from(j)), 1e-12) << trial;
  }
  EXPECT_EQ(planned, 300);
}

// A move between design poses (0.06 rad at 0.5 rad/s and 5 rad/s^2, 20 ms):
// a triangle of about ten periods, as joint_move.hpp says; a long move (2 rad) reaches the velocity
// limit (the plan is not needlessly slow: within 5 % of it).
TEST(JointMove, TypicalAndLongMoves) {
  Move m;
  ASSERT_TRUE(m.plan(Vm::Zero(), Vm::Constant(0.06), 0.5, 5.0, 0.02));
  std::printf("0.06 rad: %d periods\n", m.periods());
  EXPECT_GE(m.periods(), 8);
  EXPECT_LE(m.periods(), 14);
  (void)play(m);
  ASSERT_TRUE(m.plan(Vm::Zero(), Vm::Constant(2.0), 0.5, 5.0, 0.02));
  const Profile p = play(m);
  std::printf("2 rad: %d periods, peak %.4f rad/s\n", m.periods(), p.peak);
  EXPECT_GE(p.peak, 0.95 * 0.5);
  EXPECT_LE(m.periods() * 0.02, 2.0 / 0.5 + 0.5);  // 4 s at the limit plus the ramps
}

// A drive that integrates its set-point behind a first-order lag ends at
// the target too (the lag delays the motion, it keeps its integral).
TEST(JointMove, ALaggingDriveEndsAtTheTarget) {
  const Vm from = Vm::Constant(0.2), to = (Vm() << 0.25, 0.15, 0.2, 0.3, 0.2, 0.17).finished();
  Move m;
  ASSERT_TRUE(m.plan(from, to, 0.5, 5.0, 0.02));
  const double alpha = 1.0 - std::exp(-0.02 / 0.03);
  Vm q = from, v = Vm::Zero();
  for (int c = 0; c < m.periods() + 60; ++c) {
    v += alpha * (m.next() - v);
    q += 0.02 * v;
  }
  EXPECT_LE((q - to).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(JointMove, ZeroDisplacementGivesNoPeriod) {
  Move m;
  const Vm q = Vm::Constant(0.3);
  ASSERT_TRUE(m.plan(q, q, 0.5, 5.0, 0.02));
  EXPECT_EQ(m.periods(), 0);
  EXPECT_TRUE(m.done());
  EXPECT_EQ(m.next(), Vm::Zero());
}

// Non-finite input, limits <= 0 (or NaN) and a move longer than kMaxPeriods
// are refused: plan() returns false and nothing is planned (a move planned
// before is dropped).
TEST(JointMoveRejects, NonFiniteInputOrImpossibleLimits) {
  const Vm a = Vm::Zero(), b = Vm::Constant(0.05);
  auto refused = [](Move& m) {
    EXPECT_EQ(m.periods(), 0);
    EXPECT_TRUE(m.done());
    EXPECT_EQ(m.next(), Vm::Zero());
  };
  Vm nan_to = b;
  nan_to(2) = NAN;
  Vm inf_from = a;
  inf_from(4) = INFINITY;
  struct Case {
    Vm from, to;
    double v, acc, tau;
  };
  const Case cases[] = {{a, nan_to, 0.5, 5, 0.02},   {inf_from, b, 0.5, 5, 0.02},  {a, b, 0, 5, 0.02},
                        {a, b, -0.5, 5, 0.02},       {a, b, NAN, 5, 0.02},         {a, b, 0.5, 0, 0.02},
                        {a, b, 0.5, NAN, 0.02},      {a, b, 0.5, 5, 0},            {a, b, 0.5, 5, -0.02},
                        {a, b, 0.5, 5, NAN},         {a, Vm::Constant(1e3), 0.5, 5, 0.02}};
  for (const Case& c : cases) {
    Move m;
    ASSERT_TRUE(m.plan(a, b, 0.5, 5, 0.02));  // something planned before
    ASSERT_GT(m.periods(), 0);
    EXPECT_FALSE(m.plan(c.from, c.to, c.v, c.acc, c.tau)) << c.v << " " << c.acc << " " << c.tau;
    refused(m);
  }
}
