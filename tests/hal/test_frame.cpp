// CanFrame validation, DLC/length mapping, filters, error-frame classification,
// time types and Result.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "ilc/hal/bus_statistics.hpp"
#include "ilc/hal/can_filter.hpp"
#include "ilc/hal/can_frame.hpp"
#include "ilc/hal/clock.hpp"
#include "ilc/hal/error_frame.hpp"
#include "ilc/hal/time.hpp"

using namespace ilc::hal;

namespace {
// The first n bytes of a fixed pattern.
std::span<const std::uint8_t> bytes(std::size_t n) {
  static const std::array<std::uint8_t, 80> pattern = [] {
    std::array<std::uint8_t, 80> a{};
    for (std::size_t i = 0; i < a.size(); ++i) a[i] = static_cast<std::uint8_t>(i * 7 + 1);
    return a;
  }();
  return {pattern.data(), n};
}
}  // namespace

TEST(CanFrame, DefaultIsEmptyStandardClassic) {
  const CanFrame f;
  EXPECT_EQ(f.id(), 0U);
  EXPECT_EQ(f.size(), 0U);
  EXPECT_FALSE(f.is_extended() || f.is_remote() || f.is_error() || f.is_fd());
}

TEST(CanFrame, ClassicAcceptsUpToEightBytesAndElevenBitIds) {
  for (std::size_t n = 0; n <= 8; ++n) {
    const auto data = bytes(n);
    auto f = CanFrame::classic(0x7FF, data);
    ASSERT_TRUE(f.ok()) << n;
    EXPECT_EQ(f.value().size(), n);
    EXPECT_EQ(f.value().dlc(), n);
    EXPECT_TRUE(std::equal(data.begin(), data.end(), f.value().data().begin()));
  }
  EXPECT_EQ(CanFrame::classic(0x7FF, bytes(9)).status(), Status::kInvalidLength);
  EXPECT_EQ(CanFrame::classic(0x800, bytes(1)).status(), Status::kInvalidId);
}

TEST(CanFrame, ExtendedIdsUseTwentyNineBits) {
  auto f = CanFrame::classic(0x1FFFFFFF, bytes(2), IdFormat::Extended);
  ASSERT_TRUE(f.ok());
  EXPECT_TRUE(f.value().is_extended());
  EXPECT_EQ(f.value().id(), 0x1FFFFFFFU);
  EXPECT_EQ(CanFrame::classic(0x20000000, bytes(2), IdFormat::Extended).status(), Status::kInvalidId);
  // The same numeric id in both formats is two different frames.
  EXPECT_FALSE(CanFrame::classic(0x123, {}).value() == CanFrame::classic(0x123, {}, IdFormat::Extended).value());
}

TEST(CanFrame, RemoteCarriesDlcButNoData) {
  auto f = CanFrame::remote(0x123, 4);
  ASSERT_TRUE(f.ok());
  EXPECT_TRUE(f.value().is_remote());
  EXPECT_EQ(f.value().size(), 0U);
  EXPECT_EQ(f.value().remote_dlc(), 4);
  EXPECT_EQ(CanFrame::remote(0x123, 9).status(), Status::kInvalidLength);
  EXPECT_EQ(CanFrame::remote(0x800, 0).status(), Status::kInvalidId);
}

TEST(CanFrame, FdOnlyValidFdLengths) {
  const std::array<std::size_t, 16> valid{0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64};
  for (std::size_t n = 0; n <= 70; ++n) {
    const bool expect_ok = std::find(valid.begin(), valid.end(), n) != valid.end();
    auto f = CanFrame::fd(0x100, bytes(n));
    EXPECT_EQ(f.ok(), expect_ok) << n;
    EXPECT_EQ(is_valid_fd_length(n), expect_ok) << n;
    if (expect_ok) {
      EXPECT_EQ(f.value().size(), n);
      EXPECT_EQ(fd_dlc_to_length(f.value().dlc()), n);
    } else {
      EXPECT_EQ(f.status(), Status::kInvalidLength);
    }
  }
  auto brs = CanFrame::fd(0x100, bytes(12), IdFormat::Standard, FdFlags{true, true});
  ASSERT_TRUE(brs.ok());
  EXPECT_TRUE(brs.value().fd_flags().bit_rate_switch);
  EXPECT_TRUE(brs.value().fd_flags().error_state_indicator);
  EXPECT_EQ(brs.value().dlc(), 9);
  EXPECT_EQ(CanFrame::fd(0x800, bytes(8)).status(), Status::kInvalidId);
}

TEST(CanFrame, ErrorFrameClassesAndLength) {
  auto f = CanFrame::error(error_class::kBusOff, bytes(8));
  ASSERT_TRUE(f.ok());
  EXPECT_TRUE(f.value().is_error());
  EXPECT_EQ(f.value().id(), error_class::kBusOff);
  EXPECT_EQ(CanFrame::error(0x20000000, bytes(8)).status(), Status::kInvalidId);
  EXPECT_EQ(CanFrame::error(error_class::kBusOff, bytes(9)).status(), Status::kInvalidLength);
}

