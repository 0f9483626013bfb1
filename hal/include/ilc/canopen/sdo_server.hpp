// An SDO server (CiA 301) over a node's object dictionary: expedited and
// segmented upload and download, one transfer at a time, non-blocking.
// Requests come in through on_request() (0x600 + node) with the dictionary to
// serve (the owner's: the server keeps no reference, so its owner stays
// copyable), responses and aborts
// go out through the Transmitter (0x580 + node); process(now) ends a segmented
// transfer whose next segment is overdue with abort 0x05040000.
//
// Every refusal is an abort frame naming the reason (sdo_abort.hpp) and leaves
// the dictionary as it was: a segmented download is stored only when its last
// segment arrived with the announced size. Frames that are not SDO requests
// (another length than 8, remote, FD) are counted and not answered: there is
// no well-formed request to answer. Block transfer is answered with
// kCommandSpecifierInvalid.
#pragma once

#include <array>
#include <cstdint>

#include "ilc/canopen/object_dictionary.hpp"
#include "ilc/canopen/sdo_frame.hpp"
#include "ilc/canopen/transmitter.hpp"
#include "ilc/hal/can_bus.hpp"
#include "ilc/hal/time.hpp"

namespace ilc::canopen {

using hal::Nanos;

struct SdoServerCounters {
  std::uint64_t requests = 0;
  std::uint64_t uploads = 0;     // completed
  std::uint64_t downloads = 0;   // completed (stored)
  std::uint64_t aborts_sent = 0;
  std::uint64_t aborts_received = 0;
  std::uint64_t timeouts = 0;
  std::uint64_t malformed = 0;   // not an 8-byte data frame
};

class SdoServer {
 public:
  static constexpr Nanos kDefaultTimeout = hal::milliseconds(500);

  explicit SdoServer(std::uint8_t node, Nanos timeout = kDefaultTimeout) noexcept : node_(node), timeout_(timeout) {}

  // A frame on 0x600 + node at rx.timestamp, served from `od`.
  void on_request(const hal::ReceivedFrame& rx, ObjectDictionary& od, Transmitter& tx) noexcept;
  // Ends an overdue segmented transfer. Returns the next instant to look (kNever if idle).
  Nanos process(Nanos now, Transmitter& tx) noexcept;
  [[nodiscard]] Nanos next_timer() const noexcept {
    return state_ == State::kIdle ? hal::kNever : hal::add_saturating(deadline_, 1);
  }
  // Drops a transfer in progress without a frame (NMT reset of the node).
  void reset() noexcept { state_ = State::kIdle; }

  [[nodiscard]] std::uint8_t node() const noexcept { return node_; }
  [[nodiscard]] bool busy() const noexcept { return state_ != State::kIdle; }
  [[nodiscard]] SdoAbort last_abort() const noexcept { return last_abort_; }
  [[nodiscard]] const SdoServerCounters& counters() const noexcept { return counters_; }

 private:
  enum class State : std::uint8_t { kIdle, kDownloading, kUploading };

  void initiate_download(const sdo::Bytes& b, ObjectDictionary& od, Transmitter& tx) noexcept;
  void download_segment(const sdo::Bytes& b, ObjectDictionary& od, Transmitter& tx) noexcept;
  void initiate_upload(const sdo::Bytes& b, const ObjectDictionary& od, Transmitter& tx) noexcept;
  void upload_segment(const sdo::Bytes& b, Transmitter& tx) noexcept;
  void abort(std::uint16_t index, std::uint8_t sub, SdoAbort code, Transmitter& tx) noexcept;
  void respond(const sdo::Bytes& b, Transmitter& tx) noexcept;

  std::uint8_t node_;
  Nanos timeout_;
  State state_ = State::kIdle;
  std::uint16_t index_ = 0;
  std::uint8_t sub_ = 0;
  bool toggle_ = false;          // the toggle the next segment must carry
  std::size_t size_ = 0;         // the transfer's size
  std::size_t done_ = 0;         // bytes moved so far
  Nanos deadline_ = hal::kNever;
  Nanos now_ = 0;                // the time of the request being handled
  std::array<std::uint8_t, kMaxObjectSize> buffer_{};
  SdoAbort last_abort_ = SdoAbort::kNone;
  SdoServerCounters counters_{};
};

}  // namespace ilc::canopen
