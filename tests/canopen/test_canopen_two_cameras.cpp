// A two-camera cell (cameras 0x10 and 0x12) on an in-process loopback bus
// with a manual clock, co-simulated in one thread: the master configured for
// two cameras (MasterConfig::cell(false, 2)), CellHardware<Clock, 2> and a
// SlaveCell<Plant, 2> around a small plant whose features are known numbers
// per camera and per step. The 16 features arrive stacked [camera 1; camera 2]
// for every SYNC; a missing, late (stale) or not-valid camera-2 point, or
// camera 2's lost heartbeat, fails the cycle naming node 0x12; an NMT command
// to 0x12 reaches camera 2 alone; with FD frames each camera sends one; the
// log checker passes the run's candump log as a two-camera cell's. No world
// node (a real cell's bring-up: no trial control).
#include <gtest/gtest.h>

#include <array>
#include <cstddef>
#include <memory>
#include <sstream>
#include <string>
#include <type_traits>

#include "ilc/canopen/co_simulated_cell.hpp"
#include "ilc/canopen/describe.hpp"
#include "ilc/canopen/log_check.hpp"
#include "ilc/hal/candump_format.hpp"
#include "ilc/hal/camera_codec.hpp"
#include "ilc/hal/loopback_bus.hpp"
#include "ilc/hal/nmt_codec.hpp"
#include "ilc/hal/node_filters.hpp"

namespace co = ilc::canopen;
namespace hal = ilc::hal;
namespace dict = ilc::hal::dict;
using ilc::loop::HardwareStatus;

namespace {

// Feature i (u1 v1 .. u4 v4) of camera c after `steps` periods: a whole number
// of nanometres (exact on the bus), different for every camera, feature and step.
double feature(std::size_t c, std::size_t i, std::uint64_t steps) {
  return static_cast<double>(1000 * (16 * steps + 8 * c + i + 1)) * 1e-9;
}

struct TwoCameraPlant {
  std::array<double, 6> q{};
  std::uint64_t steps = 0;
  std::array<bool, 2> measured{true, true};

