// The CANopen master behind canopen::CellHardware, in the cycle executor,
// against the simulated cell on an in-process loopback bus (sim::InProcessCell:
// one thread, manual clock, deterministic; sim::CellThread: real time): the
// bus run equals the direct plant with the dictionary's rounding bit for bit,
// bring-up, the cycle, the fault handling (missing and late replies, trial
// control retries, unencodable set-points, a rebooted node, a lost master
// heartbeat, bus-off, link down), the safe stop, determinism down to the log,
// and trials without a world node, the arm returned through the drives.
#include <gtest/gtest.h>

#include "same_runs.hpp"

#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "ilc/canopen/cell_file.hpp"
#include "ilc/canopen/describe.hpp"
#include "ilc/canopen/log_check.hpp"
#include "ilc/experiment/simulated/simulated_cells.hpp"
#include "ilc/experiment/simulated/simulated_run.hpp"
#include "ilc/experiment/experiment_runner.hpp"
#include "ilc/experiment/experiment_session.hpp"
#include "ilc/hal/heartbeat_codec.hpp"
#include "ilc/hal/nmt_codec.hpp"
#include "ilc/sim/cell_thread.hpp"
#include "ilc/sim/in_process_cell.hpp"
#include "ilc/timing/monotonic_clock.hpp"

namespace ie = ilc::experiment;
namespace co = ilc::canopen;
namespace hal = ilc::hal;
namespace dict = ilc::hal::dict;
using ilc::loop::HardwareStatus;

namespace {

ie::ExperimentConfig config(const char* file, int trials) {
  ie::ExperimentConfig cfg;
  EXPECT_EQ(ie::load_config_file(cfg, std::string(ILC_SOURCE_DIR "/tools/experiment/") + file), "");
  cfg.trials = trials;
  return cfg;
}

using ilc::test::expect_same_runs;

hal::LoopbackFaults drop_all(std::uint32_t id) {
  hal::LoopbackFaults f;
  f.applies_to = hal::CanFilter::standard(id);
  f.drop_ppm = 1'000'000;
  return f;
}

// An InProcessCell brought up and ready for trial 0, driven cycle by cycle.
struct UpCell {
  explicit UpCell(ilc::sim::InProcessCellOptions o = {}) : cell(ilc::sim::WorldConfig{}, o) {
    EXPECT_TRUE(cell.bring_up()) << co::describe(cell.master().fault());
  }
  ilc::sim::InProcessCell cell;
  ilc::sim::InProcessCell::Hardware& hw() { return cell.hardware(); }
  co::Master& master() { return cell.master(); }
  std::string fault() { return co::describe(master().fault()); }
  HardwareStatus read() { return hw().read(0, 0); }
  // What the executor's clock trigger does between cycles: time moves one period.
  void next_period() { (void)cell.clock().sleep_until(cell.clock().now() + dict::kControlPeriod); }
  HardwareStatus write(double v) {
    cell.image().command.fill(v);
    cell.image().halt = false;
    return hw().write(0, 0);
  }
};

}  // namespace

TEST(CanopenCell, LoopbackRunEqualsTheQuantisedDirectPlantBitForBit) {
  for (const char* file : {"improved.conf", "paper.conf"}) {
    SCOPED_TRACE(file);
    const ie::ExperimentConfig cfg = config(file, 12);
    const ilc::sim::WorldConfig wc = ie::world_config_for(cfg);
    ilc::sim::World reference(wc);
    ie::SimulatedRunner runner(cfg, reference.demonstration(), reference.model());
    ilc::sim::InProcessCell cell(wc);
    ASSERT_TRUE(cell.bring_up()) << co::describe(cell.master().fault());
    ilc::sim::World direct_world(wc);
    for (const char* method : {"ilc", "broyden"}) {
      SCOPED_TRACE(method);
      const ie::MethodRun over_bus = ie::run_in_process(runner, method, cell);
      const ie::MethodRun quantised = ie::run_direct(runner, method, direct_world, ilc::sim::Quantisation::kDictionary);
      expect_same_runs(over_bus, quantised);
      EXPECT_GT(over_bus.trial_loop->cycles, 12u * 10u);
      EXPECT_EQ(over_bus.trial_loop->overruns, 0u);
    }
    const auto& c = cell.master().counters();
    EXPECT_EQ(cell.hardware().counters().reply_timeouts, 0u);
    EXPECT_EQ(c.stale_replies, 0u);
    EXPECT_EQ(c.malformed_frames, 0u);
    EXPECT_EQ(c.emcy_received, 0u);
    EXPECT_EQ(c.syncs_sent, cell.hardware().counters().cycles_complete);
  }
}

