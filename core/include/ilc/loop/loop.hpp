// Umbrella header for the cycle loop (header-only, no heap, no exceptions,
// no I/O, no OS: the Linux clock, scheduling and the log drain thread are in
// hal/, <ilc/timing/...>).
#pragma once

#include "ilc/loop/clock_trigger.hpp"
#include "ilc/loop/cycle_executor.hpp"
#include "ilc/loop/cycle_record.hpp"
#include "ilc/loop/cycle_statistics.hpp"
#include "ilc/loop/cycle_status.hpp"
#include "ilc/loop/external_trigger.hpp"
#include "ilc/loop/immediate_trigger.hpp"
#include "ilc/loop/latency_histogram.hpp"
#include "ilc/loop/loop_time.hpp"
#include "ilc/loop/manual_clock.hpp"
#include "ilc/loop/overrun_policy.hpp"
#include "ilc/loop/overwriting_spsc_ring.hpp"
#include "ilc/loop/servo_image.hpp"
#include "ilc/loop/servo_sample.hpp"
#include "ilc/loop/spsc_ring.hpp"
#include "ilc/loop/trial_loop.hpp"
#include "ilc/loop/trial_sequencer.hpp"
#include "ilc/loop/trial_step_update.hpp"
#include "ilc/loop/wake.hpp"