  [[nodiscard]] std::array<double, 6> joints() const { return q; }
  [[nodiscard]] std::array<double, 6> joint_velocities() const { return {}; }
  [[nodiscard]] std::array<double, 8> features(std::size_t camera) const {
    std::array<double, 8> f{};
    for (std::size_t i = 0; i < f.size(); ++i) f[i] = feature(camera, i, steps);
    return f;
  }
  [[nodiscard]] bool features_measured(std::size_t camera) const { return measured[camera]; }
  std::array<bool, 6> step(const std::array<double, 6>& u) {
    for (std::size_t j = 0; j < q.size(); ++j) q[j] += u[j] * 0.02;
    ++steps;
    return {};
  }
};

// After the cell's loop has run, optionally sends one frame on the medium
// from a third endpoint (a camera 2 that answers with an old counter), once,
// right after the cell answered a SYNC: the master's collection of that SYNC
// is open then.
struct Injection {
  hal::LoopbackMedium* medium = nullptr;
  hal::LoopbackBus* bus = nullptr;
  bool armed = false;
  hal::CanFrame frame{};
  hal::LoopbackFaults faults_after{};  // the faults in force again once it is sent
};

struct InjectingHooks {
  Injection* injection = nullptr;
  template <typename Slaves>
  std::uint64_t service(Slaves& s) noexcept {
    const std::uint64_t cycles = s.service();
    if (cycles > 0 && injection->armed) {
      injection->armed = false;
      injection->medium->clear_faults();  // the injected frame itself is not dropped
      (void)injection->bus->send(injection->frame);
      injection->medium->set_faults(injection->faults_after);
    }
    return cycles;
  }
  template <typename Slaves>
  [[nodiscard]] hal::Nanos next_timer(const Slaves& s) const noexcept {
    return s.next_timer();
  }
};

using Cell = co::CoSimulatedCell<hal::LoopbackMedium, TwoCameraPlant, 1000, InjectingHooks, 2>;
static_assert(std::is_same_v<Cell::Image, co::CellImageOf<2>>);
static_assert(Cell::Image::kFeatures == 16 && Cell::Image::kJoints == 6);
static_assert(std::is_same_v<co::CellImageOf<1>, co::CellImage>, "the one-camera image is unchanged");

std::shared_ptr<hal::LoopbackMedium> manual_medium() {
  hal::LoopbackMediumOptions o;
  o.manual_clock = true;
  return hal::LoopbackMedium::create(o);
}

co::CellConfig cell_config(hal::Nanos reply_budget) {
  co::CellConfig c;
  c.world_node = false;
  c.reply_budget = reply_budget;
  return c;
}

co::SlaveCellConfig slave_config(bool camera_fd) {
  co::SlaveCellConfig c;
  c.world_node = false;
  c.camera_fd = camera_fd;
  return c;
}

hal::LoopbackBusOptions tap_options() {
  hal::LoopbackBusOptions o;
  o.queue_capacity = 4096;  // the whole of a short run
  return o;
}

hal::LoopbackFaults drop_all(std::uint32_t id) {
  hal::LoopbackFaults f;
  f.applies_to = hal::CanFilter::standard(id);
  f.drop_ppm = 1'000'000;
  return f;
}

// The two-camera cell brought up, ready for a trial, driven cycle by cycle.
struct TwoCameraCell {
  explicit TwoCameraCell(hal::Nanos reply_budget = hal::milliseconds(200), bool camera_fd = false)
      : medium(manual_medium()),
        master_bus(medium, "master"),
        cell_bus(medium, "cell"),
        injector_bus(medium, "injector"),
        tap(medium, "tap", tap_options()),
        injection{medium.get(), &injector_bus},
        cell(*medium, master_bus, cell_bus, plant, co::MasterConfig::cell(false, 2), cell_config(reply_budget),
             slave_config(camera_fd), InjectingHooks{&injection}) {
    const auto m = hal::consumed_filters(hal::NodeRole::Master, 0, 2);
    const auto s = hal::cell_filters(false, 2);
    const std::array<hal::CanFilter, 1> nothing{hal::CanFilter::standard(0x7FF)};  // the injector only sends
    EXPECT_TRUE(m && s);
    EXPECT_EQ(master_bus.set_filters(m.value().view()), hal::Status::kOk);
    EXPECT_EQ(cell_bus.set_filters(s.value().view()), hal::Status::kOk);
    EXPECT_EQ(injector_bus.set_filters(nothing), hal::Status::kOk);
    EXPECT_TRUE(cell.hardware().bring_up()) << fault();
    EXPECT_EQ(cell.hardware().prepare_trial(0), HardwareStatus::kOk) << fault();
  }
  std::string fault() { return co::describe(cell.master().fault()); }
  HardwareStatus read() { return cell.hardware().read(0, 0); }
  HardwareStatus write(double v) {
    cell.image().command.fill(v);
    cell.image().halt = false;
    return cell.hardware().write(0, 0);
  }
  void next_period() { (void)cell.clock().sleep_until(cell.clock().now() + dict::kControlPeriod); }
  const co::SlaveCell<TwoCameraPlant, 2>& slaves() { return cell.slaves().cell(); }
  // Everything on the bus so far, as a candump log (medium time).
  std::string log() {
    std::string text;
    hal::ReceivedFrame rx;
    std::array<char, 256> line{};
    while (tap.receive(rx, 0) == hal::Status::kOk) {
      const std::size_t n = hal::format_candump_line(line, rx.timestamp, "vcan0", rx.frame);
      text.append(line.data(), n);
      text += '\n';
    }
    return text;
  }
  void run_cycles(int n) {
    for (int k = 0; k < n; ++k) {
      ASSERT_EQ(read(), HardwareStatus::kOk) << fault();
      ASSERT_EQ(write(0.0), HardwareStatus::kOk) << fault();
      next_period();
    }
  }

