// The Model/Data split (ilc_model.hpp, ilc_data.hpp, ilc_algorithm.hpp):
//   - IlcController is one model plus one data: the free functions on a
//     separate (const) model and data give the same bits;
//   - several data objects train against one shared const model
//     independently;
//   - a model built at compile time (constinit) equals the same model built
//     at run time;
//   - a data object is bound to its model's length; compact bounds reject
//     what they cannot store, and the rejected calls change nothing.
#include <cmath>
#include <memory>

#include "test_support.hpp"

using namespace ilc_test;

namespace {

using C = PlantController<>;
using Model = C::Model;
using Data = C::Data;

// The model test_support's setup_on_plant builds, without a controller.
void build_model(Model& m, const SyntheticPlant& plant, const C::Params& p) {
  ASSERT_EQ(m.configure(p), ilc::Status::kOk);
  for (int k = 0; k < kTestSamples; ++k) {
    const double t = k * kTau;
    const Eigen::Vector2d xd = plant.desired(t);
    ASSERT_EQ(m.set_desired(k, xd), ilc::Status::kOk);
    const Eigen::Matrix2d G = SyntheticPlant::g(t, xd, plant.period);
    C::Row lo = C::Row::constant(-INFINITY), hi = C::Row::constant(INFINITY);
    for (int l = 0; l < 2; ++l)
      for (int c = 0; c < 2; ++c) {
        lo.W_l[l](0, c) = G(l, c) - 0.5 * std::abs(G(l, c));
        hi.W_l[l](0, c) = G(l, c) + 0.5 * std::abs(G(l, c));
      }
    ASSERT_EQ(m.set_row_bounds(k, lo, hi), ilc::Status::kOk);
  }
}

void init_data(const Model& m, Data& d) {
  ASSERT_EQ(d.reset(m), ilc::Status::kOk);
  for (int k = 0; k < kTestSamples; ++k) {
    C::Row w;
    for (int l = 0; l < 2; ++l)
      for (int c = 0; c < 2; ++c) w.W_l[l](0, c) = m.bounds().lower(k, C::Layout::wl_offset(l) + c * C::kL);
    ASSERT_EQ(ilc::set_row_weights(m, d, k, w), ilc::Status::kOk);
  }
}

// One trial of (model, data) on the plant; the plant starts at x_d(0) + offset.
ilc::TrialSummary<double> run_pair(const Model& m, Data& d, const SyntheticPlant& plant, double offset = 0.0) {
  EXPECT_EQ(ilc::begin_trial(m, d), ilc::Status::kOk);
  Eigen::Vector2d x = plant.desired(0.0) + Eigen::Vector2d(offset, -offset);
  for (int k = 0; k < d.length(); ++k) {
    C::StepOutput out;
    EXPECT_EQ(ilc::step(m, d, k, x, out), ilc::Status::kOk) << k;
    if (out.trial_finished) break;
    x = plant.advance(k * kTau, x, out.command, kTau);
  }
  ilc::TrialSummary<double> s;
  EXPECT_EQ(ilc::end_trial(m, d, s), ilc::Status::kOk);
  return s;
}

}  // namespace

TEST(ModelData, ControllerEqualsAConstModelWithItsData) {
  SyntheticPlant plant{2.0};
  auto c = std::make_unique<C>();
  C::Params p = plant_params<C>();
  p.eps_m = 0.01;  // cuts and extensions happen
  setup_on_plant(*c, plant, p);
  auto model = std::make_unique<Model>();
  build_model(*model, plant, p);
  auto data = std::make_unique<Data>();
  init_data(*model, *data);
  const Model& shared = *model;
  EXPECT_EQ(shared.hash(), c->model_hash());
  for (int i = 0; i < 20; ++i) {
    const ilc::TrialSummary<double> a = run_trial(*c, plant).summary;
    const ilc::TrialSummary<double> b = run_pair(shared, *data, plant);
    ASSERT_EQ(a.events, b.events) << i;
    ASSERT_EQ(a.segment_end_after, b.segment_end_after) << i;
    ASSERT_EQ(c->state_hash(), data->state_hash(shared)) << i;
  }
  EXPECT_EQ(c->table_hash(), data->table_hash());
}