TEST(CanFrame, MutableDataKeepsLength) {
  auto f = CanFrame::classic(0x1, bytes(3)).value();
  f.mutable_data()[2] = 0xAA;
  EXPECT_EQ(f.size(), 3U);
  EXPECT_EQ(f[2], 0xAA);
  EXPECT_EQ(f.mutable_data().size(), 3U);
}

TEST(CanFilter, KernelSemantics) {
  const auto std123 = CanFrame::classic(0x123, bytes(1)).value();
  const auto ext123 = CanFrame::classic(0x123, bytes(1), IdFormat::Extended).value();
  const auto rtr123 = CanFrame::remote(0x123, 1).value();
  const auto std124 = CanFrame::classic(0x124, bytes(1)).value();
  const auto exact = CanFilter::standard(0x123);
  EXPECT_TRUE(exact.matches(std123));
  EXPECT_FALSE(exact.matches(ext123));  // EFF bit in the mask
  EXPECT_FALSE(exact.matches(rtr123));  // RTR bit in the mask
  EXPECT_FALSE(exact.matches(std124));
  const auto range = CanFilter::standard(0x120, 0x7F0);
  EXPECT_TRUE(range.matches(std123));
  EXPECT_TRUE(range.matches(std124));
  EXPECT_TRUE(CanFilter::extended(0x123).matches(ext123));
  EXPECT_FALSE(CanFilter::extended(0x123).matches(std123));
  EXPECT_TRUE(CanFilter::all().matches(rtr123));
  const std::array<CanFilter, 2> list{CanFilter::standard(0x100), CanFilter::standard(0x124)};
  EXPECT_TRUE(passes_filters(list, std124));
  EXPECT_FALSE(passes_filters(list, std123));
  EXPECT_TRUE(passes_filters({}, std123));
  EXPECT_TRUE(passes_filters(list, CanFrame::error(error_class::kBusOff, {}).value()));
  EXPECT_EQ(kernel_can_id(ext123), 0x80000123U);
  EXPECT_EQ(kernel_can_id(rtr123), 0x40000123U);
}

TEST(ErrorFrame, ClassifierRejectsDataFrames) {
  EXPECT_EQ(classify_error_frame(CanFrame::classic(0x1, {}).value()).status(), Status::kInvalidFrame);
}

TEST(ErrorFrame, ControllerStateFromData1) {
  auto classify = [](std::uint8_t data1) {
    const std::array<std::uint8_t, 8> d{0, data1, 0, 0, 0, 0, 0, 0};
    return classify_error_frame(CanFrame::error(error_class::kController, d).value()).value();
  };
  EXPECT_EQ(classify(controller_problem::kRxWarning).state, ControllerState::ErrorWarning);
  EXPECT_EQ(classify(controller_problem::kTxWarning).state, ControllerState::ErrorWarning);
  EXPECT_EQ(classify(controller_problem::kRxPassive).state, ControllerState::ErrorPassive);
  EXPECT_EQ(classify(controller_problem::kTxPassive | controller_problem::kTxWarning).state,
            ControllerState::ErrorPassive);
  EXPECT_EQ(classify(controller_problem::kActive).state, ControllerState::ErrorActive);
  const auto overflow = classify(controller_problem::kRxOverflow);
  EXPECT_TRUE(overflow.rx_overflow);
  EXPECT_FALSE(overflow.has_state);
  EXPECT_EQ(overflow.controller_flags, controller_problem::kRxOverflow);
}

TEST(ErrorFrame, BusOffRestartCountersAndDetails) {
  const std::array<std::uint8_t, 8> d{17, 0, 0x08, 0x19, 0x07, 0, 130, 5};
  auto busoff = classify_error_frame(CanFrame::error(error_class::kBusOff | error_class::kController, d).value()).value();
  EXPECT_EQ(busoff.state, ControllerState::BusOff);  // bus-off beats data[1]
  auto restart = classify_error_frame(CanFrame::error(error_class::kRestarted, d).value()).value();
  EXPECT_EQ(restart.state, ControllerState::ErrorActive);
  auto counters = classify_error_frame(CanFrame::error(error_class::kCounters, d).value()).value();
  ASSERT_TRUE(counters.has_counters);
  EXPECT_EQ(counters.tx_error_count, 130);
  EXPECT_EQ(counters.rx_error_count, 5);
  EXPECT_EQ(counters.state, ControllerState::ErrorPassive);  // 130 >= 128
  const std::array<std::uint8_t, 8> warn{0, 0, 0, 0, 0, 0, 10, 100};
  EXPECT_EQ(classify_error_frame(CanFrame::error(error_class::kCounters, warn).value()).value().state,
            ControllerState::ErrorWarning);
  auto detail = classify_error_frame(
                    CanFrame::error(error_class::kLostArbitration | error_class::kProtocol | error_class::kTransceiver, d)
                        .value())
                    .value();
  EXPECT_EQ(detail.lost_arbitration_bit, 17);
  EXPECT_EQ(detail.protocol_type, 0x08);
  EXPECT_EQ(detail.protocol_location, 0x19);
  EXPECT_EQ(detail.transceiver, 0x07);
  EXPECT_FALSE(detail.has_state);
  EXPECT_EQ(error_class_name(6), "bus-off");
}

