// Checks a candump log (can-utils `candump -L` format) of the experiment's bus
// against the dictionary and the control cycle of docs/can.md:
//   - every line is a well-formed record and every frame decodes with its
//     dictionary codec (no malformed frame, no unknown COB-ID, no error frame);
//   - every SYNC is answered by every drive (TPDO1 0x181..0x186) and the camera
//     (0x190..0x490, or its FD frame; with two cameras also 0x192..0x492) with
//     that SYNC's counter, before the next SYNC;
//   - every SYNC gets the six set-points (0x201..0x206), each carrying the
//     counter of that SYNC, before the next SYNC (a set-point for another SYNC
//     is an error: it would take effect in the wrong cycle);
//   - heartbeats from every node (the world node 0x11 only when expected), the
//     controller (0x77F) included, optionally
//     with a largest allowed gap;
//   - no EMCY (unless allowed; an "error reset" 0x0000 is always fine).
// The same checks hold for the master's own log (ilc-train --log).
#pragma once

#include <array>
#include <cstdint>
#include <istream>
#include <string>
#include <vector>

#include "ilc/hal/dictionary.hpp"
#include "ilc/hal/time.hpp"

namespace ilc::canopen {

struct LogCheckOptions {
  hal::Nanos max_heartbeat_gap = hal::Nanos{0};  // zero: gaps are reported, not checked
  bool allow_emcy = false;
  bool require_setpoints = true;  // every SYNC must get its six set-points
  // The simulator's world node 0x11 is on the bus (its heartbeat is required).
  // false: a cell of six drives and a camera - a heartbeat of 0x11 or trial
  // control traffic is a problem.
  bool world_node = true;
  // Cameras on the bus: 1 (node 0x10), or 2 (also 0x12: its TPDOs answer every
  // SYNC and its heartbeat is required; with 1 its COB-IDs are unknown frames).
  std::size_t cameras = 1;
  // The drives' PDOs are the standard CiA 402 layout (cia402_pdo_codec.hpp): no
  // counter, so a feedback or set-point counts for the last SYNC before it.
  bool standard_layout = false;
  std::size_t max_problems = 20;  // problems kept with their line numbers (all are counted)
};

struct HeartbeatStats {
  std::uint64_t count = 0;
  bool boot_up = false;
  hal::Nanos max_gap = hal::Nanos{0};
  hal::Nanos last{};
};

struct LogCheckReport {
  std::size_t lines = 0;
  std::size_t records = 0;
  std::size_t malformed_lines = 0;
  std::size_t undecodable_frames = 0;
  std::size_t unknown_frames = 0;
  std::size_t error_frames = 0;
  std::size_t syncs = 0;
  std::size_t cycles_fully_answered = 0;
  std::size_t cycles_missing_replies = 0;
  std::size_t cycles_missing_setpoints = 0;
  std::size_t replies = 0;
  std::size_t replies_wrong_sync = 0;
  std::size_t replies_duplicate = 0;
  std::size_t setpoints = 0;
  std::size_t setpoints_wrong_sync = 0;
  std::size_t setpoints_duplicate = 0;
  std::size_t nmt = 0;
  std::size_t trial_control = 0;
  std::size_t trial_status = 0;
  std::size_t sdo = 0;          // SDO requests and responses (the master's configuration at bring-up)
  std::size_t emcy = 0;
  std::size_t emcy_errors = 0;  // EMCY other than 0x0000 error reset
  std::size_t timestamps_backwards = 0;
  std::size_t heartbeat_gaps_too_long = 0;
  std::array<HeartbeatStats, hal::dict::kMaxNodeId + 1> heartbeats{};
  std::vector<std::string> problems;  // "line 12: ..." (first max_problems)
  std::size_t problem_count = 0;

  [[nodiscard]] bool ok() const { return problem_count == 0; }
  [[nodiscard]] std::string summary() const;
};

LogCheckReport check_log(std::istream& in, const LogCheckOptions& options = {});

}  // namespace ilc::canopen
