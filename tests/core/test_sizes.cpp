// Storage is fixed and sizeof equals the documented formulas:
//   table      (K + 1) * (n + nL + nLm) * (1 + kernel state) * sizeof(S)
//              + (K + 1) * sizeof(Slot), rounded up to alignof(S)   (local_network_table.hpp)
//   bounds     K * 2 * Pattern::kCount * sizeof(S)                  (parameter_bounds.hpp)
//   trajectory K * n * sizeof(S) + K flag bytes, rounded up to alignof(S)
// and the model / data split adds only a small fixed part to them; the same
// formulas for the one-camera (n = 8) and the two-camera (n = 16) types of
// visual_servo.hpp, and for the Broyden baseline
//   Broyden    (2 K + 1) * n * m * sizeof(S) (bounds and estimate) + trajectory
//              + (n + m) * sizeof(S) + parameters and a few words.
#include <cstdio>
#include <type_traits>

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
  // The two-camera configuration (vs::two_camera: n = 16, L = 17, 96 bounded weights per row).
  check_formula<double, 16, 6, 251, ilc::ConstantKernel<double>, JacobianTermBounded<16, 6, 17>>();
  check_formula<float, 16, 6, 251, ilc::ConstantKernel<float>, JacobianTermBounded<16, 6, 17>>();
}

namespace {

// The Broyden baseline: the estimate and the K bound pairs of n x m, the
// desired trajectory, x(k-1) and q(k-1), then the parameters, the last
// summary and four words (broyden_controller.hpp's members).
template <typename S, int N, int M, int K>
void check_broyden_formula() {
  using B = ilc::BroydenController<S, N, M, K>;
  const std::size_t tables = (2 * K + 1) * std::size_t{N} * M * sizeof(S) +
                             round_up(K * N * sizeof(S) + K, alignof(S)) + (N + M) * sizeof(S);
  EXPECT_EQ(sizeof(ilc::DesiredTrajectory<S, N, K>), round_up(K * N * sizeof(S) + K, alignof(S)));
  EXPECT_GE(sizeof(B), tables + sizeof(typename B::Params));
  EXPECT_LE(sizeof(B), tables + sizeof(typename B::Params) + sizeof(typename B::Summary) + 32);
}

}  // namespace

TEST(Sizes, BroydenFormulaHolds) {
  check_broyden_formula<double, 8, 6, 251>();
  check_broyden_formula<float, 8, 6, 251>();
  check_broyden_formula<double, 16, 6, 251>();
  check_broyden_formula<float, 16, 6, 251>();
  check_broyden_formula<double, 3, 2, 20>();
}

namespace {

template <int N, int M, int L = N + 1>
void check_jacobian_pattern() {
  using P = ilc::JacobianTermBounded<N, M, L>;
  using Layout = ilc::LocalNetworkLayout<N, M, L>;
  static_assert(ilc::valid_bound_pattern<P, Layout::kWeights>());
  EXPECT_EQ(P::kCount, N * M);
  for (int l = 0; l < N; ++l)
    for (int c = 0; c < M; ++c) EXPECT_EQ(P::element(l * M + c), Layout::wl_offset(l) + c * L);  // W_l(0, c)
}

}  // namespace