TEST(CanopenCell, BringsTheNetworkUpAndRunsACycle) {
  UpCell c;
  EXPECT_TRUE(c.cell.slaves().all_operational());
  EXPECT_EQ(c.master().network_state(), co::NetworkState::kOperational);
  ASSERT_EQ(c.hw().prepare_trial(0), HardwareStatus::kOk);
  EXPECT_EQ(c.cell.slaves().trial_state(), dict::TrialState::Running);
  ASSERT_EQ(c.read(), HardwareStatus::kOk) << c.fault();
  for (int i = 0; i < 8; ++i)
    EXPECT_NEAR(c.cell.image().features[static_cast<std::size_t>(i)], c.cell.world().camera_features()(i), 0.6e-9);
  for (int j = 0; j < 6; ++j)
    EXPECT_NEAR(c.cell.image().joints[static_cast<std::size_t>(j)], c.cell.world().joint_positions()(j), 0.6e-6);
  ASSERT_EQ(c.write(0.1), HardwareStatus::kOk);
  EXPECT_EQ(c.cell.world().sample_index(), 0u);
  ASSERT_EQ(c.read(), HardwareStatus::kOk);
  EXPECT_EQ(c.cell.world().sample_index(), 1u);
  ASSERT_EQ(c.hw().end_trial(), HardwareStatus::kOk);
  EXPECT_EQ(c.cell.slaves().trial_state(), dict::TrialState::Idle);
  EXPECT_GT(c.master().counters().heartbeats_sent, 0u);
}

TEST(CanopenCell, BringUpFailsNamingTheSilentNode) {
  ilc::sim::InProcessCellOptions o;
  o.master.bringup_timeout = hal::seconds(1);
  ilc::sim::InProcessCell cell(ilc::sim::WorldConfig{}, o);
  cell.medium().set_faults(drop_all(dict::heartbeat_cob(dict::kCameraNode)));
  EXPECT_FALSE(cell.bring_up());
  const std::string why = co::describe(cell.master().fault());
  EXPECT_EQ(cell.master().fault().code, co::FaultCode::kBringUpTimeout);
  EXPECT_NE(why.find("camera"), std::string::npos) << why;
  EXPECT_EQ(why.find("drive"), std::string::npos) << why;
}

TEST(CanopenCell, MissingFeedbackTimesOutSafeStopsAndTheNextTrialWorks) {
  UpCell c;
  ASSERT_EQ(c.hw().prepare_trial(0), HardwareStatus::kOk);
  c.cell.medium().set_faults(drop_all(dict::drive_feedback_cob(3)));
  EXPECT_EQ(c.read(), HardwareStatus::kError);
  EXPECT_NE(c.fault().find("no reply from drive 3"), std::string::npos) << c.fault();
  EXPECT_EQ(c.hw().counters().reply_timeouts, 1u);
  EXPECT_EQ(c.hw().safe_stop(), HardwareStatus::kOk);
  EXPECT_EQ(c.master().network_state(), co::NetworkState::kPreOperational);
  c.cell.medium().clear_faults();
  c.master().clear_fault();
  c.cell.master_endpoint();  // the late frames of the failed cycle must not confuse the next trial
  ASSERT_EQ(c.hw().end_trial(), HardwareStatus::kOk);  // pre-operational: no trial control to send
  ASSERT_EQ(c.hw().prepare_trial(1), HardwareStatus::kOk) << c.fault();  // starts the network again
  EXPECT_TRUE(c.master().operational());
  EXPECT_EQ(c.read(), HardwareStatus::kOk) << c.fault();
}

TEST(CanopenCell, RepliesToAnotherSyncAreRejected) {
  ilc::sim::InProcessCellOptions o;
  o.cell.reply_budget = hal::milliseconds(30);
  UpCell c(o);
  ASSERT_EQ(c.hw().prepare_trial(0), HardwareStatus::kOk);
  ASSERT_EQ(c.read(), HardwareStatus::kOk);
  ASSERT_EQ(c.write(0.0), HardwareStatus::kOk);
  // Drive 2's feedback of the next cycle arrives 45 ms late, after that cycle gave up.
  hal::LoopbackFaults late;
  late.applies_to = hal::CanFilter::standard(dict::drive_feedback_cob(2));
  late.delay_ppm = 1'000'000;
  late.delay = hal::milliseconds(45);
  c.cell.medium().set_faults(late);
  EXPECT_EQ(c.read(), HardwareStatus::kError);
  c.cell.medium().clear_faults();
  for (int k = 0; k < 4; ++k) {  // the late frame shows up during one of these cycles and must not be taken
    ASSERT_EQ(c.write(0.0), HardwareStatus::kOk) << c.fault();
    c.next_period();
    ASSERT_EQ(c.read(), HardwareStatus::kOk) << c.fault();
  }
  EXPECT_EQ(c.master().counters().stale_replies, 1u);
  EXPECT_EQ(c.hw().counters().reply_timeouts, 1u);
}

TEST(CanopenCell, TrialControlIsRetriedAndCounted) {
  UpCell c;
  hal::LoopbackFaults f = drop_all(dict::kCobTrialStatus);
  c.cell.medium().set_faults(f);
  EXPECT_EQ(c.hw().prepare_trial(0), HardwareStatus::kError);
  EXPECT_EQ(c.master().counters().ack_retries, 2u);  // 3 attempts
  EXPECT_EQ(c.master().counters().ack_timeouts, 1u);
  EXPECT_NE(c.fault().find("did not acknowledge"), std::string::npos) << c.fault();
  f.drop_ppm = 500'000;  // half the answers lost (seeded: reproducible); a retry recovers most
  c.cell.medium().set_faults(f);
  int ok = 0;
  for (int i = 0; i < 10; ++i) ok += c.hw().prepare_trial(i) == HardwareStatus::kOk ? 1 : 0;
  EXPECT_GE(ok, 5);
  EXPECT_GT(c.master().counters().ack_retries, 2u + 5u);
}

