// BusPlant + the simulated nodes over an in-process loopback bus (InProcessCell).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <string>
#include <thread>

#include "experiment_runner.hpp"
#include "experiment_session.hpp"
#include "heartbeat_thread.hpp"
#include "ilc/hal/heartbeat_codec.hpp"
#include "in_process_cell.hpp"
#include "threaded_sim.hpp"
#include "quantizing_sim_plant.hpp"
#include "results_writer.hpp"

namespace ie = ilc::experiment;

namespace {

ie::ExperimentConfig config(const char* file, int trials) {
  ie::ExperimentConfig cfg;
  EXPECT_EQ(ie::load_config_file(cfg, std::string(ILC_SOURCE_DIR "/tools/experiment/") + file), "");
  cfg.trials = trials;
  return cfg;
}

void expect_same_runs(const ie::MethodRun& a, const ie::MethodRun& b) {
  ASSERT_EQ(a.trials.size(), b.trials.size());
  for (std::size_t i = 0; i < a.trials.size(); ++i) {
    const ie::TrialResult& x = a.trials[i];
    const ie::TrialResult& y = b.trials[i];
    EXPECT_EQ(x.aborted, y.aborted) << x.abort_reason << " / " << y.abort_reason;
    ASSERT_EQ(x.samples.size(), y.samples.size()) << "trial " << x.trial;
    EXPECT_EQ(x.segment_end, y.segment_end);
    EXPECT_EQ(x.cut_at, y.cut_at);
    EXPECT_EQ(x.events, y.events);
    EXPECT_EQ(x.rms_mm, y.rms_mm) << "trial " << x.trial;  // bit-identical, not close
    for (std::size_t k = 0; k < x.samples.size(); ++k) {
      ASSERT_EQ(x.samples[k].image_norm, y.samples[k].image_norm) << "trial " << x.trial << " sample " << k;
      ASSERT_EQ(x.samples[k].cartesian, y.samples[k].cartesian) << "trial " << x.trial << " sample " << k;
    }
  }
}

}  // namespace

TEST(BusPlant, LoopbackRunEqualsTheQuantisedDirectPlantBitForBit) {
  for (const char* file : {"improved.conf", "paper.conf"}) {
    SCOPED_TRACE(file);
    const ie::ExperimentConfig cfg = config(file, 12);
    const ilc::sim::WorldConfig wc = ie::world_config_for(cfg);
    ilc::sim::World reference(wc);
    ie::ExperimentRunner runner(cfg, reference.demonstration(), reference.model());

    ilc::train::InProcessCell cell(wc);
    ASSERT_TRUE(cell.plant().start_network()) << cell.plant().last_error();
    ilc::sim::World direct_world(wc);
    ilc::test::QuantizingSimPlant direct(direct_world);
    for (const char* method : {"ilc", "broyden"}) {
      SCOPED_TRACE(method);
      const ie::MethodRun over_bus = runner.run(method, cell.plant());
      const ie::MethodRun quantised = runner.run(method, direct);
      expect_same_runs(over_bus, quantised);
    }
    const auto& c = cell.plant().counters();
    EXPECT_EQ(c.reply_timeouts, 0u);
    EXPECT_EQ(c.stale_replies, 0u);
    EXPECT_EQ(c.malformed_frames, 0u);
    EXPECT_EQ(c.emcy_received, 0u);
    EXPECT_EQ(c.syncs_sent, c.cycles_complete);
  }
}

namespace {

// An InProcessCell brought up and ready for trial 0.
struct UpCell {
  explicit UpCell(ilc::train::InProcessCellOptions o = {}) : cell(ilc::sim::WorldConfig{}, o) {
    EXPECT_TRUE(cell.plant().start_network()) << cell.plant().last_error();
  }
  ilc::train::InProcessCell cell;
  ilc::train::BusPlant& plant() { return cell.plant(); }
};

ilc::hal::LoopbackFaults drop_all(std::uint32_t id) {
  ilc::hal::LoopbackFaults f;
  f.applies_to = ilc::hal::CanFilter::standard(id);
  f.drop_ppm = 1'000'000;
  return f;
}

}  // namespace

TEST(BusPlant, BringsTheNetworkUpAndRunsACycle) {
  UpCell c;
  EXPECT_TRUE(c.cell.nodes().all_operational());
  ASSERT_TRUE(c.plant().reset_trial(0));
  const ie::PlantSample s = c.plant().sample();
  ASSERT_TRUE(s.ok) << c.plant().last_error();
  EXPECT_NEAR((s.features - c.cell.world().camera_features()).cwiseAbs().maxCoeff(), 0.0, 0.6e-9);
  EXPECT_NEAR((s.joints - c.cell.world().joint_positions()).cwiseAbs().maxCoeff(), 0.0, 0.6e-6);
  ASSERT_TRUE(c.plant().apply(ie::Joints::Constant(0.1)));
  EXPECT_EQ(c.cell.world().sample_index(), 0u);
  ASSERT_TRUE(c.plant().sample().ok);
  EXPECT_EQ(c.cell.world().sample_index(), 1u);
  c.plant().stop();
  EXPECT_EQ(c.cell.nodes().world_node().state(), ilc::hal::dict::TrialState::Idle);
  EXPECT_GT(c.plant().counters().heartbeats_sent, 0u);
}

