// The CiA 301 communication objects every slave of the cell has, as table
// entries both dictionaries share (drive_dictionary.hpp, camera_dictionary.hpp)
// and the reads that serve them from a node's identity:
//   0x1000 device type, 0x1001 error register, 0x1008 device name,
//   0x1014 COB-ID EMCY, 0x1017 producer heartbeat time (ms, rw),
//   0x1018 identity (vendor-ID, product code, revision, serial number).
// The vendor-ID is 0: these are the project's own simulated nodes, not a
// registered vendor's products; the serial number is the node id.
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>

#include "ilc/canopen/object_dictionary.hpp"
#include "ilc/hal/time.hpp"

namespace ilc::canopen {

struct SlaveIdentity {
  std::uint32_t device_type = 0;  // 0x1000: profile number (low 16 bits) and its additional information
  const char* name = "";          // 0x1008, exactly name_length characters (no terminator on the bus)
  std::uint8_t name_length = 0;
  std::uint32_t vendor_id = 0;
  std::uint32_t product_code = 0;
  std::uint32_t revision = 0;
};

namespace od {
constexpr ObjectEntry u8_const(std::uint16_t index, std::uint8_t sub, const char* name) {
  return {index, sub, DataType::kUnsigned8, Access::kConstant, false, 1, 0, 0xFF, name};
}
constexpr ObjectEntry u32_const(std::uint16_t index, std::uint8_t sub, const char* name) {
  return {index, sub, DataType::kUnsigned32, Access::kConstant, false, 4, 0, 0xFFFFFFFF, name};
}
// A read-only value a TPDO may carry (an actual value, a statusword).
constexpr ObjectEntry ro_pdo(std::uint16_t index, std::uint8_t sub, DataType t, std::uint8_t size, const char* name) {
  return {index, sub, t, Access::kReadOnly, true, size, 0, 0, name};
}
constexpr ObjectEntry kDeviceType = u32_const(0x1000, 0, "Device type");
constexpr ObjectEntry kErrorRegister{0x1001, 0, DataType::kUnsigned8, Access::kReadOnly, false, 1, 0, 0xFF,
                                     "Error register"};
constexpr ObjectEntry kCobIdEmcy = u32_const(0x1014, 0, "COB-ID EMCY");
constexpr ObjectEntry kProducerHeartbeat{0x1017, 0, DataType::kUnsigned16, Access::kReadWrite, false, 2, 0, 0xFFFF,
                                         "Producer heartbeat time"};
constexpr ObjectEntry kIdentityCount = u8_const(0x1018, 0, "Highest sub-index supported");
constexpr ObjectEntry kVendorId = u32_const(0x1018, 1, "Vendor-ID");
constexpr ObjectEntry kProductCode = u32_const(0x1018, 2, "Product code");
constexpr ObjectEntry kRevision = u32_const(0x1018, 3, "Revision number");
constexpr ObjectEntry kSerial = u32_const(0x1018, 4, "Serial number");
constexpr ObjectEntry device_name(std::uint8_t length) {
  return {0x1008, 0, DataType::kVisibleString, Access::kConstant, false, length, 0, 0, "Manufacturer device name"};
}

// True when (index, sub) is increasing along the table: find() does not need
// it, the EDS check and a reader of the table do.
template <std::size_t N>
constexpr bool sorted(const std::array<ObjectEntry, N>& t) {
  for (std::size_t i = 1; i < N; ++i) {
    if (t[i - 1].index > t[i].index) return false;
    if (t[i - 1].index == t[i].index && t[i - 1].sub >= t[i].sub) return false;
  }
  return true;
}
}  // namespace od

// Serves a read of one of the shared objects; false if `e` is not one of them.
inline bool read_communication_object(const ObjectEntry& e, std::span<std::uint8_t> out, const SlaveIdentity& id,
                                      std::uint8_t node, std::uint8_t error_register, hal::Nanos heartbeat_period) noexcept {
  switch (e.index) {
    case 0x1000: encode_integer(id.device_type, out); return true;
    case 0x1001: encode_integer(error_register, out); return true;
    case 0x1008:
      std::fill(out.begin(), out.end(), std::uint8_t{0});
      for (std::size_t i = 0; i < out.size() && i < id.name_length; ++i) out[i] = static_cast<std::uint8_t>(id.name[i]);
      return true;
    case 0x1014: encode_integer(0x80 + node, out); return true;
    case 0x1017: encode_integer(heartbeat_period / hal::milliseconds(1), out); return true;
    case 0x1018:
      switch (e.sub) {
        case 0: encode_integer(4, out); return true;
        case 1: encode_integer(id.vendor_id, out); return true;
        case 2: encode_integer(id.product_code, out); return true;
        case 3: encode_integer(id.revision, out); return true;
        case 4: encode_integer(node, out); return true;
        default: return false;
      }
    default: return false;
  }
}

}  // namespace ilc::canopen
