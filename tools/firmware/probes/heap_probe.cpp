// Deliberately uses the heap. Never part of an image: tests/firmware uses it to prove that
//  - linking it with the firmware's link options fails (the no-heap guard fires), and
//  - the symbol check flags its object file (the check can fail).
// The pointers escape through volatile globals so the compiler cannot elide the allocations
// (C++14 allows removing a new/delete pair whose result is unobservable).
#include <cstdlib>
#include <new>

void* volatile g_block;
int* volatile g_array;

int main() {
  g_block = std::malloc(64);
  g_array = new int[16];
  delete[] g_array;
  std::free(g_block);
  return 0;
}
