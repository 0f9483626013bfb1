// ilc-sim: the simulated cell of the experiment - six joint drives (nodes
// 1..6), the camera (0x10; with cell.cameras = 2 also the second camera,
// 0x12) and, unless --no-world-node, the world's trial
// supervisor (0x11), the CANopen slaves of canopen::SlaveCell around one
// sim::World - as ONE process on a SocketCAN interface, driven by the
// master's SYNC through its cycle executor (canopen::SlaveCellLoop). It reads the same
// configuration as ilc-demo / ilc-train (only the world's settings matter
// here) and runs until SIGINT/SIGTERM. docs/can.md describes the cycle.
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ilc/experiment/command_line.hpp"
#include "ilc/experiment/experiment_options.hpp"
#include "ilc/experiment/simulated/simulated_run.hpp"
#include "ilc/experiment/output_directory.hpp"
#include "ilc/hal/clock.hpp"
#include "ilc/hal/logging_bus.hpp"
#include "ilc/hal/node_filters.hpp"
#include "ilc/hal/socketcan_bus.hpp"
#include "ilc/loop/spsc_ring.hpp"
#include "ilc/canopen/slave_cell_loop.hpp"
#include "ilc/sim/world_plant.hpp"
#include "ilc/timing/log_drain.hpp"
#include "ilc/timing/monotonic_clock.hpp"

namespace ie = ilc::experiment;
namespace canopen = ilc::canopen;
namespace hal = ilc::hal;

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