TEST(BusPlant, BringUpFailsNamingTheSilentNode) {
  ilc::train::InProcessCellOptions o;
  o.plant.bringup_timeout = ilc::hal::seconds(1);
  ilc::train::InProcessCell cell(ilc::sim::WorldConfig{}, o);
  cell.medium().set_faults(drop_all(ilc::hal::dict::heartbeat_cob(ilc::hal::dict::kCameraNode)));
  EXPECT_FALSE(cell.plant().start_network());
  EXPECT_NE(cell.plant().last_error().find("camera"), std::string::npos) << cell.plant().last_error();
  EXPECT_EQ(cell.plant().last_error().find("drive"), std::string::npos) << cell.plant().last_error();
}

TEST(BusPlant, MissingFeedbackTimesOutWithAReason) {
  UpCell c;
  ASSERT_TRUE(c.plant().reset_trial(0));
  c.cell.medium().set_faults(drop_all(ilc::hal::dict::drive_feedback_cob(3)));
  const ie::PlantSample s = c.plant().sample();
  EXPECT_FALSE(s.ok);
  EXPECT_NE(c.plant().last_error().find("no reply from drive 3"), std::string::npos) << c.plant().last_error();
  EXPECT_EQ(c.plant().counters().reply_timeouts, 1u);
  c.cell.medium().clear_faults();
  c.plant().stop();
  // The next trial works again, and the late frames of the failed cycle do not confuse it.
  ASSERT_TRUE(c.plant().reset_trial(1));
  EXPECT_TRUE(c.plant().sample().ok) << c.plant().last_error();
}

TEST(BusPlant, RepliesToAnotherSyncAreRejected) {
  ilc::train::InProcessCellOptions o;
  o.plant.reply_timeout = ilc::hal::milliseconds(30);
  UpCell c(o);
  ASSERT_TRUE(c.plant().reset_trial(0));
  ASSERT_TRUE(c.plant().sample().ok);
  ASSERT_TRUE(c.plant().apply(ie::Joints::Zero()));
  // Drive 2's feedback of the next cycle arrives 45 ms late, after that cycle gave up.
  ilc::hal::LoopbackFaults late;
  late.applies_to = ilc::hal::CanFilter::standard(ilc::hal::dict::drive_feedback_cob(2));
  late.delay_ppm = 1'000'000;
  late.delay = ilc::hal::milliseconds(45);
  c.cell.medium().set_faults(late);
  EXPECT_FALSE(c.plant().sample().ok);
  c.cell.medium().clear_faults();
  for (int k = 0; k < 4; ++k) {  // the late frame shows up during one of these cycles and must not be taken
    ASSERT_TRUE(c.plant().apply(ie::Joints::Zero())) << c.plant().last_error();
    ASSERT_TRUE(c.plant().sample().ok) << c.plant().last_error();
  }
  EXPECT_EQ(c.plant().counters().stale_replies, 1u);
  EXPECT_EQ(c.plant().counters().reply_timeouts, 1u);
}

TEST(BusPlant, TrialControlIsRetriedAndCounted) {
  UpCell c;
  ilc::hal::LoopbackFaults f = drop_all(ilc::hal::dict::kCobTrialStatus);
  c.cell.medium().set_faults(f);
  EXPECT_FALSE(c.plant().reset_trial(0));
  EXPECT_EQ(c.plant().counters().ack_retries, 2u);  // 3 attempts
  EXPECT_EQ(c.plant().counters().ack_timeouts, 1u);
  EXPECT_NE(c.plant().last_error().find("did not acknowledge"), std::string::npos);
  f.drop_ppm = 500'000;  // half the answers lost (seeded: reproducible); a retry recovers most
  c.cell.medium().set_faults(f);
  int ok = 0;
  for (int i = 0; i < 10; ++i) ok += c.plant().reset_trial(i) ? 1 : 0;
  EXPECT_GE(ok, 5);
  EXPECT_GT(c.plant().counters().ack_retries, 2u + 5u);
}

TEST(BusPlant, SetpointsBeyondTheDictionaryAreSaturatedAndNaNIsRefused) {
  UpCell c;
  ASSERT_TRUE(c.plant().reset_trial(0));
  ASSERT_TRUE(c.plant().sample().ok);
  ie::Joints u = ie::Joints::Zero();
  u(4) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(c.plant().apply(u));
  EXPECT_NE(c.plant().last_error().find("joint 5"), std::string::npos) << c.plant().last_error();
  EXPECT_EQ(c.plant().counters().setpoints_sent, 0u) << "nothing may be sent for an unencodable u";
  u(4) = -100.0;
  EXPECT_TRUE(c.plant().apply(u));
  EXPECT_EQ(c.plant().counters().setpoints_saturated, 1u);
  ASSERT_TRUE(c.plant().sample().ok);
  EXPECT_TRUE(c.cell.nodes().drive(4).commanded_velocity() == -ilc::hal::dict::kTargetVelocityMax);
}

