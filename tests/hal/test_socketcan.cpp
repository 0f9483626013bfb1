// SocketCanBus against a real vcan interface. Needs SocketCAN with vcan and root
// (it runs `ip link` itself); tools/with-vcan provides both in a QEMU VM.
//   ILC_VCAN_IFACE          the FD-capable vcan to use (default vcan0); the test
//                           FAILS if it cannot be opened - it never skips.
//   ILC_VCAN_CLASSIC_IFACE  optional classic (MTU 16) vcan; when unset the test
//                           creates its own classic vcan.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <signal.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "ilc/hal/candump_format.hpp"
#include "ilc/hal/candump_reader.hpp"
#include "ilc/hal/clock.hpp"
#include "ilc/hal/dictionary.hpp"
#include "ilc/hal/drive_feedback_codec.hpp"
#include "ilc/hal/node_filters.hpp"
#include "ilc/hal/socketcan_bus.hpp"

using namespace ilc::hal;

namespace {

std::string env_or(const char* name, const char* fallback) {
  const char* v = std::getenv(name);
  return (v != nullptr && *v != '\0') ? v : fallback;
}

const std::string kIface = env_or("ILC_VCAN_IFACE", "vcan0");

int sh(const std::string& command) {
  const int rc = std::system((command + " >/dev/null 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

SocketCanOptions options(const std::string& iface) {
  SocketCanOptions o;
  o.interface = iface;
  return o;
}

template <std::size_t N>
CanFrame classic(std::uint32_t id, const std::array<std::uint8_t, N>& d, IdFormat fmt = IdFormat::Standard) {
  return CanFrame::classic(id, d, fmt).value();
}

// Receives until `want` data frames arrived or `budget` passed.
std::vector<ReceivedFrame> collect(SocketCanBus& bus, std::size_t want, Nanos budget = seconds(2)) {
  std::vector<ReceivedFrame> got;
  const Nanos deadline = monotonic_now() + budget;
  ReceivedFrame rx;
  while (got.size() < want) {
    const Nanos left = deadline - monotonic_now();
    if (left <= Nanos{0}) break;
    const Status s = bus.receive(rx, left);
    if (s == Status::kOk) got.push_back(rx);
    if (s == Status::kTimeout) break;
  }
  return got;
}

// Drops whatever is queued (frames from earlier tests).
void flush(SocketCanBus& bus) {
  ReceivedFrame rx;
  while (bus.receive(rx, Nanos{0}) != Status::kWouldBlock) {
  }
}

// A vcan interface this test owns (created and deleted by it).
class OwnVcan {
 public:
  OwnVcan(std::string name, int mtu) : name_(std::move(name)) {
    (void)sh("ip link del " + name_);
    ok_ = sh("ip link add dev " + name_ + " type vcan") == 0 && sh("ip link set " + name_ + " mtu " + std::to_string(mtu)) == 0 &&
          sh("ip link set up " + name_) == 0;
  }
  ~OwnVcan() { (void)sh("ip link del " + name_); }
  [[nodiscard]] bool ok() const { return ok_; }
  [[nodiscard]] const std::string& name() const { return name_; }

 private:
  std::string name_;
  bool ok_ = false;
};

// A child process whose stdout we read (for candump).
class Child {
 public:
  explicit Child(std::vector<std::string> argv) {
    int fds[2];
    if (::pipe(fds) != 0) return;
    pid_ = ::fork();
    if (pid_ == 0) {
      ::dup2(fds[1], 1);
      ::close(fds[0]);
      ::close(fds[1]);
      std::vector<char*> args;
      for (auto& a : argv) args.push_back(a.data());
      args.push_back(nullptr);
      ::execvp(args[0], args.data());
      ::_exit(127);
    }
    ::close(fds[1]);
    fd_ = fds[0];
  }
  ~Child() {
    if (pid_ > 0) {
      ::kill(pid_, SIGTERM);
      ::waitpid(pid_, nullptr, 0);
    }
    if (fd_ >= 0) ::close(fd_);
  }
  // Next full line of output, or false after `timeout_ms`.
  bool read_line(std::string& line, int timeout_ms) {
    for (;;) {
      const auto nl = pending_.find('\n');
      if (nl != std::string::npos) {
        line = pending_.substr(0, nl);
        pending_.erase(0, nl + 1);
        return true;
      }
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, timeout_ms) <= 0) return false;
      char buf[1024];
      const ssize_t n = ::read(fd_, buf, sizeof(buf));
      if (n <= 0) return false;
      pending_.append(buf, static_cast<std::size_t>(n));
    }
  }
  [[nodiscard]] bool started() const { return pid_ > 0 && fd_ >= 0; }

 private:
  pid_t pid_ = -1;
  int fd_ = -1;
  std::string pending_;
};

class SocketCan : public ::testing::Test {
 protected:
  void SetUp() override {
    // Every test starts from an up interface (a failed test must not poison the next).
    (void)sh("ip link set up " + kIface);
  }
};

}  // namespace

TEST_F(SocketCan, OpensTheConfiguredInterface) {
  SocketCanBus bus(options(kIface));
  ASSERT_EQ(bus.open(), Status::kOk) << "cannot open " << kIface << " (set ILC_VCAN_IFACE; run via tools/with-vcan)";
  EXPECT_TRUE(bus.is_open());
  EXPECT_GT(bus.interface_index(), 0);
  EXPECT_EQ(bus.name(), kIface);
}

TEST_F(SocketCan, OpenErrorsAreStatuses) {
  EXPECT_EQ(SocketCanBus(options("ilcnosuch0")).open(), Status::kNoSuchInterface);
  EXPECT_EQ(SocketCanBus(options("")).open(), Status::kInvalidArgument);
  EXPECT_EQ(SocketCanBus(options("abcdefghijklmnopq")).open(), Status::kInvalidArgument);
  SocketCanOptions many = options(kIface);
  many.filters.assign(kMaxKernelFilters + 1, CanFilter::all());
  EXPECT_EQ(SocketCanBus(many).open(), Status::kInvalidArgument);
  many.filters.resize(kMaxKernelFilters);
  EXPECT_EQ(SocketCanBus(many).open(), Status::kOk);
  SocketCanBus never_opened(options(kIface));
  ReceivedFrame rx;
  EXPECT_EQ(never_opened.send(CanFrame{}), Status::kNotOpen);
  EXPECT_EQ(never_opened.receive(rx, Nanos{0}), Status::kNotOpen);
}

TEST_F(SocketCan, SendReceiveClassicAndLoopbackStaysOn) {
  SocketCanBus a(options(kIface));
  SocketCanOptions own = options(kIface);
  own.receive_own = true;
  SocketCanBus b(own);
  ASSERT_EQ(a.open(), Status::kOk);
  ASSERT_EQ(b.open(), Status::kOk);
  // CAN_RAW_LOOPBACK must still be on: otherwise nothing reaches the other socket.
  int loopback = 0;
  socklen_t len = sizeof(loopback);
  ASSERT_EQ(::getsockopt(a.native_handle(), SOL_CAN_RAW, CAN_RAW_LOOPBACK, &loopback, &len), 0);
  EXPECT_EQ(loopback, 1);

  const std::vector<CanFrame> sent{classic<4>(0x123, {0xDE, 0xAD, 0xBE, 0xEF}),
                                   classic<8>(0x1ABCDEF0, {1, 2, 3, 4, 5, 6, 7, 8}, IdFormat::Extended),
                                   CanFrame::remote(0x7FF, 3).value(), CanFrame::classic(0x000, {}).value()};
  for (const CanFrame& f : sent) ASSERT_EQ(a.send(f), Status::kOk);
  const auto got = collect(b, sent.size());
  ASSERT_EQ(got.size(), sent.size());
  for (std::size_t i = 0; i < sent.size(); ++i) EXPECT_EQ(got[i].frame, sent[i]) << i;
  EXPECT_EQ(a.statistics().tx_frames, sent.size());
  EXPECT_EQ(b.statistics().rx_frames, sent.size());
  ReceivedFrame rx;
  EXPECT_EQ(a.receive(rx, milliseconds(20)), Status::kTimeout);  // not its own (RECV_OWN_MSGS off)
  ASSERT_EQ(b.send(sent[0]), Status::kOk);
  const auto own_copy = collect(b, 1);  // RECV_OWN_MSGS on
  ASSERT_EQ(own_copy.size(), 1U);
  EXPECT_EQ(own_copy[0].frame, sent[0]);
}

TEST_F(SocketCan, FdEnabledWhenMtuIs72) {
  SocketCanBus a(options(kIface));
  SocketCanBus b(options(kIface));
  ASSERT_EQ(a.open(), Status::kOk);
  ASSERT_EQ(b.open(), Status::kOk);
  ASSERT_EQ(a.interface_mtu(), static_cast<int>(CANFD_MTU)) << kIface << " must be an FD vcan (MTU 72)";
  EXPECT_TRUE(a.fd_enabled());
  std::array<std::uint8_t, 64> data{};
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = static_cast<std::uint8_t>(i);
  const CanFrame fd64 = CanFrame::fd(0x190, data, IdFormat::Standard, FdFlags{true, false}).value();
  const CanFrame fd12 = CanFrame::fd(0x12345, std::span(data.data(), 12), IdFormat::Extended).value();
  ASSERT_EQ(a.send(fd64), Status::kOk);
  ASSERT_EQ(a.send(fd12), Status::kOk);
  ASSERT_EQ(a.send(classic<1>(0x1, {9})), Status::kOk);  // classic still fine on an FD socket
  const auto got = collect(b, 3);
  ASSERT_EQ(got.size(), 3U);
  EXPECT_EQ(got[0].frame, fd64);
  EXPECT_EQ(got[1].frame, fd12);
  EXPECT_EQ(got[2].frame, classic<1>(0x1, {9}));
}

TEST_F(SocketCan, FdNotSupportedOnClassicInterface) {
  std::unique_ptr<OwnVcan> own;
  std::string iface = env_or("ILC_VCAN_CLASSIC_IFACE", "");
  if (iface.empty()) {
    own = std::make_unique<OwnVcan>("ilchalc0", 16);
    ASSERT_TRUE(own->ok()) << "cannot create a classic vcan (needs root and the vcan module)";
    iface = own->name();
  }
  SocketCanBus a(options(iface));
  SocketCanBus b(options(iface));
  ASSERT_EQ(a.open(), Status::kOk);
  ASSERT_EQ(b.open(), Status::kOk);
  EXPECT_EQ(a.interface_mtu(), static_cast<int>(CAN_MTU));
  EXPECT_FALSE(a.fd_enabled());
  const std::array<std::uint8_t, 12> data{};
  EXPECT_EQ(a.send(CanFrame::fd(0x190, data).value()), Status::kFdNotSupported);
  EXPECT_EQ(a.statistics().tx_failures, 1U);
  ASSERT_EQ(a.send(classic<2>(0x181, {1, 2})), Status::kOk);
  const auto got = collect(b, 1);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0].frame, classic<2>(0x181, {1, 2}));
}