void usage(const ie::ExperimentConfig& defaults) {
  std::printf(
      "usage: ilc-sim --can IFACE [options]\n"
      "The simulated cell on a CAN bus: joint drives 1..6, camera 0x10 and world supervisor 0x11\n"
      "(CANopen dictionary of hal/README.md, contract in docs/can.md) as one process. Boots the\n"
      "nodes (boot-up heartbeats), answers NMT, and once started: every SYNC is answered by each\n"
      "drive's feedback and the camera's image features; set-points take effect at the next SYNC;\n"
      "the world resets on the trial-control message. Drives stop with EMCY 0x8130 when the\n"
      "master's heartbeat is lost and with 0x8250 on an RPDO timeout. Runs until SIGINT/SIGTERM.\n"
      "With cell.cameras = 2 the world's second camera (sim.camera2) is node 0x12 and answers\n"
      "every SYNC after 0x10 (ilc-train needs the same setting).\n\n"
      "options:\n"
      "  --can IFACE            SocketCAN interface (vcan0, can0, ...)\n"
      "  --no-world-node        no node 0x11: a cell of six drives and a camera, as a real one;\n"
      "                         the master returns the arm to the start through the drives\n"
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

constexpr ie::Program kProgram{"ilc-sim"};

hal::Nanos parse_ms(const std::string& option, const std::string& text) {
  return hal::milliseconds(ie::parse_whole_number(option, text, 1, 60'000, "milliseconds"));
}

using Clock = ilc::timing::MonotonicClock;

// What the cell is run with besides the configuration.
struct SimOptions {
  canopen::SlaveCellConfig slaves;
  std::string iface, log_path, timing_path;
  bool quiet = false;
};

// The cell with `Cameras` cameras (cell.cameras): the slaves' loop and the
// socket's filters take the second camera's node 0x12 only when there is one.
template <std::size_t Cameras>
int run(const ie::ExperimentConfig& cfg, const SimOptions& options) {
  using Loop = canopen::SlaveCellLoop<ilc::sim::WorldPlant, Clock, 1000, Cameras>;
  using Ring = ilc::loop::SpscRing<typename Loop::Record, 4096>;
  const canopen::SlaveCellConfig& so = options.slaves;
  const std::string& iface = options.iface;
  const std::string& log_path = options.log_path;
  const std::string& timing_path = options.timing_path;
  const bool quiet = options.quiet;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> log(nullptr, &std::fclose);
  if (!log_path.empty()) {
    log.reset(std::fopen(log_path.c_str(), "w"));
    if (!log) return kProgram.fail("cannot write " + log_path + ": " + std::strerror(errno));
  }
  try {
    ilc::sim::World world(ie::world_config_for(cfg));
    ilc::sim::WorldPlant plant(world);
    hal::SocketCanOptions bo;
    bo.interface = iface;
    const auto cell_filters = hal::cell_filters(so.world_node, Cameras);
    if (!cell_filters) return kProgram.fail("the cell's CAN filters: " + std::string(hal::to_string(cell_filters.status())), 3);
    const hal::FilterList& filters = cell_filters.value();
    bo.filters.assign(filters.view().begin(), filters.view().end());
    hal::SocketCanBus socket_bus(bo);
    if (const hal::Status s = socket_bus.open(); s != hal::Status::kOk)
      return kProgram.fail(hal::describe_open_failure(iface, s), 3);
    if (so.camera_fd && !socket_bus.fd_enabled())
      return kProgram.fail("--camera-fd needs a CAN FD interface (MTU 72); " + iface + " is classic", 2);
    std::optional<hal::CandumpWriter> log_writer;  // whole records only (hal/candump_format.hpp)
    if (log) log_writer.emplace(log.get(), iface);
    hal::LoggingBus bus(socket_bus, log_writer ? &*log_writer : nullptr, hal::wall_clock_offset());

    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);

    // A SYNC-driven slave: no SYNC for a while is no fault (the master may be
    // between trials), so the tick may take an hour; the stop flag ends the wait.
    Clock clock;
    auto cell = std::make_unique<Loop>(plant, bus, clock, so, ilc::loop::seconds(3600), &g_stop);
    // The drives' view of every cycle, drained off the loop thread.
    auto ring = std::make_unique<Ring>();
    std::vector<canopen::SlaveCellSample> rows;
    auto sink = [&rows](const typename Loop::Record& r) { rows.push_back(r.payload); };
    ilc::timing::LogDrain<Ring, decltype(sink)> drain(*ring, sink);
    drain.start();
    if (!quiet) {
      std::printf("ilc-sim: drives 1-6, camera 0x10%s%s on %s (seed %llu, noise %.3g px, latency %d)\n",
                  Cameras == 2 ? ", camera 0x12" : "", so.world_node ? ", world 0x11" : " (no world node)", iface.c_str(),
                  static_cast<unsigned long long>(cfg.seed), cfg.noise_px, cfg.latency_frames);
      std::fflush(stdout);
    }
    (void)cell->run_until_stopped(*ring);
    drain.stop();

    const canopen::SlaveCellCounters& c = cell->cell().counters();
    bus.finish_log();  // every frame still in the log ring to the writer, before its last flush
    if (log_writer && (!log_writer->flush() || log_writer->lines_lost() > 0)) {
      return kProgram.fail("cannot write the log " + log_path + ": " + std::to_string(log_writer->lines_lost()) +
                  " lines could not be written", 4);
    }
    if (log_writer && bus.frames_dropped() > 0)
      return kProgram.fail("the log " + log_path + " is not complete: " + std::to_string(bus.frames_dropped()) +
                  " frames were not logged (the log ring was full: the writer fell behind)", 4);
    if (!timing_path.empty()) {
      std::string csv = "counter,setpoints,sync_to_last_setpoint_us\n";
      for (const canopen::SlaveCellSample& r : rows) {
        if (r.previous_counter == 0) continue;
        char line[96];
        if (r.previous_setpoints > 0) {
          std::snprintf(line, sizeof line, "%u,%u,%.3f\n", static_cast<unsigned>(r.previous_counter),
                        static_cast<unsigned>(r.previous_setpoints), ilc::loop::to_microseconds(r.previous_sync_to_last_setpoint));
        } else {
          std::snprintf(line, sizeof line, "%u,0,\n", static_cast<unsigned>(r.previous_counter));
        }
        csv += line;
      }
      ie::OutputDirectory::write_file_atomically(timing_path, csv);
    }
    if (!quiet) {
      const auto& st = cell->executor().statistics();
      std::printf(
          "ilc-sim: stopped; %llu SYNCs, %llu trial resets, %llu steps, rx %llu (%llu malformed), tx %llu "
          "(%llu failed); cell loop: %llu cycles, %u overruns, %u SYNCs missed, cycle p50 %.1f us max %.1f us\n",
          (unsigned long long)c.syncs, (unsigned long long)c.trial_resets, (unsigned long long)c.steps,
          (unsigned long long)c.frames_received, (unsigned long long)c.frames_malformed,
          (unsigned long long)cell->cell().transmitter().sent(),
          (unsigned long long)cell->cell().transmitter().failures(), (unsigned long long)st.cycles, st.overruns,
          st.skipped, ilc::loop::to_microseconds(st.write_time.percentile(50000) + st.read_time.percentile(50000)),
          ilc::loop::to_microseconds(st.write_time.max() + st.read_time.max()));
    }
  } catch (const ie::OutputError& e) {
    return kProgram.fail(e.what(), 4);
  } catch (const std::exception& e) {
    return kProgram.fail(e.what());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  ie::ExperimentConfig cfg;
  ie::ExperimentOptions experiment_options;
  canopen::SlaveCellConfig so;
  std::string iface, log_path, timing_path;
  bool quiet = false;
  ie::CommandLine cl;
  cl.option("--can", [&](const std::string& v) { iface = v; });
  cl.flag("--no-world-node", [&] { so.world_node = false; });
  cl.flag("--camera-fd", [&] { so.camera_fd = true; });
  cl.option("--heartbeat-ms", [&](const std::string& v) { so.heartbeat_period = parse_ms("--heartbeat-ms", v); });
  cl.option("--master-timeout-ms", [&](const std::string& v) {
    so.master_heartbeat_timeout = parse_ms("--master-timeout-ms", v);
  });
  cl.option("--rpdo-timeout-ms", [&](const std::string& v) { so.rpdo_timeout = parse_ms("--rpdo-timeout-ms", v); });
  cl.option("--log", [&](const std::string& v) { log_path = v; });
  cl.option("--timing", [&](const std::string& v) { timing_path = v; });
  cl.flag("--quiet", [&] { quiet = true; });
  if (const int rc = cl.parse_for_main(argc, argv, &experiment_options, kProgram, [&] { usage(cfg); }); rc >= 0) return rc;
  if (iface.empty()) return kProgram.fail("--can IFACE is required (see --help)");
  if (std::string e = experiment_options.build(cfg, ie::check_world); !e.empty()) return kProgram.fail(e);

  SimOptions options{so, iface, log_path, timing_path, quiet};
  return cfg.cameras == 2 ? run<2>(cfg, options) : run<1>(cfg, options);
}
