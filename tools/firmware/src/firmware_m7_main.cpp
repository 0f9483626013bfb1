// The Cortex-M7 image's main() (QEMU mps2-an500): the M4 paper profile's experiment
// (firmware_experiment.hpp: the controller in the cycle executor over the CANopen master,
// against the simulated cell on the in-image bus), with the paper-size model a constinit
// constant, built by the compiler and placed in ROM (.rodata), and only the data (table and
// training state, 518 kB) and the rig (bus, cell, master, executors) in RAM (.bss). Trained
// through an IlcTrainer (model + data). Prints over semihosting.
//
// Lines starting with '#' are diagnostics of this image only: stack use, the data's and the
// rig's sizes and where the model lives (its address must lie in ROM, below the RAM at
// 0x20000000).
#include <cstdint>

#include "board.hpp"
#include "firmware_experiment.hpp"
#include "line_buffer.hpp"
#include "resource_line.hpp"
#include "semihosting.hpp"

namespace {

using Profile = ilc::firmware::M7PaperProfile;

// In flash: evaluated at compile time (a run-time initialisation would need a .bss copy and a
// static constructor; constinit makes that a compile error).
constinit const ilc::firmware::PaperModel g_model = ilc::firmware::make_paper_model();

// In RAM: zero-filled by the startup code, then constructed by the static-constructor pass.
ilc::firmware::PaperData g_data;
ilc::firmware::ExperimentController<Profile> g_trainer(g_model, g_data);  // two references
ilc::firmware::ExperimentRig<Profile> g_rig(g_trainer);

void print_line(const char* line) { ilc::firmware::semihosting::write0(line); }

}  // namespace

int main() {
  const int status = ilc::firmware::run_experiment<Profile>(g_trainer, g_rig, &print_line);

  ilc::firmware::print_resource_line(&print_line, sizeof g_data, sizeof g_rig);
  ilc::firmware::LineBuffer<128> line;
  line.append("# model_bytes=").append_unsigned(sizeof g_model);
  line.append(" model_address=").append_hex(static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(&g_model)), 8);
  line.append(" data_address=").append_hex(static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(&g_data)), 8);
  line.append('\n');
  print_line(line.c_str());
  return status;
}
