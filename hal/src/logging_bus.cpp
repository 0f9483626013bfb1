#include "ilc/hal/logging_bus.hpp"

#include <atomic>
#include <chrono>

#include "ilc/hal/clock.hpp"
#include "ilc/loop/spsc_ring.hpp"
#include "ilc/timing/log_drain.hpp"

namespace ilc::hal {

namespace {

struct LogRecord {
  Nanos time;  // wall clock
  CanFrame frame;
};

using LogRing = loop::SpscRing<LogRecord, LoggingBus::kLogRecords>;

// The drain's sink: one writer line per record. A line the writer cannot
// format or write is counted by the writer itself (lines_lost()).
struct WriteLine {
  CandumpWriter* writer;
  void operator()(const LogRecord& r) const { (void)writer->write(r.time, r.frame); }
};

}  // namespace

struct LoggingBus::Drain {
  explicit Drain(CandumpWriter* writer) : drain(ring, WriteLine{writer}, std::chrono::microseconds(2000)) {}
  LogRing ring;
  timing::LogDrain<LogRing, WriteLine> drain;
  std::atomic<bool> finished{false};
};

LoggingBus::LoggingBus(CanBus& inner, CandumpWriter* writer, Nanos realtime_minus_monotonic)
    : inner_(inner), offset_(realtime_minus_monotonic) {
  if (writer == nullptr) return;
  drain_ = std::make_unique<Drain>(writer);
  drain_->drain.start();
}

LoggingBus::~LoggingBus() { finish_log(); }

void LoggingBus::finish_log() {
  if (!drain_) return;
  drain_->finished.store(true, std::memory_order_release);
  drain_->drain.stop();  // a last full drain, then the thread ends
}

std::uint64_t LoggingBus::frames_dropped() const noexcept { return drain_ ? drain_->ring.dropped() : 0; }

std::uint64_t LoggingBus::frames_logged() const noexcept { return drain_ ? drain_->drain.drained() : 0; }

void LoggingBus::log(Nanos monotonic, const CanFrame& frame) noexcept {
  if (!drain_ || drain_->finished.load(std::memory_order_acquire)) return;
  (void)drain_->ring.push(LogRecord{add_saturating(monotonic, offset_), frame});  // a full ring counts the drop
}

Status LoggingBus::send(const CanFrame& frame) {
  const Nanos t = monotonic_now();
  const Status s = inner_.send(frame);
  if (s == Status::kOk) log(t, frame);
  return s;
}

Status LoggingBus::receive(ReceivedFrame& out, Nanos timeout) {
  const Status s = inner_.receive(out, timeout);
  if (s == Status::kOk || s == Status::kErrorFrame || s == Status::kBusOff) log(out.timestamp, out.frame);
  return s;
}

}  // namespace ilc::hal
