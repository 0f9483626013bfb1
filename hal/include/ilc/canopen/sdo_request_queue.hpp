// The SDO requests of a master to many servers (CiA 301 SDO client side): a
// fixed-capacity table of requests, each carried out by an SdoClient of a
// small pool, so that every node has at most one transfer at a time while
// transfers to different nodes run in parallel. The requests of one node run
// in the order they were submitted.
//
//   submit()    takes a request and gives the caller a ticket; the first
//               request of an idle node goes out at once. kFull when every
//               slot is held (nothing is queued then: the caller decides),
//               kInvalid for a request the client cannot carry (node 0 or
//               above 127, a download of 0 or more than kMaxObjectSize bytes).
//   on_frame()  a response on 0x580 + node, handed to that node's transfer;
//               when it ends, the node's next request starts.
//   process()   ends overdue transfers (SDO timeout, abort 0x05040000 to the
//               server) and starts requests waiting for a free client;
//               returns the next instant it has something to do.
//   state()     kBusy while the request waits or runs, then kDone (an
//               upload's bytes in result().data()) or kAborted (the code, and
//               which end sent it, in result()).
//   release()   gives the slot back. A slot is held from submit() to
//               release(), so a result is never overwritten before its owner
//               has read it and a full table is reported, never dropped;
//               releasing a request that has not finished withdraws it (a
//               running transfer is aborted to its server).
// Non-blocking, no allocation, no exceptions (CANopenNode's style: the owner
// calls process(now) from its loop).
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "ilc/canopen/sdo_client.hpp"

namespace ilc::canopen {

enum class SdoQueueStatus : std::uint8_t {
  kOk,
  kFull,     // every slot is held: release finished requests first
  kInvalid,  // a request no transfer can carry
};

enum class SdoDirection : std::uint8_t { kDownload, kUpload };

struct SdoRequest {
  SdoDirection direction = SdoDirection::kUpload;
  std::uint8_t node = 0;
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  std::uint8_t size = 0;  // download: the bytes of `data` to write (1..kMaxObjectSize)
  std::array<std::uint8_t, kMaxObjectSize> data{};

  // An expedited-size download of an integer (1..4 bytes, little-endian).
  [[nodiscard]] static constexpr SdoRequest write(std::uint8_t node, std::uint16_t index, std::uint8_t sub,
                                                  std::uint8_t size, std::uint32_t value) noexcept {
    SdoRequest r;
    r.direction = SdoDirection::kDownload;
    r.node = node;
    r.index = index;
    r.sub = sub;
    r.size = size;
    for (std::size_t i = 0; i < 4; ++i) r.data[i] = static_cast<std::uint8_t>(value >> (8 * i));
    return r;
  }
  [[nodiscard]] static constexpr SdoRequest read(std::uint8_t node, std::uint16_t index, std::uint8_t sub) noexcept {
    SdoRequest r;
    r.node = node;
    r.index = index;
    r.sub = sub;
    return r;
  }
};

// How a request ended (valid once state() is not kBusy).
struct SdoResult {
  SdoTransferState state = SdoTransferState::kIdle;
  SdoAbort abort = SdoAbort::kNone;  // kAborted: the reason
  std::uint32_t abort_code = 0;      // as the server sent it (it may send codes SdoAbort does not name)
  bool aborted_by_server = false;
  std::uint8_t size = 0;  // an upload's bytes
  std::array<std::uint8_t, kMaxObjectSize> bytes{};
  [[nodiscard]] std::span<const std::uint8_t> data() const noexcept { return {bytes.data(), size}; }
};

struct SdoQueueCounters {
  std::uint64_t submitted = 0;
  std::uint64_t refused_full = 0;     // submit() found every slot held
  std::uint64_t refused_invalid = 0;
  std::uint64_t completed = 0;
  std::uint64_t aborted = 0;          // by either end, timeouts included
  std::uint64_t withdrawn = 0;        // released before they finished
  std::uint64_t unexpected = 0;       // a response for a node with no transfer running
  std::uint64_t most_in_parallel = 0;
};

class SdoRequestQueue {
 public:
  static constexpr std::size_t kCapacity = 32;  // requests held (submitted, not yet released)
  static constexpr std::size_t kClients = 8;    // transfers running at once, each to another node
  using Ticket = std::uint8_t;

  explicit SdoRequestQueue(Nanos timeout = SdoClient::kDefaultTimeout) noexcept;

  SdoQueueStatus submit(const SdoRequest& request, Nanos now, Transmitter& tx, Ticket& ticket) noexcept;
  // True if the frame was the response of a running transfer (consumed).
  bool on_frame(const hal::ReceivedFrame& rx, Transmitter& tx) noexcept;
  Nanos process(Nanos now, Transmitter& tx) noexcept;
  [[nodiscard]] Nanos next_timer() const noexcept;

  [[nodiscard]] SdoTransferState state(Ticket t) const noexcept;
  [[nodiscard]] const SdoResult& result(Ticket t) const noexcept;
  [[nodiscard]] const SdoRequest& request(Ticket t) const noexcept;
  void release(Ticket t, Transmitter& tx) noexcept;
  // Ends every request (a running one with `why` to its server) and frees every slot.
  void clear(SdoAbort why, Transmitter& tx) noexcept;

  [[nodiscard]] std::size_t held() const noexcept;
  [[nodiscard]] std::size_t running() const noexcept;
  // Transfers running to `node` (0 or 1).
  [[nodiscard]] std::size_t transfers_to(std::uint8_t node) const noexcept;
  [[nodiscard]] const SdoQueueCounters& counters() const noexcept { return counters_; }
  // The counters of the protocol itself, summed over the pool.
  [[nodiscard]] SdoClientCounters client_counters() const noexcept;

 private:
  static constexpr std::uint8_t kNoClient = 0xFF;
  struct Slot {
    bool held = false;
    std::uint8_t client = kNoClient;  // the client carrying it, while it runs
    std::uint32_t order = 0;          // submission order (the requests of a node run in it)
    SdoRequest request{};
    SdoResult result{};
  };

  // Starts the oldest waiting request of every node that has none running, while clients are free.
  void start_waiting(Nanos now, Transmitter& tx) noexcept;
  bool start(std::size_t slot, Nanos now, Transmitter& tx) noexcept;
  // A client that is no longer busy: its result into its slot, the client freed.
  void collect(std::size_t client) noexcept;
  [[nodiscard]] bool valid(Ticket t) const noexcept { return t < kCapacity && slots_[t].held; }

  std::array<SdoClient, kClients> clients_;
  std::array<std::uint8_t, kClients> client_slot_{};  // the slot a busy client carries
  std::array<Slot, kCapacity> slots_{};
  std::uint32_t next_order_ = 0;
  SdoQueueCounters counters_{};
};

}  // namespace ilc::canopen
