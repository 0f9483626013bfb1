// Host twin of the firmware example: the same experiment source (firmware_experiment.cpp),
// compiled for the build machine, printing to stdout. tests/firmware compares its output line
// by line with the firmware's semihosting output under QEMU.
//
// Usage: ilc_firmware_host_twin small|paper
#include <cstdio>
#include <cstring>

#include "firmware_experiment.hpp"

namespace {

// Static, like on the target: the paper-size controller is 1.5 MB.
ilc::firmware::ExperimentController<ilc::firmware::SmallProfile> g_small;
ilc::firmware::ExperimentController<ilc::firmware::PaperProfile> g_paper;
ilc::firmware::ExperimentRig<ilc::firmware::SmallProfile> g_small_rig(g_small);
ilc::firmware::ExperimentRig<ilc::firmware::PaperProfile> g_paper_rig(g_paper);

void print_line(const char* line) { std::fputs(line, stdout); }

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && std::strcmp(argv[1], "small") == 0) {
    return ilc::firmware::run_experiment<ilc::firmware::SmallProfile>(g_small, g_small_rig, &print_line);
  }
  if (argc == 2 && std::strcmp(argv[1], "paper") == 0) {
    return ilc::firmware::run_experiment<ilc::firmware::PaperProfile>(g_paper, g_paper_rig, &print_line);
  }
  std::fprintf(stderr, "usage: %s small|paper\n", argc > 0 ? argv[0] : "ilc_firmware_host_twin");
  return 2;
}
