#include "ilc/canopen/sdo_server.hpp"

#include <algorithm>

namespace ilc::canopen {

void SdoServer::respond(const sdo::Bytes& b, Transmitter& tx) noexcept {
  (void)tx.send(sdo::frame(sdo::response_cob(node_), b));
}

void SdoServer::abort(std::uint16_t index, std::uint8_t sub, SdoAbort code, Transmitter& tx) noexcept {
  state_ = State::kIdle;
  deadline_ = hal::kNever;
  last_abort_ = code;
  ++counters_.aborts_sent;
  (void)tx.send(sdo::abort_frame(sdo::response_cob(node_), index, sub, code));
}

void SdoServer::on_request(const hal::ReceivedFrame& rx, ObjectDictionary& od, Transmitter& tx) noexcept {
  if (!sdo::is_sdo_frame(rx.frame, sdo::request_cob(node_))) {
    ++counters_.malformed;
    return;
  }
  ++counters_.requests;
  now_ = rx.timestamp;
  const sdo::Bytes b = sdo::bytes_of(rx.frame);
  switch (sdo::command_of(b[0])) {
    case sdo::ccs::kInitiateDownload: initiate_download(b, od, tx); return;
    case sdo::ccs::kDownloadSegment: download_segment(b, od, tx); return;
    case sdo::ccs::kInitiateUpload: initiate_upload(b, od, tx); return;
    case sdo::ccs::kUploadSegment: upload_segment(b, tx); return;
    case sdo::ccs::kAbort:
      // The client gave up: drop the transfer, answer nothing (CiA 301: an abort is not confirmed).
      ++counters_.aborts_received;
      state_ = State::kIdle;
      deadline_ = hal::kNever;
      return;
    default:  // block upload / download, or 7
      abort(sdo::index_of(b), b[3], SdoAbort::kCommandSpecifierInvalid, tx);
      return;
  }
}

void SdoServer::initiate_download(const sdo::Bytes& b, ObjectDictionary& od, Transmitter& tx) noexcept {
  // A new initiate replaces a transfer in progress (the client started over).
  state_ = State::kIdle;
  deadline_ = hal::kNever;
  const std::uint16_t index = sdo::index_of(b);
  const std::uint8_t sub = b[3];
  SdoAbort why = SdoAbort::kNone;
  const std::size_t entry_size = od.writable_size(index, sub, why);
  if (entry_size == 0) return abort(index, sub, why, tx);
  const bool size_indicated = (b[0] & sdo::kSizeIndicated) != 0;
  if ((b[0] & sdo::kExpedited) != 0) {
    // Size not indicated: the object's own size (at most the 4 bytes there are).
    const std::size_t n = size_indicated ? sdo::kExpeditedMax - ((b[0] >> 2) & 0x03U)
                                         : std::min(entry_size, sdo::kExpeditedMax);
    const SdoAbort a = od.download(index, sub, std::span<const std::uint8_t>(b.data() + 4, n));
    if (a != SdoAbort::kNone) return abort(index, sub, a, tx);
    ++counters_.downloads;
  } else {
    size_ = size_indicated ? sdo::u32_of(b) : 0;
    if (size_indicated && size_ > entry_size) return abort(index, sub, SdoAbort::kLengthTooHigh, tx);
    if (size_indicated && size_ < entry_size) return abort(index, sub, SdoAbort::kLengthTooLow, tx);
    size_ = entry_size;  // a download with the size not indicated must still end at the object's size
    state_ = State::kDownloading;
    index_ = index;
    sub_ = sub;
    toggle_ = false;
    done_ = 0;
    deadline_ = hal::add_saturating(now_, timeout_);
  }
  sdo::Bytes r{};
  r[0] = sdo::with_command(sdo::scs::kInitiateDownload);
  sdo::put_multiplexer(r, index, sub);
  respond(r, tx);
}

void SdoServer::download_segment(const sdo::Bytes& b, ObjectDictionary& od, Transmitter& tx) noexcept {
  if (state_ != State::kDownloading) return abort(index_, sub_, SdoAbort::kCommandSpecifierInvalid, tx);
  const bool toggle = (b[0] & sdo::kToggle) != 0;
  if (toggle != toggle_) return abort(index_, sub_, SdoAbort::kToggleBitNotAlternated, tx);
  const std::size_t n = sdo::kSegmentData - ((b[0] >> 1) & 0x07U);
  if (done_ + n > size_) return abort(index_, sub_, SdoAbort::kLengthTooHigh, tx);
  std::copy_n(b.begin() + 1, n, buffer_.begin() + static_cast<std::ptrdiff_t>(done_));
  done_ += n;
  const bool last = (b[0] & sdo::kLastSegment) != 0;
  if (last) {
    if (done_ != size_) return abort(index_, sub_, SdoAbort::kLengthTooLow, tx);
    const SdoAbort a = od.download(index_, sub_, std::span<const std::uint8_t>(buffer_.data(), done_));
    if (a != SdoAbort::kNone) return abort(index_, sub_, a, tx);
    ++counters_.downloads;
    state_ = State::kIdle;
    deadline_ = hal::kNever;
  } else {
    deadline_ = hal::add_saturating(now_, timeout_);
  }
  sdo::Bytes r{};
  r[0] = static_cast<std::uint8_t>(sdo::with_command(sdo::scs::kDownloadSegment) | (toggle ? sdo::kToggle : 0));
  respond(r, tx);
  toggle_ = !toggle_;
}

void SdoServer::initiate_upload(const sdo::Bytes& b, const ObjectDictionary& od, Transmitter& tx) noexcept {
  state_ = State::kIdle;
  deadline_ = hal::kNever;
  const std::uint16_t index = sdo::index_of(b);
  const std::uint8_t sub = b[3];
  std::size_t size = 0;
  const SdoAbort a = od.upload(index, sub, buffer_, size);
  if (a != SdoAbort::kNone) return abort(index, sub, a, tx);
  sdo::Bytes r{};
  sdo::put_multiplexer(r, index, sub);
  if (size <= sdo::kExpeditedMax) {
    r[0] = static_cast<std::uint8_t>(sdo::with_command(sdo::scs::kInitiateUpload) | ((sdo::kExpeditedMax - size) << 2) |
                                     sdo::kExpedited | sdo::kSizeIndicated);
    std::copy_n(buffer_.begin(), size, r.begin() + 4);
    ++counters_.uploads;
  } else {
    r[0] = static_cast<std::uint8_t>(sdo::with_command(sdo::scs::kInitiateUpload) | sdo::kSizeIndicated);
    sdo::put_u32(r, static_cast<std::uint32_t>(size));
    state_ = State::kUploading;
    index_ = index;
    sub_ = sub;
    toggle_ = false;
    size_ = size;
    done_ = 0;
    deadline_ = hal::add_saturating(now_, timeout_);
  }
  respond(r, tx);
}

void SdoServer::upload_segment(const sdo::Bytes& b, Transmitter& tx) noexcept {
  if (state_ != State::kUploading) return abort(index_, sub_, SdoAbort::kCommandSpecifierInvalid, tx);
  const bool toggle = (b[0] & sdo::kToggle) != 0;
  if (toggle != toggle_) return abort(index_, sub_, SdoAbort::kToggleBitNotAlternated, tx);
  const std::size_t n = std::min(sdo::kSegmentData, size_ - done_);
  const bool last = done_ + n == size_;
  sdo::Bytes r{};
  r[0] = static_cast<std::uint8_t>(sdo::with_command(sdo::scs::kUploadSegment) | (toggle ? sdo::kToggle : 0) |
                                   ((sdo::kSegmentData - n) << 1) | (last ? sdo::kLastSegment : 0));
  std::copy_n(buffer_.begin() + static_cast<std::ptrdiff_t>(done_), n, r.begin() + 1);
  done_ += n;
  toggle_ = !toggle_;
  if (last) {
    ++counters_.uploads;
    state_ = State::kIdle;
    deadline_ = hal::kNever;
  } else {
    deadline_ = hal::add_saturating(now_, timeout_);
  }
  respond(r, tx);
}

Nanos SdoServer::process(Nanos now, Transmitter& tx) noexcept {
  if (state_ != State::kIdle && now > deadline_) {
    ++counters_.timeouts;
    abort(index_, sub_, SdoAbort::kProtocolTimedOut, tx);
  }
  return next_timer();
}

}  // namespace ilc::canopen
