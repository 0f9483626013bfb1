// Deterministic fakes for the cycle-executor tests: a clock whose time only
// moves when the test (or a fake part "doing work") moves it, hardware and a
// controller that record the order of calls and can be told to fail or to
// take a given time in a given cycle. With them every overrun is provoked
// exactly, and nothing depends on the machine's timing. No heap: fixed arrays.
#pragma once

#include <array>
#include <cstdint>

#include "ilc/loop/loop.hpp"

namespace loop_test {

using ilc::loop::HardwareStatus;
using ilc::loop::Nanos;
using ilc::loop::UpdateResult;

constexpr Nanos kPeriod = 1'000'000;  // 1 ms

class FakeClock {
 public:
  Nanos now() noexcept { return now_; }
  bool sleep_until(Nanos t) noexcept {
    ++sleeps_;
    if (sleeps_ <= kMaxRecorded) sleep_targets_[sleeps_ - 1] = t;
    if (t > now_) now_ = t + wake_delay_;  // woken wake_delay_ after the deadline
    return !fail_sleep_;
  }
  void advance(Nanos d) noexcept { now_ += d; }
  void set(Nanos t) noexcept { now_ = t; }
  void set_wake_delay(Nanos d) noexcept { wake_delay_ = d; }
  void fail_sleeps(bool f) noexcept { fail_sleep_ = f; }
  int sleeps() const noexcept { return sleeps_; }
  Nanos sleep_target(int i) const noexcept { return sleep_targets_[static_cast<std::size_t>(i)]; }

  static constexpr int kMaxRecorded = 64;

 private:
  Nanos now_ = 5'000'000;  // an arbitrary non-zero epoch
  Nanos wake_delay_ = 0;
  bool fail_sleep_ = false;
  int sleeps_ = 0;
  std::array<Nanos, kMaxRecorded> sleep_targets_{};
};

// What happened, in order: 'R' read, 'U' update, 'W' write, 'S' safe_stop.
class CallLog {
 public:
  void add(char c, Nanos time, Nanos period) noexcept {
    if (n_ < kMax) {
      calls_[n_] = c;
      times_[n_] = time;
      periods_[n_] = period;
    }
    ++n_;
  }
  std::size_t size() const noexcept { return n_; }
  char at(std::size_t i) const noexcept { return calls_[i]; }
  Nanos time(std::size_t i) const noexcept { return times_[i]; }
  Nanos period(std::size_t i) const noexcept { return periods_[i]; }
  // The sequence as a string (tests only; outside any measured region).
  template <typename String>
  String sequence() const {
    String s;
    for (std::size_t i = 0; i < n_ && i < kMax; ++i) s += calls_[i];
    return s;
  }
  static constexpr std::size_t kMax = 512;

 private:
  std::size_t n_ = 0;
  std::array<char, kMax> calls_{};
  std::array<Nanos, kMax> times_{};
  std::array<Nanos, kMax> periods_{};
};

// Per-cycle programmable cost / failure (cycle = index of the read() call).
struct CyclePlan {
  static constexpr int kMax = 64;
  std::array<Nanos, kMax> read_cost{};
  std::array<Nanos, kMax> update_cost{};
  std::array<Nanos, kMax> write_cost{};
  int fail_read_at = -1;
  int fail_write_at = -1;
  int fail_update_at = -1;
  int finish_at = -1;
  int request_stop_at = -1;  // the update step calls the stop hook in this cycle
};

class FakeHardware {
 public:
  FakeHardware(FakeClock& clock, CallLog& log, const CyclePlan& plan) : clock_(clock), log_(log), plan_(plan) {}
  HardwareStatus read(Nanos t, Nanos p) noexcept {
    log_.add('R', t, p);
    const int c = reads_++;
    if (c < CyclePlan::kMax) clock_.advance(plan_.read_cost[static_cast<std::size_t>(c)]);
    return c == plan_.fail_read_at ? HardwareStatus::kError : HardwareStatus::kOk;
  }
  HardwareStatus write(Nanos t, Nanos p) noexcept {
    log_.add('W', t, p);
    const int c = writes_++;
    if (c < CyclePlan::kMax) clock_.advance(plan_.write_cost[static_cast<std::size_t>(c)]);
    return c == plan_.fail_write_at ? HardwareStatus::kError : HardwareStatus::kOk;
  }
  HardwareStatus safe_stop() noexcept {
    log_.add('S', clock_.now(), 0);
    ++safe_stops_;
    return HardwareStatus::kOk;
  }
  int reads() const noexcept { return reads_; }
  int safe_stops() const noexcept { return safe_stops_; }

 private:
  FakeClock& clock_;
  CallLog& log_;
  const CyclePlan& plan_;
  int reads_ = 0;
  int writes_ = 0;
  int safe_stops_ = 0;
};

template <typename StopHook>
class FakeController {
 public:
  FakeController(FakeClock& clock, CallLog& log, const CyclePlan& plan, const StopHook& hook)
      : clock_(clock), log_(log), plan_(plan), hook_(hook) {}
  UpdateResult update(Nanos t, Nanos p) noexcept {
    log_.add('U', t, p);
    const int c = updates_++;
    if (c < CyclePlan::kMax) clock_.advance(plan_.update_cost[static_cast<std::size_t>(c)]);
    if (c == plan_.request_stop_at) hook_();
    if (c == plan_.fail_update_at) return UpdateResult::kError;
    if (c == plan_.finish_at) return UpdateResult::kFinished;
    return UpdateResult::kContinue;
  }
  int updates() const noexcept { return updates_; }

 private:
  FakeClock& clock_;
  CallLog& log_;
  const CyclePlan& plan_;
  const StopHook& hook_;
  int updates_ = 0;
};

}  // namespace loop_test
