#include "ilc/timing/realtime_setup.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <string>

namespace ilc::timing {

namespace {

// AddressSanitizer / ThreadSanitizer reserve terabytes of shadow memory
// (MAP_NORESERVE); mlockall(MCL_CURRENT) would try to make all of it resident.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitizerShadowMemory = true;
#else
constexpr bool kSanitizerShadowMemory = false;
#endif

std::string errno_text(int err) {
  const char* name = err == EPERM ? "EPERM" : err == ENOMEM ? "ENOMEM" : err == EINVAL ? "EINVAL" : "errno";
  return std::string(name) + " " + std::to_string(err) + ": " + std::strerror(err);
}

std::string limit_text(int resource) {
  rlimit lim{};
  if (getrlimit(resource, &lim) != 0) return "unknown";
  if (lim.rlim_cur == RLIM_INFINITY) return "unlimited";
  return std::to_string(static_cast<unsigned long long>(lim.rlim_cur));
}

// Touch the stack pages the loop will use, so that (with mlockall) they are
// resident before the first cycle. noinline so the array is really on the stack.
[[gnu::noinline]] void prefault_stack(std::size_t bytes) {
  constexpr std::size_t kChunk = 4096;
  volatile unsigned char* probe = static_cast<volatile unsigned char*>(__builtin_alloca(bytes));
  for (std::size_t i = 0; i < bytes; i += kChunk) probe[i] = 0;
}

}  // namespace

RealtimeGrant apply_realtime(const RealtimeRequest& req) {
  RealtimeGrant g;
  std::string& r = g.report;

  if (req.lock_memory && kSanitizerShadowMemory) {
    r += "mlockall(MCL_CURRENT|MCL_FUTURE): NOT attempted (sanitizer build: it would lock the sanitizer's "
         "shadow memory)\n";
  } else if (req.lock_memory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      g.memory_locked = true;
      r += "mlockall(MCL_CURRENT|MCL_FUTURE): granted\n";
    } else {
      const int err = errno;
      r += "mlockall(MCL_CURRENT|MCL_FUTURE): NOT granted (" + errno_text(err) +
           "; needs CAP_IPC_LOCK or RLIMIT_MEMLOCK (ulimit -l, now " + limit_text(RLIMIT_MEMLOCK) +
           " bytes) above the process size); page faults may add latency\n";
    }
  } else {
    r += "mlockall: not requested\n";
  }
  if (req.prefault_stack_bytes > 0) {
    prefault_stack(req.prefault_stack_bytes);
    r += "stack prefault: " + std::to_string(req.prefault_stack_bytes) + " bytes touched\n";
  }

  if (req.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(static_cast<unsigned>(req.cpu), &set);
    const int rc = pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
    if (rc == 0) {
      g.pinned = true;
      g.cpu = req.cpu;
      r += "affinity: pinned to CPU " + std::to_string(req.cpu) + "\n";
    } else {
      r += "affinity: CPU " + std::to_string(req.cpu) + " NOT granted (" + errno_text(rc) + ")\n";
    }
  }

  if (req.cpu_dma_latency_us >= 0) {
    const int fd = open("/dev/cpu_dma_latency", O_WRONLY | O_CLOEXEC);
    const std::int32_t value = req.cpu_dma_latency_us;
    if (fd >= 0 && write(fd, &value, sizeof value) == static_cast<ssize_t>(sizeof value)) {
      g.dma_latency_fd = fd;
      r += "/dev/cpu_dma_latency " + std::to_string(value) + " us: granted (held while the loop runs)\n";
    } else {
      const int err = errno;
      if (fd >= 0) close(fd);
      r += "/dev/cpu_dma_latency " + std::to_string(value) + " us: NOT granted (" + errno_text(err) +
           "); CPU idle states may add wake-up latency\n";
    }
  }

  if (req.fifo_priority > 0) {
    const int lo = sched_get_priority_min(SCHED_FIFO);
    const int hi = sched_get_priority_max(SCHED_FIFO);
    if (req.fifo_priority < lo || req.fifo_priority > hi) {
      r += "SCHED_FIFO priority " + std::to_string(req.fifo_priority) + ": NOT granted (outside " +
           std::to_string(lo) + ".." + std::to_string(hi) + "); running SCHED_OTHER\n";
    } else {
      sched_param sp{};
      sp.sched_priority = req.fifo_priority;
      // pthread_setschedparam returns the error number.
      const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
      if (rc == 0) {
        g.fifo = true;
        g.priority = req.fifo_priority;
        r += "SCHED_FIFO priority " + std::to_string(req.fifo_priority) + ": granted\n";
      } else {
        r += "SCHED_FIFO priority " + std::to_string(req.fifo_priority) + ": NOT granted (" + errno_text(rc) +
             (rc == EPERM ? "; needs CAP_SYS_NICE or RLIMIT_RTPRIO (ulimit -r, now " + limit_text(RLIMIT_RTPRIO) +
                                ") >= the priority"
                          : std::string()) +
             "); running SCHED_OTHER\n";
      }
    }
  } else {
    r += "SCHED_FIFO: not requested (SCHED_OTHER)\n";
  }
  return g;
}

void release_realtime(const RealtimeGrant& grant) {
  if (grant.fifo) {
    sched_param sp{};
    sp.sched_priority = 0;
    pthread_setschedparam(pthread_self(), SCHED_OTHER, &sp);
  }
  if (grant.memory_locked) munlockall();
  if (grant.dma_latency_fd >= 0) close(grant.dma_latency_fd);
}

}  // namespace ilc::timing