TEST_F(SocketCan, MtuChangeWhileDownIsPickedUp) {
  OwnVcan own("ilchalm0", 72);
  ASSERT_TRUE(own.ok());
  SocketCanBus a(options(own.name()));
  ASSERT_EQ(a.open(), Status::kOk);
  ASSERT_TRUE(a.fd_enabled());
  const std::array<std::uint8_t, 16> data{};
  const CanFrame fd = CanFrame::fd(0x100, data).value();
  ASSERT_EQ(a.send(fd), Status::kOk);
  ASSERT_EQ(sh("ip link set " + own.name() + " down"), 0);
  EXPECT_EQ(a.send(fd), Status::kLinkDown);
  ASSERT_EQ(sh("ip link set " + own.name() + " mtu 16"), 0);
  ASSERT_EQ(sh("ip link set up " + own.name()), 0);
  EXPECT_EQ(a.send(fd), Status::kFdNotSupported);  // not EINVAL: the MTU is re-read after the link came back
  EXPECT_FALSE(a.fd_enabled());
  EXPECT_EQ(a.send(classic<1>(0x100, {1})), Status::kOk);
}

TEST_F(SocketCan, KernelFiltersDeliverOnlyMatchingIds) {
  SocketCanBus tx(options(kIface));
  SocketCanOptions drive_opts = options(kIface);
  const auto filters = consumed_filters(NodeRole::Drive, 3);
  ASSERT_TRUE(filters.ok());
  const FilterList& drive3 = filters.value();
  drive_opts.filters.assign(drive3.view().begin(), drive3.view().end());
  SocketCanBus drive(drive_opts);
  SocketCanBus all(options(kIface));
  ASSERT_EQ(tx.open(), Status::kOk);
  ASSERT_EQ(drive.open(), Status::kOk);
  ASSERT_EQ(all.open(), Status::kOk);
  std::vector<CanFrame> sent;
  for (std::uint32_t id : {0x000U, 0x080U, 0x183U, 0x202U, 0x203U, 0x204U, 0x703U, 0x77FU, 0x603U}) {
    sent.push_back(classic<1>(id, {static_cast<std::uint8_t>(id)}));
  }
  sent.push_back(classic<1>(0x203, {0xEE}, IdFormat::Extended));  // same low bits, extended
  sent.push_back(CanFrame::remote(0x203, 1).value());              // remote request
  for (const CanFrame& f : sent) ASSERT_EQ(tx.send(f), Status::kOk);
  EXPECT_EQ(collect(all, sent.size()).size(), sent.size());
  const auto got = collect(drive, sent.size(), milliseconds(300));
  std::vector<std::uint32_t> ids;
  for (const auto& r : got) {
    EXPECT_FALSE(r.frame.is_extended() || r.frame.is_remote());
    ids.push_back(r.frame.id());
  }
  EXPECT_EQ(ids, (std::vector<std::uint32_t>{0x000, 0x080, 0x203, 0x77F, 0x603}));  // 0x603: its SDO requests
  // Filters can be replaced at run time.
  const std::array<CanFilter, 1> only_feedback{CanFilter::standard(0x183)};
  ASSERT_EQ(drive.set_filters(only_feedback), Status::kOk);
  for (const CanFrame& f : sent) ASSERT_EQ(tx.send(f), Status::kOk);
  const auto got2 = collect(drive, sent.size(), milliseconds(300));
  ASSERT_EQ(got2.size(), 1U);
  EXPECT_EQ(got2[0].frame.id(), 0x183U);
}

