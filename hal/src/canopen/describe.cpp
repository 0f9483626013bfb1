#include "ilc/canopen/describe.hpp"

#include <cstdio>

#include "ilc/canopen/sdo_abort.hpp"
#include "ilc/hal/dictionary.hpp"

namespace ilc::canopen {

namespace dict = hal::dict;

namespace {

std::string hex(std::uint32_t v, int digits) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%0*X", digits, static_cast<unsigned>(v));
  return b;
}

const char* emcy_meaning(std::uint32_t code) {
  switch (code) {
    case dict::emcy_code::kErrorReset: return "error reset";
    case dict::emcy_code::kCanOverrun: return "CAN overrun";
    case dict::emcy_code::kCanErrorPassive: return "CAN error passive";
    case dict::emcy_code::kHeartbeatLost: return "master heartbeat lost";
    case dict::emcy_code::kBusOffRecovered: return "recovered from bus-off";
    case dict::emcy_code::kRpdoTimeout: return "RPDO timeout";
    default: break;
  }
  // Another code: its class (CiA 301, table of the emergency error codes).
  switch (code >> 12) {
    case 0x1: return "generic error";
    case 0x2: return "current";
    case 0x3: return "voltage";
    case 0x4: return "temperature";
    case 0x5: return "device hardware";
    case 0x6: return "device software";
    case 0x7: return "additional modules";
    case 0x8: return "monitoring";
    case 0x9: return "external error";
    case 0xF: return (code >> 8) == 0xFF ? "device-specific" : "additional functions";
    default: return "manufacturer-specific";
  }
}

std::string object_name(std::uint32_t object) {
  char b[24];
  std::snprintf(b, sizeof b, "0x%04X:%u", static_cast<unsigned>(object >> 8), static_cast<unsigned>(object & 0xFF));
  return b;
}

}  // namespace

std::string node_name(std::uint8_t n) {
  if (dict::is_drive_node(n)) return "drive " + std::to_string(n);
  if (n == dict::kCameraNode) return "camera";
  if (n == dict::kCamera2Node) return "camera 2";
  if (n == dict::kWorldNode) return "world";
  if (n == dict::kMasterNode) return "master";
  return "node " + hex(n, 2);
}

std::string node_names(const NodeSet& nodes) {
  std::string s;
  for (std::uint8_t n = 1; n <= NodeSet::kMaxNode; ++n)
    if (nodes.test(n)) s += (s.empty() ? "" : ", ") + node_name(n);
  return s;
}

std::string describe(const Fault& f) {
  const std::string sync = "SYNC " + std::to_string(f.sync) + ": ";
  switch (f.code) {
    case FaultCode::kNone: return "";
    case FaultCode::kSendFailed:
      return "send of frame " + hex(f.value, 3) + " failed: " + std::string(hal::to_string(f.bus));
    case FaultCode::kReceiveFailed: return "receive failed: " + std::string(hal::to_string(f.bus));
    case FaultCode::kBusOff: return "the CAN controller went bus-off";
    case FaultCode::kReplyTimeout: {
      NodeSet drives = f.nodes;
      drives.reset(dict::kCameraNode);
      drives.reset(dict::kCamera2Node);
      std::string missing = node_names(drives);
      for (std::uint32_t k = 0; k < dict::kMaxCameras; ++k) {
        const std::string what = k == 0 ? "camera point " : "camera 2 point ";
        for (std::uint32_t p = 0; p < dict::kCameraPointCount; ++p)
          if ((f.value & (1U << (dict::kCameraPointCount * k + p))) != 0)
            missing += (missing.empty() ? "" : ", ") + what + std::to_string(p + 1);
      }
      if (f.expected != 0)
        return sync + "no reply from " + missing + " within the synchronous window (" + std::to_string(f.expected) +
               " us)";
      return sync + "no reply from " + missing + " within the reply budget";
    }
    case FaultCode::kHeartbeatLost: return node_name(f.node) + ": heartbeat lost";
    case FaultCode::kNodeRebooted: return node_name(f.node) + " rebooted; started it again";
    case FaultCode::kEmcy:
      return node_name(f.node) + ": EMCY " + hex(f.value, 4) + " (" + emcy_meaning(f.value) + ")";
    case FaultCode::kDriveFault:
      return sync + node_name(f.node) + " reports a fault (statusword " + hex(f.value, 2) + ")";
    case FaultCode::kCameraPointLost:
      return sync + (f.node == dict::kCamera2Node ? "camera 2" : "the camera") + " lost image point " +
             std::to_string(f.value);
    case FaultCode::kSetpointNotEncodable:
      return "the set-point of joint " + std::to_string(f.value) +
             " cannot be sent (not finite, or beyond +-32 rad/s without saturation)";
    case FaultCode::kBringUpTimeout: return "no heartbeat from " + node_names(f.nodes) + " within the bring-up timeout";
    case FaultCode::kNmtTimeout:
      return node_names(f.nodes) + " did not answer the NMT command (boot-up / operational heartbeat) in time";
    case FaultCode::kTrialControlTimeout:
      return "world node did not acknowledge the trial control of trial " + std::to_string(f.value) +
             " after every attempt";
    case FaultCode::kNotOperational: return "the network is not operational";
    case FaultCode::kReturnMoveFailed:
      return "the return to the start did not arrive within " + std::to_string(f.value) + " cycles";
    case FaultCode::kSdoAborted:
      return node_name(f.node) + ": SDO to " + object_name(f.object) + " failed: " +
             (f.expected != 0 ? "the slave aborted with " : "the master aborted with ") + hex(f.value, 8) + " (" +
             abort_name(f.value) + ")";
    case FaultCode::kBootCheckFailed:
      return node_name(f.node) + ": " + object_name(f.object) + " is " + hex(f.value, 8) + ", the cell file expects " +
             hex(f.expected, 8) + " (another device at this node id?)";
    case FaultCode::kSdoQueueFull:
      return node_name(f.node) + ": SDO to " + object_name(f.object) +
             " not sent: the master's SDO queue is full (requests submitted and not released)";
  }
  return to_string(f.code);
}

std::string describe(const MasterCounters& c) {
  char b[512];
  std::snprintf(b, sizeof b,
                "%llu SYNCs, %llu stale (%llu outside the synchronous window) and %llu duplicate replies, %llu "
                "malformed, %llu unexpected, %llu EMCY, "
                "%llu retries, %llu ack timeouts, %llu lost nodes, %llu restarted, %llu send failures, %llu receive "
                "errors, %llu error frames, %llu set-point components saturated at 32 rad/s, %llu heartbeats sent",
                (unsigned long long)c.syncs_sent, (unsigned long long)c.stale_replies,
                (unsigned long long)c.replies_outside_window,
                (unsigned long long)c.duplicate_replies, (unsigned long long)c.malformed_frames,
                (unsigned long long)c.unexpected_frames, (unsigned long long)c.emcy_received,
                (unsigned long long)c.ack_retries, (unsigned long long)c.ack_timeouts,
                (unsigned long long)c.nodes_lost, (unsigned long long)c.nodes_restarted,
                (unsigned long long)c.send_failures, (unsigned long long)c.receive_errors,
                (unsigned long long)c.error_frames, (unsigned long long)c.setpoints_saturated,
                (unsigned long long)c.heartbeats_sent);
  return b;
}

}  // namespace ilc::canopen
