// Startup code for the QEMU mps2-an386 board (Arm MPS2 with the AN386 FPGA image: Cortex-M4F).
//
// Reset sequence, in this order because each step relies on the previous one:
//   1. enable the FPU (CPACR CP10/CP11 full access) before any instruction can touch s0-s31,
//      in assembly so the compiler cannot spill FP registers in a prologue first, and set
//      FPSCR to IEEE-754 behaviour (round to nearest, denormals kept, NaNs propagated);
//   2. copy .data from its load address (in ROM) to RAM and zero .bss, so static objects have
//      their initial values before anything reads them;
//   3. fill the unused stack with a pattern (high-water measurement, board.hpp);
//   4. run the static constructors (.preinit_array, .init_array);
//   5. call main() and report its return value through semihosting SYS_EXIT.
// Steps 1 and 5 are the assembly of Reset_Handler (C++ may not call main() itself), steps 2-4
// are ilc_firmware_init(). No newlib crt0, no _init/_fini, no atexit: static destructors never
// run (the program ends by stopping the core). Keep static objects trivially destructible (the
// controller is): for a non-trivial one the compiler registers the destructor through
// __aeabi_atexit with __dso_handle, which comes from crtbegin.o and is not linked here, so
// such an object fails the link instead of silently pulling in newlib's atexit machinery.
//
// Faults print the fault status registers and the stacked PC through semihosting and exit with
// status kFaultExitStatus, so a crash under QEMU is a failing test rather than a hang.
#include <array>
#include <cstddef>
#include <cstdint>

#include "board.hpp"
#include "line_buffer.hpp"
#include "semihosting.hpp"

extern "C" {
// Linker script symbols (linker/mps2_an386.ld.in).
extern std::uint32_t __data_load_start[];
extern std::uint32_t __data_start[];
extern std::uint32_t __data_end[];
extern std::uint32_t __bss_start[];
extern std::uint32_t __bss_end[];
extern std::uint32_t __stack_limit[];
extern std::uint32_t __stack_top[];
extern void (*__preinit_array_start[])();
extern void (*__preinit_array_end[])();
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();

void Reset_Handler();
void Fault_Handler();
void Default_Handler();
void ilc_firmware_init();
[[noreturn]] void ilc_firmware_exit(int status);
[[noreturn]] void ilc_firmware_fault(const std::uint32_t* stacked_frame, std::uint32_t exc_return);
}

namespace {

constexpr int kFaultExitStatus = 70;
constexpr std::uint32_t kStackPaint = 0xA5A5A5A5U;

// System Control Block registers (Armv7-M ARM, B3.2).
volatile std::uint32_t& scb_register(std::uintptr_t address) {
  return *reinterpret_cast<volatile std::uint32_t*>(address);
}
constexpr std::uintptr_t kIcsr = 0xE000ED04U;
constexpr std::uintptr_t kCfsr = 0xE000ED28U;
constexpr std::uintptr_t kHfsr = 0xE000ED2CU;
constexpr std::uintptr_t kMmfar = 0xE000ED34U;
constexpr std::uintptr_t kBfar = 0xE000ED38U;

std::uint32_t current_sp() {
  std::uint32_t sp;
  __asm__ volatile("mov %0, sp" : "=r"(sp));
  return sp;
}

}  // namespace

// Steps 1 and 5. The vector table's first word sets SP on reset; it is loaded again here so the
// image also starts correctly when a debugger jumps to Reset_Handler without a core reset.
extern "C" __attribute__((naked, noreturn)) void Reset_Handler() {
  __asm__ volatile(
      "ldr r0, =__stack_top      \n"
      "mov sp, r0                \n"
      "ldr r0, =0xE000ED88       \n"  // CPACR
      "ldr r1, [r0]              \n"
      "orr r1, r1, #(0xF << 20)  \n"  // CP10 and CP11: full access
      "str r1, [r0]              \n"
      "dsb                       \n"
      "isb                       \n"  // the FPU is usable from the next instruction on
      "movs r0, #0               \n"  // FPSCR: round to nearest, no flush-to-zero, no
      "vmsr fpscr, r0            \n"  // default NaN (IEEE-754, like the host); architecturally
                                       // its reset value is UNKNOWN
      "bl ilc_firmware_init      \n"
      "bl main                   \n"  // status in r0
      "b ilc_firmware_exit       \n"
      ".ltorg                    \n");
}

