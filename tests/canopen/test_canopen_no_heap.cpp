// No heap across the whole master path: whole trials of the paper's ILC-NN
// (double, K = 251) through the cycle executor over the CANopen master, its
// state machines, the codecs, the co-simulated bus and the simulated cell's
// slaves in their own SYNC-driven executor - with and without the world node
// (the return move through the drives) - with every operator new / delete and
// malloc-family call counted and Eigen's run-time heap guard on. The set-up
// (building the cell, configuring the controller, bringing the network up)
// happens before counting starts. Built without NDEBUG.
#ifdef NDEBUG
#error "test_canopen_no_heap must be built without NDEBUG (Eigen's guard is an eigen_assert)"
#endif

#include <gtest/gtest.h>

#include <memory>
#include <new>

#include "allocation_counter.hpp"
#include "ilc/canopen/return_move.hpp"
#include "ilc/experiment/simulated/simulated_cells.hpp"
#include "ilc/experiment/simulated/simulated_run.hpp"
#include "ilc/experiment/experiment_runner.hpp"
#include "ilc/experiment/experiment_session.hpp"
#include "ilc/loop/trial_sequencer.hpp"
#include "ilc/loop/trial_step_update.hpp"
#include "ilc/sim/in_process_cell.hpp"

namespace ie = ilc::experiment;
namespace co = ilc::canopen;
using namespace ilc::loop;

namespace {

using Controller = ie::ExperimentRunner::Ilc;
using Cell = ilc::sim::InProcessCell;
using Update = TrialStepUpdate<Controller, co::CellImage>;
using Mover = co::ReturnMove<co::CellImage>;
using Sequencer = TrialSequencer<Cell::Hardware, Update, Mover, Cell::Trigger>;
using Ring = SpscRing<CycleRecord<co::CellSample>, 512>;

struct Counted {
  long news = -1;
  long mallocs = -1;
  int failed_trials = 0;
  std::uint64_t cycles = 0;
  std::uint64_t move_cycles = 0;
};

Counted run_counted(bool world_node, int trials) {
  ie::ExperimentConfig cfg;
  EXPECT_EQ(ie::load_config_file(cfg, ILC_SOURCE_DIR "/tools/experiment/improved.conf"), "");
  const ilc::sim::WorldConfig wc = ie::world_config_for(cfg);
  ilc::sim::World reference(wc);
  ie::SimulatedRunner runner(cfg, reference.demonstration(), reference.model());
  runner.prepare("ilc");  // configures the statically placed controller
  Controller& controller = ie::ilc_storage();
  ilc::sim::InProcessCellOptions o;
  o.world_node = world_node;
  Cell cell(wc, o);
  EXPECT_TRUE(cell.bring_up());
  Update update(controller, cell.image());
  co::ReturnMoveConfig mc;
  for (int j = 0; j < 6; ++j) mc.target[static_cast<std::size_t>(j)] = reference.demonstration().theta_d(0)(j);
  Mover mover(cell.image(), mc);
  auto sequencer = std::make_unique<Sequencer>(cell.hardware(), update, mover, cell.trigger(), cell.executor_config());
  auto ring = std::make_unique<Ring>();
  Counted c;
  {
    alloc_test::NoHeapScope guard;
    for (int i = 0; i < trials; ++i) {
      const TrialOutcome out = sequencer->run_trial(i, 252, 3000, *ring);
      if (out.stage != TrialStage::kDone) ++c.failed_trials;
      c.cycles += out.run.cycles;
      c.move_cycles += out.move.cycles;
      CycleRecord<co::CellSample> r;
      while (ring->pop(r)) {
      }
    }
    c.news = alloc_test::news();
    c.mallocs = alloc_test::mallocs();
  }
  cell.shut_down();
  return c;
}

}  // namespace

TEST(NoHeapOnTheMasterPath, CounterSeesAllocations) {
  alloc_test::start_counting();
  static void* volatile sink;
  sink = ::operator new(24);
  ::operator delete(sink);
  alloc_test::stop_counting();
  EXPECT_EQ(alloc_test::news(), 2);
}

TEST(NoHeapOnTheMasterPath, TrialsWithTheWorldNodeAllocateNothing) {
  const Counted c = run_counted(true, 6);
  EXPECT_EQ(c.failed_trials, 0);
  EXPECT_GT(c.cycles, 6u * 40u);
  EXPECT_EQ(c.move_cycles, 0u);
  EXPECT_EQ(c.news, 0);
  EXPECT_EQ(c.mallocs, 0);
}

TEST(NoHeapOnTheMasterPath, TrialsWithTheReturnThroughTheDrivesAllocateNothing) {
  const Counted c = run_counted(false, 4);
  EXPECT_EQ(c.failed_trials, 0);
  EXPECT_GT(c.cycles, 4u * 40u);
  EXPECT_GT(c.move_cycles, 4u * 3u);
  EXPECT_EQ(c.news, 0);
  EXPECT_EQ(c.mallocs, 0);
}
