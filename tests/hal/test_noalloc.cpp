// The frame path must not allocate: every global operator new and every
// malloc-family call in this binary is counted (tests/support/allocation_counter),
// and a steady-state cycle of the experiment's traffic over a LoopbackBus (with
// fault injection), the codecs, a heartbeat consumer and candump formatting
// must leave the count unchanged. The first test proves the counter works.
// (The whole master path, master and slaves in the cycle executor, is checked
// by tests/canopen/test_canopen_no_heap.cpp.)
#include <gtest/gtest.h>

#include "allocation_counter.hpp"

#include <array>
#include <atomic>
#include <cstdlib>
#include <memory>
#include <new>
#include <vector>

#include "ilc/hal/camera_codec.hpp"
#include "ilc/hal/camera_feature_assembler.hpp"
#include "ilc/hal/candump_format.hpp"
#include "ilc/hal/candump_reader.hpp"
#include "ilc/hal/drive_feedback_codec.hpp"
#include "ilc/hal/drive_setpoint_codec.hpp"
#include "ilc/hal/heartbeat_codec.hpp"
#include "ilc/canopen/heartbeat_consumer.hpp"
#include "ilc/hal/loopback_bus.hpp"
#include "ilc/hal/message_id.hpp"
#include "ilc/hal/sync_codec.hpp"

using namespace ilc::hal;
namespace d = ilc::hal::dict;

TEST(NoAlloc, CounterSeesAllocations) {
  alloc_test::start_counting();
  auto v = std::make_unique<std::vector<int>>(100);
  alloc_test::stop_counting();
  EXPECT_GE(alloc_test::news(), 2);
}

TEST(NoAlloc, SteadyStateControlCycle) {
  LoopbackMediumOptions mo;
  mo.manual_clock = true;
  auto medium = LoopbackMedium::create(mo);
  LoopbackBus master(medium, "master");
  std::vector<std::unique_ptr<LoopbackBus>> drives;
  for (int i = 0; i < 6; ++i) drives.push_back(std::make_unique<LoopbackBus>(medium, "drive"));
  LoopbackBus camera(medium, "camera");
  LoopbackFaults faults;
  faults.drop_ppm = 20000;
  faults.corrupt_ppm = 20000;
  faults.duplicate_ppm = 20000;
  faults.delay_ppm = 20000;
  faults.delay = milliseconds(5);
  medium->set_faults(faults);
  ilc::canopen::HeartbeatConsumer monitor;
  for (std::uint8_t n = 1; n <= 6; ++n) ASSERT_TRUE(monitor.watch(n, d::kHeartbeatTimeout, medium->now()));
  CameraFeatureAssembler assembler;
  std::array<char, kMaxCandumpLineLength> line{};

  SyncCounter sync;
  std::size_t decoded = 0;
  alloc_test::start_counting();
  for (int cycle = 0; cycle < 2000; ++cycle) {
    ASSERT_EQ(master.send(encode_sync(sync)), Status::kOk);
    for (std::uint8_t n = 1; n <= 6; ++n) {
      auto& bus = *drives[n - 1];
      ReceivedFrame rx;
      while (bus.receive(rx, Nanos{0}) == Status::kOk) {
      }
      (void)bus.send(encode_drive_feedback(n, {0.001 * cycle, 0.5, d::statusword::kOperationEnabled, sync}).value());
      if (cycle % 3 == 0) (void)bus.send(encode_heartbeat({n, d::NmtState::Operational}).value());
    }
    for (std::size_t p = 0; p < 4; ++p) {
      (void)camera.send(encode_camera_point(p, {1e-3, -1e-3, true}, sync).value());
    }
    assembler.begin(sync);
    ReceivedFrame rx;
    while (master.receive(rx, Nanos{0}) == Status::kOk) {
      const MessageId id = identify(rx.frame);
      if (id.kind == MessageKind::DriveFeedback) decoded += decode_drive_feedback(rx.frame, id.node, sync).ok();
      if (id.kind == MessageKind::CameraPoint) decoded += assembler.accept(rx.frame) == CodecStatus::kOk;
      if (id.kind == MessageKind::Heartbeat) {
        if (const auto hb = decode_heartbeat(rx.frame)) (void)monitor.on_heartbeat(hb.value(), rx.timestamp);
      }
      decoded += format_candump_line(line, Nanos(1), "vcan0", rx.frame) > 0;
      decoded += parse_candump_line(std::string_view(line.data())).ok();
    }
    (void)monitor.update(medium->now());
    for (std::uint8_t n = 1; n <= 6; ++n) {
      (void)master.send(encode_drive_setpoint(n, {0.1, sync, {true, false, false, false}}).value());
    }
    medium->advance(d::kControlPeriod);
    ++sync;
  }
  alloc_test::stop_counting();
  EXPECT_EQ(alloc_test::news(), 0) << "the frame path allocated";
  EXPECT_EQ(alloc_test::mallocs(), 0) << "the frame path called malloc";
  EXPECT_GT(decoded, 2000U * 10);
}
