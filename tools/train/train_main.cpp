// ilc-train: the controller process. Runs the paper's experiment (ILC-NN and
// dynamic Broyden, the ExperimentRunner ilc-demo uses, the same configuration
// file and options) against the simulated cell over a CAN bus - ilc-sim on a
// SocketCAN interface, or the nodes on a thread over an in-process loopback bus
// - and writes the same result files as ilc-demo.
#include <sys/prctl.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <iterator>
#include <memory>
#include <optional>
#include <string>

#include "bus_plant.hpp"
#include "experiment_options.hpp"
#include "experiment_session.hpp"
#include "heartbeat_thread.hpp"
#include "ilc/hal/loopback_bus.hpp"
#include "ilc/hal/node_filters.hpp"
#include "ilc/hal/socketcan_bus.hpp"
#include "logging_bus.hpp"
#include "stop_signal.hpp"
#include "threaded_sim.hpp"

namespace ie = ilc::experiment;
namespace hal = ilc::hal;
using ilc::sim_node::SystemBusClock;

namespace {

void usage(const ie::ExperimentConfig& defaults) {
  std::printf(
      "usage: ilc-train (--can IFACE | --loopback) [options]\n"
      "The controller process of the experiment: runs the trials of ILC-NN and dynamic Broyden\n"
      "(the same runner and configuration as ilc-demo) against the simulated cell over CAN\n"
      "(start `ilc-sim --can IFACE` with the same configuration first, or in any order: this\n"
      "program waits for the nodes) and writes trials.csv, errors_*.csv, demonstration.csv and\n"
      "summary.txt to the output directory (tools/plot-demo DIR draws the figures).\n\n"
      "bus:\n"
      "  --can IFACE          SocketCAN interface (vcan0, can0, ...)\n"
      "  --loopback           no kernel CAN: the simulated nodes on a thread over an in-process\n"
      "                       loopback bus, in real time (what tools/hil-bench compares with vcan)\n"
      "  --period MS          SYNC period: 0 = lockstep, the next SYNC as soon as a cycle is\n"
      "                       complete (default; tests), 20 = real time with absolute deadlines\n"
      "  --reply-timeout MS   how long a SYNC's replies may take (default 200)\n"
      "  --bringup-timeout S  how long to wait for the nodes' first heartbeats (default 10)\n"
      "  --log FILE           candump -L format log of every frame this process sent or received\n"
      "  --timing FILE        per-cycle timing CSV (SYNC -> replies, compute, RPDO send, jitter)\n"
      "  --sim-timing FILE    with --loopback: the drives' view, SYNC -> last set-point, CSV\n"
      "  --quiet              no per-trial progress lines\n"
      "  --help               this text\n\n"
      "experiment (as ilc-demo):\n%s\n"
      "The output directory is locked while a run uses it (a second run on it is refused), and\n"
      "its result files are replaced only by a complete new set (written aside, then renamed).\n"
      "SIGINT/SIGTERM stop the run cleanly: the trial in progress is aborted, the drives are\n"
      "stopped and the network put to pre-operational, the log is completed, the results are\n"
      "not written (the directory keeps what it had). During bring-up the signal takes effect\n"
      "when bring-up ends (at most --bringup-timeout).\n\n"
      "exit status: 0 done, 1 the bus failed during the run (trials aborted, timeouts) or the\n"
      "cell runs another world configuration than this one (checked at every trial's start),\n"
      "2 bad option or configuration, 3 the network could not be brought up, 4 the results,\n"
      "the log or a timing file could not be written or the output directory is in use,\n"
      "128+N stopped by signal N.\n\n"
      "settings (defaults = the paper's values):\n%s",
      ie::ExperimentOptions::help(), ie::describe(defaults).c_str());
}

// Forwards to the bus plant and checks, at the first sample of every trial,
// that the cell reports what this process's configuration predicts (the
// world's start is fixed by the seed, reset perturbation, noise and latency):
// ilc-sim started with another --config/--set would silently give other results.
class ConfigCheckingPlant final : public ie::TrialPlant {
 public:
  // `probe`: a world of this configuration, used for nothing else.
  ConfigCheckingPlant(ie::TrialPlant& inner, ilc::sim::World& probe) : inner_(inner), probe_(probe) {}
  bool reset_trial(int trial) override {
    trial_ = trial;
    first_ = true;
    return inner_.reset_trial(trial);
  }
  ie::PlantSample sample() override {
    ie::PlantSample s = inner_.sample();
    if (s.ok && first_) {
      first_ = false;
      probe_.reset_trial(static_cast<std::uint64_t>(trial_));
      // The codec rounds to 1e-9 m / 1e-6 rad: anything beyond half a step is another world.
      const double df = (s.features - probe_.camera_features()).cwiseAbs().maxCoeff();
      const double dq = (s.joints - probe_.joint_positions()).cwiseAbs().maxCoeff();
      if (!(df <= 0.6 * hal::dict::kImageCoordinateResolution) || !(dq <= 0.6 * hal::dict::kPositionResolution)) {
        if (mismatches_ == 0)
          std::fprintf(stderr,
                       "ilc-train: the cell's start of trial %d differs from this configuration's (features by %.3g m, "
                       "joints by %.3g rad): is ilc-sim running with the same --config/--set?\n",
                       trial_ + 1, df, dq);
        ++mismatches_;
      }
    }
    return s;
  }
  bool apply(const ie::Joints& u) override { return inner_.apply(u); }
  void stop() override { inner_.stop(); }
  [[nodiscard]] int mismatches() const { return mismatches_; }