TEST(CanopenCell, SetpointsBeyondTheDictionaryAreSaturatedAndNaNIsRefused) {
  UpCell c;
  ASSERT_EQ(c.hw().prepare_trial(0), HardwareStatus::kOk);
  ASSERT_EQ(c.read(), HardwareStatus::kOk);
  c.cell.image().command.fill(0.0);
  c.cell.image().command[4] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(c.hw().write(0, 0), HardwareStatus::kError);
  EXPECT_NE(c.fault().find("joint 5"), std::string::npos) << c.fault();
  EXPECT_EQ(c.master().counters().setpoints_sent, 0u) << "nothing may be sent for an unencodable command";
  c.cell.image().command[4] = -100.0;
  EXPECT_EQ(c.hw().write(0, 0), HardwareStatus::kOk);
  EXPECT_EQ(c.master().counters().setpoints_saturated, 1u);
  ASSERT_EQ(c.read(), HardwareStatus::kOk);
  EXPECT_TRUE(c.cell.slaves().drive(4).commanded_velocity() == -dict::kTargetVelocityMax);
}

TEST(CanopenCell, RebootedNodeIsStartedAgain) {
  UpCell c;
  ASSERT_EQ(c.hw().prepare_trial(0), HardwareStatus::kOk);
  ASSERT_EQ(c.read(), HardwareStatus::kOk);
  // Another tool resets the camera behind the master's back.
  hal::LoopbackBus intruder(c.cell.shared_medium(), "tool");
  ASSERT_EQ(intruder.send(hal::encode_nmt({dict::NmtCommand::ResetNode, 0x10}).value()), hal::Status::kOk);
  ASSERT_EQ(c.write(0.0), HardwareStatus::kOk);
  (void)c.cell.clock().sleep_until(c.cell.clock().now());  // the cell handles what is queued for it
  EXPECT_FALSE(c.cell.slaves().all_operational());
  // Serving the bus the master sees the boot-up and starts the camera again.
  c.hw().idle_for(hal::milliseconds(20));
  EXPECT_EQ(c.master().counters().nodes_restarted, 1u);
  EXPECT_EQ(c.master().fault().code, co::FaultCode::kNodeRebooted);
  EXPECT_TRUE(c.cell.slaves().all_operational());
  EXPECT_EQ(c.read(), HardwareStatus::kOk) << c.fault();
}

TEST(CanopenCell, ALostMasterHeartbeatStopsTheDrivesAndTheTrialSafely) {
  UpCell c;
  ASSERT_EQ(c.hw().prepare_trial(0), HardwareStatus::kOk);
  ASSERT_EQ(c.read(), HardwareStatus::kOk);
  ASSERT_EQ(c.write(0.2), HardwareStatus::kOk);
  c.cell.medium().set_faults(drop_all(dict::heartbeat_cob(dict::kMasterNode)));
  c.hw().idle_for(hal::milliseconds(250));  // beyond the drives' 150 ms consumer time
  EXPECT_EQ(c.cell.slaves().drive(0).fault_code(), dict::emcy_code::kHeartbeatLost);
  EXPECT_EQ(c.master().fault().code, co::FaultCode::kEmcy);
  EXPECT_NE(c.fault().find("EMCY 0x8130"), std::string::npos) << c.fault();
  c.master().clear_fault();
  EXPECT_EQ(c.read(), HardwareStatus::kError) << "the drives report the fault in their statusword";
  EXPECT_EQ(c.master().fault().code, co::FaultCode::kDriveFault);
  EXPECT_EQ(c.hw().safe_stop(), HardwareStatus::kOk);
  // The heartbeat is back: preparing the next trial starts the network and
  // resets the drives' fault (CiA 402 fault reset, EMCY 0x0000), so it runs.
  c.cell.medium().clear_faults();
  c.master().clear_fault();
  const std::uint64_t recoveries = c.hw().counters().recoveries;
  ASSERT_EQ(c.hw().prepare_trial(1), HardwareStatus::kOk) << c.fault();
  EXPECT_EQ(c.hw().counters().recoveries, recoveries + 1);
  EXPECT_FALSE(c.cell.slaves().drive(0).faulted());
  co::EmcyRecord last;
  ASSERT_TRUE(c.master().emcys().recent(0, last));
  EXPECT_EQ(last.emcy.code, dict::emcy_code::kErrorReset);
  EXPECT_EQ(c.read(), HardwareStatus::kOk) << c.fault();
  EXPECT_EQ(c.write(0.1), HardwareStatus::kOk) << c.fault();
}

