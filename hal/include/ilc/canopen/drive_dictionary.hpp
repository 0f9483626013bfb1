// The object dictionary of a joint drive (nodes 1..6) as a table: what an SDO
// client can read and write, and what hal/eds/ilc_servo_drive.eds describes
// (tests/canopen/check_eds.py checks the two against each other both ways).
// The values are the drive's (drive_slave.hpp). Units are the project's, not
// a factor group (no 0x608F/0x6091/0x6092 objects): positions 1e-6 rad
// (0x6064), velocities 1e-6 rad/s (0x606C, 0x60FF), accelerations 1e-6 rad/s^2
// (0x6083, 0x6084, 0x6085), all of the joint; every such object's name says
// its unit. A master with drives of other units scales per drive (the cell
// file's counts_per_rad, cell_file.hpp).
//
// PDOs: RPDO1 (0x1400/0x1600), TPDO1 and TPDO2 (0x1800/0x1A00, 0x1801/0x1A01),
// mapped over SDO with the CiA 301 rules (pdo_channel.hpp). After a reset they
// hold the project's set-point and feedback layout (docs/can.md, "The bus
// contract"), which carries the SYNC counter and a control byte in the
// manufacturer objects 0x2000 / 0x2001 (read-only: a master cannot map them
// again, only the reset restores that layout); TPDO2 is not valid. The
// standard layout a master maps instead: RPDO1 = controlword 0x6040 + target
// velocity 0x60FF, TPDO1 = statusword 0x6041 + position actual 0x6064, TPDO2 =
// velocity actual 0x606C.
#pragma once

#include <array>
#include <initializer_list>

#include "ilc/canopen/communication_objects.hpp"
#include "ilc/canopen/error_history.hpp"
#include "ilc/canopen/object_dictionary.hpp"