  TwoCameraPlant plant;
  std::shared_ptr<hal::LoopbackMedium> medium;
  hal::LoopbackBus master_bus;
  hal::LoopbackBus cell_bus;
  hal::LoopbackBus injector_bus;
  hal::LoopbackBus tap;
  Injection injection;
  Cell cell;
};

}  // namespace

TEST(TwoCameraCell, BringsUpBothCamerasAndStacksTheirFeaturesPerSync) {
  TwoCameraCell c;
  EXPECT_TRUE(c.slaves().all_operational());
  EXPECT_TRUE(c.cell.master().manages(dict::kCamera2Node));
  EXPECT_EQ(c.cell.master().collector().cameras(), 2u);
  EXPECT_EQ(c.slaves().camera(1).node(), dict::kCamera2Node);
  EXPECT_TRUE(c.slaves().camera(1).nmt().operational());
  for (int k = 0; k < 5; ++k) {
    ASSERT_EQ(c.read(), HardwareStatus::kOk) << c.fault();
    // The TPDOs answering a SYNC report the state after the period the plant just integrated.
    ASSERT_EQ(c.cell.image().features.size(), 16u);
    for (std::size_t cam = 0; cam < 2; ++cam)
      for (std::size_t i = 0; i < 8; ++i)
        EXPECT_NEAR(c.cell.image().features[8 * cam + i], feature(cam, i, c.plant.steps), 0.5e-9)
            << "cycle " << k << " camera " << cam + 1 << " feature " << i;
    ASSERT_EQ(c.write(0.0), HardwareStatus::kOk) << c.fault();
    c.next_period();
  }
  EXPECT_EQ(c.cell.hardware().counters().cycles_complete, 5u);
  EXPECT_EQ(c.cell.master().counters().stale_replies, 0u);
  EXPECT_EQ(c.cell.master().counters().unexpected_frames, 0u) << "camera 2's TPDOs are the cell's PDOs";
  EXPECT_EQ(c.slaves().camera(0).counters().frames_sent, 4u * 5u);
  EXPECT_EQ(c.slaves().camera(1).counters().frames_sent, 4u * 5u);
}

TEST(TwoCameraCell, AMissingCamera2FrameFailsTheCycleNamingNode0x12) {
  // A budget shorter than the drives' 60 ms RPDO timeout: the reply timeout is the first fault.
  TwoCameraCell c(hal::milliseconds(30));
  ASSERT_EQ(c.read(), HardwareStatus::kOk) << c.fault();
  ASSERT_EQ(c.write(0.0), HardwareStatus::kOk);
  c.next_period();
  c.medium->set_faults(drop_all(dict::camera_point_cob(1, 1)));  // camera 2's point 2 (0x292)
  EXPECT_EQ(c.read(), HardwareStatus::kError);
  const co::Fault& f = c.cell.master().fault();
  EXPECT_EQ(f.code, co::FaultCode::kReplyTimeout);
  EXPECT_TRUE(f.nodes.test(dict::kCamera2Node));
  EXPECT_FALSE(f.nodes.test(dict::kCameraNode)) << "camera 1 answered";
  EXPECT_EQ(f.value, 1u << (4 + 1)) << "bit 4k+p: camera 2's point 2";
  EXPECT_NE(c.fault().find("camera 2 point 2"), std::string::npos) << c.fault();
  EXPECT_EQ(c.cell.hardware().counters().reply_timeouts, 1u);
}

