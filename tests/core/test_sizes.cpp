// Storage is fixed and sizeof equals the documented formulas:
//   table      (K + 1) * (n + nL + nLm) * (1 + kernel state) * sizeof(S)
//              + (K + 1) * sizeof(Slot), rounded up to alignof(S)   (local_network_table.hpp)
//   bounds     K * 2 * Pattern::kCount * sizeof(S)                  (parameter_bounds.hpp)
//   trajectory K * n * sizeof(S) + K flag bytes, rounded up to alignof(S)
// and the model / data split adds only a small fixed part to them.
#include <cstdio>

#include <gtest/gtest.h>

#include "ilc/core/ilc.hpp"

namespace {

constexpr std::size_t round_up(std::size_t n, std::size_t a) { return (n + a - 1) / a * a; }

template <typename S, int N, int M, int K, typename Kernel, typename Pattern>
void check_formula() {
  using C = ilc::IlcController<S, N, M, K, ilc::TaylorBasis<S, N>, Kernel, Pattern>;
  using Model = typename C::Model;
  using Data = typename C::Data;
  constexpr int L = N + 1;
  constexpr std::size_t weights = N + N * L + N * L * M;
  constexpr std::size_t row_bytes = weights * (1 + Kernel::kStatePerElement) * sizeof(S);
  using Slot = typename C::Table::Slot;
  EXPECT_EQ(sizeof(Slot), K < 255 ? 1u : (K < 65535 ? 2u : 4u));
  EXPECT_EQ(sizeof(typename C::Table), round_up((K + 1) * row_bytes + (K + 1) * sizeof(Slot), alignof(S)));
  EXPECT_EQ(C::table_bytes(), K * row_bytes);  // the learned rows (what table_hash covers)
  EXPECT_EQ(sizeof(typename C::Bounds), K * 2 * Pattern::kCount * sizeof(S));
  EXPECT_EQ(C::bounds_bytes(), sizeof(typename C::Bounds));
  EXPECT_EQ(sizeof(typename C::Trajectory), round_up(K * N * sizeof(S) + K, alignof(S)));
  // Per row: the decreasing-gain count and the trial's xdot_d_hat increments
  // (n scalars, IlcData::trial_increments_ for the trial filter, stored
  // whether or not trial_filter_hz is used: the size is a compile-time formula).
  EXPECT_EQ(C::per_row_state_bytes(), K * sizeof(std::uint16_t) + K * N * sizeof(S));
  EXPECT_EQ(C::history_bytes(), (ilc::kMaxLearningLead + 2) * (M + L + N) * sizeof(S));
  // The model is its two tables plus the parameters (ilc_model.hpp: sizeof
  // IlcModelParams + sizeof BasisParams) and a few derived words (K1 + K2 per
  // coordinate, two ints, two flags, padding). It was bounded by a flat
  // 256 B + 2 n sizeof(S) for the parameters, which the two scalars added in
  // df6418d (one_step_ahead_correction, trial_filter_hz) exceeded by 8 B; the
  // documented formula is the bound now.
  const std::size_t model_tables = sizeof(typename C::Bounds) + sizeof(typename C::Trajectory);
  const std::size_t params = sizeof(typename Model::StoredParams) + sizeof(typename Model::BasisParams);
  EXPECT_GE(sizeof(Model), model_tables + sizeof(typename Model::StoredParams));
  EXPECT_LE(sizeof(Model), model_tables + params + N * sizeof(S) + 32);
  // The data is the table, the per-row state and the history plus the
  // training bookkeeping, e_delta(k-1) (n) and dq(k-1) (m, the joint-space signal).
  const std::size_t data_tables = sizeof(typename C::Table) + C::per_row_state_bytes() + C::history_bytes();
  EXPECT_GE(sizeof(Data), data_tables);
  EXPECT_LE(sizeof(Data), data_tables + 128 + (M + N) * sizeof(S));
  // The controller is one of each and a copy of the user's parameters.
  EXPECT_GE(sizeof(C), sizeof(Model) + sizeof(Data));
  EXPECT_LE(sizeof(C), sizeof(Model) + sizeof(Data) + sizeof(typename C::Params) + 16);
}

}  // namespace

TEST(Sizes, FormulasHold) {
  using ilc::AllElementsBounded;
  using ilc::JacobianTermBounded;
  check_formula<double, 8, 6, 251, ilc::ConstantKernel<double>, AllElementsBounded<8, 6, 9>>();
  check_formula<float, 8, 6, 251, ilc::ConstantKernel<float>, AllElementsBounded<8, 6, 9>>();
  check_formula<float, 8, 6, 251, ilc::ConstantKernel<float>, JacobianTermBounded<8, 6, 9>>();
  check_formula<double, 8, 6, 251, ilc::FirstOrderKernel<double>, JacobianTermBounded<8, 6, 9>>();
  check_formula<float, 2, 2, 17, ilc::FirstOrderKernel<float>, AllElementsBounded<2, 2, 3>>();
  check_formula<double, 3, 5, 40, ilc::ConstantKernel<double>, AllElementsBounded<3, 5, 4>>();
  check_formula<float, 8, 6, 300, ilc::ConstantKernel<float>, JacobianTermBounded<8, 6, 9>>();  // 2-byte slots
}

