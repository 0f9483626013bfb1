// Host twin of the Cortex-M7 image: the same experiment source (firmware_experiment.cpp, the
// M7PaperProfile) and the same compile-time model, built for the build machine, printing to
// stdout. tests/firmware compares its output line by line with the image's under QEMU.
//
// Usage: ilc_firmware_host_twin_m7 m7_paper           the compile-time model, as in the image
//        ilc_firmware_host_twin_m7 m7_paper_runtime   the same builder run at run time (its margin
//                                                     read from a volatile, so the compiler cannot
//                                                     fold it); firmware_m7_matches_runtime_model
//                                                     requires the image's output from both
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "firmware_experiment.hpp"

// The builder's rejection, reached only when it runs at run time (m7_paper_runtime) and a call
// it makes is refused; at compile time reaching it is a build error.
void ilc::firmware::detail::reject(const char* what) {
  std::fprintf(stderr, "the paper model's builder was refused: %s\n", what);
  std::exit(3);
}

namespace {

using Profile = ilc::firmware::M7PaperProfile;

constinit const ilc::firmware::PaperModel g_model = ilc::firmware::make_paper_model();
ilc::firmware::PaperModel g_runtime_model;
ilc::firmware::PaperData g_data;  // static, like on the target: 518 kB
volatile float g_margin_ratio = ilc::firmware::kBoundMarginRatio;

void print_line(const char* line) { std::fputs(line, stdout); }

int run(const ilc::firmware::PaperModel& model) {
  static ilc::firmware::ExperimentController<Profile> trainer(model, g_data);
  static ilc::firmware::ExperimentRig<Profile> rig(trainer);
  return ilc::firmware::run_experiment<Profile>(trainer, rig, &print_line);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && std::strcmp(argv[1], "m7_paper") == 0) return run(g_model);
  if (argc == 2 && std::strcmp(argv[1], "m7_paper_runtime") == 0) {
    g_runtime_model = ilc::firmware::make_paper_model(g_margin_ratio);
    return run(g_runtime_model);
  }
  std::fprintf(stderr, "usage: %s m7_paper|m7_paper_runtime\n", argc > 0 ? argv[0] : "ilc_firmware_host_twin_m7");
  return 2;
}