// Regression: a slave whose heartbeat stopped while its PDOs went on used to
// be reported (kHeartbeatLost) but the trial ran on unsupervised. Now the
// next cycle fails and the executor stops safely.
TEST(CanopenCell, ALostSlaveHeartbeatFailsTheCycleAndTheNextTrialWorks) {
  UpCell c;
  ASSERT_EQ(c.hw().prepare_trial(0), HardwareStatus::kOk);
  ASSERT_EQ(c.read(), HardwareStatus::kOk) << c.fault();
  c.cell.medium().set_faults(drop_all(dict::heartbeat_cob(4)));
  const hal::Nanos from = c.cell.clock().now();
  int cycles = 0;
  HardwareStatus s = HardwareStatus::kOk;
  while (s == HardwareStatus::kOk && cycles < 50) {
    ASSERT_EQ(c.write(0.0), HardwareStatus::kOk) << c.fault();
    c.next_period();
    s = c.read();
    ++cycles;
  }
  ASSERT_EQ(s, HardwareStatus::kError) << "the cycles went on without drive 4's heartbeat";
  // Its last heartbeat came at most one heartbeat period before the drop:
  // lost 150 ms after it, noticed at the next cycle's start.
  EXPECT_LE(c.cell.clock().now() - from, dict::kHeartbeatTimeout + dict::kControlPeriod);
  EXPECT_EQ(c.master().fault().code, co::FaultCode::kHeartbeatLost);
  EXPECT_EQ(c.master().fault().node, 4u);
  EXPECT_TRUE(c.master().lost_slaves().test(4));
  EXPECT_EQ(c.hw().counters().heartbeat_losses, 1u);
  EXPECT_EQ(c.hw().safe_stop(), HardwareStatus::kOk);
  EXPECT_FALSE(c.master().lost_slaves().any()) << "nothing is supervised in pre-operational";
  c.cell.medium().clear_faults();
  c.master().clear_fault();
  ASSERT_EQ(c.hw().prepare_trial(1), HardwareStatus::kOk) << c.fault();
  EXPECT_EQ(c.read(), HardwareStatus::kOk) << c.fault();
}

TEST(CanopenCell, ADrivesOwnFaultStopsTheCycleAndIsResetBeforeTheNextTrial) {
  UpCell c;
  ASSERT_EQ(c.hw().prepare_trial(0), HardwareStatus::kOk);
  ASSERT_EQ(c.read(), HardwareStatus::kOk);
  ASSERT_EQ(c.write(0.2), HardwareStatus::kOk);  // the trial's first set-point: its fault-reset edge comes next
  c.next_period();
  ASSERT_EQ(c.read(), HardwareStatus::kOk);
  ASSERT_EQ(c.write(0.2), HardwareStatus::kOk);
  c.cell.fault_drive(1, 0x2310, 0x03);  // drive 2: over-current
  EXPECT_TRUE(c.cell.slaves().drive(1).faulted());
  EXPECT_EQ(c.cell.slaves().drive(1).commanded_velocity(), 0.0);
  EXPECT_EQ(c.cell.slaves().drive(1).statusword(), 0x18);
  c.cell.fault_drive(1, 0x3210, 0x05);  // ignored while faulted
  EXPECT_EQ(c.cell.slaves().drive(1).fault_code(), 0x2310);
  c.next_period();
  EXPECT_EQ(c.read(), HardwareStatus::kError);
  EXPECT_EQ(c.master().fault().code, co::FaultCode::kEmcy);
  EXPECT_NE(c.fault().find("drive 2: EMCY 0x2310 (current)"), std::string::npos) << c.fault();
  co::EmcyRecord last;
  ASSERT_TRUE(c.master().emcys().recent(0, last));
  EXPECT_EQ(last.emcy.error_register, 0x03);
  EXPECT_EQ(c.hw().counters().drive_faults, 1u);
  EXPECT_EQ(c.hw().safe_stop(), HardwareStatus::kOk);
  c.master().clear_fault();
  ASSERT_EQ(c.hw().prepare_trial(1), HardwareStatus::kOk) << c.fault();
  EXPECT_FALSE(c.cell.slaves().drive(1).faulted());
  EXPECT_EQ(c.read(), HardwareStatus::kOk) << c.fault();
  EXPECT_THROW(c.cell.fault_drive(6, 0x2310, 0x03), std::out_of_range);
}

TEST(CanopenCell, BusOffAndLinkDownFailTheCycleAndTheCellRecovers) {
  UpCell c;
  ASSERT_EQ(c.hw().prepare_trial(0), HardwareStatus::kOk);
  c.cell.master_endpoint().set_bus_off(true);
  EXPECT_EQ(c.read(), HardwareStatus::kError);
  EXPECT_EQ(c.master().fault().bus, hal::Status::kBusOff) << c.fault();
  (void)c.hw().safe_stop();
  c.cell.master_endpoint().set_bus_off(false);
  c.master().clear_fault();
  ASSERT_EQ(c.hw().prepare_trial(1), HardwareStatus::kOk) << c.fault();
  ASSERT_EQ(c.read(), HardwareStatus::kOk) << c.fault();
  ASSERT_EQ(c.write(0.0), HardwareStatus::kOk);
  c.cell.medium().set_link_up(false);
  EXPECT_EQ(c.read(), HardwareStatus::kError);
  EXPECT_GT(c.master().counters().send_failures + c.master().counters().receive_errors, 0u);
  (void)c.hw().safe_stop();
  c.cell.medium().set_link_up(true);
  c.master().clear_fault();
  ASSERT_EQ(c.hw().prepare_trial(2), HardwareStatus::kOk) << c.fault();
  EXPECT_EQ(c.read(), HardwareStatus::kOk) << c.fault();
}

