// No heap after construction, proven two ways in one binary built without
// NDEBUG:
//  1. Eigen's EIGEN_RUNTIME_NO_MALLOC guard, switched off around whole trials
//     (and a test that shows the guard does fire);
//  2. counting replacements of every global operator new / delete form, and
//     link-time wraps of malloc/calloc/realloc/free/aligned_alloc/
//     posix_memalign (tests/support/allocation_counter.cpp): all must read
//     zero across full trials of both controllers.
#ifdef NDEBUG
#error "test_no_heap must be built without NDEBUG (Eigen's guard is an eigen_assert)"
#endif
#ifndef EIGEN_RUNTIME_NO_MALLOC
#error "test_no_heap needs EIGEN_RUNTIME_NO_MALLOC"
#endif

#include <array>
#include <cstdlib>

#include <Eigen/Dense>

#include "allocation_counter.hpp"
#include "test_support.hpp"

using namespace ilc_test;
using alloc_test::NoHeapScope;

TEST(NoHeapGuards, EigenGuardFires) {
  EXPECT_DEATH(
      {
        Eigen::internal::set_is_malloc_allowed(false);
        Eigen::MatrixXd m(50, 50);  // a dynamic matrix needs the heap
        m.setZero();
      },
      "heap allocation is forbidden");
}

TEST(NoHeapGuards, CountersSeeAllocations) {
  // volatile sinks keep the compiler from eliding the pair (it may for new-expressions)
  static void* volatile sink;
  alloc_test::start_counting();
  sink = ::operator new(24);
  ::operator delete(sink);
  sink = std::malloc(16);
  std::free(sink);
  alloc_test::stop_counting();
  EXPECT_EQ(alloc_test::news(), 2);     // new + delete
  EXPECT_GE(alloc_test::mallocs(), 2);  // malloc + free (plus the ones behind new/delete)
}

TEST(NoHeap, IlcControllerFullTrials) {
  SyntheticPlant plant{2.0};
  using C = PlantController<ilc::FirstOrderKernel<double>>;
  auto c = std::make_unique<C>();  // construction may allocate; nothing after
  auto p = plant_params<C>();
  p.eps_m = 0.01;  // cuts and extensions (generalisation) happen too
  p.generalisation = ilc::Generalisation::kAverageVelocityAndWeights;
  setup_on_plant(*c, plant, p);
  long news = -1, mallocs = -1;
  int trials_with_events = 0;
  {
    NoHeapScope guard;
    for (int i = 0; i < 40; ++i) {
      ASSERT_EQ(c->begin_trial(), ilc::Status::kOk);
      Eigen::Vector2d x = plant.desired(0.0);
      C::StepOutput out;
      for (int k = 0;; ++k) {
        ASSERT_EQ(c->step(k, x, out), ilc::Status::kOk);
        if (out.trial_finished) break;
        x = plant.advance(k * kTau, x, out.command, kTau);
      }
      C::Summary s;
      ASSERT_EQ(c->end_trial(s), ilc::Status::kOk);
      if (s.events != ilc::kEventNone) ++trials_with_events;
    }
    news = alloc_test::news();
    mallocs = alloc_test::mallocs();
  }
  EXPECT_GT(trials_with_events, 0);
  EXPECT_EQ(news, 0);
  EXPECT_EQ(mallocs, 0);
}

TEST(NoHeap, BroydenFullTrials) {
  constexpr int K = 101;
  using B = ilc::BroydenController<double, 2, 2, K>;
  auto b = std::make_unique<B>();
  SyntheticPlant plant{2.0};
  ASSERT_EQ(b->configure(B::Params{}), ilc::Status::kOk);
  for (int k = 0; k < K; ++k) {
    const Eigen::Vector2d xd = plant.desired(k * kTau);
    ASSERT_EQ(b->set_desired(k, xd), ilc::Status::kOk);
    const Eigen::Matrix2d G = SyntheticPlant::g(k * kTau, xd, plant.period);
    ASSERT_EQ(b->set_bounds(k, G - 0.5 * G.cwiseAbs(), G + 0.5 * G.cwiseAbs()), ilc::Status::kOk);
  }
  const Eigen::Matrix2d G0 = SyntheticPlant::g(0, plant.desired(0), plant.period);
  ASSERT_EQ(b->set_jacobian(G0 - 0.5 * G0.cwiseAbs()), ilc::Status::kOk);
  long news = -1, mallocs = -1;
  {
    NoHeapScope guard;
    for (int i = 0; i < 5; ++i) {
      ASSERT_EQ(b->begin_trial(), ilc::Status::kOk);
      Eigen::Vector2d x = plant.desired(0.0), q = Eigen::Vector2d::Zero();
      B::StepOutput out;
      for (int k = 0;; ++k) {
        ASSERT_EQ(b->step(k, x, q, out), ilc::Status::kOk);
        if (out.trial_finished) break;
        x = plant.advance(k * kTau, x, out.command, kTau);
        q += kTau * out.command;
      }
      B::Summary s;
      ASSERT_EQ(b->end_trial(s), ilc::Status::kOk);
    }
    news = alloc_test::news();
    mallocs = alloc_test::mallocs();
  }
  EXPECT_EQ(news, 0);
  EXPECT_EQ(mallocs, 0);
}

// The learned-state codec: encoding and decoding (also a rejected decode)
// into and from a buffer allocated before, nothing else.
TEST(NoHeap, LearnedStateSaveAndLoad) {
  SyntheticPlant plant{2.0};
  using C = PlantController<ilc::FirstOrderKernel<double>>;
  auto c = std::make_unique<C>();
  setup_on_plant(*c, plant, plant_params<C>());
  auto buffer = std::make_unique<std::array<unsigned char, C::learned_state_size()>>();
  std::size_t size = 0;
  long news = -1, mallocs = -1;
  {
    NoHeapScope guard;
    ASSERT_EQ(c->save_learned_state(buffer->data(), buffer->size(), size), ilc::LearnedStateStatus::kOk);
    ASSERT_EQ(c->load_learned_state(buffer->data(), size), ilc::LearnedStateStatus::kOk);
    (*buffer)[size / 2] ^= 1;
    ASSERT_EQ(c->load_learned_state(buffer->data(), size), ilc::LearnedStateStatus::kCrcMismatch);
    news = alloc_test::news();
    mallocs = alloc_test::mallocs();
  }
  EXPECT_EQ(news, 0);
  EXPECT_EQ(mallocs, 0);
}
