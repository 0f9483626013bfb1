#include "ilc/hal/socketcan_bus.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <utility>

#include "ilc/hal/clock.hpp"

namespace ilc::hal {

// Our restated constants must be the kernel's.
static_assert(error_class::kTxTimeout == CAN_ERR_TX_TIMEOUT);
static_assert(error_class::kLostArbitration == CAN_ERR_LOSTARB);
static_assert(error_class::kController == CAN_ERR_CRTL);
static_assert(error_class::kProtocol == CAN_ERR_PROT);
static_assert(error_class::kTransceiver == CAN_ERR_TRX);
static_assert(error_class::kNoAck == CAN_ERR_ACK);
static_assert(error_class::kBusOff == CAN_ERR_BUSOFF);
static_assert(error_class::kBusError == CAN_ERR_BUSERROR);
static_assert(error_class::kRestarted == CAN_ERR_RESTARTED);
static_assert(error_class::kAll == CAN_ERR_MASK);
static_assert(controller_problem::kRxOverflow == CAN_ERR_CRTL_RX_OVERFLOW);
static_assert(controller_problem::kTxOverflow == CAN_ERR_CRTL_TX_OVERFLOW);
static_assert(controller_problem::kRxWarning == CAN_ERR_CRTL_RX_WARNING);
static_assert(controller_problem::kTxWarning == CAN_ERR_CRTL_TX_WARNING);
static_assert(controller_problem::kRxPassive == CAN_ERR_CRTL_RX_PASSIVE);
static_assert(controller_problem::kTxPassive == CAN_ERR_CRTL_TX_PASSIVE);
static_assert(controller_problem::kActive == CAN_ERR_CRTL_ACTIVE);
static_assert(kCanEffFlag == CAN_EFF_FLAG && kCanRtrFlag == CAN_RTR_FLAG && kCanErrFlag == CAN_ERR_FLAG);
static_assert(kMaxKernelFilters == CAN_RAW_FILTER_MAX);
static_assert(kMaxStandardId == CAN_SFF_MASK && kMaxExtendedId == CAN_EFF_MASK);
#ifdef CAN_ERR_CNT
static_assert(error_class::kCounters == CAN_ERR_CNT);
#endif

namespace {

Status status_from_errno(int e) {
  switch (e) {
    case EAFNOSUPPORT:
    case EPROTONOSUPPORT:
    case ESOCKTNOSUPPORT:
      return Status::kNotSupported;
    case ENODEV:
    case ENXIO:
      return Status::kNoSuchInterface;
    case EPERM:
    case EACCES:
      return Status::kPermissionDenied;
    case ENETDOWN:
      return Status::kLinkDown;
    default:
      return Status::kIoError;
  }
}

timespec to_timespec(Nanos d) {
  const std::int64_t ns = std::max<std::int64_t>(d, 0);
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / 1000000000);
  ts.tv_nsec = static_cast<long>(ns % 1000000000);
  return ts;
}

// Waits for `events` on fd up to `timeout`; returns poll's revents (0 on timeout).
short wait_for(int fd, short events, Nanos timeout) {
  pollfd p{fd, events, 0};
  const timespec ts = to_timespec(timeout);
  const int r = ::ppoll(&p, 1, &ts, nullptr);
  return r > 0 ? p.revents : 0;
}

bool interface_gone(int e) { return e == ENODEV || e == ENXIO; }

}  // namespace

SocketCanBus::SocketCanBus(SocketCanOptions options) : options_(std::move(options)) {}

SocketCanBus::~SocketCanBus() { close(); }

void SocketCanBus::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  ifindex_ = 0;
  mtu_ = 0;
  fd_enabled_ = false;
}

Status SocketCanBus::open() {
  if (options_.interface.empty() || options_.interface.size() >= IFNAMSIZ) return Status::kInvalidArgument;
  if (options_.filters.size() > kMaxKernelFilters) return Status::kInvalidArgument;
  close();
  link_down_ = false;
  needs_rebind_ = false;
  return create_and_bind();
}

