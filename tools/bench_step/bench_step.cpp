// ns per step() for the paper's sizes (n = 8, m = 6, L = 9, K = 251), float
// and double, ILC-NN and Broyden in the same run, and the same for the
// two-camera configuration (vs::two_camera, n = 16): BM_IlcStep16 the
// application's constant-basis IlcNn (L = 1), BM_IlcStep16Taylor the
// first-order IlcNnTaylor (L = 17), BM_BroydenStep16; and BM_IlcStepConstant,
// the one-camera constant basis (vs::IlcNnConstantBasis, L = 1), the like-for-
// like reference for BM_IlcStep16. tools/bench gives the ratios against the
// one-camera BM_IlcStep from one run.
//
// The measurements fed to the controllers are the desired trajectory plus a
// small fixed perturbation (inside Omega_M, so no trial is cut): step() does
// the same work whatever the data (no data-dependent loops), so this measures
// the per-sample cost a real loop pays. Trial boundaries (begin/end_trial)
// are excluded from the timing.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>

#include <benchmark/benchmark.h>

#include "ilc/core/visual_servo.hpp"

namespace {

constexpr int M = ilc::vs::kJoints;
constexpr int K = ilc::vs::kSamples;

template <typename S, int N>
Eigen::Matrix<S, N, 1> desired(int k) {
  Eigen::Matrix<S, N, 1> x;
  for (int j = 0; j < N; ++j) x(j) = S(1e-3 * std::sin(0.01 * k + j) + 2e-4 * j);
  return x;
}

template <typename S, int N>
Eigen::Matrix<S, N, M> jacobian(int k) {
  Eigen::Matrix<S, N, M> J;
  for (int r = 0; r < N; ++r)
    for (int c = 0; c < M; ++c) J(r, c) = S(5e-3 * std::cos(0.3 * r + 0.7 * c + 0.002 * k) + (r == c ? 4e-3 : 0.0));
  return J;
}

template <typename S, int N>
Eigen::Matrix<S, N, 1> measurement(int k) {
  Eigen::Matrix<S, N, 1> x = desired<S, N>(k);
  for (int j = 0; j < N; ++j) x(j) += S(2e-5 * std::sin(0.37 * k + 1.3 * j));
  return x;
}

template <typename C>
void ilc_step(benchmark::State& state) {
  using S = typename C::Scalar;
  constexpr int N = C::kN;
  auto c = std::make_unique<C>();
  typename C::Params p;
  p.eps_m = S(1);  // never cut: a full trial every time
  if (c->configure(p) != ilc::Status::kOk) state.SkipWithError("configure failed");
  for (int k = 0; k < K; ++k) {
    c->set_desired(k, desired<S, N>(k));
    const auto J = jacobian<S, N>(k);
    typename C::Row lo = C::Row::constant(-INFINITY), hi = C::Row::constant(INFINITY), w;
    for (int l = 0; l < N; ++l)
      for (int m = 0; m < M; ++m) {
        lo.W_l[l](0, m) = J(l, m) - S(0.5) * std::abs(J(l, m));
        hi.W_l[l](0, m) = J(l, m) + S(0.5) * std::abs(J(l, m));
        w.W_l[l](0, m) = lo.W_l[l](0, m);
      }
    c->set_row_bounds(k, lo, hi);
    c->set_row_weights(k, w);
  }
  std::array<Eigen::Matrix<S, N, 1>, K> xs;
  for (int k = 0; k < K; ++k) xs[k] = measurement<S, N>(k);
  typename C::StepOutput out;
  typename C::Summary summary;
  int k = 0;
  c->begin_trial();
  for (auto _ : state) {
    if (c->step(k, xs[k], out) != ilc::Status::kOk) {
      state.SkipWithError("step failed");
      break;
    }
    benchmark::DoNotOptimize(out.command.data());
    if (out.trial_finished) {
      state.PauseTiming();
      c->end_trial(summary);
      c->begin_trial();
      k = 0;
      state.ResumeTiming();
    } else {
      ++k;
    }
  }
  state.counters["table_bytes"] = static_cast<double>(C::table_bytes());
  state.counters["controller_bytes"] = static_cast<double>(sizeof(C));
}

template <typename B>
void broyden_step(benchmark::State& state) {
  using S = typename B::Scalar;
  constexpr int N = B::kN;
  auto b = std::make_unique<B>();
  typename B::Params p;
  p.eps_m = S(1);
  if (b->configure(p) != ilc::Status::kOk) state.SkipWithError("configure failed");
  for (int k = 0; k < K; ++k) {
    b->set_desired(k, desired<S, N>(k));
    const auto J = jacobian<S, N>(k);
    b->set_bounds(k, J - S(0.5) * J.cwiseAbs(), J + S(0.5) * J.cwiseAbs());
  }
  const auto J0 = jacobian<S, N>(0);
  b->set_jacobian(J0 - S(0.5) * J0.cwiseAbs());
  std::array<Eigen::Matrix<S, N, 1>, K> xs;
  std::array<Eigen::Matrix<S, M, 1>, K> qs;
  for (int k = 0; k < K; ++k) {
    xs[k] = measurement<S, N>(k);
    for (int j = 0; j < M; ++j) qs[k](j) = S(0.01 * k * (j + 1));
  }
  typename B::StepOutput out;
  typename B::Summary summary;
  int k = 0;
  b->begin_trial();
  for (auto _ : state) {
    if (b->step(k, xs[k], qs[k], out) != ilc::Status::kOk) {
      state.SkipWithError("step failed");
      break;
    }
    benchmark::DoNotOptimize(out.command.data());
    if (out.trial_finished) {
      state.PauseTiming();
      b->end_trial(summary);
      b->begin_trial();
      k = 0;
      state.ResumeTiming();
    } else {
      ++k;
    }
  }
}

// One camera (the paper's n = 8) and two cameras (n = 16); the names are
// what tools/bench's table reads.
template <typename S>
void BM_IlcStep(benchmark::State& state) {
  ilc_step<ilc::vs::IlcNn<S>>(state);
}
template <typename S>
void BM_BroydenStep(benchmark::State& state) {
  broyden_step<ilc::vs::Broyden<S>>(state);
}
template <typename S>
void BM_IlcStep16(benchmark::State& state) {
  ilc_step<ilc::vs::two_camera::IlcNn<S>>(state);
}
template <typename S>
void BM_IlcStep16Taylor(benchmark::State& state) {
  ilc_step<ilc::vs::two_camera::IlcNnTaylor<S>>(state);
}
template <typename S>
void BM_IlcStepConstant(benchmark::State& state) {
  ilc_step<ilc::vs::IlcNnConstantBasis<S>>(state);
}
template <typename S>
void BM_BroydenStep16(benchmark::State& state) {
  broyden_step<ilc::vs::two_camera::Broyden<S>>(state);
}

BENCHMARK_TEMPLATE(BM_IlcStep, float);
BENCHMARK_TEMPLATE(BM_IlcStep, double);
BENCHMARK_TEMPLATE(BM_BroydenStep, float);
BENCHMARK_TEMPLATE(BM_BroydenStep, double);
BENCHMARK_TEMPLATE(BM_IlcStep16, float);
BENCHMARK_TEMPLATE(BM_IlcStep16, double);
BENCHMARK_TEMPLATE(BM_IlcStep16Taylor, float);
BENCHMARK_TEMPLATE(BM_IlcStep16Taylor, double);
BENCHMARK_TEMPLATE(BM_IlcStepConstant, float);
BENCHMARK_TEMPLATE(BM_IlcStepConstant, double);
BENCHMARK_TEMPLATE(BM_BroydenStep16, float);
BENCHMARK_TEMPLATE(BM_BroydenStep16, double);

template <typename Cf, typename Cd>
void print_ilc_sizes(const char* name) {
  std::printf("%s, n=%d m=%d L=%d K=%d (%d learned scalars per row, %d of them bounded):\n", name, Cd::kN, Cd::kM,
              Cd::kL, Cd::kK, Cd::kWeights, Cd::Model::kBounded);
  std::printf("  float : table %zu B, model %zu B, data %zu B, whole controller %zu B\n", Cf::table_bytes(),
              sizeof(typename Cf::Model), sizeof(typename Cf::Data), sizeof(Cf));
  std::printf("  double: table %zu B, model %zu B, data %zu B, whole controller %zu B\n", Cd::table_bytes(),
              sizeof(typename Cd::Model), sizeof(typename Cd::Data), sizeof(Cd));
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) {
      std::printf(
          "usage: ilc-bench-step [--benchmark_* flags]\n\n"
          "Google Benchmark of step() for the paper's sizes (ILC-NN and Broyden, float and double, n = 8)\n"
          "and for two cameras (n = 16: BM_IlcStep16 constant basis L = 1, BM_IlcStep16Taylor L = 17,\n"
          "BM_BroydenStep16) and one camera with the constant basis (BM_IlcStepConstant), after the\n"
          "controllers' sizes;\n"
          "tools/bench runs it with repetitions and writes out/bench/. The flags are Google Benchmark's:\n\n");
      std::fflush(stdout);
      break;  // benchmark::Initialize prints them and exits
    }
  benchmark::Initialize(&argc, argv);  // takes the --benchmark_* flags
  if (argc > 1) {  // what Google Benchmark did not take
    std::fprintf(stderr, "ilc-bench-step: unknown option '%s' (see --help)\n", argv[1]);
    return 2;
  }
  using Cf = ilc::vs::IlcNn<float>;
  using Cd = ilc::vs::IlcNn<double>;
  std::printf("sizes for n=8 m=6 L=9 K=251 (%d learned scalars per row, %d of them bounded):\n", Cd::kWeights,
              Cd::Model::kBounded);
  std::printf("  float : table %zu B, bounds %zu B, desired %zu B; model %zu B, data %zu B, whole controller %zu B\n",
              Cf::table_bytes(), Cf::bounds_bytes(), Cf::trajectory_bytes(), sizeof(Cf::Model), sizeof(Cf::Data),
              sizeof(Cf));
  std::printf("  double: table %zu B, bounds %zu B, desired %zu B; model %zu B, data %zu B, whole controller %zu B\n",
              Cd::table_bytes(), Cd::bounds_bytes(), Cd::trajectory_bytes(), sizeof(Cd::Model), sizeof(Cd::Data),
              sizeof(Cd));
  std::printf("  Broyden: float %zu B, double %zu B\n", sizeof(ilc::vs::Broyden<float>),
              sizeof(ilc::vs::Broyden<double>));
  print_ilc_sizes<ilc::vs::IlcNnConstantBasis<float>, ilc::vs::IlcNnConstantBasis<double>>(
      "one camera, constant basis (vs::IlcNnConstantBasis)");
  print_ilc_sizes<ilc::vs::two_camera::IlcNn<float>, ilc::vs::two_camera::IlcNn<double>>(
      "two cameras, constant basis (vs::two_camera::IlcNn, the application's)");
  print_ilc_sizes<ilc::vs::two_camera::IlcNnTaylor<float>, ilc::vs::two_camera::IlcNnTaylor<double>>(
      "two cameras, first-order basis (vs::two_camera::IlcNnTaylor)");
  std::printf("  two-camera Broyden: float %zu B, double %zu B\n", sizeof(ilc::vs::two_camera::Broyden<float>),
              sizeof(ilc::vs::two_camera::Broyden<double>));
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
