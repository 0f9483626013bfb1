// The firmware example's main(): runs the experiment (firmware_experiment.hpp) with the
// controller and the rig it runs on (bus, cell, master, executors) held in statically
// allocated objects, and prints over semihosting.
//
// ILC_FIRMWARE_PROFILE (set by CMake) selects the table size: SmallProfile or PaperProfile.
// Lines starting with '#' are diagnostics of this image only (stack use); the host twin does
// not print them, and the host-vs-firmware comparison skips them.
#include "board.hpp"
#include "firmware_experiment.hpp"
#include "resource_line.hpp"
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

  ilc::firmware::print_resource_line(&print_line, sizeof g_controller, sizeof g_rig);
  return status;
}
