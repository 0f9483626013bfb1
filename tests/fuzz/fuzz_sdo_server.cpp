// Fuzz target: the drive's and the camera's SDO servers (sdo_server.hpp over
// their dictionaries) on arbitrary request frames, with time moving between
// them. Besides the sanitizers: every answer is one 8-byte frame on
// 0x580 + node with a server command specifier (0..4), at most one per
// request; an abort carries a code the project names; the drive's
// configuration stays inside the ranges its dictionary allows whatever was
// written (a quick stop option it has, at most 8 errors held, a window and an
// RPDO timeout consistent with the cycle period).
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "fuzz_check.hpp"
#include "ilc/canopen/camera_slave.hpp"
#include "ilc/canopen/drive_slave.hpp"
#include "ilc/hal/static_bus.hpp"

namespace co = ilc::canopen;
namespace hal = ilc::hal;

namespace {
std::uint32_t read_u32(co::DriveSlave& d, std::uint16_t index, std::uint8_t sub) {
  std::uint8_t b[co::kMaxObjectSize] = {};
  std::size_t n = 0;
  ILC_FUZZ_CHECK(d.dictionary().upload(index, sub, b, n) == co::SdoAbort::kNone && n == 4);
  return static_cast<std::uint32_t>(co::decode_integer(co::DataType::kUnsigned32, std::span<const std::uint8_t>(b, n)));
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static hal::StaticMedium<64, 2> medium({"client", "slaves"});
  co::Transmitter tx(medium.endpoint(1));
  co::DriveSlave drive(3, co::DriveSlaveConfig{});
  drive.reset_application();
  drive.nmt().boot(0);
  co::CameraSlave camera(hal::milliseconds(50), false);
  camera.nmt().boot(0);
  hal::ReceivedFrame drop;
  while (medium.endpoint(0).receive(drop, 0) == hal::Status::kOk) {
  }
  hal::Nanos now = 0;
  // Each request: 1 byte of control (target, DLC, time step), then up to 8 data bytes.
  while (size > 0) {
    const std::uint8_t control = data[0];
    ++data;
    --size;
    const std::size_t dlc = (control & 0x0F) > 8 ? 8 : (control & 0x0F);
    std::uint8_t bytes[8] = {};
    const std::size_t n = dlc < size ? dlc : size;
    std::memcpy(bytes, data, n);
    data += n;
    size -= n;
    now += static_cast<hal::Nanos>((control >> 5) & 0x3) * hal::milliseconds(300);
    const bool to_camera = (control & 0x10) != 0;
    const std::uint16_t cob = to_camera ? 0x610 : 0x603;
    const auto frame = hal::CanFrame::classic(cob, std::span<const std::uint8_t>(bytes, dlc));
    if (!frame) continue;
    (void)drive.process(now, tx);
    (void)camera.process(now, tx);
    while (medium.endpoint(0).receive(drop, 0) == hal::Status::kOk) {
    }
    if (to_camera) {
      camera.on_sdo_request({frame.value(), now}, tx);
    } else {
      drive.on_sdo_request({frame.value(), now}, tx);
    }
    int answers = 0;
    hal::ReceivedFrame rx;
    while (medium.endpoint(0).receive(rx, 0) == hal::Status::kOk) {
      if (rx.frame.id() == 0x083) continue;  // an EMCY of the drive (a controlword write may reset a fault)
      ++answers;
      ILC_FUZZ_CHECK(rx.frame.id() == (to_camera ? 0x590U : 0x583U));
      ILC_FUZZ_CHECK(rx.frame.size() == 8);
      const std::uint8_t cs = rx.frame[0] >> 5;
      ILC_FUZZ_CHECK(cs <= 4);
      if (cs == 4) {
        const std::uint32_t code = static_cast<std::uint32_t>(rx.frame[4]) | (static_cast<std::uint32_t>(rx.frame[5]) << 8) |
                                   (static_cast<std::uint32_t>(rx.frame[6]) << 16) |
                                   (static_cast<std::uint32_t>(rx.frame[7]) << 24);
        ILC_FUZZ_CHECK(std::strcmp(co::abort_name(code), "unknown abort code") != 0);
      }
    }
    ILC_FUZZ_CHECK(answers <= 1);
    ILC_FUZZ_CHECK(dlc == 8 || answers == 0);
    const co::DriveSlaveConfig& c = drive.config();
    ILC_FUZZ_CHECK(c.abort_connection >= 0 && c.abort_connection <= 3);
    ILC_FUZZ_CHECK(c.heartbeat_period >= 0 && c.heartbeat_period <= 65535 * hal::milliseconds(1));
    ILC_FUZZ_CHECK(c.rpdo_timeout >= 0 && c.rpdo_timeout <= 65535 * hal::milliseconds(1));
    ILC_FUZZ_CHECK(std::abs(drive.commanded_velocity()) <= 32.0);
    const std::int16_t q = drive.quick_stop_option();
    ILC_FUZZ_CHECK(q == 0 || q == 1 || q == 2 || q == 5 || q == 6);
    ILC_FUZZ_CHECK(drive.errors().count() <= co::ErrorHistory::kDepth);
    // The cycle objects stay consistent whatever order they were written in.
    const std::uint32_t period = read_u32(drive, 0x1006, 0), window = read_u32(drive, 0x1007, 0);
    if (period != 0) {
      ILC_FUZZ_CHECK(window <= period);
      ILC_FUZZ_CHECK(c.rpdo_timeout == 0 || c.rpdo_timeout > hal::microseconds(period));
    }
  }
  return 0;
}
