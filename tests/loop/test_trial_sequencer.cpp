// The loop parts around the executor: the trial sequencer (return to start,
// prepare, run, end; every failure path), the per-cycle record with a payload
// the hardware and the update annotate, the read / write times, the external
// stop flag, the immediate (lockstep) trigger, the manual clock, and
// TrialStepUpdate on a process image (halt at the trial's last sample, zero
// and halt on a rejected step; an IlcTrainer on a const model driven like the
// IlcController that holds the same model).
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <limits>
#include <string>
#include <vector>

#include "ilc/core/constant_kernel.hpp"
#include "ilc/core/ilc_controller.hpp"
#include "ilc/core/status.hpp"
#include "ilc/core/taylor_basis.hpp"
#include "ilc/core/types.hpp"
#include "ilc/loop/loop.hpp"
#include "loop_fakes.hpp"
#include "trial_fakes.hpp"

using namespace loop_test;
using namespace ilc::loop;


TEST(TrialSequencer, ReturnsPreparesRunsAndEndsInThatOrder) {
  TrialRig r;
  const TrialOutcome o = r.seq.run_trial(4, 100, 100, r.ring);
  EXPECT_EQ(o.stage, TrialStage::kDone);
  EXPECT_EQ(r.trace, "M" "RmWRmW" "P" "B" "RUWRUWRUW" "E" "F");
  EXPECT_EQ(o.move.cycles, 2u);
  EXPECT_EQ(o.run.cycles, 3u);
  EXPECT_EQ(o.run.exit, LoopExit::kFinished);
  EXPECT_EQ(r.hw.prepared, 4);
  // The trial's cycles are logged, each annotated by the hardware and the update step; the
  // return move's are not.
  ASSERT_EQ(r.ring.size(), 3u);
  CycleRecord<Payload> rec;
  for (int k = 1; k <= 3; ++k) {
    ASSERT_TRUE(r.ring.pop(rec));
    EXPECT_EQ(rec.payload.from_update, k);
    EXPECT_EQ(rec.payload.from_hardware, 2 + k);  // reads so far, the return move's 2 included
  }
  EXPECT_EQ(r.seq.executor().statistics().cycles, 3u);
  EXPECT_EQ(r.seq.mover_executor().statistics().cycles, 2u);
}

TEST(TrialSequencer, WithoutAReturnMoveTheTrialStartsAtOnce) {
  TrialRig r;
  r.hw.return_move = false;
  EXPECT_EQ(r.seq.run_trial(0, 100, 100, r.ring).stage, TrialStage::kDone);
  EXPECT_EQ(r.trace, "PBRUWRUWRUWEF");
}

TEST(TrialSequencer, AReturnMoveThatDoesNotArriveStopsSafely) {
  TrialRig r(3, -1);
  const TrialOutcome o = r.seq.run_trial(0, 100, 5, r.ring);
  EXPECT_EQ(o.stage, TrialStage::kReturnFailed);
  EXPECT_EQ(o.move.exit, LoopExit::kCycleLimit);
  EXPECT_TRUE(o.move.safe_stopped);
  EXPECT_EQ(r.trace, "MRmWRmWRmWRmWRmWS") << "no trial after a failed return";
}

TEST(TrialSequencer, EveryFailureEndsWhereItHappened) {
  {
    TrialRig r;
    r.hw.fail_prepare = true;
    EXPECT_EQ(r.seq.run_trial(0, 100, 100, r.ring).stage, TrialStage::kPrepareFailed);
    EXPECT_EQ(r.trace, "MRmWRmWP");
  }
  {
    TrialRig r;
    r.update.refuse = true;
    EXPECT_EQ(r.seq.run_trial(0, 100, 100, r.ring).stage, TrialStage::kBeginFailed);
    EXPECT_EQ(r.trace, "MRmWRmWPBE") << "the hardware's trial is ended, the controller's was not begun";
  }
  {
    TrialRig r;
    r.hw.fail_read_at = 3;  // the trial's second cycle
    const TrialOutcome o = r.seq.run_trial(0, 100, 100, r.ring);
    EXPECT_EQ(o.stage, TrialStage::kRunFailed);
    EXPECT_EQ(o.run.exit, LoopExit::kReadError);
    EXPECT_EQ(r.trace, "MRmWRmWPBRUWRSEF") << "safe stop, then the trial is ended and the controller learns";
  }
  {
    TrialRig r(50);
    const TrialOutcome o = r.seq.run_trial(0, 4, 100, r.ring);  // a trial longer than its cycle limit
    EXPECT_EQ(o.stage, TrialStage::kRunFailed);
    EXPECT_EQ(o.run.exit, LoopExit::kCycleLimit);
    EXPECT_TRUE(o.run.safe_stopped) << "a trial that did not end by itself is stopped safely";
  }
}

