// SocketCAN raw-socket backend (Linux only; built only when CMAKE_SYSTEM_NAME is Linux).
//
//  - PF_CAN / SOCK_RAW / CAN_RAW, non-blocking, bound to one interface by name.
//  - CAN FD is enabled (CAN_RAW_FD_FRAMES) when the interface MTU is CANFD_MTU (72);
//    sending FD on a classic interface returns FdNotSupported (never EINVAL).
//  - Kernel acceptance filters (CAN_RAW_FILTER, at most 512) for the ids the node
//    consumes; error frames selected by CAN_RAW_ERR_FILTER and classified.
//  - CAN_RAW_LOOPBACK is never touched (it stays on: on vcan nothing would be
//    delivered to other sockets otherwise). There is deliberately no option for it.
//  - Receive timestamps from SO_TIMESTAMPNS (SO_TIMESTAMP as fallback) via recvmsg,
//    converted from realtime to the monotonic clock; SO_RXQ_OVFL drop counts.
//  - ENOBUFS / EAGAIN on send are retried until the send deadline and counted,
//    never treated as fatal. ENETDOWN / ENODEV are reported as LinkDown; on the next
//    call the interface is re-resolved (ifindex, IFF_UP, MTU) and the socket rebound
//    if the interface was re-created. The object stays usable throughout.
//  - Every read is checked to be exactly CAN_MTU or CANFD_MTU bytes.
//
// One SocketCanBus is used by one thread at a time (no internal locking); use one
// object per thread. Nothing on the frame path allocates.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "ilc/hal/can_bus.hpp"
#include "ilc/hal/can_filter.hpp"

namespace ilc::hal {

struct SocketCanOptions {
  std::string interface = "vcan0";
  std::vector<CanFilter> filters;               // empty = receive every frame
  std::uint32_t error_mask = error_class::kAll;  // CAN_RAW_ERR_FILTER; 0 = no error frames
  bool receive_own = false;                     // CAN_RAW_RECV_OWN_MSGS
  bool enable_fd = true;                        // use FD when the interface MTU allows it
  Nanos send_timeout = milliseconds(5);  // how long ENOBUFS/EAGAIN is retried
  int receive_buffer_bytes = 0;                 // SO_RCVBUF; 0 = kernel default
  int send_buffer_bytes = 0;                    // SO_SNDBUF; 0 = kernel default
};

class SocketCanBus final : public CanBus {
 public:
  explicit SocketCanBus(SocketCanOptions options);
  ~SocketCanBus();

  // Creates and binds the socket. Errors: NotSupported (no SocketCAN in this
  // kernel), NoSuchInterface, InvalidArgument (empty/too long name, > 512 filters),
  // PermissionDenied, IoError. A down interface is not an error here: the first
  // send/receive reports LinkDown.
  [[nodiscard]] Status open();
  void close();
  [[nodiscard]] bool is_open() const { return fd_ >= 0; }

  Status send(const CanFrame& frame) override;
  Status receive(ReceivedFrame& out, Nanos timeout) override;
  [[nodiscard]] BusStatistics statistics() const override { return stats_; }
  [[nodiscard]] ControllerState controller_state() const override { return state_; }
  [[nodiscard]] bool fd_enabled() const override { return fd_enabled_; }
  [[nodiscard]] std::string_view name() const override { return options_.interface; }

  // Replaces the kernel filters (setsockopt CAN_RAW_FILTER). Empty = all frames.
  Status set_filters(std::span<const CanFilter> filters);

  [[nodiscard]] int interface_index() const { return ifindex_; }
  [[nodiscard]] int interface_mtu() const { return mtu_; }
  // The raw descriptor, for poll()-based loops over several buses.
  [[nodiscard]] int native_handle() const { return fd_; }

 private:
  Status create_and_bind();
  Status apply_filters();
  Status refresh_interface();      // ifindex, IFF_UP, MTU, FD mode; rebinds when needed
  Status ensure_ready();           // re-checks after LinkDown before using the socket
  void note_link_down(bool interface_gone);
  Status decode_received(const void* buffer, long bytes, const void* msg_header, ReceivedFrame& out);

  SocketCanOptions options_;
  int fd_ = -1;
  int ifindex_ = 0;
  int mtu_ = 0;
  bool fd_enabled_ = false;
  bool link_down_ = false;      // last operation saw ENETDOWN/ENODEV or IFF_UP clear
  bool needs_rebind_ = false;   // interface vanished or was re-created
  std::uint32_t last_drop_count_ = 0;
  BusStatistics stats_{};
  ControllerState state_ = ControllerState::ErrorActive;
};

// Why `interface` could not be opened, for a program's one-line error:
// "cannot open IFACE: reason", with what to do when the kernel has no
// SocketCAN (tools/with-vcan runs the command in the vcan VM) or the interface
// does not exist (tools/vcan-up creates a vcan one).
std::string describe_open_failure(const std::string& interface, Status s);

}  // namespace ilc::hal
