// The bus interface every backend implements (SocketCanBus, LoopbackBus,
// StaticMedium's endpoints) and the wrappers that stand between a node and its backend (a
// candump logger, a co-simulation): one virtual call per send() or receive(),
// plus one per wrapper. The CANopen master and slaves (ilc/canopen) call no
// other virtual function per frame.
//
// Objects are never deleted through this interface (the destructor is
// protected and not virtual): a virtual destructor would make every vtable
// reference operator delete, which a bare-metal image without a heap must not
// link.
#pragma once

#include <string_view>

#include "ilc/hal/bus_statistics.hpp"
#include "ilc/hal/can_frame.hpp"
#include "ilc/hal/error_frame.hpp"
#include "ilc/hal/status.hpp"
#include "ilc/hal/time.hpp"

namespace ilc::hal {

struct ReceivedFrame {
  CanFrame frame;
  Nanos timestamp;  // arrival on the loop's monotonic clock
};

class CanBus {
 public:
  CanBus(const CanBus&) = delete;
  CanBus& operator=(const CanBus&) = delete;

  // Queues one frame for transmission. Ok, or: LinkDown, BusOff, NoBuffers (the
  // send deadline passed while the queue stayed full), FdNotSupported, InvalidFrame
  // (error frames cannot be sent), NotOpen, IoError. Never permanently fatal: the
  // same object can be used again after any of them.
  [[nodiscard]] virtual Status send(const CanFrame& frame) = 0;

  // Waits up to `timeout` for one frame (0 = do not wait).
  //   Ok          a data/remote frame is in `out`;
  //   ErrorFrame  an error frame is in `out` (counted, controller state updated);
  //   BusOff      a bus-off error frame is in `out`;
  //   WouldBlock  timeout 0 and nothing queued;  Timeout  nothing within timeout;
  //   LinkDown, InvalidFrame (a malformed read was discarded), NotOpen, IoError.
  // `out` is only written when the status is Ok, ErrorFrame or BusOff.
  [[nodiscard]] virtual Status receive(ReceivedFrame& out, Nanos timeout) = 0;

  [[nodiscard]] virtual BusStatistics statistics() const = 0;
  // Controller state as learned from error frames (ErrorActive until told otherwise).
  [[nodiscard]] virtual ControllerState controller_state() const = 0;
  // True when this bus accepts CAN FD frames right now.
  [[nodiscard]] virtual bool fd_enabled() const = 0;
  [[nodiscard]] virtual std::string_view name() const = 0;

 protected:
  CanBus() = default;
  ~CanBus() = default;
};

}  // namespace ilc::hal
