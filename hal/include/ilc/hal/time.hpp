// Time in hal/: the project's one time type, ilc::loop::Nanos (signed 64-bit
// nanoseconds, ilc/loop/loop_time.hpp), made visible in ilc::hal. Receive
// timestamps and deadlines are on the monotonic clock; candump logs carry the
// wall clock (ns since the Unix epoch) and say so in their names.
#pragma once

#include "ilc/loop/loop_time.hpp"

namespace ilc::hal {

using loop::add_saturating;
using loop::kDawn;
using loop::kNever;
using loop::microseconds;
using loop::milliseconds;
using loop::nanoseconds;
using loop::Nanos;
using loop::scale_saturating;
using loop::seconds;
using loop::sub_saturating;
using loop::to_microseconds;
using loop::to_seconds;

}  // namespace ilc::hal
