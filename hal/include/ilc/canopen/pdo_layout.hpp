// Which PDO layout the drives use on the bus (docs/can.md, "The bus contract"):
//   kProject   the project's: the set-point carries the SYNC counter it was
//              computed for and a control byte, the feedback the counter it
//              answers and the statusword's low byte (drive_setpoint_codec.hpp,
//              drive_feedback_codec.hpp). What the simulated drives hold after a reset.
//   kStandard  CiA 402's: RPDO1 controlword + target velocity, TPDO1 statusword
//              + position actual (cia402_pdo_codec.hpp), mapped by the master at
//              boot; which SYNC a TPDO answers is the reception window, and the
//              drives are enabled by the controlword sequence over SDO.
// The camera keeps its layout (with its counter) in both: it follows no device profile.
#pragma once

#include <cstdint>

namespace ilc::canopen {

enum class PdoLayout : std::uint8_t { kProject, kStandard };

}  // namespace ilc::canopen
