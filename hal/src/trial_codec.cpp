#include "ilc/hal/trial_codec.hpp"

#include <array>

#include "codec_checks.hpp"
#include "ilc/hal/fixed_point.hpp"

namespace ilc::hal {
namespace {

constexpr bool valid_command(std::uint8_t c) { return c >= 1 && c <= 4; }
constexpr bool valid_state(std::uint8_t s) { return s <= 4; }

}  // namespace

Result<CanFrame, CodecStatus> encode_trial_control(const TrialControl& c) {
  const auto cmd = static_cast<std::uint8_t>(c.command);
  if (!valid_command(cmd)) return CodecStatus::kOutOfRange;
  std::array<std::uint8_t, dict::kTrialControlDlc> data{};
  fixed_point::put_u16(&data[0], c.trial_index);
  data[2] = cmd;
  return CanFrame::classic(dict::kCobTrialControl, data).value();
}

Result<TrialControl, CodecStatus> decode_trial_control(const CanFrame& f) {
  if (const CodecStatus s = detail::check_classic(f, dict::kCobTrialControl, dict::kTrialControlDlc);
      s != CodecStatus::kOk) {
    return s;
  }
  if (!valid_command(f[2])) return CodecStatus::kOutOfRange;
  return TrialControl{fixed_point::get_u16(f.data().data()), static_cast<dict::TrialCommand>(f[2])};
}

Result<CanFrame, CodecStatus> encode_trial_status(const TrialStatus& s) {
  const auto state = static_cast<std::uint8_t>(s.state);
  if (!valid_state(state)) return CodecStatus::kOutOfRange;
  std::array<std::uint8_t, dict::kTrialStatusDlc> data{};
  fixed_point::put_u16(&data[0], s.trial_index);
  data[2] = state;
  return CanFrame::classic(dict::kCobTrialStatus, data).value();
}

Result<TrialStatus, CodecStatus> decode_trial_status(const CanFrame& f) {
  if (const CodecStatus s = detail::check_classic(f, dict::kCobTrialStatus, dict::kTrialStatusDlc);
      s != CodecStatus::kOk) {
    return s;
  }
  if (!valid_state(f[2])) return CodecStatus::kOutOfRange;
  return TrialStatus{fixed_point::get_u16(f.data().data()), static_cast<dict::TrialState>(f[2])};
}

}  // namespace ilc::hal