 private:
  ie::TrialPlant& inner_;
  ilc::sim::World& probe_;
  int trial_ = 0;
  bool first_ = false;
  int mismatches_ = 0;
};

constexpr int kExitOutput = 4;

int fail(const std::string& msg, int code = 2) {
  std::fprintf(stderr, "ilc-train: %s\n", msg.c_str());
  return code;
}

void print_counters(const ilc::train::BusPlantCounters& c, const hal::BusStatistics& s) {
  std::printf(
      "bus: %llu SYNCs, %llu complete cycles, %llu reply timeouts, %llu stale and %llu duplicate replies, "
      "%llu malformed, %llu unexpected, %llu EMCY, %llu trial-control retries, %llu lost nodes, "
      "%llu send failures, %llu set-point components saturated at 32 rad/s, %llu SYNCs more than a period "
      "late; tx %llu frames (%llu retries), rx %llu (%llu dropped)\n",
      (unsigned long long)c.syncs_sent, (unsigned long long)c.cycles_complete, (unsigned long long)c.reply_timeouts,
      (unsigned long long)c.stale_replies, (unsigned long long)c.duplicate_replies,
      (unsigned long long)c.malformed_frames, (unsigned long long)c.unexpected_frames,
      (unsigned long long)c.emcy_received, (unsigned long long)c.ack_retries, (unsigned long long)c.nodes_lost,
      (unsigned long long)c.send_failures, (unsigned long long)c.setpoints_saturated,
      (unsigned long long)c.deadline_overruns, (unsigned long long)s.tx_frames, (unsigned long long)s.tx_retries,
      (unsigned long long)s.rx_frames, (unsigned long long)s.rx_dropped);
}

}  // namespace

