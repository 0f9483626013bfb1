// The probe's two-level designs (probe_design.hpp): sizes, balance,
// orthogonality, the Gray order of the moves, and the aliasing of each
// fractional factorial.
#include <cstdlib>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ilc/probe/probe_design.hpp"

using ilc::probe::DesignKind;
using Design6 = ilc::probe::ProbeDesign<6>;

namespace {

int column_dot(const Design6& d, int a, int b) {
  int s = 0;
  for (int p = 0; p < d.poses; ++p)
    s += d.signs[static_cast<std::size_t>(p)][static_cast<std::size_t>(a)] * d.signs[static_cast<std::size_t>(p)][static_cast<std::size_t>(b)];
  return s;
}
int sign(const Design6& d, int p, int j) { return d.signs[static_cast<std::size_t>(p)][static_cast<std::size_t>(j)]; }

// Column a equals the element-wise product of the columns in `of`, on every pose.
bool is_product(const Design6& d, int a, const std::vector<int>& of) {
  for (int p = 0; p < d.poses; ++p) {
    int prod = 1;
    for (int j : of) prod *= sign(d, p, j);
    if (sign(d, p, a) != prod) return false;
  }
  return true;
}
// Column a is, up to sign, the product of two other columns.
bool aliased_with_an_interaction(const Design6& d, int a) {
  for (int i = 0; i < 6; ++i)
    for (int j = i + 1; j < 6; ++j) {
      if (i == a || j == a) continue;
      const int dot = [&] {
        int s = 0;
        for (int p = 0; p < d.poses; ++p) s += sign(d, p, a) * sign(d, p, i) * sign(d, p, j);
        return s;
      }();
      if (std::abs(dot) == d.poses) return true;
    }
  return false;
}

}  // namespace

TEST(ProbeDesign, SizesAndLevels) {
  const Design6 ff = Design6::make(DesignKind::kFractionalFactorial);
  const Design6 ff8 = Design6::make(DesignKind::kFractionalFactorial8);
  const Design6 oat = Design6::make(DesignKind::kOneAtATime);
  EXPECT_EQ(ff.poses, 16);
  EXPECT_EQ(ff8.poses, 8);
  EXPECT_EQ(oat.poses, 12);
  EXPECT_EQ(Design6::kMaxPoses, 16);
  for (const Design6* d : {&ff, &ff8}) {
    std::set<std::vector<int>> distinct;
    for (int p = 0; p < d->poses; ++p) {
      std::vector<int> row;
      for (int j = 0; j < 6; ++j) {
        EXPECT_EQ(std::abs(sign(*d, p, j)), 1) << p << " " << j;  // every joint moves in every pose
        row.push_back(sign(*d, p, j));
      }
      distinct.insert(row);
    }
    EXPECT_EQ(static_cast<int>(distinct.size()), d->poses);
  }
  // One at a time: +delta then -delta of joint j, nothing else.
  for (int j = 0; j < 6; ++j)
    for (int k = 0; k < 6; ++k) {
      EXPECT_EQ(sign(oat, 2 * j, k), k == j ? 1 : 0);
      EXPECT_EQ(sign(oat, 2 * j + 1, k), k == j ? -1 : 0);
    }
  EXPECT_EQ(std::string(ilc::probe::to_string(DesignKind::kFractionalFactorial)), "fractional-factorial");
  EXPECT_EQ(std::string(ilc::probe::to_string(DesignKind::kFractionalFactorial8)), "fractional-factorial-8");
  EXPECT_EQ(std::string(ilc::probe::to_string(DesignKind::kOneAtATime)), "one-at-a-time");
}

// Balanced (every column sums to zero) and orthogonal (s_i . s_j = 0, i != j):
// the least-squares fit separates the joints. The diagonal is the number of
// poses that move the joint: 16 or 8 for the factorials, 2 one at a time.
TEST(ProbeDesign, ColumnsAreBalancedAndOrthogonal) {
  for (const DesignKind kind : {DesignKind::kFractionalFactorial, DesignKind::kFractionalFactorial8, DesignKind::kOneAtATime}) {
    const Design6 d = Design6::make(kind);
    for (int a = 0; a < 6; ++a) {
      int sum = 0;
      for (int p = 0; p < d.poses; ++p) sum += sign(d, p, a);
      EXPECT_EQ(sum, 0) << ilc::probe::to_string(kind) << " column " << a;
      for (int b = 0; b < 6; ++b)
        EXPECT_EQ(column_dot(d, a, b), a == b ? (kind == DesignKind::kOneAtATime ? 2 : d.poses) : 0)
            << ilc::probe::to_string(kind) << " columns " << a << ", " << b;
    }
  }
}

