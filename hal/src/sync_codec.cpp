#include "ilc/hal/sync_codec.hpp"

#include <array>

#include "codec_checks.hpp"

namespace ilc::hal {

CanFrame encode_sync(SyncCounter counter) {
  const std::array<std::uint8_t, dict::kSyncDlc> data{counter.value()};
  return CanFrame::classic(dict::kCobSync, data).value();
}

Result<SyncCounter, CodecStatus> decode_sync(const CanFrame& f) {
  if (const CodecStatus s = detail::check_classic(f, dict::kCobSync, dict::kSyncDlc); s != CodecStatus::kOk) return s;
  return SyncCounter::from_raw(f[0]);
}

}  // namespace ilc::hal