TEST_F(SocketCan, ErrorFilterIsSetAndErrorFramesAreClassified) {
  SocketCanOptions with_errors = options(kIface);
  SocketCanOptions without = options(kIface);
  without.error_mask = 0;
  SocketCanBus bus(with_errors);
  SocketCanBus quiet(without);
  ASSERT_EQ(bus.open(), Status::kOk);
  ASSERT_EQ(quiet.open(), Status::kOk);
  can_err_mask_t mask = 0;
  socklen_t len = sizeof(mask);
  ASSERT_EQ(::getsockopt(bus.native_handle(), SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &mask, &len), 0);
  EXPECT_EQ(mask, CAN_ERR_MASK);
  len = sizeof(mask);
  ASSERT_EQ(::getsockopt(quiet.native_handle(), SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &mask, &len), 0);
  EXPECT_EQ(mask, 0U);
  EXPECT_EQ(bus.send(CanFrame::error(error_class::kBusOff, {}).value()), Status::kInvalidFrame);

  // vcan does not generate error frames, but a raw socket may inject one; the
  // kernel then delivers it only to sockets whose error mask selects it.
  const int raw = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  ASSERT_GE(raw, 0);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(::if_nametoindex(kIface.c_str()));
  ASSERT_EQ(::bind(raw, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)), 0);
  can_frame ef{};
  ef.can_id = CAN_ERR_FLAG | CAN_ERR_CRTL;
  ef.len = 8;
  ef.data[1] = CAN_ERR_CRTL_TX_PASSIVE;
  const bool injected = ::write(raw, &ef, sizeof(ef)) == static_cast<ssize_t>(sizeof(ef));
  can_frame busoff{};
  busoff.can_id = CAN_ERR_FLAG | CAN_ERR_BUSOFF;
  busoff.len = 8;
  const bool injected2 = ::write(raw, &busoff, sizeof(busoff)) == static_cast<ssize_t>(sizeof(busoff));
  ::close(raw);
  ASSERT_TRUE(injected && injected2) << "this kernel refuses error frames from user space: " << std::strerror(errno);
  ReceivedFrame rx;
  ASSERT_EQ(bus.receive(rx, seconds(1)), Status::kErrorFrame);
  EXPECT_TRUE(rx.frame.is_error());
  EXPECT_EQ(bus.controller_state(), ControllerState::ErrorPassive);
  ASSERT_EQ(bus.receive(rx, seconds(1)), Status::kBusOff);
  EXPECT_EQ(bus.controller_state(), ControllerState::BusOff);
  EXPECT_EQ(bus.statistics().error_frames, 2U);
  EXPECT_EQ(bus.statistics().bus_off_events, 1U);
  EXPECT_EQ(bus.statistics().error_frames_by_class[2], 1U);
  EXPECT_EQ(quiet.receive(rx, milliseconds(50)), Status::kTimeout);
}

