// The image's diagnostic line of what it used, printed by both firmware mains
// after the experiment:
//   # stack_peak_bytes=N stack_size_bytes=N controller_bytes=N rig_bytes=N
// ('#' lines are this image's only: the host twin prints none, and the
// host-vs-firmware comparison skips them; tests/firmware reads this one).
#pragma once

#include <cstddef>

#include "board.hpp"
#include "line_buffer.hpp"

namespace ilc::firmware {

inline void print_resource_line(void (*print)(const char*), std::size_t controller_bytes, std::size_t rig_bytes) {
  LineBuffer<96> line;
  line.append("# stack_peak_bytes=").append_unsigned(stack_peak_bytes());
  line.append(" stack_size_bytes=").append_unsigned(stack_size_bytes());
  line.append(" controller_bytes=").append_unsigned(controller_bytes);
  line.append(" rig_bytes=").append_unsigned(rig_bytes).append('\n');
  print(line.c_str());
}

}  // namespace ilc::firmware
