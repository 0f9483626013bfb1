#include "ilc/experiment/stop_signal.hpp"

#include <csignal>
#include <cstdio>

namespace ilc::experiment {
namespace {

std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free,
              "the signal handler needs lock-free atomics");

extern "C" void on_stop_signal(int sig) {
  int none = 0;
  (void)g_signal.compare_exchange_strong(none, sig);
  g_stop.store(true);
}

}  // namespace

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  // Interrupted calls go on (the bus waits retry EINTR anyway): the flag is
  // seen before the next sample, at most one reply timeout later.
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

const std::atomic<bool>& stop_flag() { return g_stop; }

int stop_signal() { return g_signal.load(); }

const char* stop_signal_name() {
  switch (g_signal.load()) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    default: break;
  }
  static char name[32];
  std::snprintf(name, sizeof name, "signal %d", g_signal.load());
  return name;
}

}  // namespace ilc::experiment
