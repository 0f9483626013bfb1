// Determinism: two identical runs give bit-identical tables (hash of the
// table bytes), and the hash does see a change in the inputs.
#include <cstdio>

#include "test_support.hpp"

using namespace ilc_test;

namespace {
template <typename C>
std::uint64_t run(double eps_m, int trials) {
  SyntheticPlant plant{2.0};
  auto c = std::make_unique<C>();
  auto p = plant_params<C>();
  p.eps_m = eps_m;
  setup_on_plant(*c, plant, p);
  for (int i = 0; i < trials; ++i) run_trial(*c, plant);
  return c->table_hash();
}
}  // namespace

TEST(Determinism, IdenticalRunsGiveBitIdenticalTables) {
  using C = PlantController<>;
  const auto a = run<C>(0.01, 30);
  const auto b = run<C>(0.01, 30);
  std::printf("table hash %016llx\n", static_cast<unsigned long long>(a));
  EXPECT_EQ(a, b);
  EXPECT_NE(a, run<C>(0.011, 30));  // a different permitted region changes the history
}

TEST(Determinism, FirstOrderKernelIsDeterministicToo) {
  using C = PlantController<ilc::FirstOrderKernel<double>>;
  EXPECT_EQ(run<C>(0.01, 20), run<C>(0.01, 20));
}
