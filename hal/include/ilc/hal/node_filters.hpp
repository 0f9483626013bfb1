// The kernel acceptance filters for what each node role consumes, so a node's
// socket (or LoopbackBus endpoint) only wakes for its own traffic.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "ilc/hal/can_filter.hpp"
#include "ilc/hal/result.hpp"
#include "ilc/hal/status.hpp"

namespace ilc::hal {

enum class NodeRole : std::uint8_t { Drive, Camera, World, Master };

// Fixed-capacity list (no allocation).
struct FilterList {
  static constexpr std::size_t kCapacity = 16;
  std::array<CanFilter, kCapacity> items{};
  std::size_t count = 0;
  [[nodiscard]] std::span<const CanFilter> view() const { return {items.data(), count}; }
  // Appends `f`; kInvalidArgument, and the list unchanged, when it is full (a
  // node would otherwise lose some of its traffic without anybody knowing).
  [[nodiscard]] Status add(CanFilter f) {
    if (count >= items.size()) return Status::kInvalidArgument;
    items[count++] = f;
    return Status::kOk;
  }
};

// Drive n:  NMT, SYNC, its RPDO1 (0x200+n), the master heartbeat, its SDO requests (0x600+n).
// Camera:   NMT, SYNC, the master heartbeat, its SDO requests (0x610; `node` 0x12, the
//           second camera: 0x612).
// World:    NMT, SYNC, trial control (0x211), the master heartbeat.
// Master:   drive TPDO1s, camera TPDO1..4 (and the FD frame; with `cameras` = 2
//           also the second camera's 0x192..0x492: then TPDO p of both cameras
//           in one filter, 0x190 + 0x100 p with bit 1 free), trial status, every
//           heartbeat (0x700-0x77F), every EMCY (0x081-0x0FF) and every SDO
//           response (0x580-0x5FF).
// `node` is only used for Drive and Camera (0 there: the first camera),
// `cameras` only for Master. kInvalidArgument if the list cannot hold them (a
// programming error here, reported rather than hidden).
[[nodiscard]] Result<FilterList, Status> consumed_filters(NodeRole role, std::uint8_t node = 0,
                                                         std::size_t cameras = 1);

// What a process that runs the whole simulated cell (drives 1..6, the camera
// (with `cameras` = 2 both) and, with world_node, the world node) on one socket
// consumes: NMT, SYNC, the master heartbeat, the six drive RPDOs, the SDO
// requests of the drives and the cameras and trial control.
[[nodiscard]] Result<FilterList, Status> cell_filters(bool world_node, std::size_t cameras = 1);

}  // namespace ilc::hal