TEST(CanopenCell, InProcessRunsAreDeterministicDownToTheLog) {
  auto run_once = [](std::string& log_text, std::string& trials_text) {
    char* buf = nullptr;
    std::size_t len = 0;
    std::FILE* mem = open_memstream(&buf, &len);
    {
      ie::ExperimentConfig cfg = config("improved.conf", 3);
      const ilc::sim::WorldConfig wc = ie::world_config_for(cfg);
      ilc::sim::World reference(wc);
      ie::SimulatedRunner runner(cfg, reference.demonstration(), reference.model());
      ilc::sim::InProcessCellOptions o;
      o.log = mem;
      ilc::sim::InProcessCell cell(wc, o);
      ASSERT_TRUE(cell.bring_up());
      const auto runs = ie::run_methods_in_process(runner, cell);
      std::ostringstream t;
      for (const auto& nr : runs)
        for (const auto& tr : nr.run.trials) t << nr.method << tr.trial << ' ' << tr.rms_mm << ' ' << tr.samples_tracked << '\n';
      trials_text = t.str();
    }
    std::fclose(mem);
    log_text.assign(buf, len);
    std::free(buf);
  };
  std::string log1, log2, t1, t2;
  run_once(log1, t1);
  run_once(log2, t2);
  EXPECT_GT(log1.size(), 100000u);
  EXPECT_EQ(t1, t2);
  EXPECT_TRUE(log1 == log2) << "the in-process bus log differs between two identical runs";
}

TEST(CanopenCell, TrialsWithoutAWorldNodeReturnToTheStartThroughTheDrives) {
  for (const char* file : {"improved.conf", "real-cell.conf"}) {
    SCOPED_TRACE(file);
    const ie::ExperimentConfig cfg = config(file, 4);
    const ilc::sim::WorldConfig wc = ie::world_config_for(cfg);
    ilc::sim::World reference(wc);
    ie::SimulatedRunner runner(cfg, reference.demonstration(), reference.model());
    ilc::sim::InProcessCellOptions o;
    o.world_node = false;
    ilc::sim::InProcessCell cell(wc, o);
    ASSERT_TRUE(cell.bring_up()) << co::describe(cell.master().fault());
    EXPECT_FALSE(cell.master().manages(dict::kWorldNode));
    const ie::MethodRun r = ie::run_in_process(runner, "ilc", cell);
    ASSERT_EQ(r.trials.size(), 4u);
    for (const ie::TrialResult& t : r.trials) {
      EXPECT_FALSE(t.aborted) << t.abort_reason;
      EXPECT_FALSE(t.left_permitted_region) << "trial " << t.trial;
      ASSERT_TRUE(t.has_first_sample);
      const double dq = (t.first_joints - reference.demonstration().theta_d(0)).cwiseAbs().maxCoeff();
      EXPECT_LE(dq, co::ReturnMoveConfig{}.tolerance + dict::kPositionResolution) << "trial " << t.trial;
      EXPECT_GT(t.return_cycles, 0u);
    }
    EXPECT_GT(r.trials[1].return_cycles, r.trials[0].return_cycles) << "the arm moved away in trial 1";
    EXPECT_EQ(cell.slaves().counters().trial_resets, 0u);
    EXPECT_EQ(r.return_loop->overruns, 0u);
    EXPECT_EQ(cell.master().counters().ack_timeouts, 0u);
    cell.shut_down();
    if (cfg.noise_px == 0.0) {
      // Noise-free, the only difference from the world node's exact reset is a
      // start within the return's tolerance: the same trials, to within 1 %.
      ilc::sim::InProcessCell exact(wc);
      ASSERT_TRUE(exact.bring_up());
      const ie::MethodRun w = ie::run_in_process(runner, "ilc", exact);
      for (std::size_t i = 0; i < r.trials.size(); ++i) {
        EXPECT_EQ(r.trials[i].samples_tracked, w.trials[i].samples_tracked) << "trial " << i + 1;
        EXPECT_NEAR(r.trials[i].rms_mm, w.trials[i].rms_mm, 0.01 * w.trials[i].rms_mm) << "trial " << i + 1;
      }
    }
  }
}

TEST(CanopenCell, AStallOfTheMasterIsNotMistakenForLostNodes) {
  // Real time: the cell on a thread keeps sending heartbeats while the master sleeps.
  auto medium = hal::LoopbackMedium::create();
  co::SlaveCellConfig so;
  so.master_heartbeat_timeout = hal::seconds(30);  // the drives tolerate the stall here
  ilc::sim::CellThread sim(medium, ilc::sim::WorldConfig{}, so);
  hal::LoopbackBus bus(medium, "master");
  co::MasterConfig mc = co::MasterConfig::cell(true);
  mc.slave_heartbeat_timeout = hal::milliseconds(300);  // margin for a loaded test machine
  co::Master master(bus, mc);
  co::CellImage image;
  ilc::timing::MonotonicClock clock;
  co::CellHardware<ilc::timing::MonotonicClock> hw(master, clock, image, co::CellConfig{.world_node = true});
  ASSERT_TRUE(hw.bring_up()) << co::describe(master.fault());
  std::this_thread::sleep_for(std::chrono::milliseconds(800));  // well beyond the consumer timeout
  hw.idle_for(hal::milliseconds(20));
  EXPECT_EQ(master.counters().nodes_lost, 0u) << co::describe(master.fault());
  // A node that really falls silent is reported.
  medium->set_faults(drop_all(dict::heartbeat_cob(dict::kWorldNode)));
  hw.idle_for(hal::milliseconds(800));
  EXPECT_EQ(master.counters().nodes_lost, 1u);
  EXPECT_NE(co::describe(master.fault()).find("world: heartbeat lost"), std::string::npos) << co::describe(master.fault());
  hw.shut_down();
  sim.stop();
}

