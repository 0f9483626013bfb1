// Collects the TPDOs answering one SYNC: the six drives' feedback and the
// camera's four points (or its FD frame); in a two-camera cell (set_cameras(2))
// both cameras' points, and the collection is complete only when each camera
// has sent all four for this SYNC (the second camera's COB-IDs are otherwise
// no PDO of the cell: kNotAPdo). In the project layout every PDO
// carries the counter it answers; a PDO of another SYNC (late, early), a
// second one of a node for the same SYNC, or a malformed one is rejected with
// its reason and does not disturb what was gathered. In the standard layout
// (pdo_layout.hpp) the drives' TPDOs carry no counter: one counts for the SYNC
// whose reception window it was received in, by its receive time: from the
// SYNC's send time until the synchronous window (set_window, CiA 301 0x1007;
// 0: none) has passed, and while the collection is open (until end(), at the
// latest the reply budget); a TPDO received outside it is rejected
// (kOutsideWindow). With a window shorter than the SYNC period, and drives
// that do not send after it (their own 0x1007), no late answer can be taken
// for the next SYNC's. The drives' positions are scaled by their units.
#pragma once

#include <array>
#include <cstdint>

#include "ilc/canopen/pdo_layout.hpp"
#include "ilc/hal/camera_feature_assembler.hpp"
#include "ilc/hal/can_bus.hpp"
#include "ilc/hal/cia402_pdo_codec.hpp"
#include "ilc/hal/dictionary.hpp"
#include "ilc/hal/message_id.hpp"
#include "ilc/hal/sync_counter.hpp"

namespace ilc::canopen {

using hal::Nanos;

enum class PdoVerdict : std::uint8_t {
  kTaken,      // belongs to this cycle and was new
  kStale,      // answers another SYNC (its counter says so)
  kOutsideWindow,  // standard layout: received outside the SYNC's reception window
  kDuplicate,  // this node/point was already received for this SYNC
  kMalformed,  // a dictionary id whose payload does not decode
  kNotAPdo,    // not a drive feedback / camera frame
};

class PdoCollector {
 public:
  static constexpr std::size_t kDrives = hal::dict::kDriveCount;
  static constexpr std::uint8_t kAllDrives = (1U << kDrives) - 1U;

  void set_layout(PdoLayout layout) noexcept { layout_ = layout; }
  void set_units(const std::array<hal::Cia402Units, kDrives>& units) noexcept { units_ = units; }
  // The synchronous window after the SYNC (0: until end()).
  void set_window(Nanos window) noexcept { window_ = window; }
  // The cameras whose points a cycle needs: 1 (node 0x10) or 2 (also 0x12);
  // anything else is taken as the nearest of the two.
  void set_cameras(std::size_t cameras) noexcept {
    cameras_ = cameras < 1 ? 1 : cameras > hal::dict::kMaxCameras ? hal::dict::kMaxCameras : cameras;
  }
  [[nodiscard]] std::size_t cameras() const noexcept { return cameras_; }
  [[nodiscard]] Nanos window() const noexcept { return window_; }
  // The end of the current SYNC's window for the drives' TPDOs (kNever without
  // one, and in the project layout, whose counter needs none).
  [[nodiscard]] Nanos window_end() const noexcept {
    return window_ > 0 && layout_ == PdoLayout::kStandard ? hal::add_saturating(sent_at_, window_) : hal::kNever;
  }
  [[nodiscard]] PdoLayout layout() const noexcept { return layout_; }
  // Starts collecting the answers to SYNC `counter`, sent at `sent_at`.
  void begin(hal::SyncCounter counter, Nanos sent_at) noexcept;
  // Stops collecting: every PDO from now on is stale.
  void end() noexcept { active_ = false; }
  PdoVerdict accept(const hal::ReceivedFrame& rx, const hal::MessageId& id) noexcept;

  [[nodiscard]] bool active() const noexcept { return active_; }
  [[nodiscard]] bool complete() const noexcept { return drives_missing_ == 0 && cameras_complete(); }
  [[nodiscard]] std::uint8_t drives_missing() const noexcept { return drives_missing_; }  // bit j = joint j
  // Bit p = point p of camera `camera` (0-based) received for this SYNC.
  [[nodiscard]] std::uint8_t camera_received(std::size_t camera = 0) const noexcept {
    return camera_[camera].received_mask();
  }
  [[nodiscard]] hal::SyncCounter counter() const noexcept { return counter_; }
  [[nodiscard]] Nanos sent_at() const noexcept { return sent_at_; }
  // Receive time of the newest PDO taken (sent_at when none).
  [[nodiscard]] Nanos last_rx() const noexcept { return last_rx_; }

  // Valid once complete(). (The standard layout carries no velocity: zeros.)
  [[nodiscard]] const std::array<double, kDrives>& positions() const noexcept { return positions_; }
  [[nodiscard]] const std::array<double, kDrives>& velocities() const noexcept { return velocities_; }
  [[nodiscard]] const std::array<std::uint8_t, kDrives>& statuswords() const noexcept { return statuswords_; }
  [[nodiscard]] const hal::CameraFeatures& camera(std::size_t camera = 0) const noexcept {
    return camera_[camera].features();
  }

 private:
  PdoLayout layout_ = PdoLayout::kProject;
  std::array<hal::Cia402Units, kDrives> units_{};
  Nanos window_ = 0;
  bool active_ = false;
  hal::SyncCounter counter_{};
  Nanos sent_at_ = 0;
  Nanos last_rx_ = 0;
  std::uint8_t drives_missing_ = kAllDrives;
  std::array<double, kDrives> positions_{};
  std::array<double, kDrives> velocities_{};
  std::array<std::uint8_t, kDrives> statuswords_{};
  std::size_t cameras_ = 1;
  std::array<hal::CameraFeatureAssembler, hal::dict::kMaxCameras> camera_{hal::CameraFeatureAssembler(0),
                                                                          hal::CameraFeatureAssembler(1)};

  [[nodiscard]] bool cameras_complete() const noexcept {
    for (std::size_t c = 0; c < cameras_; ++c)
      if (!camera_[c].complete()) return false;
    return true;
  }
};

}  // namespace ilc::canopen
