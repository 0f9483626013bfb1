// Fuzz target: what a node does with a frame off the bus - hal::identify(),
// every decoder of the dictionary (hal/include/ilc/hal/*_codec.hpp), the error
// frame classifier and the camera feature assembler - on frames built from
// arbitrary bytes.
// Invariants beyond the sanitizers': a frame a decoder accepts is exactly the
// frame its encoder makes of the decoded value (nothing accepted that the
// dictionary does not describe, nothing lost in decoding); decoded physical
// values are finite and inside the dictionary's ranges; a complete camera set
// holds finite, in-range points.
//
// Input: [sync counter byte] then frames, each [kind][id lo][id hi][length][data...].
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>

#include "fuzz_check.hpp"
#include "ilc/hal/camera_codec.hpp"
#include "ilc/hal/camera_feature_assembler.hpp"
#include "ilc/hal/dictionary.hpp"
#include "ilc/hal/drive_feedback_codec.hpp"
#include "ilc/hal/drive_setpoint_codec.hpp"
#include "ilc/hal/emcy_codec.hpp"
#include "ilc/hal/error_frame.hpp"
#include "ilc/hal/heartbeat_codec.hpp"
#include "ilc/hal/message_id.hpp"
#include "ilc/hal/nmt_codec.hpp"
#include "ilc/hal/sync_codec.hpp"
#include "ilc/hal/trial_codec.hpp"

using namespace ilc::hal;

