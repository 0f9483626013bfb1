// Fuzz target: the cell file parser (cell_file.hpp) on arbitrary text.
// Besides the sanitizers: a refused file names what is wrong; an accepted one
// gives at most kMaxSteps boot steps, each of 1..4 bytes whose value fits its
// size, for a node of the cell (drives 1..6, the camera), and the cell's
// slave list.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_check.hpp"
#include "ilc/canopen/cell_file.hpp"

namespace co = ilc::canopen;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  for (const bool world : {false, true}) {
    const co::CellFile f = co::parse_cell_file(text, world);
    if (!f.ok()) {
      ILC_FUZZ_CHECK(!f.error.empty());
      continue;
    }
    ILC_FUZZ_CHECK(f.master.slave_count == (world ? 8 : 7));
    ILC_FUZZ_CHECK(f.master.boot.count <= co::BootConfiguration::kMaxSteps);
    for (std::size_t i = 0; i < f.master.boot.count; ++i) {
      const co::BootStep& s = f.master.boot.steps[i];
      ILC_FUZZ_CHECK(s.size >= 1 && s.size <= 4);
      ILC_FUZZ_CHECK(s.size == 4 || s.value < (1U << (8 * s.size)));
      ILC_FUZZ_CHECK((s.node >= 1 && s.node <= 6) || s.node == 0x10);
      ILC_FUZZ_CHECK(s.index != 0);
    }
    ILC_FUZZ_CHECK(f.master.heartbeat_period > 0 && f.master.slave_heartbeat_timeout > 0 && f.master.ack_timeout > 0);
  }
  return 0;
}
