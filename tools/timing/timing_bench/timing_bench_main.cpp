// ilc-timing-bench: the cycle loop on the host, measured (a benchmark: it
// reports figures, it does not pass or fail on them). tools/timing-bench runs
// it next to cyclictest and writes the side-by-side table.
//
//   ilc-timing-bench [--cycles N] [--period-us P] [--priority P] [--no-mlock]
//                    [--no-dma-latency] [--no-cycle-log] [--cpu C] [--policy count|skip|stop]
//                    [--out DIR]
//
// The loop: CycleExecutor with ClockTrigger on CLOCK_MONOTONIC (absolute
// clock_nanosleep deadlines), SCHED_FIFO and mlockall when granted, a
// PM QoS request on /dev/cpu_dma_latency (as cyclictest), a
// synthetic arm as the hardware (read: the features of the synthetic plant,
// write: integrate the plant with the command), the paper-sized float
// controller ilc::vs::IlcNn<float> as the update (one step() per cycle). The
// controller's trial ends every 251 cycles: end_trial()/begin_trial() run in
// the slack before the next release (between two executor runs on the same
// time grid), not inside a cycle. Every cycle is logged through a lock-free
// SPSC ring drained by a second thread into cycles.csv.
//
// Written to DIR (default out/timing):
//   loop.json            statistics: wake-up latency and step time (min, avg,
//                        p50, p99, p99.9, max in ns; the wake-up latency in
//                        1 us bins up to 100 ms, the step in 10 ns bins up to
//                        1 ms), overruns, what real-time settings were granted
//   loop_histogram.csv   series,bin_lower_ns,bin_width_ns,count: the non-empty
//                        bins of wake_latency, then of step_time, then one
//                        overflow row per series (bin_lower_ns = "overflow")
//   cycles.csv           one line per cycle (from the log ring; header only with
//                        --no-cycle-log, the records are then drained and dropped)
#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>

#include "ilc/timing/json_text.hpp"
#include "ilc/core/visual_servo.hpp"
#include "ilc/loop/loop.hpp"
#include "ilc/timing/log_drain.hpp"
#include "ilc/timing/monotonic_clock.hpp"
#include "ilc/timing/paper_controller_setup.hpp"
#include "ilc/timing/realtime_setup.hpp"
#include "ilc/timing/synthetic_servo_plant.hpp"

namespace {

using ilc::loop::HardwareStatus;
using ilc::loop::Nanos;
using Controller = ilc::vs::IlcNn<float>;
using Plant = ilc::timing::SyntheticServoPlant<float>;
// 1 us bins up to 100 ms (tools/timing-bench runs cyclictest -h 100000 to match): on a
// loaded or virtual machine more than 0.1 % of the wake-ups can exceed a 1 ms range,
// and then p99.9 would only say "beyond the histogram".
constexpr std::uint32_t kBins = 100000;
// The step takes 0.2-1 us on a fast machine: 10 ns bins (the same 100 000 of them
// reach 1 ms, and the max beyond stays exact), so p50 is not "bin 0".
constexpr Nanos kStepBin = 10;

// The process image shared by the hardware and the update step.
using ProcessImage = ilc::loop::ServoImage<8, 6>;

// A synthetic arm + camera: the plant integrated per cycle.
class SyntheticArm {
 public:
  SyntheticArm(const Plant& plant, ProcessImage& image) : plant_(plant), image_(image) {}

  void reset_trial(int trial) noexcept {
    k_ = 0;
    state_ = plant_.initial_state(trial, ilc::timing::scenario_ilc_params<Controller>().eps_f(0));
  }
  HardwareStatus read(Nanos, Nanos) noexcept {
    for (std::size_t i = 0; i < 8; ++i) image_.features[i] = static_cast<double>(state_(static_cast<Eigen::Index>(i)));
    return HardwareStatus::kOk;
  }
  HardwareStatus write(Nanos, Nanos) noexcept {
    Plant::Joints u = Plant::Joints::Zero();
    if (!image_.halt)
      for (std::size_t j = 0; j < 6; ++j) u(static_cast<Eigen::Index>(j)) = static_cast<float>(image_.command[j]);
    if (k_ < Plant::K - 1) state_ = plant_.advance(k_, state_, u);
    ++k_;
    return HardwareStatus::kOk;
  }
  HardwareStatus safe_stop() noexcept {
    image_.command.fill(0.0);
    image_.halt = true;
    return HardwareStatus::kOk;
  }