// Steps 2-4.
extern "C" void ilc_firmware_init() {
  const std::uint32_t* load = __data_load_start;
  for (std::uint32_t* word = __data_start; word < __data_end; ++word) *word = *load++;
  for (std::uint32_t* word = __bss_start; word < __bss_end; ++word) *word = 0U;

  // Leave a margin below the current frame: this function's own stack is in use.
  const auto paint_end = reinterpret_cast<std::uint32_t*>(current_sp() - 64U);
  for (std::uint32_t* word = __stack_limit; word < paint_end; ++word) *word = kStackPaint;

  for (auto* init = __preinit_array_start; init < __preinit_array_end; ++init) (*init)();
  for (auto* init = __init_array_start; init < __init_array_end; ++init) (*init)();
}

extern "C" void ilc_firmware_exit(int status) { ilc::firmware::semihosting::exit(status); }

// Fault entry: pass the exception stack frame (MSP or PSP, by EXC_RETURN bit 2) and EXC_RETURN.
extern "C" __attribute__((naked, noreturn)) void Fault_Handler() {
  __asm__ volatile(
      "tst lr, #4                \n"
      "ite eq                    \n"
      "mrseq r0, msp             \n"
      "mrsne r0, psp             \n"
      "mov r1, lr                \n"
      "b ilc_firmware_fault      \n");
}

extern "C" void ilc_firmware_fault(const std::uint32_t* stacked_frame, std::uint32_t exc_return) {
  ilc::firmware::LineBuffer<160> line;
  line.append("# FAULT exception=").append_unsigned(scb_register(kIcsr) & 0x1FFU);
  line.append(" hfsr=").append_hex(scb_register(kHfsr), 8);
  line.append(" cfsr=").append_hex(scb_register(kCfsr), 8);
  line.append(" mmfar=").append_hex(scb_register(kMmfar), 8);
  line.append(" bfar=").append_hex(scb_register(kBfar), 8);
  line.append(" pc=").append_hex(stacked_frame[6], 8);
  line.append(" lr=").append_hex(stacked_frame[5], 8);
  line.append(" exc_return=").append_hex(exc_return, 8);
  line.append('\n');
  ilc::firmware::semihosting::write0(line.c_str());
  ilc::firmware::semihosting::exit(kFaultExitStatus);
}

// Interrupts this image never enables: getting one is a fault of the same kind.
extern "C" __attribute__((naked, noreturn)) void Default_Handler() {
  __asm__ volatile("b Fault_Handler");
}

namespace {

using Handler = void (*)();

// Armv7-M vector table: initial SP, 15 system exceptions, then the board's 32 interrupts
// (QEMU's mps2-an386 model configures the NVIC with num-irq = 32).
struct VectorTable {
  const void* initial_stack_pointer;
  Handler system[15];
  std::array<Handler, 32> interrupts;
};

constexpr std::array<Handler, 32> unused_interrupts() {
  std::array<Handler, 32> handlers{};
  for (auto& handler : handlers) handler = Default_Handler;
  return handlers;
}

}  // namespace

// Constant-initialised, so it is emitted as data in .isr_vector (placed at address 0), never
// built at run time.
extern "C" __attribute__((section(".isr_vector"), used)) constinit const VectorTable ilc_vector_table = {
    __stack_top,
    {
        Reset_Handler,    // 1 Reset
        Fault_Handler,    // 2 NMI
        Fault_Handler,    // 3 HardFault
        Fault_Handler,    // 4 MemManage
        Fault_Handler,    // 5 BusFault
        Fault_Handler,    // 6 UsageFault
        nullptr,          // 7 reserved
        nullptr,          // 8 reserved
        nullptr,          // 9 reserved
        nullptr,          // 10 reserved
        Default_Handler,  // 11 SVCall
        Default_Handler,  // 12 DebugMonitor
        nullptr,          // 13 reserved
        Default_Handler,  // 14 PendSV
        Default_Handler,  // 15 SysTick
    },
    unused_interrupts(),
};

namespace ilc::firmware {

std::uint32_t stack_size_bytes() {
  return static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(__stack_top) -
                                    reinterpret_cast<std::uintptr_t>(__stack_limit));
}

std::uint32_t stack_peak_bytes() {
  const std::uint32_t* word = __stack_limit;
  while (word < __stack_top && *word == kStackPaint) ++word;
  return static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(__stack_top) -
                                    reinterpret_cast<std::uintptr_t>(word));
}

}  // namespace ilc::firmware
