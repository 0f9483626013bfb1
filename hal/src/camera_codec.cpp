#include "ilc/hal/camera_codec.hpp"

#include <array>

#include "codec_checks.hpp"
#include "ilc/hal/fixed_point.hpp"

namespace ilc::hal {
namespace {

constexpr bool coordinate_raw_in_range(std::int32_t raw) {
  return raw <= dict::kImageCoordinateMaxRaw && raw >= -dict::kImageCoordinateMaxRaw;
}

CodecStatus quantize_point(const ImagePoint& p, std::int32_t& u, std::int32_t& v) {
  const auto ru = fixed_point::quantize(p.u, dict::kImageCoordinateResolution, dict::kImageCoordinateMaxRaw);
  if (!ru.ok()) return ru.status();
  const auto rv = fixed_point::quantize(p.v, dict::kImageCoordinateResolution, dict::kImageCoordinateMaxRaw);
  if (!rv.ok()) return rv.status();
  u = ru.value();
  v = rv.value();
  return CodecStatus::kOk;
}

}  // namespace

Result<CanFrame, CodecStatus> encode_camera_point(std::size_t point, const ImagePoint& p, SyncCounter sync,
                                                  std::size_t camera) {
  if (point >= dict::kCameraPointCount || camera >= dict::kMaxCameras) return CodecStatus::kInvalidNode;
  std::int32_t u = 0;
  std::int32_t v = 0;
  if (const CodecStatus s = quantize_point(p, u, v); s != CodecStatus::kOk) return s;
  std::array<std::uint8_t, dict::kCameraPointDlc> data{};
  fixed_point::put_i24(&data[0], u);
  fixed_point::put_i24(&data[3], v);
  data[6] = sync.value();
  data[7] = static_cast<std::uint8_t>(point | (p.valid ? dict::camera_point_byte::kValid : 0));
  return CanFrame::classic(dict::camera_point_cob(point, camera), data).value();
}

Result<ImagePoint, CodecStatus> decode_camera_point(const CanFrame& f, std::size_t point, SyncCounter expected,
                                                    std::size_t camera) {
  if (point >= dict::kCameraPointCount || camera >= dict::kMaxCameras) return CodecStatus::kInvalidNode;
  if (const CodecStatus s = detail::check_classic(f, dict::camera_point_cob(point, camera), dict::kCameraPointDlc);
      s != CodecStatus::kOk) {
    return s;
  }
  const std::uint8_t* d = f.data().data();
  const std::int32_t u = fixed_point::get_i24(d);
  const std::int32_t v = fixed_point::get_i24(d + 3);
  if (!coordinate_raw_in_range(u) || !coordinate_raw_in_range(v)) return CodecStatus::kOutOfRange;
  const auto sync = SyncCounter::from_raw(d[6]);
  if (!sync.ok()) return sync.status();
  const std::uint8_t pb = d[7];
  if ((pb & dict::camera_point_byte::kReservedMask) != 0) return CodecStatus::kReservedBitsSet;
  if ((pb & dict::camera_point_byte::kIndexMask) != point) return CodecStatus::kOutOfRange;
  if (sync.value() != expected) return CodecStatus::kWrongSyncCounter;
  return ImagePoint{fixed_point::to_physical(u, dict::kImageCoordinateResolution),
                    fixed_point::to_physical(v, dict::kImageCoordinateResolution),
                    (pb & dict::camera_point_byte::kValid) != 0};
}

Result<CanFrame, CodecStatus> encode_camera_features_fd(const CameraFeatures& features, bool bit_rate_switch) {
  return encode_camera_features_fd(0, features, bit_rate_switch);
}

Result<CanFrame, CodecStatus> encode_camera_features_fd(std::size_t camera, const CameraFeatures& features,
                                                        bool bit_rate_switch) {
  if (camera >= dict::kMaxCameras) return CodecStatus::kInvalidNode;
  std::array<std::uint8_t, dict::kCameraFdLength> data{};
  std::uint8_t mask = 0;
  for (std::size_t p = 0; p < dict::kCameraPointCount; ++p) {
    std::int32_t u = 0;
    std::int32_t v = 0;
    if (const CodecStatus s = quantize_point(features.points[p], u, v); s != CodecStatus::kOk) return s;
    fixed_point::put_i24(&data[6 * p], u);
    fixed_point::put_i24(&data[6 * p + 3], v);
    if (features.points[p].valid) mask = static_cast<std::uint8_t>(mask | (1U << p));
  }
  data[24] = features.sync.value();
  data[25] = mask;
  return CanFrame::fd(dict::camera_features_fd_cob(camera), data, IdFormat::Standard, FdFlags{bit_rate_switch, false}).value();
}

Result<CameraFeatures, CodecStatus> decode_camera_features_fd(const CanFrame& f, SyncCounter expected,
                                                              std::size_t camera) {
  if (camera >= dict::kMaxCameras) return CodecStatus::kInvalidNode;
  if (!f.is_fd() || f.is_extended() || f.is_error()) return CodecStatus::kWrongFormat;
  if (f.id() != dict::camera_features_fd_cob(camera)) return CodecStatus::kWrongId;
  if (f.size() != dict::kCameraFdLength) return CodecStatus::kWrongLength;
  const std::uint8_t* d = f.data().data();
  CameraFeatures out;
  for (std::size_t p = 0; p < dict::kCameraPointCount; ++p) {
    const std::int32_t u = fixed_point::get_i24(d + 6 * p);
    const std::int32_t v = fixed_point::get_i24(d + 6 * p + 3);
    if (!coordinate_raw_in_range(u) || !coordinate_raw_in_range(v)) return CodecStatus::kOutOfRange;
    out.points[p] = ImagePoint{fixed_point::to_physical(u, dict::kImageCoordinateResolution),
                               fixed_point::to_physical(v, dict::kImageCoordinateResolution),
                               ((d[25] >> p) & 1U) != 0};
  }
  const auto sync = SyncCounter::from_raw(d[24]);
  if (!sync.ok()) return sync.status();
  if ((d[25] & dict::kCameraFdValidReservedMask) != 0) return CodecStatus::kReservedBitsSet;
  for (std::size_t i = 26; i < dict::kCameraFdLength; ++i) {
    if (d[i] != 0) return CodecStatus::kReservedBitsSet;
  }
  if (sync.value() != expected) return CodecStatus::kWrongSyncCounter;
  out.sync = sync.value();
  return out;
}

}  // namespace ilc::hal
