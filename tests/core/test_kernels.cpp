// Learning kernels: each kernel's recursion equals its accumulation
// sum_{j<=i} F(i-j) y(j), and the positive-real conditions are enforced.
#include <cmath>
#include <complex>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "ilc/core/constant_kernel.hpp"
#include "ilc/core/first_order_kernel.hpp"

namespace {

template <typename Kernel>
double run_recursion(const typename Kernel::Params& p, const std::vector<double>& y) {
  double acc = 0;
  double state[Kernel::kStatePerElement > 0 ? Kernel::kStatePerElement : 1] = {0};
  for (double v : y) {
    acc += Kernel::increment(p, v, state);
    Kernel::advance(state, v);
  }
  return acc;
}

double convolution(const std::vector<double>& y, double (*F)(int, double, double), double k, double a) {
  const int i = static_cast<int>(y.size()) - 1;
  double s = 0;
  for (int j = 0; j <= i; ++j) s += F(i - j, k, a) * y[j];
  return s;
}

double f_constant(int, double k, double) { return k; }
double f_first_order(int n, double k, double a) { return n == 0 ? k : k * (1 - a); }

std::vector<double> random_signal(unsigned seed, int n) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> d(-1, 1);
  std::vector<double> y(n);
  for (auto& v : y) v = d(gen);
  return y;
}

}  // namespace

TEST(ConstantKernel, RecursionEqualsAccumulation) {
  ilc::ConstantKernel<double>::Params p{10.0};
  for (int n = 1; n <= 40; n += 13) {
    const auto y = random_signal(n, n);
    EXPECT_NEAR(run_recursion<ilc::ConstantKernel<double>>(p, y), convolution(y, f_constant, 10.0, 0), 1e-12);
  }
  EXPECT_EQ(ilc::ConstantKernel<double>::f0(p), 10.0);
}

TEST(FirstOrderKernel, RecursionEqualsAccumulation) {
  for (double a : {-0.9, -0.3, 0.0, 0.5, 0.95}) {
    ilc::FirstOrderKernel<double>::Params p{2.0, a};
    ASSERT_TRUE(ilc::FirstOrderKernel<double>::valid(p));
    const auto y = random_signal(7, 30);
    EXPECT_NEAR(run_recursion<ilc::FirstOrderKernel<double>>(p, y), convolution(y, f_first_order, 2.0, a), 1e-12)
        << a;
  }
}

TEST(FirstOrderKernel, ZeroAtZeroEqualsConstantKernel) {
  const auto y = random_signal(3, 25);
  EXPECT_DOUBLE_EQ(run_recursion<ilc::FirstOrderKernel<double>>({3.0, 0.0}, y),
                   run_recursion<ilc::ConstantKernel<double>>({3.0}, y));
}

// Re F(e^{jw}) = k (1 + a) / 2 for w != 0: positive real iff a > -1 (k > 0).
TEST(FirstOrderKernel, PositiveRealPartMatchesTheDocumentedFormula) {
  for (double a : {-0.9, 0.0, 0.7}) {
    for (double w = 0.1; w < 3.14; w += 0.5) {
      const std::complex<double> z = std::polar(1.0, w);
      const std::complex<double> F = 2.0 * (1.0 - a / z) / (1.0 - 1.0 / z);
      EXPECT_NEAR(F.real(), 2.0 * (1 + a) / 2, 1e-12);
    }
  }
}

TEST(Kernels, ValidityConditions) {
  using FO = ilc::FirstOrderKernel<double>;
  EXPECT_FALSE(FO::valid({1.0, -1.0}));
  EXPECT_FALSE(FO::valid({1.0, 1.0}));
  EXPECT_FALSE(FO::valid({-1.0, 0.0}));
  EXPECT_FALSE(FO::valid({NAN, 0.0}));
  EXPECT_FALSE(FO::valid({1.0, NAN}));
  EXPECT_TRUE(FO::valid({0.0, 0.0}));
  using CK = ilc::ConstantKernel<double>;
  EXPECT_FALSE(CK::valid({-0.1}));
  EXPECT_FALSE(CK::valid({INFINITY}));
  EXPECT_TRUE(CK::valid({10.0}));
}

// Lemma 2: for a constant unknown a, sum_i y(i) (a - sum_j F(i-j) y(j)) stays
// bounded when y is driven by the mismatch itself (y(i) = a - estimate): the
// accumulation learns a and the sum converges.
TEST(Kernels, Lemma2AccumulationIsBounded) {
  for (double zero : {0.0, 0.5, -0.5}) {
    ilc::FirstOrderKernel<double>::Params p{0.3, zero};
    double est = 0, state = 0, sum = 0;
    const double a = 1.7;
    double sum_at_100 = 0;
    for (int i = 0; i < 400; ++i) {
      const double y = a - est;
      const double next = est + ilc::FirstOrderKernel<double>::increment(p, y, &state);
      ilc::FirstOrderKernel<double>::advance(&state, y);
      est = next;
      sum += y * (a - est);
      if (i == 100) sum_at_100 = sum;
    }
    EXPECT_NEAR(est, a, 1e-9);
    EXPECT_NEAR(sum, sum_at_100, 1e-6);  // converged: bounded
  }
}
