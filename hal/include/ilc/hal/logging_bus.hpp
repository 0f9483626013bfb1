// A CanBus decorator that records every frame a node sends (successfully) and
// receives to a candump log (can-utils `candump -L` format, CandumpWriter),
// so a process records exactly the traffic it saw. Received frames carry
// their receive timestamp (kernel SO_TIMESTAMP via SocketCanBus, or the
// loopback medium's time), sent frames the time of the send; both are on the
// monotonic clock and are shifted to the wall clock by one offset taken at
// construction, so a wall-clock step during a run does not reorder the lines.
//
// The log is kept off the caller's thread (the cycle loop): send() and
// receive() only push the frame and its time into a fixed ring (SpscRing,
// kLogRecords records, no lock, no allocation); a drain thread of this object
// pops them and hands them to the writer, which does the formatting, the
// buffering and the file I/O. A full ring - the writer stalled for longer than
// the ring holds, on a slow disk or a network share - drops the frame and
// counts it (frames_dropped()); the loop never waits for the log. The program
// reports drops and the writer's lost lines at the end: a log with gaps is
// reported, not hidden.
//
// One thread at a time may call send() and receive() (the ring has one
// producer); another may take over after a hand-over that orders the two
// (a thread start or join). Several LoggingBus may share one writer: each has
// its own ring and drain, and the writer keeps the order of its write() calls
// (candump_format.hpp). So the lines of one bus are in the order it saw the
// frames; lines of two buses sharing a writer interleave by when each drain
// ran, not by timestamp.
#pragma once

#include <cstdint>
#include <memory>

#include "ilc/hal/can_bus.hpp"
#include "ilc/hal/candump_format.hpp"

namespace ilc::hal {

class LoggingBus final : public CanBus {
 public:
  // 4096 frames: about 7 s of the experiment's traffic (ten TPDOs, six RPDOs,
  // SYNC and heartbeats every 20 ms); the drain empties it every 2 ms.
  static constexpr std::uint32_t kLogRecords = 4096;

  // `writer` stays owned by the caller and must outlive this bus (or
  // finish_log()); a null writer logs nothing and starts no thread.
  // realtime_minus_monotonic: the offset of the two clocks (wall_clock_offset()).
  LoggingBus(CanBus& inner, CandumpWriter* writer, Nanos realtime_minus_monotonic);
  ~LoggingBus();  // finish_log()
  LoggingBus(const LoggingBus&) = delete;
  LoggingBus& operator=(const LoggingBus&) = delete;

  Status send(const CanFrame& frame) override;
  Status receive(ReceivedFrame& out, Nanos timeout) override;
  [[nodiscard]] BusStatistics statistics() const override { return inner_.statistics(); }
  [[nodiscard]] ControllerState controller_state() const override { return inner_.controller_state(); }
  [[nodiscard]] bool fd_enabled() const override { return inner_.fd_enabled(); }
  [[nodiscard]] std::string_view name() const override { return inner_.name(); }

  // Hands every frame still in the ring to the writer and stops the drain
  // thread; frames sent or received afterwards are not logged. Call it before
  // the writer's final flush(). Idempotent.
  void finish_log();
  // Frames not logged because the ring was full.
  [[nodiscard]] std::uint64_t frames_dropped() const noexcept;
  // Frames handed to the writer so far.
  [[nodiscard]] std::uint64_t frames_logged() const noexcept;

 private:
  void log(Nanos monotonic, const CanFrame& frame) noexcept;

  struct Drain;  // the ring and its thread (logging_bus.cpp)

  CanBus& inner_;
  Nanos offset_;
  std::unique_ptr<Drain> drain_;  // null without a writer
};

}  // namespace ilc::hal