Status SocketCanBus::create_and_bind() {
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) return status_from_errno(errno);
  fd_ = fd;
  last_drop_count_ = 0;
  auto fail = [this](Status s) {
    close();
    return s;
  };

  ifreq ifr{};
  std::memcpy(ifr.ifr_name, options_.interface.data(), options_.interface.size());
  if (::ioctl(fd_, SIOCGIFINDEX, &ifr) < 0) return fail(errno == ENODEV ? Status::kNoSuchInterface : status_from_errno(errno));
  ifindex_ = ifr.ifr_ifindex;

  if (const Status s = apply_filters(); s != Status::kOk) return fail(s);
  const can_err_mask_t err_mask = options_.error_mask & CAN_ERR_MASK;
  if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof(err_mask)) < 0) {
    return fail(status_from_errno(errno));
  }
  const int own = options_.receive_own ? 1 : 0;
  if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &own, sizeof(own)) < 0) {
    return fail(status_from_errno(errno));
  }
  // CAN_RAW_LOOPBACK is left at its default (on), deliberately.
  const int on = 1;
  if (::setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof(on)) < 0 &&
      ::setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMP, &on, sizeof(on)) < 0) {
    return fail(status_from_errno(errno));
  }
  if (::setsockopt(fd_, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof(on)) < 0) return fail(status_from_errno(errno));
  if (options_.receive_buffer_bytes > 0 &&
      ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &options_.receive_buffer_bytes, sizeof(int)) < 0) {
    return fail(status_from_errno(errno));
  }
  if (options_.send_buffer_bytes > 0 &&
      ::setsockopt(fd_, SOL_SOCKET, SO_SNDBUF, &options_.send_buffer_bytes, sizeof(int)) < 0) {
    return fail(status_from_errno(errno));
  }

  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifindex_;
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) < 0) {
    return fail(interface_gone(errno) ? Status::kNoSuchInterface : status_from_errno(errno));
  }
  needs_rebind_ = false;
  // MTU, FD mode and IFF_UP. A down interface leaves the socket bound and reports
  // LinkDown on first use.
  link_down_ = true;
  const Status s = refresh_interface();
  if (s != Status::kOk && s != Status::kLinkDown) return fail(s);
  return Status::kOk;
}

Status SocketCanBus::apply_filters() {
  if (options_.filters.size() > kMaxKernelFilters) return Status::kInvalidArgument;
  can_filter kernel[kMaxKernelFilters];
  std::size_t n = 0;
  if (options_.filters.empty()) {
    kernel[n++] = can_filter{0, 0};  // the kernel default: everything
  } else {
    for (const CanFilter& f : options_.filters) kernel[n++] = can_filter{f.can_id, f.can_mask};
  }
  if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, kernel, static_cast<socklen_t>(n * sizeof(can_filter))) < 0) {
    return status_from_errno(errno);
  }
  return Status::kOk;
}

Status SocketCanBus::set_filters(std::span<const CanFilter> filters) {
  if (filters.size() > kMaxKernelFilters) return Status::kInvalidArgument;
  options_.filters.assign(filters.begin(), filters.end());
  if (fd_ < 0) return Status::kOk;  // applied at the next open/rebind
  return apply_filters();
}

Status SocketCanBus::refresh_interface() {
  ifreq ifr{};
  std::memcpy(ifr.ifr_name, options_.interface.data(), options_.interface.size());
  if (::ioctl(fd_, SIOCGIFINDEX, &ifr) < 0) {
    if (errno == ENODEV) {
      note_link_down(true);
      return Status::kLinkDown;
    }
    return status_from_errno(errno);
  }
  if (ifr.ifr_ifindex != ifindex_ || needs_rebind_) {
    // The interface was deleted and created again: the old binding is dead.
    needs_rebind_ = true;  // stays set if the new socket cannot be made; ensure_ready() retries
    close();
    ++stats_.rebinds;
    return create_and_bind() == Status::kOk ? (link_down_ ? Status::kLinkDown : Status::kOk) : Status::kLinkDown;
  }
  if (::ioctl(fd_, SIOCGIFFLAGS, &ifr) < 0) return status_from_errno(errno);
  if ((ifr.ifr_flags & IFF_UP) == 0) {
    if (!link_down_) ++stats_.link_down_events;
    link_down_ = true;
    return Status::kLinkDown;
  }
  // Up. The MTU can only change while the link is down, so it is read here.
  if (::ioctl(fd_, SIOCGIFMTU, &ifr) < 0) return status_from_errno(errno);
  mtu_ = ifr.ifr_mtu;
  const int want_fd = (options_.enable_fd && mtu_ == static_cast<int>(CANFD_MTU)) ? 1 : 0;
  if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &want_fd, sizeof(want_fd)) < 0) {
    if (errno != ENOPROTOOPT) return status_from_errno(errno);
    fd_enabled_ = false;  // kernel without FD support
  } else {
    fd_enabled_ = want_fd != 0;
  }
  link_down_ = false;
  return Status::kOk;
}

Status SocketCanBus::ensure_ready() {
  if (fd_ < 0) {
    if (!needs_rebind_) return Status::kNotOpen;
    // The interface vanished while we were bound: try to find it again.
    const Status s = create_and_bind();
    if (s == Status::kOk) ++stats_.rebinds;
    if (s == Status::kNoSuchInterface) needs_rebind_ = true;
    return s == Status::kOk ? (link_down_ ? Status::kLinkDown : Status::kOk)
                           : (s == Status::kNoSuchInterface ? Status::kLinkDown : s);
  }
  if (!link_down_ && !needs_rebind_) return Status::kOk;
  return refresh_interface();
}