TEST(TwoCameraCell, ACamera2FrameOfAnOlderSyncIsNotTakenAndTheCycleFails) {
  // A budget shorter than the drives' 60 ms RPDO timeout: the reply timeout is the first fault.
  TwoCameraCell c(hal::milliseconds(30));
  ASSERT_EQ(c.read(), HardwareStatus::kOk) << c.fault();
  ASSERT_EQ(c.write(0.0), HardwareStatus::kOk);
  c.next_period();
  // Camera 2 answers the next SYNC's point 1 with the counter of the SYNC
  // before (its genuine frame for this SYNC is lost).
  const hal::SyncCounter previous = c.cell.master().last_sync();
  const auto stale = hal::encode_camera_point(0, {1e-6, 2e-6, true}, previous, 1);
  ASSERT_TRUE(stale);
  c.injection.frame = stale.value();
  c.injection.faults_after = drop_all(dict::camera_point_cob(0, 1));
  c.injection.armed = true;
  c.medium->set_faults(c.injection.faults_after);
  EXPECT_EQ(c.read(), HardwareStatus::kError);
  EXPECT_FALSE(c.injection.armed) << "the stale frame was sent during the collection";
  const co::Fault& f = c.cell.master().fault();
  EXPECT_EQ(f.code, co::FaultCode::kReplyTimeout) << c.fault();
  EXPECT_TRUE(f.nodes.test(dict::kCamera2Node));
  EXPECT_EQ(f.value, 1u << 4) << "camera 2's point 1";
  EXPECT_EQ(c.cell.master().counters().stale_replies, 1u);
}

TEST(TwoCameraCell, ALateCamera2FrameFailsItsCycleAndIsRejectedInALaterOne) {
  TwoCameraCell c(hal::milliseconds(30));
  ASSERT_EQ(c.read(), HardwareStatus::kOk) << c.fault();
  ASSERT_EQ(c.write(0.0), HardwareStatus::kOk);
  // Camera 2's point 3 of the next cycle arrives 45 ms late, after that cycle gave up.
  hal::LoopbackFaults late;
  late.applies_to = hal::CanFilter::standard(dict::camera_point_cob(2, 1));
  late.delay_ppm = 1'000'000;
  late.delay = hal::milliseconds(45);
  c.medium->set_faults(late);
  EXPECT_EQ(c.read(), HardwareStatus::kError);
  EXPECT_TRUE(c.cell.master().fault().nodes.test(dict::kCamera2Node)) << c.fault();
  c.medium->clear_faults();
  c.cell.master().clear_fault();
  for (int k = 0; k < 4; ++k) {  // the late frame shows up during one of these and must not be taken
    ASSERT_EQ(c.write(0.0), HardwareStatus::kOk) << c.fault();
    c.next_period();
    ASSERT_EQ(c.read(), HardwareStatus::kOk) << c.fault();
  }
  EXPECT_EQ(c.cell.master().counters().stale_replies, 1u);
  EXPECT_EQ(c.cell.hardware().counters().reply_timeouts, 1u);
}

TEST(TwoCameraCell, ACamera2PointNotValidIsALostPointOfNode0x12) {
  TwoCameraCell c;
  c.plant.measured[1] = false;
  EXPECT_EQ(c.read(), HardwareStatus::kError);
  const co::Fault& f = c.cell.master().fault();
  EXPECT_EQ(f.code, co::FaultCode::kCameraPointLost);
  EXPECT_EQ(f.node, dict::kCamera2Node);
  EXPECT_EQ(f.value, 1u);
  EXPECT_NE(c.fault().find("camera 2 lost image point 1"), std::string::npos) << c.fault();
}

TEST(TwoCameraCell, Camera2sLostHeartbeatFailsTheCycleNamingNode0x12) {
  TwoCameraCell c;
  c.medium->set_faults(drop_all(dict::heartbeat_cob(dict::kCamera2Node)));
  HardwareStatus s = HardwareStatus::kOk;
  for (int k = 0; k < 20 && s == HardwareStatus::kOk; ++k) {  // 150 ms consumer time: 8 periods
    s = c.read();
    if (s == HardwareStatus::kOk) {
      ASSERT_EQ(c.write(0.0), HardwareStatus::kOk) << c.fault();
      c.next_period();
    }
  }
  EXPECT_EQ(s, HardwareStatus::kError);
  const co::Fault& f = c.cell.master().fault();
  EXPECT_EQ(f.code, co::FaultCode::kHeartbeatLost) << c.fault();
  EXPECT_EQ(f.node, dict::kCamera2Node);
  EXPECT_EQ(c.fault(), "camera 2: heartbeat lost");
  EXPECT_TRUE(c.cell.master().lost_slaves().test(dict::kCamera2Node));
  EXPECT_FALSE(c.cell.master().lost_slaves().test(dict::kCameraNode));
}

