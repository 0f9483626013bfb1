// The object dictionary of the camera (node 0x10, and the second camera 0x12
// of a two-camera cell: the same device) as a table: what an SDO client can
// read and write, and what hal/eds/ilc_servo_camera.eds describes (its COB-IDs
// relative to $NODEID, so for either node).
// The camera follows no CiA device profile (device type 0). Its four classic
// TPDOs carry image point p in manufacturer object 0x2100 + p: u and v
// (INTEGER24, 1e-9 m on the sensor), the SYNC counter answered and the point
// byte (bits 0-1 the index, bit 7 valid). The mapping is fixed (const). With
// --camera-fd the camera sends the one FD frame of docs/can.md instead, which
// these objects do not describe.
#pragma once

#include <array>
#include <initializer_list>

#include "ilc/canopen/communication_objects.hpp"
#include "ilc/canopen/error_history.hpp"
#include "ilc/canopen/object_dictionary.hpp"

namespace ilc::canopen {

namespace camera_od {
inline constexpr std::uint32_t kDeviceType = 0x00000000;
inline constexpr char kName[] = "ilc-servo camera";
inline constexpr std::uint32_t kProductCode = 0x00000002;
inline constexpr std::uint32_t kRevision = 0x00010000;
inline constexpr SlaveIdentity kIdentity{kDeviceType, kName, sizeof(kName) - 1, 0, kProductCode, kRevision};

using od::ro_pdo;
using od::u32_const;
using od::u8_const;

inline constexpr std::size_t kEntries = 10 + (ErrorHistory::kDepth + 1) + 4 * 3 + 4 * 5 + 4 * 5;

constexpr std::array<ObjectEntry, kEntries> make_table() {
  std::array<ObjectEntry, kEntries> t{};
  std::size_t i = 0;
  for (const ObjectEntry& e : {od::kDeviceType, od::kErrorRegister}) t[i++] = e;
  for (const ObjectEntry& e : od::error_field_entries()) t[i++] = e;
  for (const ObjectEntry& e : {od::device_name(sizeof(kName) - 1), od::kCobIdEmcy, od::kProducerHeartbeat,
                               od::kIdentityCount, od::kVendorId, od::kProductCode, od::kRevision, od::kSerial})
    t[i++] = e;
  for (std::uint16_t p = 0; p < 4; ++p) {  // TPDO1..4 communication parameters
    const auto x = static_cast<std::uint16_t>(0x1800 + p);
    t[i++] = u8_const(x, 0, "Highest sub-index supported");
    t[i++] = u32_const(x, 1, "COB-ID used by TPDO");
    t[i++] = u8_const(x, 2, "Transmission type");
  }
  for (std::uint16_t p = 0; p < 4; ++p) {  // TPDO1..4 mapping
    const auto x = static_cast<std::uint16_t>(0x1A00 + p);
    t[i++] = u8_const(x, 0, "Number of mapped objects");
    t[i++] = u32_const(x, 1, "Mapped object 1");
    t[i++] = u32_const(x, 2, "Mapped object 2");
    t[i++] = u32_const(x, 3, "Mapped object 3");
    t[i++] = u32_const(x, 4, "Mapped object 4");
  }
  for (std::uint16_t p = 0; p < 4; ++p) {  // image point p
    const auto x = static_cast<std::uint16_t>(0x2100 + p);
    t[i++] = u8_const(x, 0, "Highest sub-index supported");
    t[i++] = ro_pdo(x, 1, DataType::kInteger24, 3, "Image u (1e-9 m)");
    t[i++] = ro_pdo(x, 2, DataType::kInteger24, 3, "Image v (1e-9 m)");
    t[i++] = ro_pdo(x, 3, DataType::kUnsigned8, 1, "SYNC counter answered");
    t[i++] = ro_pdo(x, 4, DataType::kUnsigned8, 1, "Point byte");
  }
  return t;
}
inline constexpr std::array<ObjectEntry, kEntries> kTable = make_table();
static_assert(od::sorted(kTable), "the camera's dictionary is sorted by index and sub-index");
}  // namespace camera_od

}  // namespace ilc::canopen
