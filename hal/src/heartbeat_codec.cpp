#include "ilc/hal/heartbeat_codec.hpp"

#include <array>

#include "codec_checks.hpp"

namespace ilc::hal {

Result<CanFrame, CodecStatus> encode_heartbeat(const Heartbeat& h) {
  if (!dict::is_valid_node(h.node)) return CodecStatus::kInvalidNode;
  const auto state = static_cast<std::uint8_t>(h.state);
  if (!is_valid_nmt_state(state)) return CodecStatus::kOutOfRange;
  const std::array<std::uint8_t, dict::kHeartbeatDlc> data{state};
  return CanFrame::classic(dict::heartbeat_cob(h.node), data).value();
}

Result<Heartbeat, CodecStatus> decode_heartbeat(const CanFrame& f) {
  if (!detail::is_classic_data(f)) return CodecStatus::kWrongFormat;
  if (f.id() <= dict::kCobHeartbeatBase || f.id() > dict::heartbeat_cob(dict::kMaxNodeId)) return CodecStatus::kWrongId;
  if (f.size() != dict::kHeartbeatDlc) return CodecStatus::kWrongLength;
  if (!is_valid_nmt_state(f[0])) return CodecStatus::kOutOfRange;
  return Heartbeat{static_cast<std::uint8_t>(f.id() - dict::kCobHeartbeatBase), static_cast<dict::NmtState>(f[0])};
}

}  // namespace ilc::hal
