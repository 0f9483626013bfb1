// What the board support (startup_mps2_an386.cpp) offers the application.
#pragma once

#include <cstdint>

namespace ilc::firmware {

// Bytes of the reserved stack region (linker script: .stack) that have been written since reset.
// The startup code fills the unused stack with a pattern before main(); this scans for the
// lowest overwritten word. It is a measured high-water mark of the run so far, a lower bound of
// the worst case; the static bound comes from -fstack-usage (scripts/stack_report.py).
std::uint32_t stack_peak_bytes();

// Size of the reserved stack region in bytes.
std::uint32_t stack_size_bytes();

}  // namespace ilc::firmware
