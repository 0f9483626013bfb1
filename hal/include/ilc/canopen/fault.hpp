// What went wrong on the master's side, as a code plus the numbers that
// locate it (no text on the cycle path: describe.hpp turns a Fault into a
// sentence on the host). The master keeps the first fault since the last
// clear_fault() and counts every one (MasterCounters).
#pragma once

#include <cstdint>

#include "ilc/canopen/node_set.hpp"
#include "ilc/hal/status.hpp"

namespace ilc::canopen {

enum class FaultCode : std::uint8_t {
  kNone,
  kSendFailed,            // bus: a frame could not be sent (status in `bus`, COB-ID in `value`)
  kReceiveFailed,         // bus: receive() reported LinkDown, IoError, ... (`bus`)
  kBusOff,                // bus: our controller went bus-off
  kReplyTimeout,          // a SYNC's TPDOs did not all arrive within the reply budget (`nodes`: missing
                          // drives and cameras, `value`: bit 4k+p = camera k+1's point p+1 missing
                          // (one camera: bits 0-3), `sync`; `expected`: the
                          // synchronous window in us when it closed the wait for a drive, else 0)
  kHeartbeatLost,         // a slave's heartbeat is overdue (`node`)
  kNodeRebooted,          // a slave sent a boot-up message while operational and was started again (`node`)
  kEmcy,                  // a slave reported an emergency (`node`, error code in `value`)
  kDriveFault,            // a drive's statusword reports a fault (`node`, statusword in `value`, `sync`)
  kCameraPointLost,       // a camera (`node`: 0x10, or 0x12) flagged a point not valid (point 1..4 in
                          // `value`, `sync`)
  kSetpointNotEncodable,  // a commanded velocity cannot be sent (NaN, or beyond +-32 rad/s without
                          // saturation; joint 1..6 in `value`)
  kBringUpTimeout,        // no heartbeat from `nodes` within the bring-up timeout
  kNmtTimeout,            // `nodes` did not answer an NMT command (boot-up / state) in time, after retries
  kTrialControlTimeout,   // the world node did not acknowledge (trial index in `value`), after retries
  kNotOperational,        // a cycle was asked for while the network is not operational
  kReturnMoveFailed,      // the return to the demonstration's start did not converge (cycles in `value`);
                          // nothing in hal/ or sim/ raises it: a return that does not arrive is the
                          // sequencer's loop::TrialStage::kReturnFailed
  kSdoAborted,            // an SDO step's transfer to `node` failed (boot configuration, reconfiguration or the
                          // CiA 402 enable sequence): abort code in `value` (0x05040000 after
                          // every attempt timed out), `object` = index << 8 | sub; `expected` = 1 when the
                          // slave sent the abort, 0 when the master did
  kBootCheckFailed,       // `node`'s object (`object`) holds `value`, the step expects `expected` (an expect step of
                          // the boot configuration: the cell file's or constant data; the enable sequence's statusword)
  kSdoQueueFull,          // a step's SDO request to `node` (`object`) found the master's SDO queue full
};

struct Fault {
  FaultCode code = FaultCode::kNone;
  std::uint8_t node = 0;
  std::uint8_t sync = 0;                    // the SYNC counter of the cycle, when it matters
  std::uint32_t value = 0;                  // see the codes
  hal::Status bus = hal::Status::kOk;       // the bus status, for bus faults
  NodeSet nodes;                            // the nodes concerned, for several at once
  std::uint32_t object = 0;                 // SDO faults: index << 8 | sub-index
  std::uint32_t expected = 0;               // see the codes
  [[nodiscard]] constexpr bool any() const noexcept { return code != FaultCode::kNone; }
};

constexpr const char* to_string(FaultCode c) noexcept {
  switch (c) {
    case FaultCode::kNone: return "none";
    case FaultCode::kSendFailed: return "send failed";
    case FaultCode::kReceiveFailed: return "receive failed";
    case FaultCode::kBusOff: return "bus-off";
    case FaultCode::kReplyTimeout: return "reply timeout";
    case FaultCode::kHeartbeatLost: return "heartbeat lost";
    case FaultCode::kNodeRebooted: return "node rebooted";
    case FaultCode::kEmcy: return "emergency";
    case FaultCode::kDriveFault: return "drive fault";
    case FaultCode::kCameraPointLost: return "camera point lost";
    case FaultCode::kSetpointNotEncodable: return "set-point cannot be sent";
    case FaultCode::kBringUpTimeout: return "bring-up timeout";
    case FaultCode::kNmtTimeout: return "NMT timeout";
    case FaultCode::kTrialControlTimeout: return "trial control timeout";
    case FaultCode::kNotOperational: return "network not operational";
    case FaultCode::kReturnMoveFailed: return "return to start failed";
    case FaultCode::kSdoAborted: return "SDO configuration failed";
    case FaultCode::kBootCheckFailed: return "boot check failed";
    case FaultCode::kSdoQueueFull: return "SDO queue full";
  }
  return "unknown";
}

}  // namespace ilc::canopen
