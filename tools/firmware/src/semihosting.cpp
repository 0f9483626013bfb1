#include "semihosting.hpp"

namespace ilc::firmware::semihosting {
namespace {

// r0 carries the operation in and the result out; the host may read memory through r1, hence
// the "memory" clobber (the string or parameter block must be written before the BKPT).
std::uint32_t call(std::uint32_t operation, const void* parameter) {
  register std::uint32_t r0 __asm__("r0") = operation;
  register const void* r1 __asm__("r1") = parameter;
  __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

// SYS_EXIT takes the reason code itself in r1 on 32-bit targets, not a pointer.
std::uint32_t call_with_value(std::uint32_t operation, std::uint32_t value) {
  register std::uint32_t r0 __asm__("r0") = operation;
  register std::uint32_t r1 __asm__("r1") = value;
  __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

}  // namespace

void write0(const char* text) { call(kSysWrite0, text); }

void writec(char c) { call(kSysWriteC, &c); }

void exit(int status) {
  if (status != 0) {
    const std::uint32_t block[2] = {kAdpStoppedApplicationExit, static_cast<std::uint32_t>(status)};
    call(kSysExitExtended, block);
    // Only reached if the host does not implement SYS_EXIT_EXTENDED.
    call_with_value(kSysExit, kAdpStoppedRunTimeErrorUnknown);
  } else {
    call_with_value(kSysExit, kAdpStoppedApplicationExit);
  }
  // A host that ignores SYS_EXIT (no debugger attached would have faulted already): park here.
  for (;;) {
    __asm__ volatile("wfi");
  }
}

}  // namespace ilc::firmware::semihosting
