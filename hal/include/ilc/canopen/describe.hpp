// Faults as sentences, for messages and logs on the host (hosted part of
// hal/: it builds std::string). Nothing on the cycle path calls it.
#pragma once

#include <cstdint>
#include <string>

#include "ilc/canopen/fault.hpp"
#include "ilc/canopen/master.hpp"

namespace ilc::canopen {

// "drive 3", "camera", "world", "master", "node 0x42".
std::string node_name(std::uint8_t node);
// "drive 1, drive 4, camera".
std::string node_names(const NodeSet& nodes);
// e.g. "SYNC 17: no reply from drive 3, camera point 2 within 200 ms",
// "camera: heartbeat lost", "drive 2: EMCY 0x8250 (RPDO timeout)", "" for kNone.
std::string describe(const Fault& fault);
// One line of the master's counters.
std::string describe(const MasterCounters& counters);

}  // namespace ilc::canopen
