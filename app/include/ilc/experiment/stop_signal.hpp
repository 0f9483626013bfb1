// SIGINT and SIGTERM as a request to stop a run cleanly (ilc-demo, ilc-train).
// The handler only records the signal (async-signal-safe: two lock-free
// atomics). The cycle executor watches the flag (loop::ExecutorConfig::
// stop_flag, set by ExperimentRunner::set_stop_flag) before every cycle: the
// trial in progress ends as aborted ("interrupted") after the cycle it is in,
// the executor's safe stop sends the halt set-points for that cycle's SYNC
// (they replace its command before it takes effect) and puts the network to
// pre-operational, no further trial starts, the log is flushed whole, and the
// program exits with 128 + the signal number and a message. The results of
// an interrupted run are not written: the output directory keeps the
// complete results it had.
#pragma once

#include <atomic>

namespace ilc::experiment {

// Installs the handler for SIGINT and SIGTERM (once, before the run starts).
void install_stop_handlers();
// Set once either signal arrived.
const std::atomic<bool>& stop_flag();
// The first signal that arrived, 0 if none.
int stop_signal();
// "SIGINT", "SIGTERM" or "signal N".
const char* stop_signal_name();

}  // namespace ilc::experiment