namespace ilc::canopen {

namespace drive_od {
// CiA 402 device type: profile 402 (0x0192), additional information 0x0002 (servo drive).
inline constexpr std::uint32_t kDeviceType = 0x00020192;
inline constexpr char kName[] = "ilc-servo joint drive";
inline constexpr std::uint32_t kProductCode = 0x00000001;
inline constexpr std::uint32_t kRevision = 0x00010000;
// 0x6502 supported drive modes: bit 8, cyclic synchronous velocity.
inline constexpr std::uint32_t kSupportedModes = 0x00000100;
inline constexpr std::int8_t kModeCyclicSynchronousVelocity = 9;
// 0x6007 abort connection option codes.
inline constexpr std::int16_t kAbortNoAction = 0;
inline constexpr std::int16_t kAbortFault = 1;
inline constexpr std::int16_t kAbortDisableVoltage = 2;
inline constexpr std::int16_t kAbortQuickStop = 3;
// 0x605A quick stop option codes the drive has (CiA 402; 3, 4, 7, 8 brake on a
// current or voltage limit, which a velocity-level simulated drive does not model).
inline constexpr std::int16_t kQuickStopDisable = 0;        // disable drive function: Switch on disabled at once
inline constexpr std::int16_t kQuickStopSlowDown = 1;       // 0x6084 ramp, then Switch on disabled
inline constexpr std::int16_t kQuickStopRamp = 2;           // 0x6085 ramp, then Switch on disabled
inline constexpr std::int16_t kQuickStopSlowDownStay = 5;   // 0x6084 ramp, stay in Quick stop active
inline constexpr std::int16_t kQuickStopRampStay = 6;       // 0x6085 ramp, stay in Quick stop active
// The drive's default: stay in Quick stop active at standstill, as the drive did
// before 0x605A existed (CiA 402 suggests 2); with the default quick stop
// deceleration the ramp reaches zero within one 20 ms period from any velocity
// the simulated joints reach (<= 3 rad/s), so a quick stop still stops at the next SYNC.
inline constexpr std::int16_t kDefaultQuickStopOption = kQuickStopRampStay;
// Accelerations in 1e-6 rad/s^2 (UNSIGNED32: at most ~4295 rad/s^2).
inline constexpr std::uint32_t kDefaultProfileAcceleration = 10'000'000;  // 10 rad/s^2 (0x6083, 0x6084)
inline constexpr std::uint32_t kDefaultQuickStopDeceleration = 1'000'000'000;  // 1000 rad/s^2 (0x6085)
// 0x1019: the SYNC counter's overflow, the master's (hal/sync_counter.hpp: 1..240).
inline constexpr std::uint8_t kSyncCounterOverflow = 240;

inline constexpr SlaveIdentity kIdentity{kDeviceType, kName, sizeof(kName) - 1, 0, kProductCode, kRevision};

using od::ro_pdo;
using od::u32_const;
using od::u8_const;

constexpr ObjectEntry rw(std::uint16_t index, std::uint8_t sub, DataType t, std::uint8_t size, std::int64_t lo,
                         std::int64_t hi, const char* name, bool pdo = false) {
  return {index, sub, t, Access::kReadWrite, pdo, size, lo, hi, name};
}

inline constexpr std::array<const char*, 8> kMappedObjectNames{"Mapped object 1", "Mapped object 2", "Mapped object 3",
                                                               "Mapped object 4", "Mapped object 5", "Mapped object 6",
                                                               "Mapped object 7", "Mapped object 8"};
inline constexpr std::size_t kEntries = 86;

// A PDO's mapping parameter: sub 0 the count (0..8), subs 1..8 the entries.
constexpr void add_mapping(std::array<ObjectEntry, kEntries>& t, std::size_t& i, std::uint16_t index) {
  t[i++] = rw(index, 0, DataType::kUnsigned8, 1, 0, 8, "Number of mapped objects");
  for (std::uint8_t s = 1; s <= 8; ++s)
    t[i++] = rw(index, s, DataType::kUnsigned32, 4, 0, 0xFFFFFFFF, kMappedObjectNames[s - 1U]);
}
// A TPDO's communication parameter: the COB-ID (bit 31: not valid) and the transmission type.
constexpr void add_tpdo(std::array<ObjectEntry, kEntries>& t, std::size_t& i, std::uint16_t index) {
  t[i++] = u8_const(index, 0, "Highest sub-index supported");
  t[i++] = rw(index, 1, DataType::kUnsigned32, 4, 0, 0xFFFFFFFF, "COB-ID used by TPDO");
  t[i++] = rw(index, 2, DataType::kUnsigned8, 1, 0, 255, "Transmission type");
}

constexpr std::array<ObjectEntry, kEntries> make_table() {
  std::array<ObjectEntry, kEntries> t{};
  std::size_t i = 0;
  for (const ObjectEntry& e : {od::kDeviceType, od::kErrorRegister}) t[i++] = e;
  for (const ObjectEntry& e : od::error_field_entries()) t[i++] = e;
  for (const ObjectEntry& e : {
           // COB-ID SYNC: the drive consumes the SYNC on 0x80 only (bit 30 clear: it does not produce one).
           rw(0x1005, 0, DataType::kUnsigned32, 4, 0, 0xFFFFFFFF, "COB-ID SYNC"),
           // Communication cycle period and synchronous window length, microseconds (0: not used).
           rw(0x1006, 0, DataType::kUnsigned32, 4, 0, 0xFFFFFFFF, "Communication cycle period (us)"),
           rw(0x1007, 0, DataType::kUnsigned32, 4, 0, 0xFFFFFFFF, "Synchronous window length (us)"),
           od::device_name(sizeof(kName) - 1),
           od::kCobIdEmcy,
           u8_const(0x1016, 0, "Highest sub-index supported"),
           // Consumer heartbeat time: node id in bits 16-23, ms in bits 0-15; the master 0x7F only, or 0 (off).
           rw(0x1016, 1, DataType::kUnsigned32, 4, 0, 0x00FFFFFF, "Consumer heartbeat time"),
           od::kProducerHeartbeat,
           od::kIdentityCount,
           od::kVendorId,
           od::kProductCode,
           od::kRevision,
           od::kSerial,
           rw(0x1019, 0, DataType::kUnsigned8, 1, 0, 240, "Synchronous counter overflow value"),
           u8_const(0x1400, 0, "Highest sub-index supported"),
           rw(0x1400, 1, DataType::kUnsigned32, 4, 0, 0xFFFFFFFF, "COB-ID used by RPDO"),
           rw(0x1400, 2, DataType::kUnsigned8, 1, 0, 255, "Transmission type"),
           // The RPDO timeout (CiA 301 event timer of an RPDO: deadline monitoring), ms; 0 = off.
           rw(0x1400, 5, DataType::kUnsigned16, 2, 0, 0xFFFF, "Event timer"),
       })
    t[i++] = e;
  add_mapping(t, i, 0x1600);
  add_tpdo(t, i, 0x1800);
  add_tpdo(t, i, 0x1801);
  add_mapping(t, i, 0x1A00);
  add_mapping(t, i, 0x1A01);
  for (const ObjectEntry& e : {
           u8_const(0x2000, 0, "Highest sub-index supported"),
           ro_pdo(0x2000, 1, DataType::kUnsigned8, 1, "Set-point SYNC counter"),
           ro_pdo(0x2000, 2, DataType::kUnsigned8, 1, "Set-point control byte"),
           u8_const(0x2001, 0, "Highest sub-index supported"),
           ro_pdo(0x2001, 1, DataType::kInteger16, 2, "Velocity actual (1e-3 rad/s)"),
           ro_pdo(0x2001, 2, DataType::kUnsigned8, 1, "Statusword bits 0-7"),
           ro_pdo(0x2001, 3, DataType::kUnsigned8, 1, "Feedback SYNC counter"),
           rw(0x6007, 0, DataType::kInteger16, 2, 0, 3, "Abort connection option code"),
           ObjectEntry{0x603F, 0, DataType::kUnsigned16, Access::kReadOnly, false, 2, 0, 0xFFFF, "Error code"},
           rw(0x6040, 0, DataType::kUnsigned16, 2, 0, 0xFFFF, "Controlword", true),
           ro_pdo(0x6041, 0, DataType::kUnsigned16, 2, "Statusword"),
           rw(0x605A, 0, DataType::kInteger16, 2, 0, 8, "Quick stop option code"),
           rw(0x6060, 0, DataType::kInteger8, 1, -128, 127, "Modes of operation"),
           ObjectEntry{0x6061, 0, DataType::kInteger8, Access::kReadOnly, false, 1, -128, 127,
                       "Modes of operation display"},
           ro_pdo(0x6064, 0, DataType::kInteger32, 4, "Position actual value (1e-6 rad)"),
           ro_pdo(0x606C, 0, DataType::kInteger32, 4, "Velocity actual value (1e-6 rad/s)"),
           rw(0x6083, 0, DataType::kUnsigned32, 4, 1, 0xFFFFFFFF, "Profile acceleration (1e-6 rad/s^2)"),
           rw(0x6084, 0, DataType::kUnsigned32, 4, 1, 0xFFFFFFFF, "Profile deceleration (1e-6 rad/s^2)"),
           rw(0x6085, 0, DataType::kUnsigned32, 4, 1, 0xFFFFFFFF, "Quick stop deceleration (1e-6 rad/s^2)"),
           u8_const(0x60C2, 0, "Highest sub-index supported"),
           rw(0x60C2, 1, DataType::kUnsigned8, 1, 0, 255, "Interpolation time period value"),
           rw(0x60C2, 2, DataType::kInteger8, 1, -128, 63, "Interpolation time index"),
           rw(0x60FF, 0, DataType::kInteger32, 4, -32'000'000, 32'000'000, "Target velocity (1e-6 rad/s)", true),
           u32_const(0x6502, 0, "Supported drive modes"),
       })
    t[i++] = e;
  return t;
}
inline constexpr std::array<ObjectEntry, kEntries> kTable = make_table();
static_assert(od::sorted(kTable), "the drive's dictionary is sorted by index and sub-index");

// PDO mapping entries: index << 16 | sub-index << 8 | bit length.
constexpr std::uint32_t mapping(std::uint16_t index, std::uint8_t sub, std::uint8_t bits) {
  return static_cast<std::uint32_t>(index) << 16 | static_cast<std::uint32_t>(sub) << 8 | bits;
}
inline constexpr std::array<std::uint32_t, 3> kRpdo1Mapping{mapping(0x60FF, 0, 32), mapping(0x2000, 1, 8),
                                                            mapping(0x2000, 2, 8)};
inline constexpr std::array<std::uint32_t, 4> kTpdo1Mapping{mapping(0x6064, 0, 32), mapping(0x2001, 1, 16),
                                                            mapping(0x2001, 2, 8), mapping(0x2001, 3, 8)};
// The standard CiA 402 layout of a cyclic synchronous velocity drive.
inline constexpr std::array<std::uint32_t, 2> kStandardRpdo1{mapping(0x6040, 0, 16), mapping(0x60FF, 0, 32)};
inline constexpr std::array<std::uint32_t, 2> kStandardTpdo1{mapping(0x6041, 0, 16), mapping(0x6064, 0, 32)};
inline constexpr std::array<std::uint32_t, 1> kStandardTpdo2{mapping(0x606C, 0, 32)};
}  // namespace drive_od

}  // namespace ilc::canopen