int main(int argc, char** argv) {
  ie::ExperimentConfig cfg;
  ie::ExperimentOptions experiment_options;
  std::string iface, log_path, timing_path, sim_timing_path;
  bool loopback = false, quiet = false;
  ilc::train::BusPlantOptions po;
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
      } else if (a == "--loopback") {
        loopback = true;
      } else if (a == "--period") {
        po.period = hal::milliseconds(ie::parse_whole_number(a, value(), 0, 10'000));
      } else if (a == "--reply-timeout") {
        po.reply_timeout = hal::milliseconds(ie::parse_whole_number(a, value(), 1, 60'000));
      } else if (a == "--bringup-timeout") {
        po.bringup_timeout = hal::seconds(ie::parse_whole_number(a, value(), 1, 3600));
      } else if (a == "--log") {
        log_path = value();
      } else if (a == "--timing") {
        timing_path = value();
      } else if (a == "--sim-timing") {
        sim_timing_path = value();
      } else if (a == "--quiet") {
        quiet = true;
      } else if (!experiment_options.consume(argc, argv, i)) {
        return fail("unknown option '" + a + "' (see --help)");
      }
    } catch (const std::exception& e) {
      return fail(e.what());
    }
  }
  if (iface.empty() == !loopback) return fail("give exactly one of --can IFACE and --loopback (see --help)");
  if (!sim_timing_path.empty() && !loopback) return fail("--sim-timing needs --loopback (ilc-sim has its own --timing)");
  if (std::string e = experiment_options.build(cfg); !e.empty()) return fail(e);
  po.record_timing = !timing_path.empty();
  if (po.period > hal::Nanos{0}) (void)prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);  // ns wake-ups

  // Locked from here to the end: a second run on the same directory is refused now.
  std::unique_ptr<ie::OutputDirectory> out;
  try {
    out = std::make_unique<ie::OutputDirectory>(cfg.out_dir);
  } catch (const ie::OutputError& e) {
    return fail(e.what(), kExitOutput);
  }
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> log(nullptr, &std::fclose);
  if (!log_path.empty()) {
    log.reset(std::fopen(log_path.c_str(), "w"));
    if (!log) return fail("cannot write " + log_path + ": " + std::strerror(errno), kExitOutput);
  }
  ilc::train::install_stop_handlers();
  try {
    // Everything slow is built before any socket is open or the nodes are started.
    const ilc::sim::World reference(ie::world_config_for(cfg));  // demonstration + kinematics for reporting
    ilc::sim::World probe(ie::world_config_for(cfg));            // the configuration check's world
    ie::ExperimentRunner runner(cfg, reference.demonstration(), reference.model());
    runner.set_stop_flag(&ilc::train::stop_flag());
    SystemBusClock clock;

    // The bus: SocketCAN, or a real-time loopback medium with the nodes on a thread.
    std::optional<hal::SocketCanBus> socket_bus;
    std::shared_ptr<hal::LoopbackMedium> medium;
    std::optional<hal::LoopbackBus> loop_bus;
    std::optional<hal::SocketCanBus> heartbeat_socket;  // the heartbeat thread's own endpoint
    std::optional<hal::LoopbackBus> heartbeat_loop;
    hal::CanBus* heartbeat_raw = nullptr;
    const hal::CanFilter nothing[] = {ilc::train::kReceiveNothing};
    std::unique_ptr<ilc::train::ThreadedSim> sim;
    hal::CanBus* raw = nullptr;
    const hal::FilterList filters = hal::consumed_filters(hal::NodeRole::Master);
    if (loopback) {
      medium = hal::LoopbackMedium::create();
      loop_bus.emplace(medium, "master");
      (void)loop_bus->set_filters(filters.view());
      heartbeat_loop.emplace(medium, "master-heartbeat", hal::LoopbackBusOptions{.error_mask = 0});
      (void)heartbeat_loop->set_filters(nothing);
      heartbeat_raw = &*heartbeat_loop;
      ilc::sim_node::SimNodesOptions so;
      so.record_timing = !sim_timing_path.empty();
      sim = std::make_unique<ilc::train::ThreadedSim>(medium, ie::world_config_for(cfg), so);
      raw = &*loop_bus;
      iface = "loopback";
    } else {
      hal::SocketCanOptions so;
      so.interface = iface;
      so.filters.assign(filters.view().begin(), filters.view().end());
      socket_bus.emplace(so);
      if (const hal::Status s = socket_bus->open(); s != hal::Status::kOk) {
        std::string hint = s == hal::Status::kNotSupported ? " (this kernel has no SocketCAN: use tools/with-vcan)"
                           : s == hal::Status::kNoSuchInterface ? " (create it: tools/vcan-up " + iface + ")"
                                                               : "";
        return fail("cannot open " + iface + ": " + std::string(hal::to_string(s)) + hint, 3);
      }
      raw = &*socket_bus;
      hal::SocketCanOptions ho;
      ho.interface = iface;
      ho.filters.assign(std::begin(nothing), std::end(nothing));
      ho.error_mask = 0;
      heartbeat_socket.emplace(ho);
      if (const hal::Status s = heartbeat_socket->open(); s != hal::Status::kOk)
        return fail("cannot open a second socket on " + iface + ": " + std::string(hal::to_string(s)), 3);
      heartbeat_raw = &*heartbeat_socket;
    }
    // One writer for both threads' buses: it orders their lines and writes whole records only.
    std::optional<hal::CandumpWriter> log_writer;
    if (log) log_writer.emplace(log.get(), iface);
    hal::CandumpWriter* writer = log_writer ? &*log_writer : nullptr;
    ilc::sim_node::LoggingBus bus(*raw, clock, writer);
    ilc::sim_node::LoggingBus heartbeat_bus(*heartbeat_raw, clock, writer);
    po.send_heartbeat = false;  // the heartbeat thread below does
    ilc::train::BusPlant plant(bus, clock, po);
    ConfigCheckingPlant checked(plant, probe);

    ilc::train::HeartbeatThread heartbeat(heartbeat_bus);
    heartbeat.start();
    if (!quiet) std::printf("ilc-train: waiting for the cell's nodes on %s ...\n", iface.c_str());
    std::fflush(stdout);
    if (!plant.start_network()) return fail("network bring-up failed: " + plant.last_error(), 3);
    if (!quiet) std::printf("ilc-train: drives 1-6, camera 0x10, world 0x11 operational; period %s\n",
                            po.period > hal::Nanos{0}
                                ? (std::to_string(po.period / 1'000'000) + " ms").c_str()
                                : "lockstep");

    bool bus_failed = false;
    auto on_trial = [&](const ie::TrialResult& r) {
      if (r.aborted && !plant.last_error().empty()) bus_failed = true;
      if (!quiet || r.aborted) {
        std::printf("%s\n", ie::progress_line(r, cfg.trials).c_str());
        if (r.aborted && !plant.last_error().empty()) std::printf("        bus: %s\n", plant.last_error().c_str());
      }
      plant.clear_error();
      std::fflush(stdout);
    };
    const std::vector<ie::NamedRun> runs = ie::run_methods(runner, checked, cfg, on_trial);
    plant.stop_network();
    heartbeat.stop();
    if (sim) sim->stop();
    std::string log_error;
    if (log_writer && (!log_writer->flush() || log_writer->lines_lost() > 0))
      log_error = std::to_string(log_writer->lines_lost()) + " of " +
                  std::to_string(log_writer->lines_written() + log_writer->lines_lost()) + " lines could not be written";
    if (log && std::fclose(log.release()) != 0 && log_error.empty()) log_error = std::string("close: ") + std::strerror(errno);
    if (!log_error.empty()) std::fprintf(stderr, "ilc-train: cannot write the log %s: %s\n", log_path.c_str(), log_error.c_str());
    if (ilc::train::stop_signal() != 0) {
      int complete = 0;
      for (const auto& nr : runs)
        for (const auto& t : nr.run.trials) complete += t.aborted ? 0 : 1;
      std::fprintf(stderr,
                   "ilc-train: stopped by %s: the trial in progress was aborted, the drives stopped and the network "
                   "put to pre-operational; %d trial(s) were complete; their results are not written (%s keeps what it "
                   "had)%s\n",
                   ilc::train::stop_signal_name(), complete, cfg.out_dir.c_str(),
                   log_path.empty() || !log_error.empty() ? "" : ("; the log " + log_path + " is complete").c_str());
      return 128 + ilc::train::stop_signal();
    }
    const std::string summary = ie::write_outputs(*out, cfg, runs, reference);
    if (!timing_path.empty()) ilc::train::write_cycle_timing_csv(timing_path, plant.timing(), po.period);
    if (sim && !sim_timing_path.empty()) ilc::sim_node::write_sync_responses_csv(sim_timing_path, sim->nodes().timing());
    std::printf("\n%s\n", summary.c_str());
    print_counters(plant.counters(), bus.statistics());
    if (heartbeat.failures() > 0) std::printf("heartbeat: %llu sends failed\n", (unsigned long long)heartbeat.failures());
    std::printf("results: %s/trials.csv, %s/errors_*.csv, %s/summary.txt\n", cfg.out_dir.c_str(),
                cfg.out_dir.c_str(), cfg.out_dir.c_str());
    if (checked.mismatches() > 0)
      return fail(std::to_string(checked.mismatches()) +
                      " trial(s) started from another state than this configuration gives: the cell runs another "
                      "configuration, the results do not describe this one",
                  1);
    if (!log_error.empty()) return fail("the results are complete, the log is not (see above)", kExitOutput);
    const auto& c = plant.counters();
    if (bus_failed || c.reply_timeouts > 0 || c.ack_timeouts > 0 || c.send_failures > 0 || c.nodes_lost > 0 ||
        heartbeat.failures() > 0)
      return fail("the bus failed during the run (see the counters above)", 1);
  } catch (const ie::OutputError& e) {
    return fail(e.what(), kExitOutput);
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  return 0;
}