TEST(ModelData, SeveralDataObjectsShareOneModel) {
  SyntheticPlant plant{2.0};
  C::Params p = plant_params<C>();
  auto model = std::make_unique<Model>();
  build_model(*model, plant, p);
  const Model& shared = *model;
  auto a = std::make_unique<Data>(), b = std::make_unique<Data>(), a_alone = std::make_unique<Data>();
  init_data(shared, *a);
  init_data(shared, *b);
  init_data(shared, *a_alone);
  // a and b interleaved, with different starting offsets; a_alone repeats a's trials by itself
  for (int i = 0; i < 6; ++i) {
    run_pair(shared, *a, plant, 0.0);
    run_pair(shared, *b, plant, 2e-4);
  }
  for (int i = 0; i < 6; ++i) run_pair(shared, *a_alone, plant, 0.0);
  EXPECT_EQ(a->state_hash(shared), a_alone->state_hash(shared));  // b did not disturb a
  EXPECT_NE(a->table_hash(), b->table_hash());                    // they learned different things
  // IlcTrainer: the same thing with the controller's API
  ilc::IlcTrainer<Model> trainer(shared, *b);
  const std::uint64_t before = trainer.state_hash();
  C::StepOutput out;
  EXPECT_EQ(trainer.step(0, plant.desired(0.0), out), ilc::Status::kOutOfOrder);  // no trial
  EXPECT_EQ(trainer.state_hash(), before);
  ASSERT_EQ(trainer.begin_trial(), ilc::Status::kOk);
  EXPECT_EQ(trainer.step(0, plant.desired(0.0), out), ilc::Status::kOk);
  C::Summary s;
  EXPECT_EQ(trainer.end_trial(s), ilc::Status::kOk);
}

TEST(ModelData, DataIsBoundToItsModelsLength) {
  SyntheticPlant plant{2.0};
  C::Params p = plant_params<C>();
  auto model = std::make_unique<Model>(), short_model = std::make_unique<Model>();
  build_model(*model, plant, p);
  p.length = 50;
  build_model(*short_model, plant, p);
  auto d = std::make_unique<Data>();
  init_data(*model, *d);
  const std::uint64_t before = d->state_hash(*model);
  EXPECT_EQ(ilc::begin_trial(*short_model, *d), ilc::Status::kOutOfOrder);  // reset() to another model first
  EXPECT_EQ(d->state_hash(*model), before);
  ASSERT_EQ(ilc::begin_trial(*model, *d), ilc::Status::kOk);
  C::StepOutput out;
  const std::uint64_t in_trial = d->state_hash(*model);
  EXPECT_EQ(ilc::step(*short_model, *d, 0, plant.desired(0.0), out), ilc::Status::kOutOfOrder);
  EXPECT_EQ(d->reset(*short_model), ilc::Status::kOutOfOrder);  // not during a trial
  EXPECT_EQ(d->state_hash(*model), in_trial);
  C::Summary s;
  ASSERT_EQ(ilc::end_trial(*model, *d, s), ilc::Status::kOk);
  ASSERT_EQ(d->reset(*short_model), ilc::Status::kOk);
  EXPECT_EQ(d->length(), 50);
  EXPECT_EQ(ilc::begin_trial(*short_model, *d), ilc::Status::kOk);
}

TEST(ModelData, CompactBoundsRejectWhatTheyCannotStoreAndChangeNothing) {
  using Vs = ilc::vs::IlcNn<double, 12>;
  auto c = std::make_unique<Vs>();
  ASSERT_EQ(c->configure(Vs::Params{}), ilc::Status::kOk);
  Vs::Row lo = Vs::Row::constant(-INFINITY), hi = Vs::Row::constant(INFINITY);
  lo.W_l[3](0, 2) = -1.0;  // a Jacobian element: stored
  hi.W_l[3](0, 2) = 2.0;
  ASSERT_EQ(c->set_row_bounds(4, lo, hi), ilc::Status::kOk);
  EXPECT_EQ(c->bounds().lower(4, Vs::Layout::wl_offset(3) + 2 * Vs::kL), -1.0);
  EXPECT_EQ(c->bounds().upper(4, Vs::Layout::wl_offset(3) + 2 * Vs::kL), 2.0);
  EXPECT_EQ(c->bounds().lower(4, 0), -INFINITY);  // xdot_d_hat: unbounded
  const std::uint64_t model = c->model_hash(), state = c->state_hash();
  Vs::Row lo2 = lo;
  lo2.xdot_d_hat(1) = -5.0;  // not in the pattern
  EXPECT_EQ(c->set_row_bounds(4, lo2, hi), ilc::Status::kUnboundedElement);
  Vs::Row hi2 = hi;
  hi2.W_l[0](1, 0) = 1.0;  // the first-order term: not in the pattern
  EXPECT_EQ(c->set_row_bounds(4, lo, hi2), ilc::Status::kUnboundedElement);
  lo2 = lo;
  lo2.W_l[3](0, 2) = 3.0;  // inverted on a stored element
  EXPECT_EQ(c->set_row_bounds(4, lo2, hi), ilc::Status::kBoundsInverted);
  EXPECT_EQ(c->model_hash(), model);
  EXPECT_EQ(c->state_hash(), state);
  // weights outside the stored bounds are refused; inside (and anything on the unbounded elements) accepted
  Vs::Row w;
  w.W_l[3](0, 2) = 2.5;
  EXPECT_EQ(c->set_row_weights(4, w), ilc::Status::kOutsideBounds);
  w.W_l[3](0, 2) = 1.5;
  w.xdot_d_hat(0) = 1e30;
  EXPECT_EQ(c->set_row_weights(4, w), ilc::Status::kOk);
}

