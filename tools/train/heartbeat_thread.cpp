#include "heartbeat_thread.hpp"

#include <chrono>

#include "ilc/hal/heartbeat_codec.hpp"

namespace ilc::train {

HeartbeatThread::HeartbeatThread(hal::CanBus& bus, hal::Nanos period, std::uint8_t node)
    : bus_(bus), period_(period), node_(node) {}

HeartbeatThread::~HeartbeatThread() { stop(); }

void HeartbeatThread::start() {
  if (thread_.joinable()) return;
  {
    std::lock_guard lock(mutex_);
    stop_ = false;
  }
  thread_ = std::thread([this] { run(); });
}

void HeartbeatThread::stop() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void HeartbeatThread::run() {
  hal::dict::NmtState state = hal::dict::NmtState::BootUp;
  auto next = std::chrono::steady_clock::now();
  std::unique_lock lock(mutex_);
  while (!stop_) {
    lock.unlock();
    const auto frame = hal::encode_heartbeat({node_, state});
    if (frame && bus_.send(frame.value()) == hal::Status::kOk) {
      ++sent_;
      state = hal::dict::NmtState::Operational;
    } else {
      ++failures_;  // retried at the next period; the counters say so
    }
    next += std::chrono::nanoseconds(period_);
    const auto now = std::chrono::steady_clock::now();
    if (next < now) next = now;  // after a stall: no burst of heartbeats
    lock.lock();
    wake_.wait_until(lock, next, [this] { return stop_; });
  }
}

}  // namespace ilc::train
