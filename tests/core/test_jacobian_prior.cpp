// The paper's prior of the input matrix (core/include/ilc/core/jacobian_prior.hpp): hand
// values, the sign of zero, compile-time use, and the row it fills.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>

#include "ilc/core/jacobian_prior.hpp"

namespace {

TEST(JacobianPrior, BoundsAreTheElementPlusMinusTheFractionOfItsMagnitude) {
  const ilc::ElementPrior<double> p = ilc::paper_element_prior(-4.0, 0.5);
  EXPECT_EQ(p.lower, -6.0);
  EXPECT_EQ(p.upper, -2.0);
  EXPECT_EQ(p.start, -6.0);  // the paper starts at the lower bound
  const ilc::ElementPrior<float> q = ilc::paper_element_prior(3.0f, 0.25f);
  EXPECT_EQ(q.lower, 2.25f);
  EXPECT_EQ(q.upper, 3.75f);
  // The same bits as j -+ f * fabs(j), the formula it replaced.
  for (const double j : {1e-9, -7.25e3, 0.123456789, -0.987654321}) {
    const auto r = ilc::paper_element_prior(j, 0.5);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(r.lower), std::bit_cast<std::uint64_t>(j - 0.5 * std::fabs(j)));
    EXPECT_EQ(std::bit_cast<std::uint64_t>(r.upper), std::bit_cast<std::uint64_t>(j + 0.5 * std::fabs(j)));
  }
}

TEST(JacobianPrior, ZeroOfEitherSignGivesAPositiveZeroMargin) {
  for (const float j : {0.0f, -0.0f}) {
    const auto p = ilc::paper_element_prior(j, 0.5f);
    // as fabs would: margin +0, so j - 0 and j + 0 (IEEE: -0 - +0 = -0, -0 + +0 = +0)
    EXPECT_EQ(std::bit_cast<std::uint32_t>(p.lower), std::bit_cast<std::uint32_t>(j - 0.5f * std::fabs(j)));
    EXPECT_EQ(std::bit_cast<std::uint32_t>(p.upper), std::bit_cast<std::uint32_t>(j + 0.5f * std::fabs(j)));
  }
}

TEST(JacobianPrior, UsableAtCompileTime) {
  constexpr ilc::ElementPrior<float> p = ilc::paper_element_prior(-2.0f, 0.5f);
  static_assert(p.lower == -3.0f && p.upper == -1.0f && p.start == -3.0f);
  SUCCEED();
}

TEST(JacobianPrior, SetInputMatrixFillsOnlyTheConstantTermOfW_l) {
  using Row = ilc::RowWeights<double, 2, 3, 4>;
  Row r = Row::constant(7.0);
  ilc::set_input_matrix(r, [](int l, int c) { return 10.0 * l + c; });
  for (int l = 0; l < 2; ++l)
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(r.W_l[static_cast<std::size_t>(l)](0, c), 10.0 * l + c);
      for (int j = 1; j < 4; ++j) EXPECT_EQ(r.W_l[static_cast<std::size_t>(l)](j, c), 7.0);  // J' terms untouched
    }
  EXPECT_EQ(r.xdot_d_hat(0), 7.0);
  EXPECT_EQ(r.W_f(1, 2), 7.0);
}

}  // namespace