TEST(Sizes, JacobianPatternListsTheConstantTermOfEveryInputMatrixRow) {
  using P = ilc::JacobianTermBounded<8, 6, 9>;
  using Layout = ilc::LocalNetworkLayout<8, 6, 9>;
  static_assert(ilc::valid_bound_pattern<P, Layout::kWeights>());
  EXPECT_EQ(P::kCount, 48);
  for (int l = 0; l < 8; ++l)
    for (int c = 0; c < 6; ++c) EXPECT_EQ(P::element(l * 6 + c), Layout::wl_offset(l) + c * 9);  // W_l(0, c)
}

// The paper's sizes in float (n = 8, m = 6, L = 9) and the largest K whose
// RAM fits a 192 KB Cortex-M4 part with a 16 KB stack, found at compile time
// from the sizeof of every K in a range.
namespace {

template <int K>
using PaperFloat = ilc::vs::IlcNn<float, K>;

// The RAM a part needs for K samples: the whole controller (the M4 example:
// model built at run time, in RAM), or the data alone (the model in flash).
template <int K, bool kModelInFlash>
constexpr std::size_t ram_bytes() {
  if constexpr (kModelInFlash) {
    return sizeof(typename PaperFloat<K>::Data);
  } else {
    return sizeof(PaperFloat<K>);
  }
}

// The largest K in [K, Hi] with ram_bytes<K>() <= budget (K - 1 if none).
template <int K, int Hi, bool kModelInFlash>
constexpr int largest_fitting(std::size_t budget) {
  if constexpr (K > Hi) {
    return Hi;
  } else {
    if (ram_bytes<K, kModelInFlash>() > budget) return K - 1;
    return largest_fitting<K + 1, Hi, kModelInFlash>(budget);
  }
}

}  // namespace

TEST(Sizes, PaperSizesAndTheLargestTableThatFits192KB) {
  using Cd = ilc::vs::IlcNn<double>;
  using Cf = ilc::vs::IlcNn<float>;
  std::printf("paper sizes n=8 m=6 L=9 K=251, %d learned scalars per row, %d bounded\n", Cd::kWeights,
              Cf::Model::kBounded);
  std::printf("  double: table %zu B (storage %zu B), bounds %zu B, trajectory %zu B; model %zu B, data %zu B, "
              "controller %zu B\n",
              Cd::table_bytes(), sizeof(Cd::Table), Cd::bounds_bytes(), Cd::trajectory_bytes(), sizeof(Cd::Model),
              sizeof(Cd::Data), sizeof(Cd));
  std::printf("  float : table %zu B (storage %zu B), bounds %zu B, trajectory %zu B; model %zu B, data %zu B, "
              "controller %zu B\n",
              Cf::table_bytes(), sizeof(Cf::Table), Cf::bounds_bytes(), Cf::trajectory_bytes(), sizeof(Cf::Model),
              sizeof(Cf::Data), sizeof(Cf));
  std::printf("  broyden double %zu B, float %zu B\n", sizeof(ilc::vs::Broyden<double>), sizeof(ilc::vs::Broyden<float>));
  EXPECT_EQ(Cd::kWeights, 512);
  EXPECT_EQ(Cd::table_bytes(), 251u * 512u * 8u);
  EXPECT_EQ(Cf::table_bytes(), 251u * 512u * 4u);
  EXPECT_EQ(Cf::bounds_bytes(), 251u * 2u * 48u * 4u);  // only the 48 Jacobian elements: 96 384 B
  // The paper's controller in float: 514 kB of table (and one spare row), 104 kB of model.
  EXPECT_LT(sizeof(Cf::Data), 520u * 1024u);
  EXPECT_LT(sizeof(Cf::Model), 106u * 1024u);

  // 192 KB of RAM, 16 KB of it stack, 128 B for the image's own .data/.bss.
  constexpr std::size_t budget = 192 * 1024 - 16 * 1024 - 128;
  constexpr int k_ram = largest_fitting<40, 160, false>(budget);
  constexpr int k_flash = largest_fitting<40, 160, true>(budget);
  static_assert(k_ram > 40 && k_ram < 160 && k_flash > k_ram && k_flash < 160);
  std::printf("  192 KB part, 16 KB stack: K <= %d (%.2f s at 20 ms) with the model in RAM, K <= %d (%.2f s) with the "
              "model in flash (%zu B of model)\n",
              k_ram, 0.02 * (k_ram - 1), k_flash, 0.02 * (k_flash - 1), sizeof(PaperFloat<k_flash>::Model));
  // Per sample: a table row (2048 B), its slot (1 B), count (2 B) and trial
  // increments (8 floats, 32 B, for the trial filter); with the model in RAM
  // also x_d(k) and its flag (33 B) and the 48 bound pairs (384 B). The 32 B
  // per sample cost one sample of K on the 192 KB part: 70 / 85 (were 71 / 86).
  constexpr std::size_t flash_100 = ram_bytes<100, true>(), flash_104 = ram_bytes<104, true>();
  constexpr std::size_t ram_100 = ram_bytes<100, false>(), ram_104 = ram_bytes<104, false>();
  EXPECT_EQ(flash_104 - flash_100, 4u * (2048u + 1u + 2u + 32u));
  EXPECT_EQ(ram_104 - ram_100, 4u * (2048u + 1u + 2u + 32u + 33u + 384u));
}
