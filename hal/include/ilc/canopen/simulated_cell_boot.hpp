// The boot configuration of the simulated cell as constant data, for a master
// without a file system (the firmware images): the steps hal/cells/ilc-sim.cell
// gives with its `layout = standard` read as `project` (the firmware keeps the
// project PDO layout, so none of the file's remapping steps), in its order
// (tests/canopen/test_cell_file.cpp checks that the two are equal). Each drive:
// device type and identity checked, then 0x1017 = 50 ms, 0x1016:1 = master
// 0x7F / 150 ms, 0x1400:5 = 60 ms, 0x6007 = 1 (fault), 0x6060 = 9, 0x60C2 =
// 20 x 10^-3 s, 0x1019 = 240, 0x1006 = 20 ms, 0x1007 = 10 ms; the camera:
// device type, identity, 0x1017 = 50 ms; with `cameras` = 2 the second camera
// (0x12) the same after it (hal/cells/ilc-sim-two-cameras.cell).
#pragma once

#include <cstddef>

#include "ilc/canopen/boot_configuration.hpp"
#include "ilc/canopen/camera_dictionary.hpp"
#include "ilc/canopen/drive_dictionary.hpp"
#include "ilc/hal/dictionary.hpp"

namespace ilc::canopen {

[[nodiscard]] constexpr BootConfiguration simulated_cell_boot(std::size_t cameras = 1) noexcept {
  namespace d = hal::dict;
  BootConfiguration b;
  constexpr std::uint32_t kHeartbeatMs = d::kHeartbeatPeriod / hal::milliseconds(1);
  for (std::uint8_t n = d::kFirstDriveNode; n <= d::kLastDriveNode; ++n) {
    b.expect(n, 0x1000, 0, 4, drive_od::kDeviceType);
    b.expect(n, 0x1018, 1, 4, drive_od::kIdentity.vendor_id);
    b.expect(n, 0x1018, 2, 4, drive_od::kIdentity.product_code);
    b.write(n, 0x1017, 0, 2, kHeartbeatMs);
    b.write(n, 0x1016, 1, 4,
            std::uint32_t{d::kMasterNode} << 16 | static_cast<std::uint32_t>(d::kHeartbeatTimeout / hal::milliseconds(1)));
    b.write(n, 0x1400, 5, 2, static_cast<std::uint32_t>(d::kRpdoTimeout / hal::milliseconds(1)));
    b.write(n, 0x6007, 0, 2, static_cast<std::uint32_t>(drive_od::kAbortFault));
    b.write(n, 0x6060, 0, 1, static_cast<std::uint32_t>(drive_od::kModeCyclicSynchronousVelocity));
    b.write(n, 0x60C2, 1, 1, static_cast<std::uint32_t>(d::kControlPeriod / hal::milliseconds(1)));
    b.write(n, 0x60C2, 2, 1, 0xFD);  // 10^-3 s (INTEGER8 -3)
    b.write(n, 0x1019, 0, 1, drive_od::kSyncCounterOverflow);
    b.write(n, 0x1006, 0, 4, static_cast<std::uint32_t>(d::kControlPeriod / hal::microseconds(1)));
    b.write(n, 0x1007, 0, 4, static_cast<std::uint32_t>(d::kControlPeriod / hal::microseconds(1) / 2));
  }
  for (std::size_t c = 0; c < cameras && c < d::kMaxCameras; ++c) {
    const std::uint8_t n = d::camera_node(c);
    b.expect(n, 0x1000, 0, 4, camera_od::kDeviceType);
    b.expect(n, 0x1018, 1, 4, camera_od::kIdentity.vendor_id);
    b.expect(n, 0x1018, 2, 4, camera_od::kIdentity.product_code);
    b.write(n, 0x1017, 0, 2, kHeartbeatMs);
  }
  return b;
}

}  // namespace ilc::canopen
