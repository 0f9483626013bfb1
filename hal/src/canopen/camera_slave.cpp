#include "ilc/canopen/camera_slave.hpp"

#include <algorithm>
#include <cmath>

#include "ilc/hal/emcy_codec.hpp"

namespace ilc::canopen {

void CameraSlave::publish(const std::array<double, kCoordinates>& features, bool measured, hal::SyncCounter counter,
                          Transmitter& tx) noexcept {
  if (!nmt_.operational()) return;
  hal::CameraFeatures cf;
  cf.sync = counter;
  for (std::size_t p = 0; p < hal::dict::kCameraPointCount; ++p) {
    const double u = features[2 * p];
    const double v = features[2 * p + 1];
    const bool representable = std::isfinite(u) && std::isfinite(v) &&
                               std::fabs(u) <= hal::dict::kImageCoordinateMax &&
                               std::fabs(v) <= hal::dict::kImageCoordinateMax;
    cf.points[p] = representable && measured ? hal::ImagePoint{u, v, true} : hal::ImagePoint{0.0, 0.0, false};
    if (!cf.points[p].valid) ++counters_.points_invalid;
  }
  if (use_fd_) {
    const auto frame = hal::encode_camera_features_fd(camera_, cf);
    if (!frame) {
      ++counters_.encode_failures;
      return;
    }
    if (tx.send(frame.value()) == hal::Status::kOk) ++counters_.frames_sent;
    return;
  }
  for (std::size_t p = 0; p < hal::dict::kCameraPointCount; ++p) {
    const auto frame = hal::encode_camera_point(p, cf.points[p], counter, camera_);
    if (!frame) {  // only representable values reach the encoder: cannot happen
      ++counters_.encode_failures;
      continue;
    }
    for (std::size_t i = 0; i < hal::dict::kCameraPointDlc; ++i) last_points_[p][i] = frame.value()[i];
    if (tx.send(frame.value()) == hal::Status::kOk) ++counters_.frames_sent;
  }
}

void CameraSlave::on_sdo_request(const hal::ReceivedFrame& rx, Transmitter& tx) noexcept {
  if (!nmt_.sdo_allowed()) {
    ++counters_.sdo_refused;
    return;
  }
  ObjectDictionary od = dictionary();
  sdo_.on_request(rx, od, tx);
}

void CameraSlave::report_communication_error(std::uint16_t code, Transmitter& tx) noexcept {
  if (!nmt_.emcy_allowed()) return;
  errors_.record(code);
  hal::Emcy e;
  e.node = nmt_.node();
  e.code = code;
  e.error_register = hal::dict::error_register::kCommunication;
  if (const auto f = hal::encode_emcy(e)) (void)tx.send(f.value());
}

void CameraSlave::read(const ObjectEntry& e, std::span<std::uint8_t> out) const noexcept {
  if (read_communication_object(e, out, camera_od::kIdentity, nmt_.node(), 0, nmt_.heartbeat_period())) return;
  const std::size_t p = e.index & 0x3U;
  if (e.index == 0x1003) {
    errors_.read(e, out);
  } else if (e.index >= 0x1800 && e.index <= 0x1803) {
    if (e.sub == 0) encode_integer(2, out);
    if (e.sub == 1) encode_integer(hal::dict::camera_point_cob(p, camera_), out);
    if (e.sub == 2) encode_integer(1, out);  // after every SYNC
  } else if (e.index >= 0x1A00 && e.index <= 0x1A03) {
    const auto object = static_cast<std::uint32_t>(0x2100 + p) << 16;
    constexpr std::array<std::uint32_t, 4> kSubAndBits{0x0118, 0x0218, 0x0308, 0x0408};
    encode_integer(e.sub == 0 ? 4 : static_cast<std::int64_t>(object | kSubAndBits[e.sub - 1U]), out);
  } else if (e.index >= 0x2100 && e.index <= 0x2103) {
    const auto& b = last_points_[p];
    switch (e.sub) {
      case 0: encode_integer(4, out); break;
      case 1: std::copy_n(b.begin(), 3, out.begin()); break;
      case 2: std::copy_n(b.begin() + 3, 3, out.begin()); break;
      case 3: out[0] = b[6]; break;
      case 4: out[0] = b[7]; break;
      default: break;
    }
  }
}

SdoAbort CameraSlave::write(const ObjectEntry& e, std::span<const std::uint8_t> value) noexcept {
  if (e.index == 0x1003) return errors_.write(decode_integer(e.type, value));
  if (e.index != 0x1017) return SdoAbort::kReadOnly;
  nmt_.set_heartbeat_period(decode_integer(e.type, value) * hal::milliseconds(1));
  return SdoAbort::kNone;
}

}  // namespace ilc::canopen