TEST(Sizes, JacobianPatternListsTheConstantTermOfEveryInputMatrixRow) {
  check_jacobian_pattern<8, 6>();  // vs::JacobianBounds: 48 elements
  check_jacobian_pattern<16, 6>();  // vs::two_camera::TaylorJacobianBounds: 96 elements
  check_jacobian_pattern<16, 6, 1>();  // vs::two_camera::JacobianBounds (L = 1): 96 elements
  check_jacobian_pattern<8, 6, 1>();   // vs::ConstantBasisJacobianBounds: 48 elements
  static_assert(ilc::vs::JacobianBounds::kCount == 48 && ilc::vs::ConstantBasisJacobianBounds::kCount == 48 &&
                ilc::vs::two_camera::JacobianBounds::kCount == 96 &&
                ilc::vs::two_camera::TaylorJacobianBounds::kCount == 96);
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

// The two-camera configuration (vs::two_camera: n = 16, m = 6, K = 251) by the
// same formulas, kWeights = n + n L + n L m, for both bases:
//   IlcNn (constant basis, L = 1, the application's): 16 + 16 + 96 = 128 per
//     row, 2 times the one-camera constant basis' 8 + 8 + 48 = 64 and a
//     quarter of the one-camera paper controller's 512;
//   IlcNnTaylor (first-order basis, L = 17): 16 + 16 * 17 + 16 * 17 * 6 =
//     1920 per row (3.75 times the one-camera 512: the n L m term grows with
//     n^2 through L = n + 1).
// Both bound the 96 W_l(0, c). The figures are printed, and the parts that
// are pure products are checked as numbers.
namespace {

template <typename Cd, typename Cf>
void print_sizes(const char* name) {
  std::printf("%s n=%d m=%d L=%d K=%d, %d learned scalars per row, %d bounded\n", name, Cd::kN, Cd::kM, Cd::kL,
              Cd::kK, Cd::kWeights, Cf::Model::kBounded);
  std::printf("  double: table %zu B (storage %zu B), bounds %zu B, trajectory %zu B; model %zu B, data %zu B, "
              "controller %zu B\n",
              Cd::table_bytes(), sizeof(typename Cd::Table), Cd::bounds_bytes(), Cd::trajectory_bytes(),
              sizeof(typename Cd::Model), sizeof(typename Cd::Data), sizeof(Cd));
  std::printf("  float : table %zu B (storage %zu B), bounds %zu B, trajectory %zu B; model %zu B, data %zu B, "
              "controller %zu B\n",
              Cf::table_bytes(), sizeof(typename Cf::Table), Cf::bounds_bytes(), Cf::trajectory_bytes(),
              sizeof(typename Cf::Model), sizeof(typename Cf::Data), sizeof(Cf));
}

}  // namespace

TEST(Sizes, TwoCameraSizes) {
  namespace tc = ilc::vs::two_camera;
  using Cd = tc::IlcNn<double>;
  using Cf = tc::IlcNn<float>;
  using Td = tc::IlcNnTaylor<double>;
  using Tf = tc::IlcNnTaylor<float>;
  static_assert(Cd::kN == 16 && Cd::kM == 6 && Cd::kL == 1 && Cd::kK == 251);
  static_assert(Td::kN == 16 && Td::kM == 6 && Td::kL == 17 && Td::kK == 251);
  static_assert(std::is_same_v<Cf::Model, tc::IlcNnModel<float>> && std::is_same_v<Cf::Data, tc::IlcNnData<float>>);
  static_assert(std::is_same_v<Tf::Model, tc::IlcNnTaylorModel<float>> &&
                std::is_same_v<Tf::Data, tc::IlcNnTaylorData<float>>);
  print_sizes<Cd, Cf>("two-camera sizes, constant basis (IlcNn):");
  print_sizes<Td, Tf>("two-camera sizes, first-order basis (IlcNnTaylor):");
  print_sizes<ilc::vs::IlcNnConstantBasis<double>, ilc::vs::IlcNnConstantBasis<float>>(
      "one-camera sizes, constant basis (IlcNnConstantBasis):");
  std::printf("  broyden double %zu B, float %zu B\n", sizeof(tc::Broyden<double>), sizeof(tc::Broyden<float>));

  // The constant basis: 128 weights a row.
  EXPECT_EQ(Cd::kWeights, 128);
  EXPECT_EQ(ilc::vs::IlcNnConstantBasis<double>::kWeights, 64);
  EXPECT_EQ(Cf::Model::kBounded, 96);
  EXPECT_EQ(sizeof(Cd::Table), 252u * 128u * 8u + 256u);  // 252 rows, 252 one-byte slots (padded to 8)
  EXPECT_EQ(sizeof(Cf::Table), 252u * 128u * 4u + 252u);
  EXPECT_EQ(Cd::table_bytes(), 251u * 128u * 8u);       // 257 024 B
  EXPECT_EQ(Cf::table_bytes(), 251u * 128u * 4u);       // 128 512 B
  EXPECT_EQ(Cd::bounds_bytes(), 251u * 2u * 96u * 8u);  // 385 536 B: the same 96 bounded weights
  EXPECT_EQ(Cf::bounds_bytes(), 251u * 2u * 96u * 4u);  // 192 768 B
  EXPECT_EQ(Cf::trajectory_bytes(), 251u * 16u * 4u);   // x_d(k); the K flag bytes are storage only
  EXPECT_EQ(Cf::per_row_state_bytes(), 251u * (2u + 16u * 4u));

  // The first-order basis: 1920 weights a row.
  EXPECT_EQ(Td::kWeights, 1920);
  EXPECT_EQ(Tf::Model::kBounded, 96);
  EXPECT_EQ(sizeof(Td::Table), 252u * 1920u * 8u + 256u);
  EXPECT_EQ(sizeof(Tf::Table), 252u * 1920u * 4u + 252u);
  EXPECT_EQ(Td::table_bytes(), 251u * 1920u * 8u);      // 3 855 360 B
  EXPECT_EQ(Tf::table_bytes(), 251u * 1920u * 4u);      // 1 927 680 B
  EXPECT_EQ(Td::bounds_bytes(), 251u * 2u * 96u * 8u);
  EXPECT_EQ(Tf::bounds_bytes(), 251u * 2u * 96u * 4u);
  EXPECT_EQ(Tf::trajectory_bytes(), 251u * 16u * 4u);
  EXPECT_EQ(Tf::per_row_state_bytes(), 251u * (2u + 16u * 4u));
  // The model (bounds on the same 96 weights, x_d, parameters) is the same size for both bases;
  // the data differ mostly by the table.
  EXPECT_EQ(sizeof(Td::Model), sizeof(Cd::Model));
  EXPECT_GE(sizeof(Td::Data) - sizeof(Cd::Data), sizeof(Td::Table) - sizeof(Cd::Table));

  // Broyden: 8 more feature rows in the estimate and the 2 K bounds, in x_d(k) and in x(k-1);
  // (2 K + 1) 8 m + K 8 + 8 floats = 96 576 + 8 032 + 32 B.
  EXPECT_EQ(sizeof(tc::Broyden<float>) - sizeof(ilc::vs::Broyden<float>),
            (2u * 251u + 1u) * 8u * 6u * 4u + 251u * 8u * 4u + 8u * 4u);
}
