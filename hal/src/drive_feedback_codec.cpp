#include "ilc/hal/drive_feedback_codec.hpp"

#include <array>

#include "codec_checks.hpp"
#include "ilc/hal/fixed_point.hpp"

namespace ilc::hal {

Result<CanFrame, CodecStatus> encode_drive_feedback(std::uint8_t drive, const DriveFeedback& fb) {
  if (!dict::is_drive_node(drive)) return CodecStatus::kInvalidNode;
  const auto pos = fixed_point::quantize(fb.position, dict::kPositionResolution, dict::kPositionMaxRaw);
  if (!pos.ok()) return pos.status();
  const auto vel = fixed_point::quantize(fb.velocity, dict::kVelocityActualResolution, dict::kVelocityActualMaxRaw);
  if (!vel.ok()) return vel.status();
  std::array<std::uint8_t, dict::kDriveFeedbackDlc> data{};
  fixed_point::put_i32(&data[0], pos.value());
  fixed_point::put_i16(&data[4], static_cast<std::int16_t>(vel.value()));
  data[6] = fb.statusword;
  data[7] = fb.sync.value();
  return CanFrame::classic(dict::drive_feedback_cob(drive), data).value();
}

Result<DriveFeedback, CodecStatus> decode_drive_feedback(const CanFrame& f, std::uint8_t drive, SyncCounter expected) {
  if (!dict::is_drive_node(drive)) return CodecStatus::kInvalidNode;
  if (const CodecStatus s = detail::check_classic(f, dict::drive_feedback_cob(drive), dict::kDriveFeedbackDlc);
      s != CodecStatus::kOk) {
    return s;
  }
  const std::uint8_t* d = f.data().data();
  const std::int32_t pos = fixed_point::get_i32(d);
  const std::int16_t vel = fixed_point::get_i16(d + 4);
  if (pos > dict::kPositionMaxRaw || pos < -dict::kPositionMaxRaw) return CodecStatus::kOutOfRange;
  if (vel > dict::kVelocityActualMaxRaw || vel < -dict::kVelocityActualMaxRaw) return CodecStatus::kOutOfRange;
  const auto sync = SyncCounter::from_raw(d[7]);
  if (!sync.ok()) return sync.status();
  if (sync.value() != expected) return CodecStatus::kWrongSyncCounter;
  return DriveFeedback{fixed_point::to_physical(pos, dict::kPositionResolution),
                       fixed_point::to_physical(vel, dict::kVelocityActualResolution), d[6], sync.value()};
}

}  // namespace ilc::hal