// The moves between consecutive poses are short: in Gray order one of the
// base joints flips and the generated ones follow their products, so at most
// three joints change (one at a time: at most two).
TEST(ProbeDesign, ConsecutivePosesDifferInAtMostThreeJoints) {
  for (const DesignKind kind : {DesignKind::kFractionalFactorial, DesignKind::kFractionalFactorial8, DesignKind::kOneAtATime}) {
    const Design6 d = Design6::make(kind);
    int worst = 0;
    for (int p = 1; p < d.poses; ++p) {
      int changed = 0;
      for (int j = 0; j < 6; ++j) changed += sign(d, p, j) != sign(d, p - 1, j) ? 1 : 0;
      EXPECT_LE(changed, 3) << ilc::probe::to_string(kind) << " pose " << p;
      EXPECT_GE(changed, 1);
      worst = std::max(worst, changed);
    }
    EXPECT_EQ(worst, kind == DesignKind::kOneAtATime ? 2 : 3) << ilc::probe::to_string(kind);
    // In the factorials exactly one base joint flips per move.
    const int base = kind == DesignKind::kFractionalFactorial ? 4 : (kind == DesignKind::kFractionalFactorial8 ? 3 : 0);
    for (int p = 1; base > 0 && p < d.poses; ++p) {
      int flipped = 0;
      for (int j = 0; j < base; ++j) flipped += sign(d, p, j) != sign(d, p - 1, j) ? 1 : 0;
      EXPECT_EQ(flipped, 1) << ilc::probe::to_string(kind) << " pose " << p;
    }
  }
}

// 2^(6-2): joints 5 and 6 are the products 1x2x3 and 2x3x4 (resolution IV):
// no joint's column is (up to sign) the product of two others, so no main
// effect is aliased with a two-joint interaction.
TEST(ProbeDesign, SixteenPoseDesignIsResolutionFour) {
  const Design6 d = Design6::make(DesignKind::kFractionalFactorial);
  EXPECT_TRUE(is_product(d, 4, {0, 1, 2}));
  EXPECT_TRUE(is_product(d, 5, {1, 2, 3}));
  for (int a = 0; a < 6; ++a) EXPECT_FALSE(aliased_with_an_interaction(d, a)) << a;
}

// 2^(6-3): joints 4, 5, 6 are the products 1x2, 1x3, 2x3 (resolution III):
// every main effect is aliased with a two-joint interaction, e.g. joint 4's
// column is joint 1's times joint 2's, and joint 1's is joint 4's times
// joint 2's. (jacobian_regression's tests show what that does to a fit.)
TEST(ProbeDesign, EightPoseDesignAliasesMainEffectsWithInteractions) {
  const Design6 d = Design6::make(DesignKind::kFractionalFactorial8);
  EXPECT_TRUE(is_product(d, 3, {0, 1}));
  EXPECT_TRUE(is_product(d, 4, {0, 2}));
  EXPECT_TRUE(is_product(d, 5, {1, 2}));
  EXPECT_TRUE(is_product(d, 0, {3, 1}));
  for (int a = 0; a < 6; ++a) EXPECT_TRUE(aliased_with_an_interaction(d, a)) << a;
}

// For another number of joints the factorials fall back to one at a time;
// the designs are compile-time constants.
TEST(ProbeDesign, OtherJointCountsFallBackToOneAtATime) {
  constexpr auto d = ilc::probe::ProbeDesign<3>::make(DesignKind::kFractionalFactorial);
  static_assert(d.poses == 6);
  static_assert(ilc::probe::ProbeDesign<3>::kMaxPoses == 16);
  static_assert(ilc::probe::ProbeDesign<9>::kMaxPoses == 18);
  EXPECT_EQ(d.signs[2][1], 1);
  EXPECT_EQ(d.signs[3][1], -1);
  EXPECT_EQ(d.signs[3][0], 0);
}