TEST_F(SocketCan, InterfaceDownMidRunIsReportedAndRecovers) {
  SocketCanBus a(options(kIface));
  SocketCanBus b(options(kIface));
  ASSERT_EQ(a.open(), Status::kOk);
  ASSERT_EQ(b.open(), Status::kOk);
  ASSERT_EQ(a.send(classic<1>(0x100, {1})), Status::kOk);
  ASSERT_EQ(collect(b, 1).size(), 1U);

  // A receiver blocked in poll() when the link goes down wakes with LinkDown.
  std::atomic<int> blocked_status{-1};
  std::atomic<std::int64_t> blocked_ns{0};
  std::thread waiter([&] {
    ReceivedFrame rx;
    const Nanos t0 = monotonic_now();
    blocked_status = static_cast<int>(b.receive(rx, seconds(5)));
    blocked_ns = (monotonic_now() - t0);
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ASSERT_EQ(sh("ip link set " + kIface + " down"), 0);
  waiter.join();
  EXPECT_EQ(blocked_status.load(), static_cast<int>(Status::kLinkDown));
  EXPECT_LT(blocked_ns.load(), seconds(4));

  EXPECT_EQ(a.send(classic<1>(0x100, {2})), Status::kLinkDown);
  EXPECT_EQ(a.send(classic<1>(0x100, {3})), Status::kLinkDown);  // stays LinkDown, never fatal
  ReceivedFrame rx;
  EXPECT_EQ(b.receive(rx, milliseconds(10)), Status::kLinkDown);
  EXPECT_EQ(a.statistics().link_down_events, 1U);
  EXPECT_EQ(b.statistics().link_down_events, 1U);

  ASSERT_EQ(sh("ip link set up " + kIface), 0);
  ASSERT_EQ(a.send(classic<1>(0x100, {4})), Status::kOk);
  const auto got = collect(b, 1);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0].frame, classic<1>(0x100, {4}));
  EXPECT_EQ(a.statistics().link_down_events, 1U);
}