 private:
  const Plant& plant_;
  ProcessImage& image_;
  Plant::Features state_ = Plant::Features::Zero();
  int k_ = 0;
};

struct Options {
  std::uint64_t cycles = 100000;
  long period_us = 1000;
  int priority = 80;
  bool mlock = true;
  bool dma_latency = true;
  bool cycle_log = true;
  int cpu = -1;
  ilc::loop::OverrunPolicy policy = ilc::loop::OverrunPolicy::kCount;
  std::string out = "out/timing";
};

constexpr const char* kUsage =
    "usage: ilc-timing-bench [--cycles N] [--period-us P] [--priority P (0: none)] [--no-mlock] "
    "[--no-dma-latency] [--no-cycle-log] [--cpu C] [--policy count|skip|stop] [--out DIR]\n";

// A bad command line: the reason, exit 2 (as every program of the project).
[[noreturn]] void usage(const char* why) {
  std::fprintf(stderr, "ilc-timing-bench: %s\n", why);
  std::exit(2);
}

long parse_long(const char* s, long lo, long hi, const char* what) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(s, &end, 10);
  if (errno || !end || *end || v < lo || v > hi) {
    std::string msg = std::string("bad value '") + s + "' for " + what + " (" + std::to_string(lo) + ".." +
                      std::to_string(hi) + ")";
    usage(msg.c_str());
  }
  return v;
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) usage((a + " needs a value").c_str());
      return argv[++i];
    };
    if (a == "--cycles") o.cycles = static_cast<std::uint64_t>(parse_long(value(), 1, 100000000, "--cycles"));
    else if (a == "--period-us") o.period_us = parse_long(value(), 50, 1000000, "--period-us");
    else if (a == "--priority") o.priority = static_cast<int>(parse_long(value(), 0, 99, "--priority"));
    else if (a == "--no-mlock") o.mlock = false;
    else if (a == "--no-dma-latency") o.dma_latency = false;
    else if (a == "--no-cycle-log") o.cycle_log = false;
    else if (a == "--cpu") o.cpu = static_cast<int>(parse_long(value(), -1, 4095, "--cpu"));
    else if (a == "--out") o.out = value();
    else if (a == "--policy") {
      const std::string p = value();
      if (p == "count") o.policy = ilc::loop::OverrunPolicy::kCount;
      else if (p == "skip") o.policy = ilc::loop::OverrunPolicy::kSkip;
      else if (p == "stop") o.policy = ilc::loop::OverrunPolicy::kStop;
      else usage(("unknown policy '" + p + "'").c_str());
    } else if (a == "-h" || a == "--help") {
      std::fputs(kUsage, stdout);
      std::fputs("\nThe loop of docs/timing.md, \"4.\", on this machine: the executor at the period, real-time\n"
                 "set-up as granted, latency histograms and a per-cycle CSV into --out (default out/timing).\n",
                 stdout);
      std::exit(0);
    } else {
      usage(("unknown option '" + a + "' (see --help)").c_str());
    }
  }
  return o;
}

using ilc::timing::json_escape;

template <typename H>
void write_stats_json(std::FILE* f, const char* name, const H& h, bool comma) {
  std::fprintf(f,
               "  \"%s\": {\"count\": %" PRIu64 ", \"min\": %" PRId64 ", \"avg\": %" PRId64 ", \"p50\": %" PRId64
               ", \"p99\": %" PRId64 ", \"p999\": %" PRId64 ", \"max\": %" PRId64 ", \"overflow\": %" PRIu64
               ", \"underflow\": %" PRIu64 ", \"bin_width\": %" PRId64 "}%s\n",
               name, h.count(), h.min(), h.mean(), h.percentile(50000), h.percentile(99000), h.percentile(99900),
               h.max(), h.overflow(), h.underflow(), h.bin_width(), comma ? "," : "");
}

template <typename H>
void print_row(const char* name, const H& h) {
  auto us = [](Nanos v) { return static_cast<double>(v) / 1000.0; };
  std::printf("%-22s %8.1f %8.1f %8.1f %8.1f %8.1f %9.1f\n", name, us(h.min()), us(h.percentile(50000)),
              us(h.percentile(99000)), us(h.percentile(99900)), us(h.max()), us(h.mean()));
}

}  // namespace