namespace {

// Dictionary COB-IDs, so that most frames reach the decoders' payload checks.
constexpr std::array<std::uint16_t, 24> kIds{0x000, 0x080, 0x081, 0x086, 0x090, 0x0FF, 0x181, 0x183, 0x186, 0x190,
                                             0x290, 0x390, 0x490, 0x191, 0x201, 0x204, 0x206, 0x211, 0x701, 0x706,
                                             0x710, 0x711, 0x77F, 0x7FF};

struct Input {
  const std::uint8_t* p;
  std::size_t n;
  std::uint8_t byte() {
    if (n == 0) return 0;
    --n;
    return *p++;
  }
};

bool make_frame(Input& in, CanFrame& out) {
  if (in.n < 4) return false;
  const std::uint8_t kind = in.byte();
  const std::uint16_t raw_id = static_cast<std::uint16_t>(in.byte() | in.byte() << 8);
  const std::uint32_t id = (kind & 0x80) ? kIds[raw_id % kIds.size()] : (raw_id & 0x7FF);
  std::size_t len = in.byte() % 65;
  std::array<std::uint8_t, 64> data{};
  for (std::size_t i = 0; i < len; ++i) data[i] = in.byte();
  switch (kind & 0x07) {
    case 0:
    case 1:
    case 2: {  // classic, the common case
      auto f = CanFrame::classic(id, std::span<const std::uint8_t>(data.data(), len > 8 ? 8 : len));
      if (!f.ok()) return false;
      out = f.value();
      return true;
    }
    case 3: {  // FD
      while (!is_valid_fd_length(len)) --len;
      auto f = CanFrame::fd(id, std::span<const std::uint8_t>(data.data(), len), IdFormat::Standard,
                            FdFlags{(kind & 0x10) != 0, false});  // ESI is set by hardware, not by an encoder
      if (!f.ok()) return false;
      out = f.value();
      return true;
    }
    case 4: {  // extended id
      auto f = CanFrame::classic(id | static_cast<std::uint32_t>(raw_id) << 11,
                                 std::span<const std::uint8_t>(data.data(), len > 8 ? 8 : len), IdFormat::Extended);
      if (!f.ok()) return false;
      out = f.value();
      return true;
    }
    case 5: {
      auto f = CanFrame::remote(id, static_cast<std::uint8_t>(len % 9));
      if (!f.ok()) return false;
      out = f.value();
      return true;
    }
    default: {
      auto f = CanFrame::error(raw_id & 0x1FFFFFFF, std::span<const std::uint8_t>(data.data(), len > 8 ? 8 : len));
      if (!f.ok()) return false;
      out = f.value();
      return true;
    }
  }
}

void check_image_point(const ImagePoint& p) {
  ILC_FUZZ_CHECK(std::isfinite(p.u) && std::isfinite(p.v));
  ILC_FUZZ_CHECK(std::abs(p.u) <= 8.388608e-3 && std::abs(p.v) <= 8.388608e-3);
}

template <typename R, typename Encode>
void expect_round_trip(const R& decoded, const CanFrame& frame, Encode encode) {
  if (!decoded.ok()) return;
  const auto again = encode(decoded.value());
  ILC_FUZZ_CHECK(again.ok());
  ILC_FUZZ_CHECK(again.value() == frame);
}

void decode_everything(const CanFrame& f, SyncCounter expected) {
  (void)to_string(identify(f).kind);
  if (const auto e = classify_error_frame(f); e.ok()) ILC_FUZZ_CHECK(f.is_error());
  expect_round_trip(decode_nmt(f), f, [](const NmtMessage& m) { return encode_nmt(m); });
  if (auto s = decode_sync(f); s.ok()) ILC_FUZZ_CHECK(encode_sync(s.value()) == f);
  expect_round_trip(decode_heartbeat(f), f, [](const Heartbeat& h) { return encode_heartbeat(h); });
  expect_round_trip(decode_emcy(f), f, [](const Emcy& e) { return encode_emcy(e); });
  expect_round_trip(decode_trial_control(f), f, [](const TrialControl& t) { return encode_trial_control(t); });
  expect_round_trip(decode_trial_status(f), f, [](const TrialStatus& t) { return encode_trial_status(t); });
  for (std::uint8_t drive = 0; drive <= 7; ++drive) {
    const auto sp = decode_drive_setpoint(f, drive, expected);
    if (sp.ok()) {
      ILC_FUZZ_CHECK(std::isfinite(sp.value().target_velocity) && std::abs(sp.value().target_velocity) <= 32.0);
      ILC_FUZZ_CHECK(sp.value().sync == expected);
    }
    expect_round_trip(sp, f, [&](const DriveSetpoint& s) { return encode_drive_setpoint(drive, s); });
    const auto fb = decode_drive_feedback(f, drive, expected);
    if (fb.ok()) {
      ILC_FUZZ_CHECK(std::isfinite(fb.value().position) && std::abs(fb.value().position) <= 100.0);
      ILC_FUZZ_CHECK(std::isfinite(fb.value().velocity) && std::abs(fb.value().velocity) <= 32.768);
    }
    expect_round_trip(fb, f, [&](const DriveFeedback& d) { return encode_drive_feedback(drive, d); });
  }
  for (std::size_t point = 0; point <= 4; ++point) {
    const auto cp = decode_camera_point(f, point, expected);
    if (cp.ok()) check_image_point(cp.value());
    expect_round_trip(cp, f, [&](const ImagePoint& p) { return encode_camera_point(point, p, expected); });
  }
  const auto fd = decode_camera_features_fd(f, expected);
  if (fd.ok())
    for (const ImagePoint& p : fd.value().points) check_image_point(p);
  expect_round_trip(fd, f, [&](const CameraFeatures& c) { return encode_camera_features_fd(c, f.fd_flags().bit_rate_switch); });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Input in{data, size};
  const auto counter = SyncCounter::from_raw(in.byte());
  const SyncCounter expected = counter.ok() ? counter.value() : SyncCounter::from_raw(1).value();
  CameraFeatureAssembler assembler;
  SyncCounter assembling = expected;  // the SYNC the assembler collects the points of
  assembler.begin(assembling);
  CanFrame f;
  while (make_frame(in, f)) {
    decode_everything(f, expected);
    const std::uint8_t before = assembler.received_mask();
    const CodecStatus s = f.is_fd() ? assembler.accept_fd(f) : assembler.accept(f);
    if (s != CodecStatus::kOk) ILC_FUZZ_CHECK(assembler.received_mask() == before);  // a rejected frame changes nothing
    if (assembler.complete()) {
      for (const ImagePoint& p : assembler.features().points) check_image_point(p);
      ILC_FUZZ_CHECK(assembler.features().sync == assembling);  // only points of the SYNC it was begun for
      assembling = assembling.next();
      assembler.begin(assembling);
    }
  }
  return 0;
}