TEST_F(SocketCan, RecreatedInterfaceIsRebound) {
  auto own = std::make_unique<OwnVcan>("ilchalr0", 72);
  ASSERT_TRUE(own->ok());
  SocketCanBus a(options("ilchalr0"));
  ASSERT_EQ(a.open(), Status::kOk);
  const int old_index = a.interface_index();
  ASSERT_EQ(a.send(classic<1>(0x1, {1})), Status::kOk);
  own.reset();  // deletes the interface
  ReceivedFrame rx;
  EXPECT_EQ(a.receive(rx, milliseconds(50)), Status::kLinkDown);
  EXPECT_EQ(a.send(classic<1>(0x1, {2})), Status::kLinkDown);
  // Another interface takes the old index so the new one surely gets a new index.
  OwnVcan filler("ilchalf0", 72);
  own = std::make_unique<OwnVcan>("ilchalr0", 72);
  ASSERT_TRUE(own->ok());
  SocketCanBus peer(options("ilchalr0"));
  ASSERT_EQ(peer.open(), Status::kOk);
  ASSERT_EQ(a.send(classic<1>(0x1, {3})), Status::kOk);
  EXPECT_NE(a.interface_index(), old_index);
  EXPECT_GE(a.statistics().rebinds, 1U);
  const auto got = collect(peer, 1);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0].frame, classic<1>(0x1, {3}));
}

