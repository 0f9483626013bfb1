// No heap after construction, proven two ways in one binary built without
// NDEBUG:
//  1. Eigen's EIGEN_RUNTIME_NO_MALLOC guard, switched off around whole trials
//     (and a test that shows the guard does fire);
//  2. counting replacements of every global operator new / delete form, and
//     link-time wraps of malloc/calloc/realloc/free/aligned_alloc/
//     posix_memalign: all must read zero across full trials of both
//     controllers.
#ifdef NDEBUG
#error "test_no_heap must be built without NDEBUG (Eigen's guard is an eigen_assert)"
#endif
#ifndef EIGEN_RUNTIME_NO_MALLOC
#error "test_no_heap needs EIGEN_RUNTIME_NO_MALLOC"
#endif

#include <atomic>
#include <cstdlib>
#include <new>

#include <Eigen/Dense>

#include "test_support.hpp"

namespace {
std::atomic<long> g_news{0};
std::atomic<long> g_mallocs{0};
std::atomic<bool> g_counting{false};
void count_new() {
  if (g_counting.load()) g_news.fetch_add(1);
}
void count_malloc() {
  if (g_counting.load()) g_mallocs.fetch_add(1);
}
}  // namespace

extern "C" {
void* __real_malloc(std::size_t);
void* __real_calloc(std::size_t, std::size_t);
void* __real_realloc(void*, std::size_t);
void __real_free(void*);
void* __real_aligned_alloc(std::size_t, std::size_t);
int __real_posix_memalign(void**, std::size_t, std::size_t);
void* __wrap_malloc(std::size_t n) {
  count_malloc();
  return __real_malloc(n);
}
void* __wrap_calloc(std::size_t a, std::size_t b) {
  count_malloc();
  return __real_calloc(a, b);
}
void* __wrap_realloc(void* p, std::size_t n) {
  count_malloc();
  return __real_realloc(p, n);
}
void __wrap_free(void* p) {
  if (p) count_malloc();
  __real_free(p);
}
void* __wrap_aligned_alloc(std::size_t a, std::size_t n) {
  count_malloc();
  return __real_aligned_alloc(a, n);
}
int __wrap_posix_memalign(void** p, std::size_t a, std::size_t n) {
  count_malloc();
  return __real_posix_memalign(p, a, n);
}
}

#pragma GCC diagnostic ignored "-Wmismatched-new-delete"  // our new is malloc, our delete is free

void* operator new(std::size_t n) {
  count_new();
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  count_new();
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  count_new();
  return std::malloc(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  count_new();
  return std::malloc(n ? n : 1);
}
void* operator new(std::size_t n, std::align_val_t a) {
  count_new();
  void* p = nullptr;
  if (posix_memalign(&p, static_cast<std::size_t>(a), n ? n : 1) == 0) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) {
  count_new();
  void* p = nullptr;
  if (posix_memalign(&p, static_cast<std::size_t>(a), n ? n : 1) == 0) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  if (p) count_new();
  std::free(p);
}
void operator delete[](void* p) noexcept {
  if (p) count_new();
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  if (p) count_new();
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  if (p) count_new();
  std::free(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  if (p) count_new();
  std::free(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  if (p) count_new();
  std::free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  if (p) count_new();
  std::free(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  if (p) count_new();
  std::free(p);
}

using namespace ilc_test;

namespace {
// The RAII bracket: counting on, Eigen's malloc forbidden.
struct NoHeapScope {
  NoHeapScope() {
    g_news = 0;
    g_mallocs = 0;
    Eigen::internal::set_is_malloc_allowed(false);
    g_counting = true;
  }
  ~NoHeapScope() {
    g_counting = false;
    Eigen::internal::set_is_malloc_allowed(true);
  }
};
}  // namespace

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
  long news, mallocs;
  {
    g_news = 0;
    g_mallocs = 0;
    g_counting = true;
    // volatile sinks keep the compiler from eliding the pair (it may for new-expressions)
    static void* volatile sink;
    sink = ::operator new(24);
    ::operator delete(sink);
    sink = std::malloc(16);
    std::free(sink);
    g_counting = false;
    news = g_news;
    mallocs = g_mallocs;
  }
  EXPECT_EQ(news, 2);  // new + delete
  EXPECT_GE(mallocs, 2);  // malloc + free (plus the ones behind new/delete)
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
    news = g_news;
    mallocs = g_mallocs;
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
    news = g_news;
    mallocs = g_mallocs;
  }
  EXPECT_EQ(news, 0);
  EXPECT_EQ(mallocs, 0);
}
