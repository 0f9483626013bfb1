#include "ilc/hal/nmt_codec.hpp"

#include <array>

#include "codec_checks.hpp"

namespace ilc::hal {

Result<CanFrame, CodecStatus> encode_nmt(const NmtMessage& m) {
  if (m.node > dict::kMaxNodeId) return CodecStatus::kInvalidNode;
  const auto cmd = static_cast<std::uint8_t>(m.command);
  if (!is_valid_nmt_command(cmd)) return CodecStatus::kOutOfRange;
  const std::array<std::uint8_t, dict::kNmtDlc> data{cmd, m.node};
  return CanFrame::classic(dict::kCobNmt, data).value();
}

Result<NmtMessage, CodecStatus> decode_nmt(const CanFrame& f) {
  if (const CodecStatus s = detail::check_classic(f, dict::kCobNmt, dict::kNmtDlc); s != CodecStatus::kOk) return s;
  if (!is_valid_nmt_command(f[0]) || f[1] > dict::kMaxNodeId) return CodecStatus::kOutOfRange;
  return NmtMessage{static_cast<dict::NmtCommand>(f[0]), f[1]};
}

}  // namespace ilc::hal
