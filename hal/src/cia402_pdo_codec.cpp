#include "ilc/hal/cia402_pdo_codec.hpp"

#include <array>

#include "codec_checks.hpp"
#include "ilc/hal/dictionary.hpp"
#include "ilc/hal/fixed_point.hpp"

namespace ilc::hal {

namespace {
// The whole INTEGER32 range of 0x6064 (a stock drive reports any position).
constexpr std::int32_t kPositionRawMax = 2'147'483'647;
}  // namespace

Result<CanFrame, CodecStatus> encode_cia402_setpoint(std::uint8_t drive, const Cia402Setpoint& sp,
                                                     const Cia402Units& units) {
  if (!dict::is_drive_node(drive)) return CodecStatus::kInvalidNode;
  const auto raw = fixed_point::quantize(sp.target_velocity, units.velocity_resolution, units.velocity_max_raw);
  if (!raw.ok()) return raw.status();
  std::array<std::uint8_t, kCia402PdoDlc> data{};
  fixed_point::put_u16(&data[0], sp.controlword);
  fixed_point::put_i32(&data[2], raw.value());
  return CanFrame::classic(dict::drive_setpoint_cob(drive), data).value();
}

Result<Cia402Setpoint, CodecStatus> decode_cia402_setpoint(const CanFrame& f, std::uint8_t drive,
                                                           const Cia402Units& units) {
  if (!dict::is_drive_node(drive)) return CodecStatus::kInvalidNode;
  if (const CodecStatus s = detail::check_classic(f, dict::drive_setpoint_cob(drive), kCia402PdoDlc); s != CodecStatus::kOk)
    return s;
  const std::uint8_t* d = f.data().data();
  const std::int32_t raw = fixed_point::get_i32(d + 2);
  if (raw > units.velocity_max_raw || raw < -units.velocity_max_raw) return CodecStatus::kOutOfRange;
  return Cia402Setpoint{fixed_point::get_u16(d), fixed_point::to_physical(raw, units.velocity_resolution)};
}

Result<CanFrame, CodecStatus> encode_cia402_feedback(std::uint8_t drive, const Cia402Feedback& fb,
                                                     const Cia402Units& units) {
  if (!dict::is_drive_node(drive)) return CodecStatus::kInvalidNode;
  const auto raw = fixed_point::quantize(fb.position, units.position_resolution, kPositionRawMax);
  if (!raw.ok()) return raw.status();
  std::array<std::uint8_t, kCia402PdoDlc> data{};
  fixed_point::put_u16(&data[0], fb.statusword);
  fixed_point::put_i32(&data[2], raw.value());
  return CanFrame::classic(dict::drive_feedback_cob(drive), data).value();
}

Result<Cia402Feedback, CodecStatus> decode_cia402_feedback(const CanFrame& f, std::uint8_t drive,
                                                           const Cia402Units& units) {
  if (!dict::is_drive_node(drive)) return CodecStatus::kInvalidNode;
  if (const CodecStatus s = detail::check_classic(f, dict::drive_feedback_cob(drive), kCia402PdoDlc); s != CodecStatus::kOk)
    return s;
  const std::uint8_t* d = f.data().data();
  return Cia402Feedback{fixed_point::get_u16(d), fixed_point::to_physical(fixed_point::get_i32(d + 2), units.position_resolution)};
}

}  // namespace ilc::hal