TEST_F(SocketCan, SilentPeerTimesOutWithinTheRequestedTimeout) {
  SocketCanBus master(options(kIface));
  SocketCanBus drive(options(kIface));
  ASSERT_EQ(master.open(), Status::kOk);
  ASSERT_EQ(drive.open(), Status::kOk);
  flush(master);
  // The drive answers a few periods, then stops.
  for (std::uint8_t k = 1; k <= 3; ++k) {
    const CanFrame fb = encode_drive_feedback(1, {0.1 * k, 0.0, 0, SyncCounter::from_raw(k).value()}).value();
    ASSERT_EQ(drive.send(fb), Status::kOk);
  }
  EXPECT_EQ(collect(master, 3).size(), 3U);
  const Nanos timeout = milliseconds(100);
  for (int i = 0; i < 3; ++i) {
    ReceivedFrame rx;
    const Nanos t0 = monotonic_now();
    EXPECT_EQ(master.receive(rx, timeout), Status::kTimeout);
    const Nanos waited = monotonic_now() - t0;
    EXPECT_GE(waited, timeout);
    EXPECT_LT(waited, timeout + milliseconds(400)) << "slack for a loaded VM";  // generous: a VM may be slow
  }
  ReceivedFrame rx;
  EXPECT_EQ(master.receive(rx, Nanos{0}), Status::kWouldBlock);
}