TEST(BusPlant, RebootedNodeIsStartedAgain) {
  UpCell c;
  ASSERT_TRUE(c.plant().reset_trial(0));
  ASSERT_TRUE(c.plant().sample().ok);
  // Another tool resets the camera behind the master's back.
  ilc::hal::LoopbackBus intruder(c.cell.shared_medium(), "tool");
  ASSERT_EQ(intruder.send(ilc::hal::encode_nmt({ilc::hal::dict::NmtCommand::ResetNode, 0x10}).value()),
            ilc::hal::Status::kOk);
  ASSERT_TRUE(c.plant().apply(ie::Joints::Zero()));
  EXPECT_FALSE(c.cell.nodes().all_operational());
  // While waiting for the next SYNC's deadline the plant sees the boot-up and
  // starts the camera again, so the cycle is complete.
  EXPECT_TRUE(c.plant().sample().ok) << c.plant().last_error();
  EXPECT_EQ(c.plant().counters().nodes_restarted, 1u);
  EXPECT_TRUE(c.cell.nodes().all_operational());
}

TEST(BusPlant, InProcessRunsAreDeterministicDownToTheLog) {
  auto run_once = [](std::string& log_text, std::string& trials_text) {
    char* buf = nullptr;
    std::size_t len = 0;
    std::FILE* mem = open_memstream(&buf, &len);
    {
      ie::ExperimentConfig cfg = config("improved.conf", 3);
      const ilc::sim::WorldConfig wc = ie::world_config_for(cfg);
      ilc::sim::World reference(wc);
      ie::ExperimentRunner runner(cfg, reference.demonstration(), reference.model());
      ilc::train::InProcessCellOptions o;
      o.log = mem;
      ilc::train::InProcessCell cell(wc, o);
      ASSERT_TRUE(cell.plant().start_network());
      const auto runs = ie::run_methods(runner, cell.plant(), cfg, {});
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

TEST(BusPlant, AStallOfTheMasterIsNotMistakenForLostNodes) {
  // Real time: the nodes on a thread keep sending heartbeats while the master sleeps.
  auto medium = ilc::hal::LoopbackMedium::create();
  ilc::sim_node::SimNodesOptions so;
  so.master_heartbeat_timeout = ilc::hal::seconds(30);  // the drives tolerate the stall here
  ilc::train::ThreadedSim sim(medium, ilc::sim::WorldConfig{}, so);
  ilc::hal::LoopbackBus bus(medium, "master");
  ilc::sim_node::SystemBusClock clock;
  ilc::train::BusPlantOptions po;
  po.node_heartbeat_timeout = ilc::hal::milliseconds(300);  // margin for a loaded test machine
  ilc::train::BusPlant plant(bus, clock, po);
  ASSERT_TRUE(plant.start_network()) << plant.last_error();
  std::this_thread::sleep_for(std::chrono::milliseconds(800));  // well beyond the consumer timeout
  plant.idle_for(ilc::hal::milliseconds(20));
  EXPECT_EQ(plant.counters().nodes_lost, 0u) << plant.last_error();
  // A node that really falls silent is reported.
  ilc::hal::LoopbackFaults f = drop_all(ilc::hal::dict::heartbeat_cob(ilc::hal::dict::kWorldNode));
  medium->set_faults(f);
  plant.idle_for(ilc::hal::milliseconds(800));
  EXPECT_EQ(plant.counters().nodes_lost, 1u);
  EXPECT_NE(plant.last_error().find("world: heartbeat lost"), std::string::npos) << plant.last_error();
  sim.stop();
}

TEST(HeartbeatThread, SendsBootUpThenOperationalEveryPeriodUntilStopped) {
  auto medium = ilc::hal::LoopbackMedium::create();
  ilc::hal::LoopbackBus listener(medium, "listener");
  ilc::hal::LoopbackBus own(medium, "heartbeat");
  ilc::train::HeartbeatThread hb(own, ilc::hal::milliseconds(20));
  hb.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(110));
  hb.stop();
  const std::uint64_t sent = hb.sent();
  EXPECT_GE(sent, 4u);
  EXPECT_LE(sent, 8u);
  std::vector<ilc::hal::Heartbeat> seen;
  ilc::hal::ReceivedFrame rx;
  while (listener.receive(rx, ilc::hal::Nanos{0}) == ilc::hal::Status::kOk)
    seen.push_back(ilc::hal::decode_heartbeat(rx.frame).value());
  ASSERT_EQ(seen.size(), sent);
  EXPECT_EQ(seen.front().state, ilc::hal::dict::NmtState::BootUp);
  EXPECT_EQ(seen.back().state, ilc::hal::dict::NmtState::Operational);
  EXPECT_EQ(seen.back().node, ilc::hal::dict::kMasterNode);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(listener.receive(rx, ilc::hal::Nanos{0}), ilc::hal::Status::kWouldBlock) << "sent after stop()";
}