// ------------------------------------------------------------------ boot configuration over SDO

namespace {

// The master configuration of hal/cells/ilc-sim.cell, for a cell with or without the world node.
co::MasterConfig cell_file_master(bool world_node) {
  const co::CellFile f = co::load_cell_file(ILC_SOURCE_DIR "/hal/cells/ilc-sim.cell", world_node);
  EXPECT_TRUE(f.ok()) << f.error;
  return f.master;
}

}  // namespace

TEST(CanopenCell, TheCellFilesStepsRunBeforeTheStartAndTheTrialsAreUnchanged) {
  const ie::ExperimentConfig cfg = config("improved.conf", 3);
  const ilc::sim::WorldConfig wc = ie::world_config_for(cfg);
  ilc::sim::World reference(wc);
  ie::SimulatedRunner runner(cfg, reference.demonstration(), reference.model());
  ilc::sim::InProcessCellOptions o;
  o.world_node = false;
  o.master = cell_file_master(false);
  // Two values other than the nodes' own defaults, to see they arrive.
  ASSERT_TRUE(o.master.boot.write(2, 0x6007, 0, 2, 3));
  ASSERT_TRUE(o.master.boot.write(dict::kCameraNode, 0x1017, 0, 2, 40));
  std::FILE* log = std::tmpfile();
  o.log = log;
  ilc::sim::InProcessCell cell(wc, o);
  ASSERT_TRUE(cell.bring_up()) << co::describe(cell.master().fault());
  EXPECT_EQ(cell.master().counters().boot_steps, o.master.boot.count);
  EXPECT_EQ(cell.slaves().drive(1).config().abort_connection, 3);
  EXPECT_EQ(cell.slaves().drive(0).config().abort_connection, 1);
  EXPECT_EQ(cell.master().config().layout, co::PdoLayout::kStandard);
  EXPECT_EQ(cell.slaves().camera().nmt().heartbeat_period(), hal::milliseconds(40));
  EXPECT_FALSE(cell.master().fault().any()) << co::describe(cell.master().fault());
  const ie::MethodRun with_boot = ie::run_in_process(runner, "ilc", cell);

  ilc::sim::InProcessCellOptions plain;
  plain.world_node = false;
  ilc::sim::InProcessCell reference_cell(wc, plain);
  ASSERT_TRUE(reference_cell.bring_up());
  expect_same_runs(with_boot, ie::run_in_process(runner, "ilc", reference_cell));

  // The SDO exchange is in the log, before the NMT start, and checks clean.
  cell.shut_down();
  ASSERT_TRUE(cell.finish_log());
  std::fflush(log);
  std::rewind(log);
  std::string text;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, log)) > 0;) text.append(buf, n);
  std::fclose(log);
  const auto first_sdo = text.find(" 601#40001000");  // the upload of drive 1's device type
  const auto remap = text.find(" 601#2F00160000");   // RPDO1's mapping count set to 0
  const auto start = text.find(" 000#0100");         // NMT start, all nodes
  const auto enable = text.find(" 601#2B4060000F00");  // controlword: enable operation, over SDO
  ASSERT_NE(first_sdo, std::string::npos);
  ASSERT_NE(remap, std::string::npos);
  ASSERT_NE(start, std::string::npos);
  ASSERT_NE(enable, std::string::npos);
  EXPECT_LT(first_sdo, remap);
  EXPECT_LT(remap, start);
  EXPECT_LT(start, enable) << "the CiA 402 enable sequence comes after the NMT start";
  // One transfer per node at a time, the nodes in parallel: drive 6's first request goes out before
  // drive 1's remapping, and the enable sequences of the six drives overlap as well.
  const auto drive6 = text.find(" 606#40001000");
  ASSERT_NE(drive6, std::string::npos);
  EXPECT_LT(drive6, remap);
  EXPECT_LT(text.find(" 606#2B4060000000", start), text.find(" 601#2B4060000F00", start));
  EXPECT_EQ(cell.master().sdo().counters().most_in_parallel, 7U) << "six drives and the camera";
  EXPECT_EQ(cell.master().sdo().held(), 0U);
  // Every drive PDO on the bus is the standard layout's (6 bytes, no counter): the check decodes them so.
  std::istringstream in(text);
  co::LogCheckOptions lo;
  lo.world_node = false;
  lo.standard_layout = true;
  const co::LogCheckReport r = co::check_log(in, lo);
  EXPECT_EQ(r.problem_count, 0U) << r.summary();
  EXPECT_GT(r.sdo, 2 * o.master.boot.count) << "a request and a response per boot step, then the enable sequences";
}