TEST(ErrorFrame, AccountingCountsByClass) {
  BusStatistics stats;
  ControllerState state = ControllerState::ErrorActive;
  const std::array<std::uint8_t, 8> passive{0, controller_problem::kRxPassive, 0, 0, 0, 0, 0, 0};
  EXPECT_EQ(account_error_frame(CanFrame::error(error_class::kController | error_class::kProtocol, passive).value(),
                                stats, state),
            Status::kErrorFrame);
  EXPECT_EQ(state, ControllerState::ErrorPassive);
  EXPECT_EQ(account_error_frame(CanFrame::error(error_class::kBusOff, {}).value(), stats, state), Status::kBusOff);
  EXPECT_EQ(state, ControllerState::BusOff);
  EXPECT_EQ(account_error_frame(CanFrame::error(error_class::kRestarted, {}).value(), stats, state),
            Status::kErrorFrame);
  EXPECT_EQ(state, ControllerState::ErrorActive);
  EXPECT_EQ(stats.error_frames, 3U);
  EXPECT_EQ(stats.error_frames_by_class[2], 1U);  // controller
  EXPECT_EQ(stats.error_frames_by_class[3], 1U);  // protocol
  EXPECT_EQ(stats.error_frames_by_class[6], 1U);  // bus-off
  EXPECT_EQ(stats.error_frames_by_class[8], 1U);  // restarted
  EXPECT_EQ(stats.bus_off_events, 1U);
  EXPECT_EQ(stats.restarts, 1U);
  EXPECT_EQ(account_error_frame(CanFrame::classic(1, {}).value(), stats, state), Status::kInvalidFrame);
  EXPECT_EQ(stats.error_frames, 3U);
}

TEST(Time, ArithmeticSaturatesWhereAsked) {
  EXPECT_EQ(milliseconds(20), 20000000);
  EXPECT_EQ((seconds(1) - milliseconds(1)), 999000000);
  EXPECT_EQ(add_saturating(kNever, seconds(1)), kNever);
  EXPECT_EQ(add_saturating(Nanos(5), kNever), kNever);
  EXPECT_EQ(add_saturating(kDawn, -seconds(1)), kDawn);
  EXPECT_EQ(sub_saturating(Nanos(0), kDawn), kNever);
  EXPECT_EQ(sub_saturating(Nanos(-7), kDawn), kNever - 6);
  EXPECT_EQ(seconds(INT64_MAX / 2), INT64_MAX);
  EXPECT_EQ(seconds(-(INT64_MAX / 2)), INT64_MIN);
  EXPECT_EQ(microseconds(-3), -3000);
  EXPECT_EQ(Nanos(100) - Nanos(40), nanoseconds(60));
  EXPECT_LT(milliseconds(1), milliseconds(2));
}

TEST(Time, RealtimeToMonotonicConversion) {
  const auto real = Nanos(1'700'000'000'000'000'000);
  const auto mono = Nanos(5'000'000'000);
  // A stamp 3 ms old maps to 3 ms before the monotonic sample.
  EXPECT_EQ(to_monotonic(real - milliseconds(3), real, mono), mono - milliseconds(3));
  // A stamp from the future is clamped to the sample time.
  EXPECT_EQ(to_monotonic(real + milliseconds(3), real, mono), mono);
  // Live: a stamp taken now converts to (about) now.
  const Nanos before = monotonic_now();
  const Nanos converted = to_monotonic(realtime_now());
  const Nanos after = monotonic_now();
  EXPECT_LE(converted, after);
  EXPECT_GE(converted, before - milliseconds(5));
}

TEST(Result, ValueAndStatus) {
  Result<int, Status> ok = 5;
  Result<int, Status> bad = Status::kTimeout;
  EXPECT_TRUE(ok.ok());
  EXPECT_EQ(ok.value(), 5);
  EXPECT_FALSE(bad.ok());
  EXPECT_EQ(bad.status(), Status::kTimeout);
  EXPECT_EQ(bad.value_or(7), 7);
  EXPECT_EQ(to_string(Status::kFdNotSupported), "FdNotSupported");
  EXPECT_EQ(to_string(Status::kLinkDown), "LinkDown");
}
