// No heap inside the cycle loop: whole ILC trials driven by the executor
// (fake clock, synthetic arm, the paper-sized float controller's step() as the
// update, both log rings), with every operator new / delete and malloc-family
// call counted, and Eigen's run-time heap guard on. Built without NDEBUG.
#ifdef NDEBUG
#error "test_loop_no_heap must be built without NDEBUG (Eigen's guard is an eigen_assert)"
#endif
#ifndef EIGEN_RUNTIME_NO_MALLOC
#error "test_loop_no_heap needs EIGEN_RUNTIME_NO_MALLOC"
#endif

#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <new>

#include <Eigen/Core>

#include "allocation_counter.hpp"
#include "ilc/core/visual_servo.hpp"
#include "ilc/loop/loop.hpp"
#include "ilc/timing/paper_controller_setup.hpp"
#include "ilc/timing/synthetic_servo_plant.hpp"
#include "loop_fakes.hpp"

using loop_test::FakeClock;
using loop_test::kPeriod;
using namespace ilc::loop;

namespace {

using Controller = ilc::vs::IlcNn<float>;
using Plant = ilc::timing::SyntheticServoPlant<float>;

using Image = ServoImage<8, 6>;
using Record = CycleRecord<ServoSample<8, 6>>;

class PlantHardware {
 public:
  PlantHardware(const Plant& plant, Image& image, FakeClock& clock) : plant_(plant), image_(image), clock_(clock) {}
  void reset(int trial) noexcept {
    k_ = 0;
    x_ = plant_.initial_state(trial, 2e-5f);
  }
  HardwareStatus read(Nanos, Nanos) noexcept {
    for (std::size_t i = 0; i < 8; ++i) image_.features[i] = static_cast<double>(x_(static_cast<Eigen::Index>(i)));
    clock_.advance(20'000);
    return HardwareStatus::kOk;
  }
  HardwareStatus write(Nanos, Nanos) noexcept {
    Plant::Joints u = Plant::Joints::Zero();
    if (!image_.halt)
      for (std::size_t j = 0; j < 6; ++j) u(static_cast<Eigen::Index>(j)) = static_cast<float>(image_.command[j]);
    if (k_ < Plant::K - 1) x_ = plant_.advance(k_, x_, u);
    ++k_;
    clock_.advance(10'000);
    return HardwareStatus::kOk;
  }
  HardwareStatus safe_stop() noexcept {
    image_.command.fill(0.0);
    image_.halt = true;
    return HardwareStatus::kOk;
  }

 private:
  const Plant& plant_;
  Image& image_;
  FakeClock& clock_;
  Plant::Features x_ = Plant::Features::Zero();
  int k_ = 0;
};

class FakeTicks {
 public:
  explicit FakeTicks(FakeClock& clock) : clock_(clock) {}
  Tick wait_for_tick(Nanos) noexcept {
    next_ = next_ == 0 ? clock_.now() + kPeriod : next_ + kPeriod;
    if (next_ > clock_.now()) clock_.set(next_);
    return Tick{WaitStatus::kOk, next_, 0};
  }

 private:
  FakeClock& clock_;
  Nanos next_ = 0;
};

// Runs `trials` ILC trials through the executor; returns the cycles run and
// counts the trials that did not end as planned.
template <typename Executor>
std::uint64_t run_trials(Executor& ex, TrialStepUpdate<Controller, Image>& update, PlantHardware& hw, int trials,
                         int& failures) {
  SpscRing<Record, 256> drop_newest;
  OverwritingSpscRing<Record, 64> overwriting;
  std::uint64_t cycles = 0;
  for (int i = 0; i < trials; ++i) {
    if (!update.begin_trial()) ++failures;
    hw.reset(i);
    const RunResult r = (i % 2 == 0) ? ex.run(1000, drop_newest) : ex.run(1000, overwriting);
    if (r.exit != LoopExit::kFinished) ++failures;
    cycles += r.cycles;
    if (!update.end_trial()) ++failures;
    Record rec;
    while (drop_newest.pop(rec)) {
    }
    while (overwriting.pop(rec)) {
    }
  }
  return cycles;
}

struct LoopRig {
  LoopRig() {
    EXPECT_EQ(ilc::timing::setup_ilc_on_plant(*controller, *plant, ilc::timing::scenario_ilc_params<Controller>()),
              ilc::Status::kOk);
  }
  std::unique_ptr<Plant> plant = std::make_unique<Plant>();
  std::unique_ptr<Controller> controller = std::make_unique<Controller>();
  Image image;
  FakeClock clock;
  PlantHardware hw{*plant, image, clock};
  TrialStepUpdate<Controller, Image> update{*controller, image};
};

}  // namespace

TEST(LoopNoHeapGuards, CountersSeeAllocations) {
  alloc_test::start_counting();
  static void* volatile sink;
  sink = ::operator new(24);
  ::operator delete(sink);
  sink = std::malloc(16);
  std::free(sink);
  alloc_test::stop_counting();
  EXPECT_EQ(alloc_test::news(), 2);
  EXPECT_GE(alloc_test::mallocs(), 2);
}

TEST(LoopNoHeapGuards, EigenGuardFires) {
  EXPECT_DEATH(
      {
        Eigen::internal::set_is_malloc_allowed(false);
        Eigen::MatrixXf m(40, 40);
        m.setZero();
      },
      "heap allocation is forbidden");
}

TEST(LoopNoHeap, ClockDrivenTrialsAllocateNothing) {
  LoopRig s;
  using Trigger = ClockTrigger<FakeClock>;
  Trigger trigger(s.clock);
  ExecutorConfig cfg;
  cfg.period = kPeriod;
  auto ex = std::make_unique<CycleExecutor<PlantHardware, TrialStepUpdate<Controller, Image>, Trigger>>(s.hw, s.update,
                                                                                                  trigger, cfg);
  int failures = 0;
  std::uint64_t cycles = 0;
  long news = -1, mallocs = -1;
  {
    alloc_test::NoHeapScope guard;
    cycles = run_trials(*ex, s.update, s.hw, 8, failures);
    news = alloc_test::news();
    mallocs = alloc_test::mallocs();
  }
  EXPECT_EQ(failures, 0);
  EXPECT_GT(cycles, 8u * 40u);  // real trials ran (cut and extended ones too)
  EXPECT_EQ(ex->statistics().cycles, cycles);
  EXPECT_EQ(news, 0);
  EXPECT_EQ(mallocs, 0);
}

TEST(LoopNoHeap, TickDrivenTrialsAllocateNothing) {
  LoopRig s;
  FakeTicks ticks(s.clock);
  using Trigger = ExternalTrigger<FakeClock, FakeTicks>;
  Trigger trigger(s.clock, ticks, kPeriod);
  ExecutorConfig cfg;
  cfg.period = kPeriod;
  cfg.overrun = OverrunPolicy::kSkip;
  auto ex = std::make_unique<CycleExecutor<PlantHardware, TrialStepUpdate<Controller, Image>, Trigger>>(s.hw, s.update,
                                                                                                  trigger, cfg);
  int failures = 0;
  std::uint64_t cycles = 0;
  long news = -1, mallocs = -1;
  {
    alloc_test::NoHeapScope guard;
    cycles = run_trials(*ex, s.update, s.hw, 4, failures);
    news = alloc_test::news();
    mallocs = alloc_test::mallocs();
  }
  EXPECT_EQ(failures, 0);
  EXPECT_GT(cycles, 4u * 40u);
  EXPECT_EQ(news, 0);
  EXPECT_EQ(mallocs, 0);
}
