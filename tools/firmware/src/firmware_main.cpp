// The firmware example's main(): runs the experiment (firmware_experiment.hpp) with the
// controller and the rig it runs on (bus, cell, master, executors) held in statically
// allocated objects, and prints over semihosting.
//
// ILC_FIRMWARE_PROFILE (set by CMake) selects the table size: SmallProfile or PaperProfile.
// Lines starting with '#' are diagnostics of this image only (stack use); the host twin does
// not print them, and the host-vs-firmware comparison skips them.
#include "board.hpp"
#include "firmware_experiment.hpp"
#include "line_buffer.hpp"
#include "semihosting.hpp"

#ifndef ILC_FIRMWARE_PROFILE
#error "define ILC_FIRMWARE_PROFILE as SmallProfile or PaperProfile"
#endif

namespace {

using Profile = ilc::firmware::ILC_FIRMWARE_PROFILE;

// The whole controller (table, bounds, desired trajectory) and the rig in .bss: zero-filled by
// the startup code, then constructed by the static-constructor pass before main().
ilc::firmware::ExperimentController<Profile> g_controller;
ilc::firmware::ExperimentRig<Profile> g_rig(g_controller);

void print_line(const char* line) { ilc::firmware::semihosting::write0(line); }

}  // namespace

int main() {
  const int status = ilc::firmware::run_experiment<Profile>(g_controller, g_rig, &print_line);

  ilc::firmware::LineBuffer<96> line;
  line.append("# stack_peak_bytes=").append_unsigned(ilc::firmware::stack_peak_bytes());
  line.append(" stack_size_bytes=").append_unsigned(ilc::firmware::stack_size_bytes());
  line.append(" controller_bytes=").append_unsigned(sizeof g_controller);
  line.append(" rig_bytes=").append_unsigned(sizeof g_rig).append('\n');
  print_line(line.c_str());
  return status;
}
