#include "ilc/hal/can_frame.hpp"

#include <algorithm>

namespace ilc::hal {
namespace {

bool id_fits(std::uint32_t id, IdFormat format) {
  return id <= (format == IdFormat::Extended ? kMaxExtendedId : kMaxStandardId);
}

}  // namespace

Result<CanFrame, Status> CanFrame::classic(std::uint32_t id, std::span<const std::uint8_t> data, IdFormat format) {
  if (!id_fits(id, format)) return Status::kInvalidId;
  if (data.size() > kMaxClassicLength) return Status::kInvalidLength;
  CanFrame f;
  f.id_ = id;
  f.size_ = static_cast<std::uint8_t>(data.size());
  f.flags_ = format == IdFormat::Extended ? kExtended : 0;
  std::copy(data.begin(), data.end(), f.data_.begin());
  return f;
}

Result<CanFrame, Status> CanFrame::remote(std::uint32_t id, std::uint8_t dlc, IdFormat format) {
  if (!id_fits(id, format)) return Status::kInvalidId;
  if (dlc > kMaxClassicLength) return Status::kInvalidLength;
  CanFrame f;
  f.id_ = id;
  f.size_ = dlc;
  f.flags_ = static_cast<std::uint8_t>(kRemote | (format == IdFormat::Extended ? kExtended : 0));
  return f;
}

Result<CanFrame, Status> CanFrame::fd(std::uint32_t id, std::span<const std::uint8_t> data, IdFormat format,
                                      FdFlags flags) {
  if (!id_fits(id, format)) return Status::kInvalidId;
  if (data.size() > kMaxFdLength || !is_valid_fd_length(data.size())) return Status::kInvalidLength;
  CanFrame f;
  f.id_ = id;
  f.size_ = static_cast<std::uint8_t>(data.size());
  std::uint8_t bits = kFd;
  if (format == IdFormat::Extended) bits |= kExtended;
  if (flags.bit_rate_switch) bits |= kBrs;
  if (flags.error_state_indicator) bits |= kEsi;
  f.flags_ = bits;
  std::copy(data.begin(), data.end(), f.data_.begin());
  return f;
}

Result<CanFrame, Status> CanFrame::error(std::uint32_t error_class, std::span<const std::uint8_t> data) {
  if (error_class > kMaxExtendedId) return Status::kInvalidId;
  if (data.size() > kMaxClassicLength) return Status::kInvalidLength;
  CanFrame f;
  f.id_ = error_class;
  f.size_ = static_cast<std::uint8_t>(data.size());
  f.flags_ = kError;
  std::copy(data.begin(), data.end(), f.data_.begin());
  return f;
}

bool CanFrame::operator==(const CanFrame& other) const {
  // Bytes past size_ are zero by construction, so the whole array compares.
  return id_ == other.id_ && size_ == other.size_ && flags_ == other.flags_ && data_ == other.data_;
}

}  // namespace ilc::hal
