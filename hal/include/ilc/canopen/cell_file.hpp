// The cell file: which devices the master expects at the cell's node ids and
// what it writes to them over SDO at bring-up (after the NMT reset, before
// the start), as text a person edits for a real cell. Hosted (std::string);
// the result is a MasterConfig whose boot configuration (boot_configuration.hpp)
// the portable master runs. The format, by example (hal/cells/ilc-sim.cell is
// the one for ilc-sim; docs/can.md, "Running with real drives", gives every key):
//
//   # comment (also ';'); blank lines are ignored; keys are unique per section
//   [cell]
//   layout = standard             # the drives' PDOs: standard (CiA 402, mapped at boot: the
//                                 # default) or project (the counter layout, as after a reset)
//   heartbeat_ms = 50             # the master's own heartbeat (0x77F)
//   slave_timeout_ms = 150        # the master's consumer time for every slave
//   sdo_timeout_ms = 200          # per SDO transfer (retried as the NMT steps are)
//   sync_window_us = 10000        # standard layout: a drive TPDO counts for its SYNC only within this
//                                 # after it (0 or absent: until the reply budget ends)
//   [drive 1]                     # drives 1..6: node = joint, all six required
//   device_type = 0x00020192      # checked: 0x1000 (upload, must be equal)
//   vendor_id = 0 / product_code = 1 / revision = 0x10000   # checked: 0x1018:1..3
//   heartbeat_ms = 50             # written: 0x1017
//   master_timeout_ms = 150       # written: 0x1016:1 = 0x7F << 16 | ms (0: no supervision)
//   rpdo_timeout_ms = 60          # written: 0x1400:5 (the RPDO event timer; 0: off)
//   abort_connection = fault      # written: 0x6007 (none | fault | disable-voltage | quick-stop)
//   mode = csv                    # written: 0x6060 = 9 (cyclic synchronous velocity; the only mode)
//   interpolation_period_ms = 20  # written: 0x60C2:1 = ms, 0x60C2:2 = -3
//   sync_counter_overflow = 240   # written: 0x1019 (before cycle_period_us: CiA 301 refuses it after)
//   cycle_period_us = 20000       # written: 0x1006
//   sync_window_us = 10000        # written: 0x1007
//   counts_per_rad = 1000000      # the drive's 0x6064 counts per rad of the joint (standard layout;
//                                 # absent: 1e6, the project's 1e-6 rad); not written
//   velocity_counts_per_rad_s = 1000000  # 0x60FF counts per rad/s (absent: counts_per_rad, per second)
//   write = 0x2000:1 u8 5         # any further write: index:sub type value (u8 i8 u16 i16 u32 i32)
//   expect = 0x6502:0 u32 0x100   # any further check
//   [camera]                      # node 0x10, required: the identity keys, heartbeat_ms, write, expect
//   [camera2]                     # node 0x12, optional, the same keys as [camera]: present, the cell
//                                 # has two cameras (the master brings up, supervises and collects
//                                 # 0x12 too: MasterConfig::cameras = 2); absent, one camera
// Per node the checks come first (the right device), then the writes in the
// file's order, then (layout = standard, drives) the CiA 301 remapping of RPDO1
// to controlword 0x6040 + target velocity 0x60FF and of TPDO1 to statusword
// 0x6041 + position actual 0x6064; nodes in the order drive 1..6, camera,
// camera2. hal/cells/ilc-sim-two-cameras.cell is ilc-sim.cell with [camera2].
#pragma once

#include <string>
#include <string_view>

#include "ilc/canopen/master.hpp"

namespace ilc::canopen {

struct CellFile {
  MasterConfig master;  // the cell's slaves (with the world node if asked for; master.cameras: 1, or 2
                        // with [camera2]) and the boot steps
  std::string error;    // empty when the file was accepted; else "line N: what is wrong"
  [[nodiscard]] bool ok() const { return error.empty(); }
};

// `with_world_node` adds the simulator's world node 0x11 to the slaves (it has
// no dictionary: nothing is written to it).
[[nodiscard]] CellFile parse_cell_file(std::string_view text, bool with_world_node);
// Reads and parses `path`; a file that cannot be read is an error too.
[[nodiscard]] CellFile load_cell_file(const std::string& path, bool with_world_node);

}  // namespace ilc::canopen
