// The cycle loop on a bare-metal Cortex-M4F, compiled by loop_headers_cortex_m4
// (compile_loop_headers.cmake) with arm-none-eabi-g++ -fno-exceptions -fno-rtti:
// every loop template is instantiated with microcontroller-style parts (a
// free-running timer as the clock, a tick from an interrupt, the paper-sized
// float controller as the update), and the object must not reference the
// heap or the exception runtime (checked with nm).
#include <cstdint>

#include "ilc/core/visual_servo.hpp"
#include "ilc/loop/loop.hpp"

namespace fw {

using ilc::loop::HardwareStatus;
using ilc::loop::Nanos;

// A 32-bit microsecond timer extended to 64-bit nanoseconds; sleep_until
// waits for it (a WFI loop on a real part).
extern "C" volatile std::uint32_t fw_timer_us;
extern "C" volatile std::uint32_t fw_tick_pending;

struct TimerClock {
  std::uint32_t last = 0;
  std::uint64_t high = 0;
  Nanos now() noexcept {
    const std::uint32_t t = fw_timer_us;
    if (t < last) high += (std::uint64_t(1) << 32);
    last = t;
    return static_cast<Nanos>((high + t) * 1000u);
  }
  bool sleep_until(Nanos deadline) noexcept {
    while (now() < deadline) {
    }
    return true;
  }
};

struct IrqTicks {
  TimerClock* clock;
  ilc::loop::Tick wait_for_tick(Nanos timeout) noexcept {
    const Nanos until = clock->now() + timeout;
    while (fw_tick_pending == 0) {
      if (clock->now() >= until) return {ilc::loop::WaitStatus::kTimeout, 0, 0};
    }
    fw_tick_pending = 0;
    return {ilc::loop::WaitStatus::kOk, clock->now(), 0};
  }
};

using Controller = ilc::vs::IlcNn<float>;

using Image = ilc::loop::ServoImage<8, 6>;
using Record = ilc::loop::CycleRecord<ilc::loop::ServoSample<8, 6>>;

extern "C" volatile float fw_features[8];
extern "C" volatile float fw_velocity[6];

struct Drives {
  Image* image;
  HardwareStatus read(Nanos, Nanos) noexcept {
    for (std::size_t j = 0; j < 8; ++j) image->features[j] = fw_features[j];
    return HardwareStatus::kOk;
  }
  HardwareStatus write(Nanos, Nanos) noexcept {
    for (std::size_t j = 0; j < 6; ++j) fw_velocity[j] = image->halt ? 0.0f : static_cast<float>(image->command[j]);
    return HardwareStatus::kOk;
  }
  HardwareStatus safe_stop() noexcept {
    for (int j = 0; j < 6; ++j) fw_velocity[j] = 0.0f;
    return HardwareStatus::kOk;
  }
};

using Update = ilc::loop::TrialStepUpdate<Controller, Image>;
using ClockExec = ilc::loop::CycleExecutor<Drives, Update, ilc::loop::ClockTrigger<TimerClock>, 200>;
using TickExec = ilc::loop::CycleExecutor<Drives, Update, ilc::loop::ExternalTrigger<TimerClock, IrqTicks>, 200>;

// Statically placed, as on a microcontroller (no heap anywhere).
Controller controller;
Image image;
Drives drives{&image};
Update update(controller, image);
TimerClock clock;
IrqTicks ticks{&clock};
ilc::loop::ClockTrigger<TimerClock> clock_trigger(clock);
ilc::loop::ExternalTrigger<TimerClock, IrqTicks> tick_trigger(clock, ticks, 20'000'000);
ilc::loop::SpscRing<Record, 64> log_ring;
ilc::loop::OverwritingSpscRing<Record, 32> monitor_ring;

constexpr ilc::loop::ExecutorConfig config(ilc::loop::OverrunPolicy p) {
  ilc::loop::ExecutorConfig cfg;
  cfg.period = 20'000'000;  // 20 ms, the paper's tau
  cfg.overrun = p;
  return cfg;
}
// Namespace scope, not function-local statics: no guard variables needed.
ClockExec clock_exec_count(drives, update, clock_trigger, config(ilc::loop::OverrunPolicy::kCount));
ClockExec clock_exec_stop(drives, update, clock_trigger, config(ilc::loop::OverrunPolicy::kStop));
TickExec tick_exec(drives, update, tick_trigger, config(ilc::loop::OverrunPolicy::kSkip));

}  // namespace fw

template class ilc::loop::SpscRing<fw::Record, 64>;
template class ilc::loop::OverwritingSpscRing<fw::Record, 32>;
template class ilc::loop::LatencyHistogram<200>;
template class ilc::loop::TrialStepUpdate<fw::Controller, fw::Image>;
// The two-camera controllers (vs::two_camera, 16 features: IlcNn, the constant basis, and
// IlcNnTaylor, the first-order one) as the update of a 16-feature image: instantiated only (no
// object: they are not in the firmware images).
template class ilc::loop::TrialStepUpdate<ilc::vs::two_camera::IlcNn<float>, ilc::loop::ServoImage<16, 6>>;
template class ilc::loop::TrialStepUpdate<ilc::vs::two_camera::IlcNnTaylor<float>, ilc::loop::ServoImage<16, 6>>;

extern "C" int fw_run_clock_trial(bool stop_on_overrun) {
  fw::ClockExec& exec = stop_on_overrun ? fw::clock_exec_stop : fw::clock_exec_count;
  if (!fw::update.begin_trial()) return -1;
  const auto r = exec.run(1000, fw::log_ring);
  (void)fw::update.end_trial();
  return static_cast<int>(r.exit) + static_cast<int>(exec.statistics().wake_latency.percentile(99900) / 1000);
}

extern "C" int fw_run_tick_trial() {
  fw::update.start_trial();
  const auto r = fw::tick_exec.run(1000, fw::monitor_ring);
  return static_cast<int>(r.exit);
}

extern "C" bool fw_drain_one(fw::Record* out) { return fw::log_ring.pop(*out) || fw::monitor_ring.pop(*out); }
