#include "ilc/canopen/sdo_client.hpp"

#include <algorithm>

namespace ilc::canopen {

bool SdoClient::begin(std::uint8_t node, std::uint16_t index, std::uint8_t sub, Step step, Nanos now) noexcept {
  if (busy() || node == 0 || node > 127) return false;
  state_ = SdoTransferState::kBusy;
  step_ = step;
  node_ = node;
  index_ = index;
  sub_ = sub;
  toggle_ = false;
  done_ = 0;
  in_flight_ = 0;
  now_ = now;
  abort_ = SdoAbort::kNone;
  abort_code_ = 0;
  by_server_ = false;
  ++counters_.transfers;
  return true;
}

void SdoClient::send(const sdo::Bytes& b, Transmitter& tx) noexcept {
  deadline_ = hal::add_saturating(now_, timeout_);
  // A failed send is left to the timeout: the bus may accept the retry of a later transfer.
  (void)tx.send(sdo::frame(sdo::request_cob(node_), b));
}

bool SdoClient::start_download(std::uint8_t node, std::uint16_t index, std::uint8_t sub,
                               std::span<const std::uint8_t> data, Nanos now, Transmitter& tx) noexcept {
  if (data.empty() || data.size() > buffer_.size()) return false;
  if (!begin(node, index, sub, Step::kInitiateDownload, now)) return false;
  std::copy(data.begin(), data.end(), buffer_.begin());
  size_ = data.size();
  sdo::Bytes b{};
  sdo::put_multiplexer(b, index, sub);
  if (size_ <= sdo::kExpeditedMax) {
    b[0] = static_cast<std::uint8_t>(sdo::with_command(sdo::ccs::kInitiateDownload) |
                                     ((sdo::kExpeditedMax - size_) << 2) | sdo::kExpedited | sdo::kSizeIndicated);
    std::copy_n(buffer_.begin(), size_, b.begin() + 4);
  } else {
    b[0] = static_cast<std::uint8_t>(sdo::with_command(sdo::ccs::kInitiateDownload) | sdo::kSizeIndicated);
    sdo::put_u32(b, static_cast<std::uint32_t>(size_));
  }
  send(b, tx);
  return true;
}

bool SdoClient::start_upload(std::uint8_t node, std::uint16_t index, std::uint8_t sub, Nanos now,
                             Transmitter& tx) noexcept {
  if (!begin(node, index, sub, Step::kInitiateUpload, now)) return false;
  size_ = 0;
  sdo::Bytes b{};
  b[0] = sdo::with_command(sdo::ccs::kInitiateUpload);
  sdo::put_multiplexer(b, index, sub);
  send(b, tx);
  return true;
}

void SdoClient::send_segment(Transmitter& tx) noexcept {
  const std::size_t n = std::min(sdo::kSegmentData, size_ - done_);
  const bool last = done_ + n == size_;
  sdo::Bytes b{};
  b[0] = static_cast<std::uint8_t>(sdo::with_command(sdo::ccs::kDownloadSegment) | (toggle_ ? sdo::kToggle : 0) |
                                   ((sdo::kSegmentData - n) << 1) | (last ? sdo::kLastSegment : 0));
  std::copy_n(buffer_.begin() + static_cast<std::ptrdiff_t>(done_), n, b.begin() + 1);
  in_flight_ = n;
  step_ = Step::kDownloadSegment;
  send(b, tx);
}

void SdoClient::fail(SdoAbort why, Transmitter& tx) noexcept {
  ++counters_.client_aborts;
  state_ = SdoTransferState::kAborted;
  abort_ = why;
  abort_code_ = static_cast<std::uint32_t>(why);
  by_server_ = false;
  deadline_ = hal::kNever;
  done_ = 0;  // no partial upload is offered as data()
  (void)tx.send(sdo::abort_frame(sdo::request_cob(node_), index_, sub_, why));
}

void SdoClient::cancel(SdoAbort why, Transmitter& tx) noexcept {
  if (busy()) fail(why, tx);
}

void SdoClient::finish() noexcept {
  ++counters_.completed;
  state_ = SdoTransferState::kDone;
  deadline_ = hal::kNever;
}

bool SdoClient::on_frame(const hal::ReceivedFrame& rx, Transmitter& tx) noexcept {
  if (!busy() || rx.frame.id() != sdo::response_cob(node_) || rx.frame.is_extended()) return false;
  if (!sdo::is_sdo_frame(rx.frame, sdo::response_cob(node_))) {
    ++counters_.malformed;  // not a response that can be understood: the timeout decides
    return true;
  }
  now_ = rx.timestamp;
  on_response(sdo::bytes_of(rx.frame), tx);
  return true;
}

void SdoClient::on_response(const sdo::Bytes& b, Transmitter& tx) noexcept {
  const std::uint8_t cs = sdo::command_of(b[0]);
  if (cs == sdo::scs::kAbort) {
    ++counters_.server_aborts;
    state_ = SdoTransferState::kAborted;
    abort_code_ = sdo::u32_of(b);
    abort_ = static_cast<SdoAbort>(abort_code_);
    by_server_ = true;
    deadline_ = hal::kNever;
    return;
  }
  const bool initiate = step_ == Step::kInitiateDownload || step_ == Step::kInitiateUpload;
  if (initiate && (sdo::index_of(b) != index_ || b[3] != sub_)) return fail(SdoAbort::kGeneralError, tx);
  switch (step_) {
    case Step::kInitiateDownload:
      if (cs != sdo::scs::kInitiateDownload) return fail(SdoAbort::kCommandSpecifierInvalid, tx);
      if (size_ <= sdo::kExpeditedMax) {
        done_ = 0;  // an upload's data() only
        return finish();
      }
      return send_segment(tx);
    case Step::kDownloadSegment: {
      if (cs != sdo::scs::kDownloadSegment) return fail(SdoAbort::kCommandSpecifierInvalid, tx);
      if (((b[0] & sdo::kToggle) != 0) != toggle_) return fail(SdoAbort::kToggleBitNotAlternated, tx);
      done_ += in_flight_;
      toggle_ = !toggle_;
      if (done_ == size_) {
        done_ = 0;
        return finish();
      }
      return send_segment(tx);
    }
    case Step::kInitiateUpload: {
      if (cs != sdo::scs::kInitiateUpload) return fail(SdoAbort::kCommandSpecifierInvalid, tx);
      const bool size_indicated = (b[0] & sdo::kSizeIndicated) != 0;
      if ((b[0] & sdo::kExpedited) != 0) {
        const std::size_t n = size_indicated ? sdo::kExpeditedMax - ((b[0] >> 2) & 0x03U) : sdo::kExpeditedMax;
        std::copy_n(b.begin() + 4, n, buffer_.begin());
        done_ = n;
        return finish();
      }
      size_ = size_indicated ? sdo::u32_of(b) : 0;
      if (size_ > buffer_.size()) return fail(SdoAbort::kOutOfMemory, tx);
      sdo::Bytes r{};
      r[0] = sdo::with_command(sdo::ccs::kUploadSegment);
      step_ = Step::kUploadSegment;
      return send(r, tx);
    }
    case Step::kUploadSegment: {
      if (cs != sdo::scs::kUploadSegment) return fail(SdoAbort::kCommandSpecifierInvalid, tx);
      if (((b[0] & sdo::kToggle) != 0) != toggle_) return fail(SdoAbort::kToggleBitNotAlternated, tx);
      const std::size_t n = sdo::kSegmentData - ((b[0] >> 1) & 0x07U);
      if (done_ + n > buffer_.size()) return fail(SdoAbort::kOutOfMemory, tx);
      if (size_ != 0 && done_ + n > size_) return fail(SdoAbort::kLengthTooHigh, tx);
      std::copy_n(b.begin() + 1, n, buffer_.begin() + static_cast<std::ptrdiff_t>(done_));
      done_ += n;
      toggle_ = !toggle_;
      if ((b[0] & sdo::kLastSegment) == 0) {
        sdo::Bytes r{};
        r[0] = static_cast<std::uint8_t>(sdo::with_command(sdo::ccs::kUploadSegment) | (toggle_ ? sdo::kToggle : 0));
        return send(r, tx);
      }
      if (size_ != 0 && done_ != size_) return fail(SdoAbort::kLengthTooLow, tx);
      return finish();
    }
  }
}

Nanos SdoClient::process(Nanos now, Transmitter& tx) noexcept {
  if (busy() && now > deadline_) {
    ++counters_.timeouts;
    fail(SdoAbort::kProtocolTimedOut, tx);
  }
  return next_timer();
}

}  // namespace ilc::canopen
