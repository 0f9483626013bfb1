// What the master does to the slaves over SDO at bring-up, between the NMT
// reset (every node back to its power-on values, CiA 301) and NMT start: a
// fixed-capacity list of steps, each node's run in order, one SDO transfer
// per node at a time (the nodes in parallel: master.hpp).
//   write   an expedited download of `size` bytes of `value` (little-endian);
//   expect  an upload whose value, its bits in `mask`, must equal `value` (the
//           device type, the identity: the right device is at that node id; a
//           statusword's state bits).
// A step that the slave aborts, that times out after the master's attempts,
// or whose value differs fails the bring-up with the node, the object and
// the reason (Fault kSdoAborted / kBootCheckFailed). An empty list: no SDO at
// all, the bring-up of a cell configured by other means. Built by the cell
// file (cell_file.hpp) on a host, or written as data in a firmware image.
#pragma once

#include <array>
#include <cstdint>

namespace ilc::canopen {

enum class BootStepKind : std::uint8_t { kWrite, kExpect };

struct BootStep {
  BootStepKind kind = BootStepKind::kWrite;
  std::uint8_t node = 0;
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  std::uint8_t size = 0;  // 1..4 bytes
  std::uint32_t value = 0;
  std::uint32_t mask = 0xFFFFFFFFU;  // expect: the bits compared
  constexpr bool operator==(const BootStep&) const = default;
};

// The object a step addresses as one number (index << 8 | sub), as faults carry it.
[[nodiscard]] constexpr std::uint32_t object_of(std::uint16_t index, std::uint8_t sub) noexcept {
  return static_cast<std::uint32_t>(index) << 8 | sub;
}

struct BootConfiguration {
  // Six drives with identity checks, settings and the standard PDO mapping (25
  // steps each in hal/cells/ilc-sim.cell), the camera (and a second camera:
  // 4 steps each), and room for a file's own writes.
  static constexpr std::size_t kMaxSteps = 192;
  std::array<BootStep, kMaxSteps> steps{};
  std::size_t count = 0;

  // False (nothing added) when full or for a size outside 1..4.
  constexpr bool add(const BootStep& s) noexcept {
    if (count >= kMaxSteps || s.size < 1 || s.size > 4) return false;
    steps[count++] = s;
    return true;
  }
  constexpr bool write(std::uint8_t node, std::uint16_t index, std::uint8_t sub, std::uint8_t size,
                       std::uint32_t value) noexcept {
    return add({BootStepKind::kWrite, node, index, sub, size, value});
  }
  constexpr bool expect(std::uint8_t node, std::uint16_t index, std::uint8_t sub, std::uint8_t size,
                        std::uint32_t value, std::uint32_t mask = 0xFFFFFFFFU) noexcept {
    return add({BootStepKind::kExpect, node, index, sub, size, value, mask});
  }
  // CiA 301 remapping of a PDO: not valid, count 0, the entries, the count, valid again.
  constexpr bool map_pdo(std::uint8_t node, std::uint16_t communication, std::uint16_t mapping, std::uint32_t cob,
                         const std::uint32_t* entries, std::uint8_t n) noexcept {
    bool ok = write(node, communication, 1, 4, 0x80000000U | cob) && write(node, mapping, 0, 1, 0);
    for (std::uint8_t i = 0; i < n; ++i) ok = ok && write(node, mapping, static_cast<std::uint8_t>(i + 1), 4, entries[i]);
    return ok && write(node, mapping, 0, 1, n) && write(node, communication, 1, 4, cob);
  }
  [[nodiscard]] constexpr bool has_steps_for(std::uint8_t node) const noexcept {
    for (std::size_t i = 0; i < count; ++i)
      if (steps[i].node == node) return true;
    return false;
  }
};

}  // namespace ilc::canopen