// --- a model built at compile time -------------------------------------------------

namespace {

using VsModel = ilc::vs::IlcNnModel<float, 8>;

// A small demonstration computed by constant evaluation: x_d(k) and +-50 %
// bounds around a fixed Jacobian-like pattern.
constexpr float demo_x(int k, int j) { return 0.01f * static_cast<float>(j + 1) + 0.002f * static_cast<float>(k * (j % 3)); }
constexpr float demo_j(int k, int b) { return 0.01f + 0.001f * static_cast<float>((b * 7 + k) % 11); }

constexpr VsModel make_model() {
  VsModel m;
  VsModel::StoredParams p;
  p.length = 8;
  p.k2 = 2.5f;
  if (m.configure(p) != ilc::Status::kOk) throw "configure";  // not a constant expression: a compile error
  for (int k = 0; k < 8; ++k) {
    std::array<float, 8> x{};
    for (int j = 0; j < 8; ++j) x[static_cast<std::size_t>(j)] = demo_x(k, j);
    if (m.set_desired(k, x) != ilc::Status::kOk) throw "set_desired";
    std::array<float, VsModel::kBounded> lo{}, hi{};
    for (int b = 0; b < VsModel::kBounded; ++b) {
      const float v = demo_j(k, b);
      lo[static_cast<std::size_t>(b)] = v - 0.5f * v;
      hi[static_cast<std::size_t>(b)] = v + 0.5f * v;
    }
    if (m.set_row_bounds(k, lo, hi) != ilc::Status::kOk) throw "set_row_bounds";
  }
  return m;
}

constinit const VsModel g_compile_time_model = make_model();

}  // namespace

TEST(ModelData, ACompileTimeModelEqualsTheSameModelBuiltAtRunTime) {
  static_assert(std::is_trivially_destructible_v<VsModel>);
  auto m = std::make_unique<VsModel>();
  VsModel::Params p;  // the user's form of the same parameters
  p.length = 8;
  p.k2 = 2.5f;
  ASSERT_EQ(m->configure(p), ilc::Status::kOk);
  for (int k = 0; k < 8; ++k) {
    Eigen::Matrix<float, 8, 1> x;
    for (int j = 0; j < 8; ++j) x(j) = demo_x(k, j);  // evaluated at run time here
    ASSERT_EQ(m->set_desired(k, x), ilc::Status::kOk);
    ilc::vs::IlcNn<float, 8>::Row lo = ilc::vs::IlcNn<float, 8>::Row::constant(-INFINITY);
    ilc::vs::IlcNn<float, 8>::Row hi = ilc::vs::IlcNn<float, 8>::Row::constant(INFINITY);
    for (int b = 0; b < VsModel::kBounded; ++b) {
      const float v = demo_j(k, b);
      const int l = b / 6, c = b % 6;
      lo.W_l[static_cast<std::size_t>(l)](0, c) = v - 0.5f * v;
      hi.W_l[static_cast<std::size_t>(l)](0, c) = v + 0.5f * v;
    }
    ASSERT_EQ(m->set_row_bounds(k, lo, hi), ilc::Status::kOk);
  }
  EXPECT_TRUE(g_compile_time_model.ready());
  EXPECT_EQ(g_compile_time_model.length(), 8);
  EXPECT_EQ(g_compile_time_model.hash(), m->hash());
  EXPECT_EQ(g_compile_time_model.tables_hash(), m->tables_hash());
  // and data trains against it
  auto d = std::make_unique<ilc::vs::IlcNnData<float, 8>>(g_compile_time_model);
  ASSERT_EQ(ilc::begin_trial(g_compile_time_model, *d), ilc::Status::kOk);
}

// A parameter set that does not validate cannot become a compile-time model.
namespace {
constexpr bool rejects_bad_params() {
  VsModel m;
  VsModel::StoredParams p;
  p.eps_d = 1.0f;  // larger than eps_M
  return m.configure(p) == ilc::Status::kInvalidParameter && m.params().eps_d != 1.0f;
}
static_assert(rejects_bad_params());
}  // namespace
