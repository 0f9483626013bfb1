#include "ilc/hal/loopback_bus.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <utility>

#include "ilc/hal/clock.hpp"

namespace ilc::hal {
namespace {

CanFrame make_error_frame(std::uint32_t classes) {
  constexpr std::array<std::uint8_t, 8> zeros{};
  return CanFrame::error(classes, zeros).value();
}

std::chrono::steady_clock::time_point to_steady(Nanos t) {
  return std::chrono::steady_clock::time_point(
      std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::nanoseconds(t)));
}

}  // namespace

// ---------------------------------------------------------------- medium

LoopbackMedium::LoopbackMedium(LoopbackMediumOptions options) : options_(options), rng_(options.fault_seed) {
  delayed_.reserve(options_.delay_capacity);
}

LoopbackMedium::~LoopbackMedium() = default;  // endpoints hold a shared_ptr, so none is left here

void LoopbackMedium::set_faults(const LoopbackFaults& faults) {
  std::lock_guard lock(mutex_);
  faults_ = faults;
  faults_active_ = faults.drop_ppm || faults.corrupt_ppm || faults.duplicate_ppm || faults.delay_ppm;
}

void LoopbackMedium::clear_faults() { set_faults(LoopbackFaults{}); }

void LoopbackMedium::reseed(std::uint64_t seed) {
  std::lock_guard lock(mutex_);
  rng_ = DeterministicRng(seed);
}

void LoopbackMedium::set_link_up(bool up) {
  std::lock_guard lock(mutex_);
  if (up == link_up_) return;
  link_up_ = up;
  for (LoopbackBus* ep : endpoints_) {
    if (!up) ++ep->stats_.link_down_events;
    ep->ready_.notify_all();
  }
}

bool LoopbackMedium::link_up() const {
  std::lock_guard lock(mutex_);
  return link_up_;
}

Status LoopbackMedium::inject_error_frame(const CanFrame& error_frame) {
  if (!error_frame.is_error()) return Status::kInvalidFrame;
  std::lock_guard lock(mutex_);
  const Nanos stamp = now_locked();
  for (LoopbackBus* ep : endpoints_) {
    if ((error_frame.id() & ep->options_.error_mask) != 0) ep->enqueue_locked(error_frame, stamp);
  }
  return Status::kOk;
}

Nanos LoopbackMedium::now() const {
  std::lock_guard lock(mutex_);
  return now_locked();
}

Nanos LoopbackMedium::now_locked() const { return options_.manual_clock ? manual_now_ : monotonic_now(); }

void LoopbackMedium::advance(Nanos d) {
  std::lock_guard lock(mutex_);
  if (!options_.manual_clock || d <= Nanos{0}) return;
  manual_now_ += d;
  release_due_locked(manual_now_);
}

LoopbackMediumStatistics LoopbackMedium::statistics() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

std::size_t LoopbackMedium::endpoint_count() const {
  std::lock_guard lock(mutex_);
  return endpoints_.size();
}

void LoopbackMedium::attach_locked(LoopbackBus* endpoint) { endpoints_.push_back(endpoint); }

void LoopbackMedium::detach_locked(LoopbackBus* endpoint) {
  endpoints_.erase(std::remove(endpoints_.begin(), endpoints_.end(), endpoint), endpoints_.end());
  for (Delayed& d : delayed_) {
    if (d.sender == endpoint) d.sender = nullptr;
  }
}

void LoopbackMedium::deliver_locked(const CanFrame& frame, const LoopbackBus* sender, Nanos stamp) {
  for (LoopbackBus* ep : endpoints_) {
    if (ep == sender && !ep->options_.receive_own) continue;
    if (frame.is_fd() && !ep->fd_enabled_locked()) continue;  // a classic socket never sees FD frames
    if (!passes_filters(ep->filters_, frame)) continue;
    ep->enqueue_locked(frame, stamp);
  }
}

bool LoopbackMedium::next_due_locked(Nanos& due) const {
  if (delayed_.empty()) return false;
  due = delayed_.front().due;
  for (const Delayed& d : delayed_) due = std::min(due, d.due);
  return true;
}

void LoopbackMedium::release_due_locked(Nanos now) {
  // Small list: repeatedly take the earliest due entry (ties in send order).
  while (!delayed_.empty()) {
    auto earliest = delayed_.begin();
    for (auto it = delayed_.begin(); it != delayed_.end(); ++it) {
      if (it->due < earliest->due || (it->due == earliest->due && it->sequence < earliest->sequence)) earliest = it;
    }
    if (earliest->due > now) return;
    const Delayed entry = *earliest;
    delayed_.erase(earliest);  // no reallocation: erase never grows capacity
    deliver_locked(entry.frame, entry.sender, now);
  }
}

void LoopbackMedium::transmit_locked(const CanFrame& sent, LoopbackBus* sender) {
  ++stats_.frames_sent;
  const Nanos now = now_locked();
  release_due_locked(now);  // keep ordering: whatever was due goes first
  CanFrame frame = sent;
  bool duplicate = false;
  bool delay = false;
  if (faults_active_ && faults_.applies_to.matches(frame)) {
    // Always draw all four decisions so the sequence does not depend on outcomes.
    const bool drop = rng_.chance_ppm(faults_.drop_ppm);
    const bool corrupt = rng_.chance_ppm(faults_.corrupt_ppm);
    duplicate = rng_.chance_ppm(faults_.duplicate_ppm);
    delay = rng_.chance_ppm(faults_.delay_ppm);
    const std::uint32_t bit_pick = rng_.below(512);
    if (drop) {
      ++stats_.frames_dropped;
      return;
    }
    if (corrupt && frame.size() > 0) {
      const std::uint32_t bit = bit_pick % static_cast<std::uint32_t>(frame.size() * 8);
      frame.mutable_data()[bit / 8] ^= static_cast<std::uint8_t>(1U << (bit % 8));
      ++stats_.frames_corrupted;
    }
  }
  const int copies = duplicate ? 2 : 1;
  if (duplicate) ++stats_.frames_duplicated;
  for (int c = 0; c < copies; ++c) {
    if (delay) {
      if (delayed_.size() < options_.delay_capacity) {
        delayed_.push_back(Delayed{now + faults_.delay, delay_sequence_++, sender, frame});
        if (c == 0) ++stats_.frames_delayed;
        continue;
      }
      ++stats_.delay_queue_full;
    }
    deliver_locked(frame, sender, now);
  }
}