void SocketCanBus::note_link_down(bool gone) {
  if (!link_down_) ++stats_.link_down_events;
  link_down_ = true;
  if (gone) needs_rebind_ = true;
}

Status SocketCanBus::send(const CanFrame& frame) {
  auto fail = [this](Status s) {
    ++stats_.tx_failures;
    return s;
  };
  if (frame.is_error()) return fail(Status::kInvalidFrame);
  if (const Status s = ensure_ready(); s != Status::kOk) return fail(s);
  if (frame.is_fd() && !fd_enabled_) return fail(Status::kFdNotSupported);

  canfd_frame buffer{};  // a can_frame is a prefix-compatible view of it
  buffer.can_id = kernel_can_id(frame);
  std::size_t bytes = CAN_MTU;
  if (frame.is_fd()) {
    bytes = CANFD_MTU;
    buffer.len = static_cast<__u8>(frame.size());
    const FdFlags flags = frame.fd_flags();
    buffer.flags = static_cast<__u8>((flags.bit_rate_switch ? CANFD_BRS : 0) | (flags.error_state_indicator ? CANFD_ESI : 0));
  } else {
    buffer.len = frame.is_remote() ? frame.remote_dlc() : static_cast<__u8>(frame.size());
  }
  std::copy(frame.data().begin(), frame.data().end(), buffer.data);

  const Nanos deadline = add_saturating(monotonic_now(), options_.send_timeout);
  for (;;) {
    const ssize_t n = ::send(fd_, &buffer, bytes, MSG_DONTWAIT);
    if (n == static_cast<ssize_t>(bytes)) {
      ++stats_.tx_frames;
      return Status::kOk;
    }
    if (n >= 0) return fail(Status::kIoError);  // a raw CAN socket never writes partially
    const int e = errno;
    if (e == EINTR) continue;
    if (e == ENOBUFS || e == EAGAIN || e == EWOULDBLOCK) {
      const Nanos remaining = deadline - monotonic_now();
      if (remaining <= Nanos{0}) {
        return fail(state_ == ControllerState::BusOff ? Status::kBusOff : Status::kNoBuffers);
      }
      ++stats_.tx_retries;
      if (e == ENOBUFS) {
        // The device queue is full; POLLOUT would report writable at once, so back off briefly.
        const timespec pause = to_timespec(std::min(remaining, microseconds(100)));
        ::nanosleep(&pause, nullptr);
      } else {
        (void)wait_for(fd_, POLLOUT, remaining);
      }
      continue;
    }
    if (e == ENETDOWN) {
      note_link_down(false);
      return fail(Status::kLinkDown);
    }
    if (interface_gone(e)) {
      note_link_down(true);
      return fail(Status::kLinkDown);
    }
    if (e == EINVAL && frame.is_fd()) {
      // The MTU changed under us (classic now): re-read it rather than fail obscurely.
      ifreq ifr{};
      std::memcpy(ifr.ifr_name, options_.interface.data(), options_.interface.size());
      if (::ioctl(fd_, SIOCGIFMTU, &ifr) == 0 && ifr.ifr_mtu != static_cast<int>(CANFD_MTU)) {
        mtu_ = ifr.ifr_mtu;
        fd_enabled_ = false;
        return fail(Status::kFdNotSupported);
      }
      return fail(Status::kInvalidFrame);
    }
    return fail(status_from_errno(e));
  }
}

Status SocketCanBus::receive(ReceivedFrame& out, Nanos timeout) {
  const Nanos deadline = add_saturating(monotonic_now(), std::max(timeout, Nanos{0}));
  canfd_frame buffer{};
  alignas(cmsghdr) unsigned char control[CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(timeval)) +
                                         CMSG_SPACE(sizeof(std::uint32_t)) + 64];
  for (;;) {
    if (const Status s = ensure_ready(); s != Status::kOk) return s;
    iovec iov{&buffer, sizeof(buffer)};
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof(control);
    const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
    if (n >= 0) return decode_received(&buffer, static_cast<long>(n), &msg, out);
    const int e = errno;
    if (e == EINTR) continue;
    if (e == EAGAIN || e == EWOULDBLOCK) {
      if (timeout <= Nanos{0}) return Status::kWouldBlock;
      const Nanos remaining = deadline - monotonic_now();
      if (remaining <= Nanos{0}) return Status::kTimeout;
      (void)wait_for(fd_, POLLIN, remaining);  // POLLERR (link down) also wakes us; recvmsg reports it
      continue;
    }
    if (e == ENETDOWN) {
      note_link_down(false);
      return Status::kLinkDown;
    }
    if (interface_gone(e)) {
      note_link_down(true);
      return Status::kLinkDown;
    }
    return status_from_errno(e);
  }
}

