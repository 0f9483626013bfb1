// The Cortex-M7 image's main() (QEMU mps2-an500): the paper-size model is a constinit constant,
// built by the compiler and placed in ROM (.rodata); only the data (table and training state,
// 517 kB) is in RAM (.bss). Prints over semihosting.
//
// Lines starting with '#' are diagnostics of this image only: stack use, the data's size and
// where the model lives (its address must lie in ROM, below the RAM at 0x20000000).
#include <cstdint>

#include "board.hpp"
#include "firmware_m7_experiment.hpp"
#include "line_buffer.hpp"
#include "semihosting.hpp"

namespace {

// In flash: evaluated at compile time (a run-time initialisation would need a .bss copy and a
// static constructor; constinit makes that a compile error).
constinit const ilc::firmware::PaperModel g_model = ilc::firmware::make_paper_model();

// In RAM: zero-filled by the startup code, then constructed by the static-constructor pass.
ilc::firmware::PaperData g_data;

void print_line(const char* line) { ilc::firmware::semihosting::write0(line); }

}  // namespace

int main() {
  const int status = ilc::firmware::run_m7_experiment(g_model, g_data, &print_line);

  ilc::firmware::LineBuffer<128> line;
  line.append("# stack_peak_bytes=").append_unsigned(ilc::firmware::stack_peak_bytes());
  line.append(" stack_size_bytes=").append_unsigned(ilc::firmware::stack_size_bytes());
  line.append(" controller_bytes=").append_unsigned(sizeof g_data).append('\n');
  print_line(line.c_str());
  line.clear();
  line.append("# model_bytes=").append_unsigned(sizeof g_model);
  line.append(" model_address=").append_hex(static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(&g_model)), 8);
  line.append(" data_address=").append_hex(static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(&g_data)), 8);
  line.append('\n');
  print_line(line.c_str());
  return status;
}
