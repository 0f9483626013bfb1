// An SDO client (CiA 301): one expedited or segmented upload or download at a
// time to one server, non-blocking in the style of the rest of ilc::canopen.
// start_download() / start_upload() send the initiate request; on_frame()
// takes the server's responses (0x580 + node) and sends the next request;
// process(now) ends a transfer whose response is overdue (abort 0x05040000
// to the server). The owner polls state(): kDone (an upload's bytes in
// data()), or kAborted with abort() naming why and aborted_by_server() saying
// which end gave up. A response that does not fit the transfer (another
// command, another object, a wrong toggle, more data than announced or than
// fits) ends it with an abort frame to the server naming the reason.
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "ilc/canopen/object_dictionary.hpp"
#include "ilc/canopen/sdo_frame.hpp"
#include "ilc/canopen/transmitter.hpp"
#include "ilc/hal/can_bus.hpp"
#include "ilc/hal/time.hpp"

namespace ilc::canopen {

using hal::Nanos;

enum class SdoTransferState : std::uint8_t { kIdle, kBusy, kDone, kAborted };

struct SdoClientCounters {
  std::uint64_t transfers = 0;         // started
  std::uint64_t completed = 0;
  std::uint64_t server_aborts = 0;     // the server aborted
  std::uint64_t client_aborts = 0;     // this client aborted (bad response or timeout)
  std::uint64_t timeouts = 0;
  std::uint64_t malformed = 0;         // on the response COB-ID, but not an 8-byte data frame
};

class SdoClient {
 public:
  static constexpr Nanos kDefaultTimeout = hal::milliseconds(200);

  explicit SdoClient(Nanos timeout = kDefaultTimeout) noexcept : timeout_(timeout) {}
  // The response timeout of the transfers started from now on.
  void set_timeout(Nanos timeout) noexcept { timeout_ = timeout; }

  // Write `data` (1..kMaxObjectSize bytes) to node's index:sub. False (nothing
  // sent) while a transfer is running, for an empty or oversized value, or node 0.
  bool start_download(std::uint8_t node, std::uint16_t index, std::uint8_t sub, std::span<const std::uint8_t> data,
                      Nanos now, Transmitter& tx) noexcept;
  // Read node's index:sub (at most kMaxObjectSize bytes) into data().
  bool start_upload(std::uint8_t node, std::uint16_t index, std::uint8_t sub, Nanos now, Transmitter& tx) noexcept;

  // A received frame; true if it was this transfer's response (consumed).
  bool on_frame(const hal::ReceivedFrame& rx, Transmitter& tx) noexcept;
  // Ends an overdue transfer. Returns the next instant to look (kNever if none).
  Nanos process(Nanos now, Transmitter& tx) noexcept;
  [[nodiscard]] Nanos next_timer() const noexcept { return busy() ? hal::add_saturating(deadline_, 1) : hal::kNever; }
  // Gives up a running transfer (abort `why` to the server).
  void cancel(SdoAbort why, Transmitter& tx) noexcept;
  // kDone / kAborted back to kIdle (the result stays readable).
  void acknowledge() noexcept {
    if (state_ != SdoTransferState::kBusy) state_ = SdoTransferState::kIdle;
  }

  [[nodiscard]] SdoTransferState state() const noexcept { return state_; }
  [[nodiscard]] bool busy() const noexcept { return state_ == SdoTransferState::kBusy; }
  [[nodiscard]] SdoAbort abort() const noexcept { return abort_; }
  // The code as the server sent it (it may send codes SdoAbort does not name).
  [[nodiscard]] std::uint32_t abort_code() const noexcept { return abort_code_; }
  [[nodiscard]] bool aborted_by_server() const noexcept { return by_server_; }
  [[nodiscard]] std::span<const std::uint8_t> data() const noexcept { return {buffer_.data(), done_}; }
  [[nodiscard]] std::uint8_t node() const noexcept { return node_; }
  [[nodiscard]] std::uint16_t index() const noexcept { return index_; }
  [[nodiscard]] std::uint8_t sub() const noexcept { return sub_; }
  [[nodiscard]] const SdoClientCounters& counters() const noexcept { return counters_; }

 private:
  enum class Step : std::uint8_t {
    kInitiateDownload,  // waiting for the initiate-download response
    kDownloadSegment,   // waiting for a segment's response
    kInitiateUpload,
    kUploadSegment,
  };

  bool begin(std::uint8_t node, std::uint16_t index, std::uint8_t sub, Step step, Nanos now) noexcept;
  void send(const sdo::Bytes& b, Transmitter& tx) noexcept;
  void send_segment(Transmitter& tx) noexcept;
  void fail(SdoAbort why, Transmitter& tx) noexcept;
  void finish() noexcept;
  void on_response(const sdo::Bytes& b, Transmitter& tx) noexcept;

  Nanos timeout_;
  SdoTransferState state_ = SdoTransferState::kIdle;
  Step step_ = Step::kInitiateDownload;
  std::uint8_t node_ = 0;
  std::uint16_t index_ = 0;
  std::uint8_t sub_ = 0;
  bool toggle_ = false;
  std::size_t size_ = 0;        // download: the value's size; upload: the announced size (0 = not indicated)
  std::size_t done_ = 0;        // bytes moved so far
  std::size_t in_flight_ = 0;   // download: bytes of the segment awaiting its response
  Nanos deadline_ = hal::kNever;
  Nanos now_ = 0;
  std::array<std::uint8_t, kMaxObjectSize> buffer_{};
  SdoAbort abort_ = SdoAbort::kNone;
  std::uint32_t abort_code_ = 0;
  bool by_server_ = false;
  SdoClientCounters counters_{};
};

}  // namespace ilc::canopen
