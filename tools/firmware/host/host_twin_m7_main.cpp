// Host twin of the Cortex-M7 image: the same experiment source (firmware_m7_experiment.cpp)
// and the same compile-time model, built for the build machine, printing to stdout.
// tests/firmware compares its output line by line with the image's under QEMU.
//
// Usage: ilc_firmware_host_twin_m7 m7_paper   (the profile name, as for ilc_firmware_host_twin)
#include <cstdio>
#include <cstring>

#include "firmware_m7_experiment.hpp"

namespace {

constinit const ilc::firmware::PaperModel g_model = ilc::firmware::make_paper_model();
ilc::firmware::PaperData g_data;  // static, like on the target: 517 kB

void print_line(const char* line) { std::fputs(line, stdout); }

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && std::strcmp(argv[1], "m7_paper") == 0) {
    return ilc::firmware::run_m7_experiment(g_model, g_data, &print_line);
  }
  std::fprintf(stderr, "usage: %s m7_paper\n", argc > 0 ? argv[0] : "ilc_firmware_host_twin_m7");
  return 2;
}