TEST(TrialSequencer, AStopFlagEndsTheTrialBeforeItsNextCycle) {
  FakeClock clock;
  std::string trace;
  TrialHardwareFake hw(clock, trace);
  hw.return_move = false;
  CountingUpdate update(trace, 10);
  CountingMover mover(trace, 1);
  TrialTrigger trigger(clock);
  std::atomic<bool> stop{false};
  ExecutorConfig c = trial_config();
  c.stop_flag = &stop;
  FakeSequencer seq(hw, update, mover, trigger, c);
  SpscRing<CycleRecord<Payload>, 16> ring;
  stop.store(true);
  const TrialOutcome o = seq.run_trial(0, 100, 100, ring);
  EXPECT_EQ(o.run.exit, LoopExit::kStopRequested);
  EXPECT_EQ(trace, "PBSEF");
  EXPECT_TRUE(seq.stop_requested());
}

TEST(CycleExecutor, MeasuresReadUpdateAndWriteTimesApart) {
  FakeClock clock;
  std::string trace;
  TrialHardwareFake hw(clock, trace);
  hw.read_cost = 7'000;
  hw.write_cost = 3'000;
  CountingUpdate update(trace, 2);
  TrialTrigger trigger(clock);
  CycleExecutor<TrialHardwareFake, CountingUpdate, TrialTrigger, 100> exec(hw, update, trigger, trial_config());
  SpscRing<CycleRecord<Payload>, 4> ring;
  EXPECT_EQ(exec.run(10, ring).exit, LoopExit::kFinished);
  const auto& st = exec.statistics();
  EXPECT_EQ(st.read_time.min(), 7'000);
  EXPECT_EQ(st.write_time.max(), 3'000);
  EXPECT_EQ(st.update_time.max(), 0);
  CycleRecord<Payload> rec;
  ASSERT_TRUE(ring.pop(rec));
  EXPECT_EQ(rec.read_time, 7'000);
  EXPECT_EQ(rec.write_time, 3'000);
  EXPECT_EQ(rec.work_time, 10'000);
}

TEST(ImmediateTrigger, ReleasesEveryCycleAtOnceAndCountsLongOnesAsOverruns) {
  FakeClock clock;
  std::string trace;
  TrialHardwareFake hw(clock, trace);
  hw.read_cost = kPeriod / 2;
  CountingUpdate update(trace, 4);
  ImmediateTrigger<FakeClock> trigger(clock);
  CycleExecutor<TrialHardwareFake, CountingUpdate, ImmediateTrigger<FakeClock>, 100> exec(hw, update, trigger,
                                                                                          trial_config());
  const Nanos start = clock.now();
  EXPECT_EQ(exec.run(10).exit, LoopExit::kFinished);
  EXPECT_EQ(clock.sleeps(), 0) << "lockstep: it never sleeps";
  EXPECT_EQ(clock.now() - start, 4 * kPeriod / 2) << "each cycle released as the previous one ended";
  EXPECT_EQ(exec.statistics().overruns, 0u);
  hw.read_cost = 2 * kPeriod;
  CountingUpdate slow(trace, 2);
  CycleExecutor<TrialHardwareFake, CountingUpdate, ImmediateTrigger<FakeClock>, 100> late(hw, slow, trigger,
                                                                                          trial_config());
  (void)late.run(10);
  EXPECT_EQ(late.statistics().overruns, 2u) << "longer than the nominal period";
}

TEST(ManualClock, MovesOnlyWhenSleptOnAndNeverBackwards) {
  ManualClock c(100);
  EXPECT_EQ(c.now(), 100);
  EXPECT_TRUE(c.sleep_until(50));
  EXPECT_EQ(c.now(), 100);
  EXPECT_TRUE(c.sleep_until(250));
  EXPECT_EQ(c.now(), 250);
  c.advance(-5);
  EXPECT_EQ(c.now(), 250);
  c.advance(kNever);
  EXPECT_EQ(c.now(), kNever) << "saturates";
}

namespace {

// The step interface of IlcController (step(k, x, out), begin_trial, end_trial(summary)) on
// two features and two joints: the command is the measurement, the trial is 3 samples.
struct ThreeSampleController {
  struct Summary {
    int steps = 0;
  };
  struct StepOutput {
    ilc::Vec<double, 2> command = ilc::Vec<double, 2>::Zero();
    bool trial_finished = false;
  };
  ilc::Status begin_trial() noexcept {
    steps = 0;
    return ilc::Status::kOk;
  }
  ilc::Status end_trial(Summary& s) noexcept {
    s.steps = steps;
    return ilc::Status::kOk;
  }
  ilc::Status step(int k, const ilc::Vec<double, 2>& x, StepOutput& out) noexcept {
    if (!(x.array() == x.array()).all()) return ilc::Status::kNonFiniteInput;
    ++steps;
    out.command = x;
    out.trial_finished = k == 2;
    return ilc::Status::kOk;
  }
  int steps = 0;
};

}  // namespace

TEST(TrialStepUpdate, HaltsAtTheTrialsLastSampleAndOnARejectedStep) {
  ThreeSampleController c;
  ServoImage<2, 2> image;
  TrialStepUpdate<ThreeSampleController, ServoImage<2, 2>> u(c, image);
  ASSERT_TRUE(u.begin_trial());
  EXPECT_FALSE(image.halt);
  image.features = {0.5, -0.25};
  EXPECT_EQ(u.update(0, 0), UpdateResult::kContinue);
  EXPECT_EQ(image.command, (std::array<double, 2>{0.5, -0.25}));
  ServoSample<2, 2> s;
  u.annotate(s);
  EXPECT_EQ(s.sample, 0);
  EXPECT_EQ(s.features, image.features);
  EXPECT_EQ(u.update(0, 0), UpdateResult::kContinue);
  EXPECT_EQ(u.update(0, 0), UpdateResult::kFinished) << "sample 2 is the last of 3";
  EXPECT_TRUE(image.halt) << "no command after the last sample: the drives stop";
  EXPECT_EQ(image.command, (std::array<double, 2>{0.0, 0.0}));
  EXPECT_EQ(u.update(0, 0), UpdateResult::kFinished) << "and it stays finished";
  EXPECT_EQ(c.steps, 3);
  ASSERT_TRUE(u.end_trial());
  EXPECT_EQ(u.summary().steps, 3);
  ASSERT_TRUE(u.begin_trial());
  EXPECT_FALSE(image.halt);
  image.features[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(u.update(0, 0), UpdateResult::kError);
  EXPECT_EQ(u.last_status(), ilc::Status::kNonFiniteInput);
  EXPECT_TRUE(image.halt);
  EXPECT_EQ(image.command, (std::array<double, 2>{0.0, 0.0}));
}

namespace {

// A small ILC controller (n = m = 2, L = 3, K = 6) and a linear plant
// x(k+1) = x(k) + tau J u(k) for the trainer test below.
using SmallIlc = ilc::IlcController<double, 2, 2, 6, ilc::TaylorBasis<double, 2>, ilc::ConstantKernel<double>>;
constexpr double kPlantTau = 0.02;
constexpr double kPlantJ[2][2] = {{0.010, 0.002}, {-0.001, 0.020}};

void configure_small(SmallIlc& c) {
  SmallIlc::Params p;
  p.length = 6;
  ASSERT_EQ(c.configure(p), ilc::Status::kOk);
  for (int k = 0; k < 6; ++k) {
    ASSERT_EQ(c.set_desired(k, ilc::Vec<double, 2>(1e-4 * k, -5e-5 * k)), ilc::Status::kOk);
    SmallIlc::Row w;  // the Jacobian estimate at half the true one, everything else zero
    for (int l = 0; l < 2; ++l)
      for (int j = 0; j < 2; ++j) w.W_l[static_cast<std::size_t>(l)](0, j) = 0.5 * kPlantJ[l][j];
    ASSERT_EQ(c.set_row_weights(k, w), ilc::Status::kOk);
  }
}

// One trial of `update` against the plant on `image`: the commands it wrote, in order.
template <typename Update>
std::vector<std::array<double, 2>> run_plant_trial(Update& u, ServoImage<2, 2>& image) {
  std::vector<std::array<double, 2>> commands;
  image.features = {0.0, 0.0};
  EXPECT_TRUE(u.begin_trial());
  for (int cycle = 0; cycle < 10; ++cycle) {
    const UpdateResult r = u.update(0, 0);
    EXPECT_NE(r, UpdateResult::kError) << "cycle " << cycle;
    if (r != UpdateResult::kContinue) break;
    commands.push_back(image.command);
    const std::array<double, 2> x = image.features;
    for (int i = 0; i < 2; ++i)
      image.features[static_cast<std::size_t>(i)] =
          x[static_cast<std::size_t>(i)] + kPlantTau * (kPlantJ[i][0] * image.command[0] + kPlantJ[i][1] * image.command[1]);
  }
  EXPECT_TRUE(u.end_trial());
  return commands;
}

}  // namespace

TEST(TrialStepUpdate, DrivesAnIlcTrainerOnAConstModelLikeTheController) {
  SmallIlc controller;
  configure_small(controller);
  // The same model, const, and a data object of its own initialised to the same weights.
  const SmallIlc::Model model = controller.model();
  SmallIlc::Data data;
  ilc::IlcTrainer<SmallIlc::Model> trainer(model, data);
  ASSERT_EQ(trainer.reset(), ilc::Status::kOk);
  for (int k = 0; k < 6; ++k) ASSERT_EQ(trainer.set_row_weights(k, controller.row(k)), ilc::Status::kOk);
  ASSERT_EQ(trainer.state_hash(), controller.state_hash());
  const std::uint64_t model_hash = model.hash();
  const std::uint64_t untrained = trainer.state_hash();

  ServoImage<2, 2> ci, ti;
  TrialStepUpdate<SmallIlc, ServoImage<2, 2>> cu(controller, ci);
  TrialStepUpdate<ilc::IlcTrainer<SmallIlc::Model>, ServoImage<2, 2>> tu(trainer, ti);
  for (int trial = 0; trial < 3; ++trial) {
    const auto from_controller = run_plant_trial(cu, ci);
    const auto from_trainer = run_plant_trial(tu, ti);
    ASSERT_FALSE(from_trainer.empty());
    EXPECT_EQ(from_trainer, from_controller) << "trial " << trial;
    EXPECT_EQ(tu.summary().samples_tracked, cu.summary().samples_tracked);
    EXPECT_EQ(tu.summary().segment_end_after, cu.summary().segment_end_after);
    EXPECT_EQ(tu.summary().events, cu.summary().events);
    EXPECT_TRUE(tu.finished());
    EXPECT_TRUE(ti.halt);
  }
  EXPECT_EQ(trainer.state_hash(), controller.state_hash()) << "the same training, bit for bit";
  EXPECT_NE(trainer.state_hash(), untrained) << "the trials trained the data";
  EXPECT_EQ(model.hash(), model_hash) << "the model is not touched";
  EXPECT_EQ(&tu.controller(), &trainer);
}
