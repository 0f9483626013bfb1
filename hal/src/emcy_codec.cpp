#include "ilc/hal/emcy_codec.hpp"

#include <algorithm>
#include <array>

#include "codec_checks.hpp"
#include "ilc/hal/fixed_point.hpp"

namespace ilc::hal {

Result<CanFrame, CodecStatus> encode_emcy(const Emcy& e) {
  if (!dict::is_valid_node(e.node)) return CodecStatus::kInvalidNode;
  std::array<std::uint8_t, dict::kEmcyDlc> data{};
  fixed_point::put_u16(&data[0], e.code);
  data[2] = e.error_register;
  std::copy(e.manufacturer.begin(), e.manufacturer.end(), data.begin() + 3);
  return CanFrame::classic(dict::emcy_cob(e.node), data).value();
}

Result<Emcy, CodecStatus> decode_emcy(const CanFrame& f) {
  if (!detail::is_classic_data(f)) return CodecStatus::kWrongFormat;
  if (f.id() <= dict::kCobEmcyBase || f.id() > dict::emcy_cob(dict::kMaxNodeId)) return CodecStatus::kWrongId;
  if (f.size() != dict::kEmcyDlc) return CodecStatus::kWrongLength;
  Emcy e;
  e.node = static_cast<std::uint8_t>(f.id() - dict::kCobEmcyBase);
  e.code = fixed_point::get_u16(&f.data()[0]);
  e.error_register = f[2];
  std::copy(f.data().begin() + 3, f.data().end(), e.manufacturer.begin());
  return e;
}

}  // namespace ilc::hal