TEST(TwoCameraCell, NmtToNode0x12ReachesCamera2Only) {
  TwoCameraCell c;
  // Stop camera 2 alone: its TPDOs stop, camera 1's go on; the cycle fails naming it.
  const auto stop = hal::encode_nmt({dict::NmtCommand::Stop, dict::kCamera2Node});
  ASSERT_TRUE(stop);
  ASSERT_EQ(c.injector_bus.send(stop.value()), hal::Status::kOk);
  EXPECT_EQ(c.read(), HardwareStatus::kError);
  EXPECT_FALSE(c.slaves().camera(1).nmt().operational());
  EXPECT_TRUE(c.slaves().camera(0).nmt().operational());
  const co::Fault& f = c.cell.master().fault();
  EXPECT_EQ(f.code, co::FaultCode::kReplyTimeout) << c.fault();
  EXPECT_TRUE(f.nodes.test(dict::kCamera2Node));
  EXPECT_EQ(f.value, 0xF0u) << "all four of camera 2's points, none of camera 1's";
}

TEST(TwoCameraCell, WithFdFramesEachCameraSendsOneFrameOnItsTpdo1) {
  TwoCameraCell c(hal::milliseconds(30), true);  // 30 ms: the reply timeout comes before the drives' RPDO timeout
  for (int k = 0; k < 3; ++k) {
    ASSERT_EQ(c.read(), HardwareStatus::kOk) << c.fault();
    for (std::size_t cam = 0; cam < 2; ++cam)
      for (std::size_t i = 0; i < 8; ++i)
        EXPECT_NEAR(c.cell.image().features[8 * cam + i], feature(cam, i, c.plant.steps), 0.5e-9);
    ASSERT_EQ(c.write(0.0), HardwareStatus::kOk);
    c.next_period();
  }
  EXPECT_EQ(c.slaves().camera(0).counters().frames_sent, 3u);
  EXPECT_EQ(c.slaves().camera(1).counters().frames_sent, 3u);
  // Camera 2's FD frame lost: the cycle fails naming 0x12, all four of its points missing.
  c.medium->set_faults(drop_all(dict::camera_features_fd_cob(1)));
  EXPECT_EQ(c.read(), HardwareStatus::kError);
  EXPECT_TRUE(c.cell.master().fault().nodes.test(dict::kCamera2Node)) << c.fault();
  EXPECT_EQ(c.cell.master().fault().value, 0xF0u);
}

TEST(TwoCameraCell, TheLogCheckerPassesTheTwoCameraLogOnlyAsATwoCameraCell) {
  TwoCameraCell c;
  c.run_cycles(12);  // more than one heartbeat period of every node
  const std::string text = c.log();
  co::LogCheckOptions two;
  two.world_node = false;
  two.cameras = 2;
  std::istringstream in2(text);
  const co::LogCheckReport r2 = co::check_log(in2, two);
  EXPECT_TRUE(r2.ok()) << r2.summary();
  EXPECT_EQ(r2.cycles_fully_answered, 12u);
  EXPECT_GT(r2.heartbeats[dict::kCamera2Node].count, 0u);
  co::LogCheckOptions one = two;
  one.cameras = 1;
  std::istringstream in1(text);
  const co::LogCheckReport r1 = co::check_log(in1, one);
  EXPECT_FALSE(r1.ok());
  EXPECT_GT(r1.unknown_frames, 0u) << "camera 2's frames are no one-camera cell's";
}
