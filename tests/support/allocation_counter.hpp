// Counts every global operator new / delete and (through link-time wraps,
// -Wl,--wrap=malloc,...) every malloc-family call made while counting is on.
// The replacements live in allocation_counter.cpp; link that file into one
// test binary only, together with the --wrap link options.
#pragma once

namespace alloc_test {

void start_counting();  // zero the counters and count from now on
void stop_counting();
long news();     // operator new / delete calls counted
long mallocs();  // malloc / calloc / realloc / free / aligned_alloc / posix_memalign calls counted

// RAII: counting on and Eigen's heap guard on (when EIGEN_RUNTIME_NO_MALLOC).
struct NoHeapScope {
  NoHeapScope();
  ~NoHeapScope();
  NoHeapScope(const NoHeapScope&) = delete;
  NoHeapScope& operator=(const NoHeapScope&) = delete;
};

}  // namespace alloc_test