TEST(CanopenCell, ABootCheckFailsTheBringUpNamingTheNodeAndTheObject) {
  ilc::sim::InProcessCellOptions o;
  o.master = cell_file_master(true);
  ASSERT_TRUE(o.master.boot.expect(4, 0x1000, 0, 4, 0x00020193));
  ilc::sim::InProcessCell cell(ilc::sim::WorldConfig{}, o);
  EXPECT_FALSE(cell.bring_up());
  EXPECT_EQ(cell.master().network_state(), co::NetworkState::kFailed);
  EXPECT_EQ(cell.master().fault().code, co::FaultCode::kBootCheckFailed);
  EXPECT_EQ(co::describe(cell.master().fault()),
            "drive 4: 0x1000:0 is 0x00020192, the cell file expects 0x00020193 (another device at this node id?)");
  EXPECT_FALSE(cell.slaves().all_operational()) << "nothing is started";
}

TEST(CanopenCell, AnSdoAbortFailsTheBringUpWithTheSlavesReason) {
  ilc::sim::InProcessCellOptions o;
  o.master = cell_file_master(true);
  ASSERT_TRUE(o.master.boot.write(5, 0x6060, 0, 1, 3));  // profile velocity: not supported
  ilc::sim::InProcessCell cell(ilc::sim::WorldConfig{}, o);
  EXPECT_FALSE(cell.bring_up());
  EXPECT_EQ(cell.master().fault().code, co::FaultCode::kSdoAborted);
  EXPECT_EQ(co::describe(cell.master().fault()),
            "drive 5: SDO to 0x6060:0 failed: the slave aborted with 0x06090030 (invalid value for parameter)");
}

TEST(CanopenCell, ASilentSdoServerTimesOutAfterEveryAttempt) {
  ilc::sim::InProcessCellOptions o;
  o.master = cell_file_master(true);
  ilc::sim::InProcessCell cell(ilc::sim::WorldConfig{}, o);
  cell.medium().set_faults(drop_all(0x583));  // drive 3's SDO responses
  EXPECT_FALSE(cell.bring_up());
  EXPECT_EQ(cell.master().fault().code, co::FaultCode::kSdoAborted);
  EXPECT_EQ(co::describe(cell.master().fault()),
            "drive 3: SDO to 0x1000:0 failed: the master aborted with 0x05040000 (SDO protocol timed out)");
  EXPECT_EQ(cell.master().counters().ack_retries, static_cast<std::uint64_t>(o.master.ack_attempts - 1));
  EXPECT_EQ(cell.master().counters().boot_steps, 5U * 25U + 4U)
      << "the other drives (25 steps each) and the camera (4) were configured meanwhile, in parallel";
}

TEST(CanopenCell, ARebootedNodeIsConfiguredAgainBeforeItsStart) {
  ilc::sim::InProcessCellOptions o;
  o.master = cell_file_master(true);
  ASSERT_TRUE(o.master.boot.write(2, 0x6007, 0, 2, 3));
  UpCell c(o);
  ASSERT_EQ(c.cell.slaves().drive(1).config().abort_connection, 3);
  const std::uint64_t steps = c.master().counters().boot_steps;
  ASSERT_EQ(c.hw().prepare_trial(0), HardwareStatus::kOk);
  ASSERT_EQ(c.read(), HardwareStatus::kOk);
  hal::LoopbackBus intruder(c.cell.shared_medium(), "tool");
  ASSERT_EQ(intruder.send(hal::encode_nmt({dict::NmtCommand::ResetNode, 2}).value()), hal::Status::kOk);
  ASSERT_EQ(c.write(0.0), HardwareStatus::kOk);
  (void)c.cell.clock().sleep_until(c.cell.clock().now());
  EXPECT_EQ(c.cell.slaves().drive(1).config().abort_connection, 1) << "the reset restored the power-on value";
  c.hw().idle_for(hal::milliseconds(20));  // within the other drives' RPDO timeout
  EXPECT_EQ(c.master().counters().nodes_reconfigured, 1U);
  // Before the trial the enable sequence of the six drives (6 x 6 steps); after the reboot drive 2's 25
  // steps of the file and the extra one, then its own enable sequence (6): it is Switch on disabled.
  EXPECT_EQ(c.master().counters().boot_steps, steps + 36U + 26U + 6U);
  EXPECT_EQ(c.cell.slaves().drive(1).config().abort_connection, 3);
  EXPECT_TRUE(c.cell.slaves().drive(1).enabled()) << "enabled again through its controlword";
  EXPECT_EQ(c.read(), HardwareStatus::kOk) << c.fault();
  EXPECT_TRUE(c.cell.slaves().all_operational());
  EXPECT_EQ(c.master().fault().code, co::FaultCode::kNodeRebooted);
}

