// ilc-sim: the simulated cell of the experiment - six joint drives (nodes 1..6),
// the camera (0x10) and the world's trial supervisor (0x11) around one
// sim::World - as ONE process on a SocketCAN interface. It reads the same
// configuration as ilc-demo / ilc-train (only the world's settings matter here)
// and runs until SIGINT/SIGTERM. docs/can.md describes the cycle.
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <optional>
#include <string>

#include "experiment_options.hpp"
#include "experiment_session.hpp"
#include "ilc/hal/socketcan_bus.hpp"
#include "logging_bus.hpp"
#include "sim_nodes.hpp"

namespace ie = ilc::experiment;
namespace hal = ilc::hal;
namespace sn = ilc::sim_node;

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

void usage(const ie::ExperimentConfig& defaults) {
  std::printf(
      "usage: ilc-sim --can IFACE [options]\n"
      "The simulated cell on a CAN bus: joint drives 1..6, camera 0x10 and world supervisor 0x11\n"
      "(CANopen dictionary of hal/README.md) as one process. Boots the nodes (boot-up heartbeats),\n"
      "answers NMT, and once started: every SYNC is answered by each drive's feedback and the\n"
      "camera's image features; set-points take effect at the next SYNC; the world resets on the\n"
      "trial-control message. Drives stop with EMCY 0x8130 when the master's heartbeat is lost\n"
      "and with 0x8250 on an RPDO timeout. Runs until SIGINT/SIGTERM.\n\n"
      "options:\n"
      "  --can IFACE            SocketCAN interface (vcan0, can0, ...)\n"
      "  --camera-fd            send the camera's four points as one CAN FD frame (FD bus only)\n"
      "  --heartbeat-ms N       heartbeat producer period (default 50)\n"
      "  --master-timeout-ms N  master heartbeat consumer timeout (default 150)\n"
      "  --rpdo-timeout-ms N    set-point timeout while enabled (default 60)\n"
      "  --log FILE             candump -L format log of every frame this process sent or received\n"
      "  --timing FILE          at exit: per SYNC, the time to the last set-point for it (CSV)\n"
      "  --quiet                no start/stop lines\n"
      "  --help                 this text\n\n"
      "world configuration (the same options and file as ilc-demo and ilc-train; the\n"
      "controller settings are accepted and ignored here):\n%s\n"
      "settings:\n%s",
      ie::ExperimentOptions::help(), ie::describe(defaults).c_str());
}

int fail(const std::string& msg, int code = 2) {
  std::fprintf(stderr, "ilc-sim: %s\n", msg.c_str());
  return code;
}

// Milliseconds in 1..60000 (timeouts and periods of the nodes).
hal::Nanos parse_ms(const std::string& option, const std::string& text) {
  return hal::milliseconds(ie::parse_whole_number(option, text, 1, 60'000, "milliseconds"));
}

}  // namespace

int main(int argc, char** argv) {
  ie::ExperimentConfig cfg;
  ie::ExperimentOptions experiment_options;
  sn::SimNodesOptions so;
  std::string iface, log_path, timing_path;
  bool quiet = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      return argv[++i];
    };
    try {
      if (a == "--help" || a == "-h") {
        usage(cfg);
        return 0;
      } else if (a == "--can") {
        iface = value();
      } else if (a == "--camera-fd") {
        so.camera_fd = true;
      } else if (a == "--heartbeat-ms") {
        so.heartbeat_period = parse_ms(a, value());
      } else if (a == "--master-timeout-ms") {
        so.master_heartbeat_timeout = parse_ms(a, value());
      } else if (a == "--rpdo-timeout-ms") {
        so.rpdo_timeout = parse_ms(a, value());
      } else if (a == "--log") {
        log_path = value();
      } else if (a == "--timing") {
        timing_path = value();
      } else if (a == "--quiet") {
        quiet = true;
      } else if (!experiment_options.consume(argc, argv, i)) {
        return fail("unknown option '" + a + "' (see --help)");
      }
    } catch (const std::exception& e) {
      return fail(e.what());
    }
  }
  if (iface.empty()) return fail("--can IFACE is required (see --help)");
  if (std::string e = experiment_options.build(cfg); !e.empty()) return fail(e);
  so.record_timing = !timing_path.empty();

  std::unique_ptr<std::FILE, int (*)(std::FILE*)> log(nullptr, &std::fclose);
  if (!log_path.empty()) {
    log.reset(std::fopen(log_path.c_str(), "w"));
    if (!log) return fail("cannot write " + log_path + ": " + std::strerror(errno));
  }
  try {
    ilc::sim::World world(ie::world_config_for(cfg));
    hal::SocketCanOptions bo;
    bo.interface = iface;
    bo.filters = sn::cell_filters();
    hal::SocketCanBus socket_bus(bo);
    if (const hal::Status s = socket_bus.open(); s != hal::Status::kOk) {
      const std::string hint = s == hal::Status::kNotSupported ? " (this kernel has no SocketCAN: use tools/with-vcan)"
                               : s == hal::Status::kNoSuchInterface ? " (create it: tools/vcan-up " + iface + ")"
                                                                   : "";
      return fail("cannot open " + iface + ": " + std::string(hal::to_string(s)) + hint, 3);
    }
    if (so.camera_fd && !socket_bus.fd_enabled())
      return fail("--camera-fd needs a CAN FD interface (MTU 72); " + iface + " is classic", 2);
    sn::SystemBusClock clock;
    std::optional<hal::CandumpWriter> log_writer;  // whole records only (hal/candump_format.hpp)
    if (log) log_writer.emplace(log.get(), iface);
    sn::LoggingBus bus(socket_bus, clock, log_writer ? &*log_writer : nullptr);
    sn::SimNodes nodes(world, bus, clock, so);

    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    if (!quiet) {
      std::printf("ilc-sim: drives 1-6, camera 0x10, world 0x11 on %s (seed %llu, noise %.3g px, latency %d)\n",
                  iface.c_str(), static_cast<unsigned long long>(cfg.seed), cfg.noise_px, cfg.latency_frames);
      std::fflush(stdout);
    }
    nodes.run(g_stop);

    const sn::SimNodesCounters& c = nodes.counters();
    if (log_writer && (!log_writer->flush() || log_writer->lines_lost() > 0)) {
      return fail("cannot write the log " + log_path + ": " + std::to_string(log_writer->lines_lost()) +
                  " lines could not be written", 4);
    }
    if (!timing_path.empty()) sn::write_sync_responses_csv(timing_path, nodes.timing());
    if (!quiet) {
      std::printf(
          "ilc-sim: stopped; %llu SYNCs, %llu trial resets, %llu steps, rx %llu (%llu malformed), "
          "tx %llu (%llu failed), %llu EMCY, master lost %llu times\n",
          (unsigned long long)c.syncs, (unsigned long long)nodes.world_node().counters().resets,
          (unsigned long long)nodes.world_node().counters().steps, (unsigned long long)c.frames_received,
          (unsigned long long)c.frames_malformed, (unsigned long long)c.frames_sent,
          (unsigned long long)c.send_failures, (unsigned long long)c.emcy_sent, (unsigned long long)c.master_lost);
    }
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  return 0;
}