TEST_F(SocketCan, TimestampsArePresentAndOnTheMonotonicClock) {
  SocketCanBus a(options(kIface));
  SocketCanBus b(options(kIface));
  ASSERT_EQ(a.open(), Status::kOk);
  ASSERT_EQ(b.open(), Status::kOk);
  flush(b);
  Nanos previous = kDawn;
  for (std::uint8_t i = 0; i < 20; ++i) {
    const Nanos before = monotonic_now();
    ASSERT_EQ(a.send(classic<1>(0x321, {i})), Status::kOk);
    const auto got = collect(b, 1);
    const Nanos after = monotonic_now();
    ASSERT_EQ(got.size(), 1U);
    // Kernel stamp converted from realtime; the conversion is exact to the
    // bracket of two clock reads, which a busy VM can widen: allow 1 ms.
    EXPECT_GE(got[0].timestamp, before - milliseconds(1))
        << "stamp - before = " << (got[0].timestamp - before) << " ns, after - before = "
        << (after - before) << " ns, i = " << int(i);
    EXPECT_LE(got[0].timestamp, after);
    EXPECT_GE(got[0].timestamp, previous);
    previous = got[0].timestamp;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  EXPECT_EQ(b.statistics().rx_missing_timestamp, 0U);
}

TEST_F(SocketCan, ReceiveQueueOverflowIsCounted) {
  SocketCanBus tx(options(kIface));
  SocketCanOptions small = options(kIface);
  small.receive_buffer_bytes = 4096;  // a handful of frames
  SocketCanBus rx(small);
  ASSERT_EQ(tx.open(), Status::kOk);
  ASSERT_EQ(rx.open(), Status::kOk);
  flush(rx);
  std::uint64_t sent = 0;
  for (int i = 0; i < 2000; ++i) {
    const std::array<std::uint8_t, 2> d{static_cast<std::uint8_t>(i), static_cast<std::uint8_t>(i >> 8)};
    if (tx.send(CanFrame::classic(0x555, d).value()) == Status::kOk) ++sent;
  }
  ASSERT_GT(sent, 1000U);
  std::uint64_t received = 0;
  ReceivedFrame r;
  while (rx.receive(r, milliseconds(50)) == Status::kOk) ++received;
  EXPECT_LT(received, sent);
  // SO_RXQ_OVFL accounts for every frame: delivered + dropped = sent. Each frame
  // carries the drop count at the time it was queued, and the drops happened after
  // the queued frames, so one more frame brings the final tally.
  ASSERT_EQ(tx.send(classic<1>(0x556, {0})), Status::kOk);
  ASSERT_EQ(rx.receive(r, seconds(1)), Status::kOk);
  EXPECT_EQ(r.frame.id(), 0x556U);
  EXPECT_GT(rx.statistics().rx_dropped, 0U);
  EXPECT_EQ(received + rx.statistics().rx_dropped, sent);
}

TEST_F(SocketCan, CandumpReadsWhatWeSendAndWeReadWhatCandumpPrints) {
  Child candump({"candump", "-L", kIface});
  ASSERT_TRUE(candump.started());
  SocketCanBus tx(options(kIface));
  ASSERT_EQ(tx.open(), Status::kOk);
  // Wait until candump is listening: send a probe until it shows up.
  const CanFrame probe = classic<1>(0x7FE, {0xAA});
  std::string line;
  bool ready = false;
  for (int i = 0; i < 100 && !ready; ++i) {
    ASSERT_EQ(tx.send(probe), Status::kOk);
    ready = candump.read_line(line, 50);
  }
  ASSERT_TRUE(ready) << "candump printed nothing";
  while (candump.read_line(line, 100)) {
  }  // drain extra probes
  std::array<std::uint8_t, 64> data{};
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = static_cast<std::uint8_t>(0xF0 ^ i);
  const std::vector<CanFrame> sent{classic<4>(0x123, {0xDE, 0xAD, 0xBE, 0xEF}),
                                   classic<3>(0x1FFFFFFF, {1, 2, 3}, IdFormat::Extended),
                                   CanFrame::remote(0x456, 0).value(),
                                   CanFrame::remote(0x457, 5).value(),
                                   CanFrame::fd(0x190, std::span(data.data(), 32), IdFormat::Standard, FdFlags{true, false}).value(),
                                   CanFrame::fd(0x191, std::span(data.data(), 0)).value(),
                                   CanFrame::classic(0x000, {}).value()};
  for (const CanFrame& f : sent) ASSERT_EQ(tx.send(f), Status::kOk);
  for (const CanFrame& f : sent) {
    ASSERT_TRUE(candump.read_line(line, 2000));
    auto rec = parse_candump_line(line);
    ASSERT_TRUE(rec.ok()) << line << ": " << to_string(rec.status());
    EXPECT_EQ(rec.value().frame, f) << line;
    EXPECT_EQ(rec.value().interface_name(), kIface);
    // Byte-identical text, except that newer kernels add the FDF flag (4) to FD frames.
    std::array<char, kMaxCandumpLineLength> ours{};
    format_candump_frame(ours, f);
    std::string theirs = line.substr(line.rfind(' ') + 1);
    if (f.is_fd() && theirs.size() > 5) {
      const auto hash = theirs.find("##");
      const int nibble = std::stoi(theirs.substr(hash + 2, 1), nullptr, 16) & ~4;
      theirs[hash + 2] = "0123456789ABCDEF"[nibble];
    }
    EXPECT_EQ(theirs, ours.data());
  }
}

TEST_F(SocketCan, CanplayerReplaysWhatWeWrite) {
  SocketCanBus rx(options(kIface));
  ASSERT_EQ(rx.open(), Status::kOk);
  flush(rx);
  const std::string path = "/tmp/ilc_hal_canplayer_" + std::to_string(::getpid()) + ".log";
  std::vector<CanFrame> frames;
  for (std::uint8_t i = 0; i < 30; ++i) {
    frames.push_back(classic<2>(0x180 + i, {i, static_cast<std::uint8_t>(~i)}));
    if (i % 5 == 0) frames.push_back(CanFrame::classic(0x12345000U + i, {}, IdFormat::Extended).value());
    if (i % 7 == 0) frames.push_back(CanFrame::remote(0x700 + i, 1).value());
  }
  {
    FILE* out = std::fopen(path.c_str(), "w");
    ASSERT_NE(out, nullptr);
    std::fputs("# written by CandumpWriter\n", out);
    CandumpWriter writer(out, kIface);
    Nanos t = realtime_now();
    for (const CanFrame& f : frames) {
      t += milliseconds(1);
      ASSERT_TRUE(writer.write(t, f));
    }
    ASSERT_TRUE(writer.flush());
    std::fclose(out);
  }
  ASSERT_EQ(sh("canplayer -I " + path), 0) << "canplayer rejected our log";
  std::remove(path.c_str());
  const auto got = collect(rx, frames.size());
  ASSERT_EQ(got.size(), frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) EXPECT_EQ(got[i].frame, frames[i]) << i;
}
