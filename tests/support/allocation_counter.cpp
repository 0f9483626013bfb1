// Global allocation counting for the no-heap tests (see allocation_counter.hpp
// and ilc_no_heap_test in tests/CMakeLists.txt).
#include "allocation_counter.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

#include <Eigen/Core>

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

namespace alloc_test {
void start_counting() {
  g_news = 0;
  g_mallocs = 0;
  g_counting = true;
}
void stop_counting() { g_counting = false; }
long news() { return g_news.load(); }
long mallocs() { return g_mallocs.load(); }
NoHeapScope::NoHeapScope() {
#ifdef EIGEN_RUNTIME_NO_MALLOC
  Eigen::internal::set_is_malloc_allowed(false);
#endif
  start_counting();
}
NoHeapScope::~NoHeapScope() {
  stop_counting();
#ifdef EIGEN_RUNTIME_NO_MALLOC
  Eigen::internal::set_is_malloc_allowed(true);
#endif
}
}  // namespace alloc_test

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
