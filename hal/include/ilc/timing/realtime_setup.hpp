// Real-time set-up of the loop thread on Linux, each part optional, each
// reported: what was asked, what was granted, and why not.
//   - mlockall(MCL_CURRENT | MCL_FUTURE): no page faults in the loop (needs
//     CAP_IPC_LOCK or a large enough RLIMIT_MEMLOCK, "ulimit -l");
//   - stack prefault: touch the loop thread's stack once after locking;
//   - SCHED_FIFO at a priority (pthread_setschedparam on the calling thread;
//     needs CAP_SYS_NICE or RLIMIT_RTPRIO, "ulimit -r", e.g. from
//     /etc/security/limits.conf);
//   - CPU affinity (pthread_setaffinity_np) to one CPU;
//   - a PM QoS request on /dev/cpu_dma_latency (held open while the loop
//     runs): keeps the CPUs out of deep idle states whose exit latency would
//     add to every wake-up (cyclictest does the same by default).
// In a sanitizer build (ASan/TSan) mlockall is not attempted (it would try to
// make the sanitizer's shadow memory resident) and the report says so.
// Nothing here is fatal: when the kernel says no (EPERM, ENOMEM, EINVAL) the
// loop runs without it and the report says so. Call it from the loop thread,
// before the loop.
#pragma once

#include <cstddef>
#include <string>

namespace ilc::timing {

struct RealtimeRequest {
  bool lock_memory = true;
  int fifo_priority = 80;  // 1..99; 0: stay SCHED_OTHER
  int cpu = -1;            // pin to this CPU; -1: leave the affinity alone
  std::size_t prefault_stack_bytes = 256 * 1024;  // 0: no prefault
  int cpu_dma_latency_us = 0;                      // -1: no PM QoS request
};

struct RealtimeGrant {
  bool memory_locked = false;
  bool fifo = false;
  int priority = 0;  // granted SCHED_FIFO priority (0 if not SCHED_FIFO)
  bool pinned = false;
  int cpu = -1;
  int dma_latency_fd = -1;  // open /dev/cpu_dma_latency while the request holds
  std::string report;  // one line per requested item: granted, or the reason it was not
};

// Applies the request to the calling thread (and mlockall to the process).
RealtimeGrant apply_realtime(const RealtimeRequest& request);

// Undo mlockall (munlockall), drop the PM QoS request and go back to
// SCHED_OTHER for the calling thread; for tests and for programs that run the
// loop only for a while.
void release_realtime(const RealtimeGrant& grant);

}  // namespace ilc::timing