TEST(CanopenCell, AFullSdoQueueFailsTheEnableSequenceNamingTheDriveAndTheOwnersRequestsAreKept) {
  ilc::sim::InProcessCellOptions o;
  o.world_node = false;
  o.master = cell_file_master(false);
  UpCell c(o);
  // The owner's own requests (to the camera, one at a time) hold every slot of the queue.
  std::vector<co::SdoRequestQueue::Ticket> held;
  const hal::Nanos now = c.cell.clock().now();
  for (std::size_t i = 0; i < co::SdoRequestQueue::kCapacity; ++i) {
    co::SdoRequestQueue::Ticket t = 0;
    ASSERT_EQ(c.master().submit_sdo(co::SdoRequest::read(dict::kCameraNode, 0x1018, 2), now, t), co::SdoQueueStatus::kOk);
    held.push_back(t);
  }
  co::SdoRequestQueue::Ticket extra = 0;
  EXPECT_EQ(c.master().submit_sdo(co::SdoRequest::read(1, 0x1000, 0), now, extra), co::SdoQueueStatus::kFull);
  EXPECT_EQ(c.hw().begin_return_move(), HardwareStatus::kError) << "the enable sequence cannot be queued";
  EXPECT_EQ(c.master().fault().code, co::FaultCode::kSdoQueueFull);
  EXPECT_EQ(c.fault(), "drive 1: SDO to 0x6040:0 not sent: the master's SDO queue is full (requests submitted and not "
                       "released)");
  c.hw().idle_for(hal::milliseconds(1));
  for (const auto t : held) {
    ASSERT_EQ(c.master().sdo().state(t), co::SdoTransferState::kDone) << "every request of the owner was carried out";
    EXPECT_EQ(co::decode_integer(co::DataType::kUnsigned32, c.master().sdo().result(t).data()), 2);  // product code
    c.master().release_sdo(t);
  }
  c.master().clear_fault();
  EXPECT_EQ(c.hw().begin_return_move(), HardwareStatus::kOk) << c.fault();
  EXPECT_TRUE(c.cell.slaves().drive(0).enabled());
}

TEST(CanopenCell, AStandardLayoutReplyDelayedPastItsSynchronousWindowIsRejectedAndCounted) {
  ilc::sim::InProcessCellOptions o;
  o.world_node = false;
  o.master = cell_file_master(false);  // the standard layout, the master's and the drives' window 10 ms
  ASSERT_EQ(o.master.sync_window, hal::milliseconds(10));
  UpCell c(o);
  ASSERT_EQ(c.hw().begin_return_move(), HardwareStatus::kOk) << c.fault();  // the drives enabled over SDO
  ASSERT_EQ(c.read(), HardwareStatus::kOk) << c.fault();
  ASSERT_EQ(c.write(0.0), HardwareStatus::kOk);
  c.next_period();
  // Drive 2's answer to the next SYNC is 15 ms late: after its window, before the SYNC after it (20 ms).
  hal::LoopbackFaults late;
  late.applies_to = hal::CanFilter::standard(dict::drive_feedback_cob(2));
  late.delay_ppm = 1'000'000;
  late.delay = hal::milliseconds(15);
  c.cell.medium().set_faults(late);
  const hal::Nanos sync = c.cell.clock().now();
  EXPECT_EQ(c.read(), HardwareStatus::kError);
  c.cell.medium().clear_faults();
  EXPECT_EQ(c.cell.clock().now(), sync + hal::milliseconds(10)) << "the wait ends with the window, not the 200 ms budget";
  EXPECT_NE(c.fault().find("no reply from drive 2 within the synchronous window (10000 us)"), std::string::npos)
      << c.fault();
  c.master().clear_fault();
  for (int k = 0; k < 3; ++k) {  // the late frame arrives before the first of these SYNCs and is not taken
    ASSERT_EQ(c.write(0.0), HardwareStatus::kOk) << c.fault();
    c.next_period();
    ASSERT_EQ(c.read(), HardwareStatus::kOk) << c.fault();
  }
  EXPECT_EQ(c.master().counters().replies_outside_window, 1U);
  EXPECT_EQ(c.master().counters().stale_replies, 1U);
  EXPECT_EQ(c.hw().counters().reply_timeouts, 1U);
  for (std::size_t j = 0; j < 6; ++j) EXPECT_EQ(c.cell.slaves().drive(j).counters().tpdos_outside_window, 0U);
}

TEST(CanopenCell, TheOwnerReadsADrivesErrorHistoryThroughTheMastersSdoQueue) {
  UpCell c;
  ASSERT_EQ(c.hw().prepare_trial(0), HardwareStatus::kOk);
  ASSERT_EQ(c.read(), HardwareStatus::kOk);
  c.cell.fault_drive(2, 0x2310, 0x03);  // drive 3: over-current
  c.hw().idle_for(hal::milliseconds(1));
  co::SdoRequestQueue::Ticket count = 0, newest = 0;
  const hal::Nanos now = c.cell.clock().now();
  ASSERT_EQ(c.master().submit_sdo(co::SdoRequest::read(3, 0x1003, 0), now, count), co::SdoQueueStatus::kOk);
  ASSERT_EQ(c.master().submit_sdo(co::SdoRequest::read(3, 0x1003, 1), now, newest), co::SdoQueueStatus::kOk);
  c.hw().idle_for(hal::milliseconds(1));
  ASSERT_EQ(c.master().sdo().state(count), co::SdoTransferState::kDone);
  ASSERT_EQ(c.master().sdo().state(newest), co::SdoTransferState::kDone);
  EXPECT_EQ(co::decode_integer(co::DataType::kUnsigned8, c.master().sdo().result(count).data()), 1);
  EXPECT_EQ(co::decode_integer(co::DataType::kUnsigned32, c.master().sdo().result(newest).data()), 0x2310);
  c.master().release_sdo(count);
  c.master().release_sdo(newest);
  EXPECT_EQ(c.master().sdo().held(), 0U);
}
