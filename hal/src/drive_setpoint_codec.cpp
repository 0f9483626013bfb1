#include "ilc/hal/drive_setpoint_codec.hpp"

#include <array>

#include "codec_checks.hpp"
#include "ilc/hal/fixed_point.hpp"

namespace ilc::hal {

Result<CanFrame, CodecStatus> encode_drive_setpoint(std::uint8_t drive, const DriveSetpoint& sp) {
  if (!dict::is_drive_node(drive)) return CodecStatus::kInvalidNode;
  const auto raw = fixed_point::quantize(sp.target_velocity, dict::kTargetVelocityResolution, dict::kTargetVelocityMaxRaw);
  if (!raw.ok()) return raw.status();
  std::array<std::uint8_t, dict::kDriveSetpointDlc> data{};
  fixed_point::put_i32(&data[0], raw.value());
  data[4] = sp.sync.value();
  data[5] = sp.control.to_byte();
  return CanFrame::classic(dict::drive_setpoint_cob(drive), data).value();
}

Result<DriveSetpoint, CodecStatus> decode_drive_setpoint(const CanFrame& f, std::uint8_t drive, SyncCounter expected) {
  if (!dict::is_drive_node(drive)) return CodecStatus::kInvalidNode;
  if (const CodecStatus s = detail::check_classic(f, dict::drive_setpoint_cob(drive), dict::kDriveSetpointDlc);
      s != CodecStatus::kOk) {
    return s;
  }
  const std::uint8_t* d = f.data().data();
  const std::int32_t raw = fixed_point::get_i32(d);
  if (raw > dict::kTargetVelocityMaxRaw || raw < -dict::kTargetVelocityMaxRaw) return CodecStatus::kOutOfRange;
  const auto sync = SyncCounter::from_raw(d[4]);
  if (!sync.ok()) return sync.status();
  const auto control = DriveControl::from_byte(d[5]);
  if (!control.ok()) return control.status();
  if (sync.value() != expected) return CodecStatus::kWrongSyncCounter;
  return DriveSetpoint{fixed_point::to_physical(raw, dict::kTargetVelocityResolution), sync.value(), control.value()};
}

}  // namespace ilc::hal