int main(int argc, char** argv) {
  const Options opt = parse(argc, argv);
  std::error_code ec;
  std::filesystem::create_directories(opt.out, ec);
  if (ec) {
    std::fprintf(stderr, "ilc-timing-bench: cannot create %s: %s\n", opt.out.c_str(), ec.message().c_str());
    return 1;
  }

  // Everything the loop touches is built here, before the loop thread starts.
  auto plant = std::make_unique<Plant>();
  auto controller = std::make_unique<Controller>();
  if (!ok(ilc::timing::setup_ilc_on_plant(*controller, *plant, ilc::timing::scenario_ilc_params<Controller>()))) {
    std::fprintf(stderr, "ilc-timing-bench: controller set-up failed\n");
    return 1;
  }
  ProcessImage image;
  SyntheticArm arm(*plant, image);
  ilc::loop::TrialStepUpdate<Controller, ProcessImage> update(*controller, image);
  ilc::timing::MonotonicClock clock;
  ilc::loop::ClockTrigger<ilc::timing::MonotonicClock> trigger(clock);
  ilc::loop::ExecutorConfig config;
  config.period = static_cast<Nanos>(opt.period_us) * ilc::loop::kNanosPerMicro;
  config.overrun = opt.policy;
  config.start_delay = 10 * config.period;
  config.work_histogram_bin = kStepBin;
  using Executor = ilc::loop::CycleExecutor<SyntheticArm, ilc::loop::TrialStepUpdate<Controller, ProcessImage>,
                                            ilc::loop::ClockTrigger<ilc::timing::MonotonicClock>, kBins>;
  auto executor = std::make_unique<Executor>(arm, update, trigger, config);

  using Ring = ilc::loop::SpscRing<ilc::loop::CycleRecord<>, 8192>;
  auto ring = std::make_unique<Ring>();
  const std::string cycles_path = opt.out + "/cycles.csv";
  std::FILE* cycles_csv = std::fopen(cycles_path.c_str(), "w");
  if (!cycles_csv) {
    std::fprintf(stderr, "ilc-timing-bench: cannot write %s\n", cycles_path.c_str());
    return 1;
  }
  std::fprintf(cycles_csv, "cycle,release_ns,wake_latency_ns,update_ns,work_ns,overruns,skipped\n");
  const bool write_cycles = opt.cycle_log;
  auto sink = [cycles_csv, write_cycles](const ilc::loop::CycleRecord<>& r) {
    if (!write_cycles) return;  // still drained and counted, not written
    std::fprintf(cycles_csv, "%" PRIu64 ",%" PRId64 ",%" PRId64 ",%" PRId64 ",%" PRId64 ",%" PRIu32 ",%" PRIu32 "\n",
                 r.cycle, r.release, r.wake_latency, r.update_time, r.work_time, r.overruns, r.skipped);
  };
  ilc::timing::LogDrain<Ring, decltype(sink)> drain(*ring, sink);
  drain.start();

  ilc::timing::RealtimeGrant grant;
  ilc::loop::RunResult last;
  int trials = 0;
  int controller_failures = 0;
  std::thread loop_thread([&] {
    ilc::timing::RealtimeRequest req;
    req.lock_memory = opt.mlock;
    req.fifo_priority = opt.priority;
    req.cpu = opt.cpu;
    req.cpu_dma_latency_us = opt.dma_latency ? 0 : -1;
    grant = ilc::timing::apply_realtime(req);
    std::uint64_t left = opt.cycles;
    Nanos next = trigger.now() + config.start_delay;
    while (left > 0) {
      if (!update.begin_trial()) {
        ++controller_failures;
        break;
      }
      arm.reset_trial(trials);
      last = executor->resume(next, left, *ring);
      left -= last.cycles;
      next = last.next_release;
      if (!update.end_trial()) ++controller_failures;
      ++trials;
      if (last.exit != ilc::loop::LoopExit::kFinished) break;  // cycle limit or a fault
    }
    ilc::timing::release_realtime(grant);
  });
  loop_thread.join();
  drain.stop();
  std::fclose(cycles_csv);

  const auto& st = executor->statistics();
  std::printf("ilc-timing-bench: %" PRIu64 " cycles at %ld us, policy %s, %d trials, exit: %s\n", st.cycles,
              opt.period_us, ilc::loop::to_string(opt.policy), trials, ilc::loop::to_string(last.exit));
  std::fputs(grant.report.c_str(), stdout);
  std::printf("%-22s %8s %8s %8s %8s %8s %9s\n", "[us]", "min", "p50", "p99", "p99.9", "max", "avg");
  print_row("wake-up latency", st.wake_latency);
  print_row("step() (update)", st.update_time);
  std::printf("overruns %" PRIu32 ", skipped %" PRIu32 ", log records %" PRIu32 " pushed, %" PRIu64
              " drained, %" PRIu32 " dropped\n",
              st.overruns, st.skipped, ring->pushed(), drain.drained(), ring->dropped());

  const std::string json_path = opt.out + "/loop.json";
  std::FILE* f = std::fopen(json_path.c_str(), "w");
  if (!f) {
    std::fprintf(stderr, "ilc-timing-bench: cannot write %s\n", json_path.c_str());
    return 1;
  }
  std::fprintf(f, "{\n  \"program\": \"ilc-timing-bench\",\n  \"units\": \"ns\",\n");
  std::fprintf(f, "  \"cycles\": %" PRIu64 ",\n  \"requested_cycles\": %" PRIu64 ",\n  \"period_ns\": %" PRId64 ",\n",
               st.cycles, opt.cycles, config.period);
  std::fprintf(f, "  \"policy\": \"%s\",\n  \"exit\": \"%s\",\n  \"trials\": %d,\n  \"controller_failures\": %d,\n",
               ilc::loop::to_string(opt.policy), ilc::loop::to_string(last.exit), trials, controller_failures);
  std::fprintf(f, "  \"overruns\": %" PRIu32 ",\n  \"skipped\": %" PRIu32 ",\n  \"worst_finish_late\": %" PRId64 ",\n",
               st.overruns, st.skipped, st.worst_finish_late);
  std::fprintf(f,
               "  \"realtime\": {\"memory_locked\": %s, \"fifo\": %s, \"priority\": %d, \"pinned\": %s, \"cpu\": %d, "
               "\"report\": \"%s\"},\n",
               grant.memory_locked ? "true" : "false", grant.fifo ? "true" : "false", grant.priority,
               grant.pinned ? "true" : "false", grant.cpu, json_escape(grant.report).c_str());
  std::fprintf(f, "  \"log\": {\"pushed\": %" PRIu32 ", \"drained\": %" PRIu64 ", \"dropped\": %" PRIu32 "},\n",
               ring->pushed(), drain.drained(), ring->dropped());
  write_stats_json(f, "wake_latency", st.wake_latency, true);
  write_stats_json(f, "step_time", st.update_time, false);
  std::fprintf(f, "}\n");
  std::fclose(f);

  const std::string hist_path = opt.out + "/loop_histogram.csv";
  std::FILE* h = std::fopen(hist_path.c_str(), "w");
  if (!h) {
    std::fprintf(stderr, "ilc-timing-bench: cannot write %s\n", hist_path.c_str());
    return 1;
  }
  std::fprintf(h, "series,bin_lower_ns,bin_width_ns,count\n");
  auto bins = [h](const char* series, const auto& hist) {
    for (std::uint32_t b = 0; b < kBins; ++b)
      if (hist.bin(b) != 0)
        std::fprintf(h, "%s,%" PRId64 ",%" PRId64 ",%" PRIu64 "\n", series, static_cast<Nanos>(b) * hist.bin_width(),
                     hist.bin_width(), hist.bin(b));
  };
  bins("wake_latency", st.wake_latency);
  bins("step_time", st.update_time);
  std::fprintf(h, "wake_latency,overflow,%" PRId64 ",%" PRIu64 "\n", st.wake_latency.bin_width(), st.wake_latency.overflow());
  std::fprintf(h, "step_time,overflow,%" PRId64 ",%" PRIu64 "\n", st.update_time.bin_width(), st.update_time.overflow());
  std::fclose(h);
  std::printf("wrote %s, %s, %s\n", json_path.c_str(), hist_path.c_str(), cycles_path.c_str());

  const bool ran_all = st.cycles == opt.cycles;
  if (!ran_all || controller_failures) {
    std::fprintf(stderr, "ilc-timing-bench: the loop stopped early (%s, %d controller failures)\n",
                 ilc::loop::to_string(last.exit), controller_failures);
    return 1;
  }
  return 0;
}
