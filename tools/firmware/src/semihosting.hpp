// Arm semihosting: console output and program exit through the debugger (or QEMU).
//
// A semihosting call is `BKPT 0xAB` on M-profile cores with the operation number in r0 and a
// parameter in r1 (Semihosting for AArch32 and AArch64, Release 2.0). QEMU implements it when
// started with `-semihosting-config enable=on,target=native`. On a real board the call only works
// while a debugger with semihosting enabled is attached (e.g. OpenOCD `arm semihosting enable`);
// without one, BKPT escalates to HardFault. Replace the print sink with a UART driver there.
//
// Written here rather than taken from newlib's librdimon, whose _write/_sbrk glue would bring
// stdio buffers and the heap into the image.
#pragma once

#include <cstdint>

namespace ilc::firmware::semihosting {

// Operation numbers (r0).
inline constexpr std::uint32_t kSysWriteC = 0x03;        // r1 -> one character
inline constexpr std::uint32_t kSysWrite0 = 0x04;        // r1 -> NUL-terminated string
inline constexpr std::uint32_t kSysExit = 0x18;          // r1 = reason code (32-bit callers)
inline constexpr std::uint32_t kSysExitExtended = 0x20;  // r1 -> {reason, subcode}

// angel_SWIreason_ReportException reason codes (r1 of SYS_EXIT).
inline constexpr std::uint32_t kAdpStoppedRunTimeErrorUnknown = 0x20023;
inline constexpr std::uint32_t kAdpStoppedApplicationExit = 0x20026;

// Writes a NUL-terminated string to the host console (SYS_WRITE0).
void write0(const char* text);

// Writes one character to the host console (SYS_WRITEC).
void writec(char c);

// Ends the program. Status 0 reports ADP_Stopped_ApplicationExit through SYS_EXIT, which every
// semihosting host maps to a successful exit. A non-zero status uses SYS_EXIT_EXTENDED so the
// host's exit code carries it (QEMU exits with that status); a host without the extension falls
// back to SYS_EXIT with RunTimeErrorUnknown, which QEMU maps to exit code 1.
[[noreturn]] void exit(int status);

}  // namespace ilc::firmware::semihosting