// ---------------------------------------------------------------- endpoint

LoopbackBus::LoopbackBus(std::shared_ptr<LoopbackMedium> medium, std::string name, LoopbackBusOptions options)
    : medium_(std::move(medium)), name_(std::move(name)), options_(options) {
  ring_.resize(std::max<std::size_t>(options_.queue_capacity, 1));
  std::lock_guard lock(medium_->mutex_);
  medium_->attach_locked(this);
}

LoopbackBus::~LoopbackBus() {
  std::lock_guard lock(medium_->mutex_);
  medium_->detach_locked(this);
}

bool LoopbackBus::fd_enabled_locked() const { return options_.fd_enabled && medium_->options_.fd_capable; }

bool LoopbackBus::fd_enabled() const { return fd_enabled_locked(); }  // both inputs are immutable

void LoopbackBus::enqueue_locked(const CanFrame& frame, Nanos stamp) {
  if (count_ == ring_.size()) {
    ++stats_.rx_dropped;
    return;
  }
  ring_[(head_ + count_) % ring_.size()] = ReceivedFrame{frame, stamp};
  ++count_;
  ready_.notify_one();
}

Status LoopbackBus::send(const CanFrame& frame) {
  std::lock_guard lock(medium_->mutex_);
  Status result = Status::kOk;
  if (!medium_->link_up_) {
    result = Status::kLinkDown;
  } else if (bus_off_) {
    result = Status::kBusOff;
  } else if (frame.is_error()) {
    result = Status::kInvalidFrame;
  } else if (frame.is_fd() && !fd_enabled_locked()) {
    result = Status::kFdNotSupported;
  } else {
    for (std::uint32_t attempt = 0; no_buffers_pending_ > 0; ++attempt) {
      --no_buffers_pending_;  // this attempt hit ENOBUFS
      if (attempt == options_.max_send_retries) {
        result = Status::kNoBuffers;
        break;
      }
      ++stats_.tx_retries;
    }
  }
  if (result != Status::kOk) {
    ++stats_.tx_failures;
    return result;
  }
  ++stats_.tx_frames;
  medium_->transmit_locked(frame, this);
  return Status::kOk;
}

Status LoopbackBus::receive(ReceivedFrame& out, Nanos timeout) {
  std::unique_lock lock(medium_->mutex_);
  const Nanos start = medium_->now_locked();
  const Nanos deadline = add_saturating(start, std::max(timeout, Nanos{0}));
  // Waiting always uses the real clock (another thread must send); with a manual
  // medium clock the real deadline is derived from the requested timeout.
  const Nanos real_deadline = add_saturating(monotonic_now(), std::max(timeout, Nanos{0}));
  for (;;) {
    const Nanos now = medium_->now_locked();
    medium_->release_due_locked(now);
    if (!medium_->link_up_) return Status::kLinkDown;
    if (count_ > 0) {
      out = ring_[head_];
      head_ = (head_ + 1) % ring_.size();
      --count_;
      if (out.frame.is_error()) return account_error_frame(out.frame, stats_, state_);
      ++stats_.rx_frames;
      return Status::kOk;
    }
    if (timeout <= Nanos{0}) return Status::kWouldBlock;
    const Nanos real_now = monotonic_now();
    if (real_now >= real_deadline || (!medium_->options_.manual_clock && now >= deadline)) return Status::kTimeout;
    Nanos wake = real_deadline;
    Nanos due{};
    if (!medium_->options_.manual_clock && medium_->next_due_locked(due) && due < wake) wake = due;
    ready_.wait_until(lock, to_steady(wake));
  }
}

BusStatistics LoopbackBus::statistics() const {
  std::lock_guard lock(medium_->mutex_);
  return stats_;
}

ControllerState LoopbackBus::controller_state() const {
  std::lock_guard lock(medium_->mutex_);
  return state_;
}

Status LoopbackBus::set_filters(std::span<const CanFilter> filters) {
  if (filters.size() > kMaxKernelFilters) return Status::kInvalidArgument;
  std::lock_guard lock(medium_->mutex_);
  filters_.assign(filters.begin(), filters.end());
  return Status::kOk;
}

void LoopbackBus::inject_no_buffers(std::uint32_t attempts) {
  std::lock_guard lock(medium_->mutex_);
  no_buffers_pending_ += attempts;
}

void LoopbackBus::set_bus_off(bool bus_off) {
  std::lock_guard lock(medium_->mutex_);
  if (bus_off == bus_off_) return;
  bus_off_ = bus_off;
  state_ = bus_off ? ControllerState::BusOff : ControllerState::ErrorActive;  // the controller knows at once
  const std::uint32_t cls = bus_off ? error_class::kBusOff : error_class::kRestarted;
  if ((cls & options_.error_mask) != 0) enqueue_locked(make_error_frame(cls), medium_->now_locked());
}

std::size_t LoopbackBus::queued() const {
  std::lock_guard lock(medium_->mutex_);
  return count_;
}

}  // namespace ilc::hal
