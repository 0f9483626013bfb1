// What a fuzz target does when an invariant breaks: print it and abort, so
// that libFuzzer records the input (a plain assert would vanish with NDEBUG).
#pragma once

#include <cstdio>
#include <cstdlib>

#define ILC_FUZZ_CHECK(cond)                                                            \
  do {                                                                                  \
    if (!(cond)) {                                                                      \
      std::fprintf(stderr, "invariant broken: %s (%s:%d)\n", #cond, __FILE__, __LINE__); \
      std::abort();                                                                     \
    }                                                                                   \
  } while (0)
