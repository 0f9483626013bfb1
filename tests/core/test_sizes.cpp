// Storage is fixed and sizeof equals the documented formulas:
//   table      K * (n + nL + nLm) * (1 + kernel state) * sizeof(S)
//   bounds     K * 2 * (n + nL + nLm) * sizeof(S)
//   trajectory K * n * sizeof(S) + K flag bytes, rounded up to alignof(S)
#include <cstdio>

#include <gtest/gtest.h>

#include "ilc/core/ilc.hpp"

namespace {
template <typename S, int N, int M, int K, typename Kernel>
void check_formula() {
  using C = ilc::IlcController<S, N, M, K, ilc::TaylorBasis<S, N>, Kernel>;
  constexpr int L = N + 1;
  constexpr std::size_t weights = N + N * L + N * L * M;
  EXPECT_EQ(sizeof(typename C::Table), K * weights * (1 + Kernel::kStatePerElement) * sizeof(S));
  EXPECT_EQ(sizeof(typename C::Bounds), K * 2 * weights * sizeof(S));
  EXPECT_EQ(sizeof(typename C::Trajectory), (K * N * sizeof(S) + K + alignof(S) - 1) / alignof(S) * alignof(S));
  EXPECT_EQ(C::table_bytes(), sizeof(typename C::Table));
  // The controller is its tables, the per-row schedule count and the
  // sample history, plus a small fixed part (parameters, training
  // bookkeeping, u(k-1), e_delta(k-1)).
  EXPECT_EQ(C::per_row_state_bytes(), K * sizeof(std::uint16_t));
  EXPECT_EQ(C::history_bytes(), (ilc::kMaxLearningLead + 2) * (M + L + N) * sizeof(S));
  const std::size_t tables = sizeof(typename C::Table) + sizeof(typename C::Bounds) + sizeof(typename C::Trajectory) +
                             C::per_row_state_bytes() + C::history_bytes();
  EXPECT_GE(sizeof(C), tables);
  EXPECT_LE(sizeof(C), tables + 512);
}
}  // namespace

TEST(Sizes, FormulasHold) {
  check_formula<double, 8, 6, 251, ilc::ConstantKernel<double>>();
  check_formula<float, 8, 6, 251, ilc::ConstantKernel<float>>();
  check_formula<double, 8, 6, 251, ilc::FirstOrderKernel<double>>();
  check_formula<float, 2, 2, 17, ilc::FirstOrderKernel<float>>();
  check_formula<double, 3, 5, 40, ilc::ConstantKernel<double>>();
}

TEST(Sizes, PaperSizesArePrinted) {
  // n = 8, m = 6, L = 9, K = 251 (the visual-servoing experiment).
  using Cd = ilc::vs::IlcNn<double>;
  using Cf = ilc::vs::IlcNn<float>;
  std::printf("paper sizes n=8 m=6 L=9 K=251, %d learned scalars per row\n", Cd::kWeights);
  std::printf("  double: table %zu B, bounds %zu B, trajectory %zu B, controller %zu B\n", Cd::table_bytes(),
              Cd::bounds_bytes(), Cd::trajectory_bytes(), sizeof(Cd));
  std::printf("  float : table %zu B, bounds %zu B, trajectory %zu B, controller %zu B\n", Cf::table_bytes(),
              Cf::bounds_bytes(), Cf::trajectory_bytes(), sizeof(Cf));
  std::printf("  broyden double %zu B, float %zu B\n", sizeof(ilc::vs::Broyden<double>), sizeof(ilc::vs::Broyden<float>));
  EXPECT_EQ(Cd::kWeights, 512);
  EXPECT_EQ(Cd::table_bytes(), 251u * 512u * 8u);
  EXPECT_EQ(Cf::table_bytes(), 251u * 512u * 4u);
}