Status SocketCanBus::decode_received(const void* raw, long bytes, const void* header, ReceivedFrame& out) {
  const auto* msg = static_cast<const msghdr*>(header);
  bool have_stamp = false;
  Nanos stamp{};
  for (cmsghdr* c = CMSG_FIRSTHDR(const_cast<msghdr*>(msg)); c != nullptr;
       c = CMSG_NXTHDR(const_cast<msghdr*>(msg), c)) {
    if (c->cmsg_level != SOL_SOCKET) continue;
    if (c->cmsg_type == SCM_TIMESTAMPNS) {
      timespec ts;
      std::memcpy(&ts, CMSG_DATA(c), sizeof(ts));
      stamp = Nanos(static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec);
      have_stamp = true;
    } else if (c->cmsg_type == SCM_TIMESTAMP) {
      timeval tv;
      std::memcpy(&tv, CMSG_DATA(c), sizeof(tv));
      stamp = Nanos(static_cast<std::int64_t>(tv.tv_sec) * 1000000000 +
                                    static_cast<std::int64_t>(tv.tv_usec) * 1000);
      have_stamp = true;
    } else if (c->cmsg_type == SO_RXQ_OVFL) {
      std::uint32_t drops;
      std::memcpy(&drops, CMSG_DATA(c), sizeof(drops));
      stats_.rx_dropped += static_cast<std::uint32_t>(drops - last_drop_count_);  // wraps like the kernel counter
      last_drop_count_ = drops;
    }
  }

  const auto* fdf = static_cast<const canfd_frame*>(raw);
  Result<CanFrame, Status> frame = Status::kInvalidFrame;
  if (bytes == static_cast<long>(CAN_MTU)) {
    const auto* cf = static_cast<const can_frame*>(raw);
    const std::uint32_t word = cf->can_id;
    if (word & CAN_ERR_FLAG) {
      frame = CanFrame::error(word & CAN_ERR_MASK, std::span<const std::uint8_t>(cf->data, std::min<std::size_t>(cf->len, 8)));
    } else {
      const IdFormat format = (word & CAN_EFF_FLAG) ? IdFormat::Extended : IdFormat::Standard;
      const std::uint32_t id = word & ((word & CAN_EFF_FLAG) ? CAN_EFF_MASK : CAN_SFF_MASK);
      if (word & CAN_RTR_FLAG) {
        frame = CanFrame::remote(id, cf->len, format);
      } else {
        frame = CanFrame::classic(id, std::span<const std::uint8_t>(cf->data, cf->len), format);
      }
    }
  } else if (bytes == static_cast<long>(CANFD_MTU)) {
    const std::uint32_t word = fdf->can_id;
    if ((word & (CAN_ERR_FLAG | CAN_RTR_FLAG)) == 0 && fdf->len <= CANFD_MAX_DLEN) {
      const IdFormat format = (word & CAN_EFF_FLAG) ? IdFormat::Extended : IdFormat::Standard;
      const std::uint32_t id = word & ((word & CAN_EFF_FLAG) ? CAN_EFF_MASK : CAN_SFF_MASK);
      frame = CanFrame::fd(id, std::span<const std::uint8_t>(fdf->data, fdf->len), format,
                           FdFlags{(fdf->flags & CANFD_BRS) != 0, (fdf->flags & CANFD_ESI) != 0});
    }
  }
  if (!frame.ok()) {
    ++stats_.rx_invalid;  // wrong read size, DLC > 8 on classic, or a length FD does not allow
    return Status::kInvalidFrame;
  }

  out.frame = frame.value();
  if (have_stamp) {
    out.timestamp = to_monotonic(stamp);
  } else {
    out.timestamp = monotonic_now();
    ++stats_.rx_missing_timestamp;
  }
  if (out.frame.is_error()) return account_error_frame(out.frame, stats_, state_);
  ++stats_.rx_frames;
  return Status::kOk;
}

std::string describe_open_failure(const std::string& interface, Status s) {
  const std::string hint = s == Status::kNotSupported     ? " (this kernel has no SocketCAN: use tools/with-vcan)"
                           : s == Status::kNoSuchInterface ? " (create it: tools/vcan-up " + interface + ")"
                                                           : "";
  return "cannot open " + interface + ": " + std::string(to_string(s)) + hint;
}

}  // namespace ilc::hal
