// The fault figures (docs/faults.md): the controller as ilc-demo runs it -
// ILC-NN in the TrialSequencer and cycle executor, over the CANopen master
// (canopen::CellHardware), against the simulated cell on the in-process bus
// (sim::InProcessCell, a co-simulation on a manual clock) - meets one fault
// per test in the middle of a trial. Each test measures, on the simulated
// clock, how long it takes from the fault to the controller's safe stop
// (halt set-points, NMT enter pre-operational) and to every drive commanding
// zero, checks that no set-point and no SYNC follows the stop until the
// network is started again, and that the learned state on disk (saved after
// every completed trial, tests/support/learned_state_file.hpp) is the last
// completed trial's, byte for byte, with a valid CRC. The figures go into one
// markdown table in the build tree (ILC_FAULT_TABLE); check_fault_table.py
// compares it with docs/faults.md. Seeds are fixed and time is the
// co-simulation's, so the table is the same on every run. The one wall-clock
// part is the SIGKILL test of the save, whose table entry is only its
// invariant (every load is the old or the new state).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <dirent.h>
#include <sys/wait.h>
#include <unistd.h>

#include "ilc/canopen/describe.hpp"
#include "ilc/experiment/simulated/simulated_cells.hpp"
#include "ilc/experiment/simulated/simulated_run.hpp"
#include "ilc/experiment/experiment_runner.hpp"
#include "ilc/experiment/experiment_session.hpp"
#include "ilc/hal/nmt_codec.hpp"
#include "ilc/sim/disturbance.hpp"
#include "ilc/sim/in_process_cell.hpp"
#include "learned_state_file.hpp"

namespace ie = ilc::experiment;
namespace co = ilc::canopen;
namespace hal = ilc::hal;
namespace dict = ilc::hal::dict;
namespace st = ilc::hal::storage;
using hal::Nanos;
using ilc::loop::HardwareStatus;
using ilc::sim::InProcessCell;

namespace {

constexpr int kTrials = 4;          // 1 and 2 complete (saved), the fault in 3, 4 after it
constexpr int kFaultTrial = 3;      // 1-based
constexpr int kFaultCycle = 40;     // the fault comes kFaultOffset after this cycle's release
constexpr Nanos kFaultOffset = hal::milliseconds(10);  // mid-period
constexpr Nanos kHold = hal::milliseconds(500);         // a lasting fault is removed this long after the stop
constexpr Nanos kPeriod = dict::kControlPeriod;
// The bound the tests assert for every stop (the reply budget, 200 ms, plus
// the heartbeat consumer's 150 ms: the slowest way a fault is detected).
constexpr Nanos kStopBound = hal::milliseconds(350);

using Controller = ie::ExperimentRunner::Ilc;

ie::ExperimentConfig improved(int trials) {
  ie::ExperimentConfig cfg;
  EXPECT_EQ(ie::load_config_file(cfg, ILC_SOURCE_DIR "/tools/experiment/improved.conf"), "");
  cfg.trials = trials;
  cfg.methods = {"ilc"};
  return cfg;
}

std::string scratch_dir() {
  char tmpl[] = "/tmp/ilc-faults-XXXXXX";
  const char* d = ::mkdtemp(tmpl);
  EXPECT_NE(d, nullptr);
  return d ? d : "/tmp";
}

double ms(Nanos d) { return static_cast<double>(d) / 1e6; }

std::string fixed1(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", v);
  return b;
}

hal::LoopbackFaults drop_all(std::uint32_t id, std::uint32_t mask = hal::kMaxStandardId) {
  hal::LoopbackFaults f;
  f.applies_to = hal::CanFilter::standard(id, mask);
  f.drop_ppm = 1'000'000;
  return f;
}

// ---------------------------------------------------------------- the bench

// Beside the cell on the medium: the fault's schedule (armed by the hardware
// wrapper at a cycle of the fault trial, then fired at an exact instant), the
// fault's own traffic (a replaying node), and the watch: every set-point,
// SYNC and NMT command on the bus, and the drives' commanded velocities.
class Bench final : public ilc::sim::Disturbance {
 public:
  explicit Bench(InProcessCell& cell)
      : cell_(cell),
        watch_(cell.shared_medium(), "watch", big_queue()),
        replay_(cell.shared_medium(), "replay", big_queue()),
        babbler_(cell.shared_medium(), "babbler") {
    const std::array<hal::CanFilter, 3> w{hal::CanFilter::standard(dict::kCobNmt),
                                          hal::CanFilter::standard(dict::kCobSync),
                                          hal::CanFilter::standard(dict::kCobRpdo1Base, 0x780)};
    EXPECT_EQ(watch_.set_filters(w), hal::Status::kOk);
    const std::array<hal::CanFilter, 1> r{hal::CanFilter::standard(dict::kCobTpdo1Base, 0x7F8)};  // drive feedback
    EXPECT_EQ(replay_.set_filters(r), hal::Status::kOk);
    const std::array<hal::CanFilter, 1> none{hal::CanFilter::extended(0x1FFFFFFF)};  // reads nothing
    EXPECT_EQ(babbler_.set_filters(none), hal::Status::kOk);
    cell.set_disturbance(this);
  }
  ~Bench() override { cell_.set_disturbance(nullptr); }

  std::function<void(Bench&)> inject;
  std::function<void(Bench&)> clear;

  // The hardware wrapper arms the fault at `at`.
  void arm(Nanos at) { fault_at_ = at; }
  [[nodiscard]] bool armed() const { return fault_at_ != hal::kNever; }
  [[nodiscard]] bool injected() const { return injected_; }
  [[nodiscard]] Nanos injected_at() const { return injected_at_; }
  bool cleared = false;

  // The controller's safe stop after the fault (the wrapper reports it).
  void on_stop(Nanos at, bool ok) {
    if (stop_at != hal::kNever || !injected_) return;
    stop_at = at;
    stop_ok = ok;
  }
  Nanos stop_at = hal::kNever;
  bool stop_ok = false;
  std::uint64_t cycles_to_stop = 0;   // cycles started from the fault to the stop (the failing one included)
  Nanos drives_zero_at = hal::kNever;  // every drive commands zero (first instant after the fault)
  std::uint64_t setpoints_after_stop = 0;  // enabling, not halted, between the stop and the next NMT start
  std::uint64_t syncs_after_stop = 0;
  std::uint64_t master_frames_after_kill = 0;  // SYNCs, set-points, NMT from a killed controller
  bool restarted = false;
  bool controller_killed = false;
  Nanos killed_at = hal::kNever;

  // The replaying node: every drive feedback it sees goes out again one
  // period later, with its old SYNC counter.
  bool replaying = false;
  std::uint64_t replayed = 0;
  // The babbling node: `flood_per_ms` frames `flood` every millisecond.
  bool flooding = false;
  hal::CanFrame flood{};
  int flood_per_ms = 0;
  std::uint64_t flooded = 0;

  void service(Nanos now) override {
    if (!injected_ && now >= fault_at_) {
      injected_ = true;
      injected_at_ = now;
      if (inject) inject(*this);
    }
    drain_watch();
    hal::ReceivedFrame rx;
    while (replay_.receive(rx, 0) == hal::Status::kOk)
      if (replaying) pending_.push_back({rx.timestamp + kPeriod, rx.frame});
    while (!pending_.empty() && pending_.front().first <= now) {
      if (replaying && replay_.send(pending_.front().second) == hal::Status::kOk) ++replayed;
      pending_.erase(pending_.begin());
    }
    if (flooding && now >= flood_next_) {
      for (int i = 0; i < flood_per_ms; ++i)
        if (babbler_.send(flood) == hal::Status::kOk) ++flooded;
      flood_next_ = now + hal::milliseconds(1);
    }
    if (injected_ && drives_zero_at == hal::kNever && !cell_.cell_killed()) {
      bool zero = true;
      for (std::size_t j = 0; j < dict::kDriveCount; ++j) zero = zero && cell_.slaves().drive(j).commanded_velocity() == 0.0;
      if (zero) drives_zero_at = now;
    }
  }
  [[nodiscard]] Nanos next_timer() const override {
    Nanos t = injected_ ? hal::kNever : fault_at_;
    if (!pending_.empty() && pending_.front().first < t) t = pending_.front().first;
    if (flooding && flood_next_ < t) t = flood_next_;
    return t;
  }

  InProcessCell& cell() { return cell_; }

 private:
  static hal::LoopbackBusOptions big_queue() {
    hal::LoopbackBusOptions o;
    o.queue_capacity = 4096;
    return o;
  }

  void drain_watch() {
    hal::ReceivedFrame rx;
    while (watch_.receive(rx, 0) == hal::Status::kOk) {
      const std::uint32_t id = rx.frame.id();
      const bool nmt = id == dict::kCobNmt;
      const bool sync = id == dict::kCobSync;
      const bool setpoint = id > dict::kCobRpdo1Base && id < dict::kCobRpdo1Base + 0x80 &&
                            dict::is_drive_node(static_cast<std::uint8_t>(id - dict::kCobRpdo1Base));
      if (controller_killed && rx.timestamp >= killed_at && (nmt || sync || setpoint)) ++master_frames_after_kill;
      if (stop_at == hal::kNever || rx.timestamp < stop_at || restarted) continue;
      if (nmt) {
        const auto m = hal::decode_nmt(rx.frame);
        if (m && m.value().command == dict::NmtCommand::Start) restarted = true;
        continue;
      }
      if (sync) ++syncs_after_stop;
      if (setpoint && rx.frame.size() == dict::kDriveSetpointDlc) {
        const std::uint8_t control = rx.frame[5];
        if ((control & dict::drive_control::kEnable) != 0 && (control & dict::drive_control::kHalt) == 0)
          ++setpoints_after_stop;
      }
    }
  }

  InProcessCell& cell_;
  hal::LoopbackBus watch_;
  hal::LoopbackBus replay_;
  hal::LoopbackBus babbler_;
  Nanos flood_next_ = 0;
  std::vector<std::pair<Nanos, hal::CanFrame>> pending_;
  Nanos fault_at_ = hal::kNever;
  bool injected_ = false;
  Nanos injected_at_ = 0;
};

// The cell's hardware as the sequencer sees it, with the fault's schedule:
// arms the fault at trial kFaultTrial, cycle kFaultCycle; reports the safe
// stop to the bench; before the next trial (or return move) holds a lasting
// fault kHold, serving the bus as the controller does between trials, then
// removes it. A killed controller does nothing any more: its last call runs
// the cell alone (the simulated clock goes on without the master) for kHold.
class FaultingHardware {
 public:
  FaultingHardware(InProcessCell::Hardware& hw, Bench& bench) : hw_(hw), bench_(bench) {}

  HardwareStatus read(Nanos t, Nanos p) noexcept {
    if (dead()) return HardwareStatus::kError;
    if (trial_ == kFaultTrial - 1 && cycle_ == kFaultCycle && !bench_.armed())
      bench_.arm(clock_now() + kFaultOffset);
    ++cycle_;
    if (bench_.injected() && bench_.stop_at == hal::kNever) ++bench_.cycles_to_stop;
    return hw_.read(t, p);
  }
  HardwareStatus write(Nanos t, Nanos p) noexcept {
    if (dead()) return HardwareStatus::kError;
    return hw_.write(t, p);
  }
  HardwareStatus safe_stop() noexcept {
    if (dead()) return HardwareStatus::kError;
    const HardwareStatus s = hw_.safe_stop();
    bench_.on_stop(clock_now(), s == HardwareStatus::kOk);
    return s;
  }
  bool needs_return_move() const noexcept { return hw_.needs_return_move(); }
  HardwareStatus begin_return_move() noexcept {
    if (dead()) return HardwareStatus::kError;
    end_fault();
    return hw_.begin_return_move();
  }
  HardwareStatus prepare_trial(int trial) noexcept {
    if (dead()) return HardwareStatus::kError;
    end_fault();
    trial_ = trial;
    cycle_ = 0;
    return hw_.prepare_trial(trial);
  }
  HardwareStatus end_trial() noexcept {
    if (dead()) return HardwareStatus::kError;
    return hw_.end_trial();
  }
  void annotate(co::CellSample& p) const noexcept { hw_.annotate(p); }
  co::CellImage& image() noexcept { return hw_.image(); }

 private:
  Nanos clock_now() noexcept { return bench_.cell().clock().now(); }

  // A killed controller: the first call after the kill lets the cell run
  // alone for kHold, every call fails.
  bool dead() noexcept {
    if (!bench_.controller_killed) return false;
    if (!ran_alone_) {
      ran_alone_ = true;
      (void)bench_.cell().clock().sleep_until(bench_.killed_at + kHold);
    }
    return true;
  }

  void end_fault() noexcept {
    if (!bench_.injected() || bench_.cleared) return;
    if (bench_.stop_at != hal::kNever) hw_.idle_for(kHold);  // the fault lasts; the controller serves the bus
    if (bench_.clear) bench_.clear(bench_);
    bench_.cleared = true;
    hw_.master().clear_fault();
  }

  InProcessCell::Hardware& hw_;
  Bench& bench_;
  int trial_ = -1;
  int cycle_ = 0;
  bool ran_alone_ = false;
};

// ---------------------------------------------------------------- one row

struct Fault {
  std::string name;       // the table's first column: the fault and how it is made
  std::function<void(Bench&)> inject;
  std::function<void(Bench&)> clear;
  int trials = kTrials;
};

struct Outcome {
  std::vector<ie::TrialResult> trials;
  std::vector<std::uint64_t> state_hashes;  // after every trial
  Nanos injected_at = 0, stop_at = hal::kNever, drives_zero_at = hal::kNever;
  bool stop_ok = false;
  std::uint64_t cycles_to_stop = 0, setpoints_after_stop = 0, syncs_after_stop = 0, master_frames_after_kill = 0;
  std::uint64_t replayed = 0, flooded = 0, master_rx_dropped = 0;
  co::MasterCounters master{};
  co::CellCounters cell{};
  std::array<std::uint16_t, dict::kDriveCount> drive_faults{};  // each drive's fault code at the end
  // The state file after the fault trial: byte-identical to the last
  // completed trial's save, and its CRC valid.
  bool checked_after_fault = false;
  bool disk_equals_last_save = false;
  bool disk_intact = false;
  int last_saved_trial = 0;   // when the file was checked after the fault trial
  bool memory_finite = false;  // the controller's table after the fault trial
  bool memory_idle = false;    // not left inside a trial
  std::vector<std::vector<unsigned char>> saves;  // every save, in order
};

Outcome run_fault(const Fault& fault) {
  const ie::ExperimentConfig cfg = improved(fault.trials);
  const ilc::sim::WorldConfig wc = ie::world_config_for(cfg);
  ilc::sim::World reference(wc);
  ie::SimulatedRunner runner(cfg, reference.demonstration(), reference.model());
  InProcessCell cell(wc);
  EXPECT_TRUE(cell.bring_up()) << co::describe(cell.master().fault());
  Bench bench(cell);
  bench.inject = fault.inject;
  bench.clear = fault.clear;
  FaultingHardware hw(cell.hardware(), bench);
  ie::RunSetup setup;
  setup.executor = cell.executor_config();
  setup.fault_text = [&cell] { return co::describe(cell.master().fault()); };
  setup.clear_fault = [&cell] { cell.master().clear_fault(); };

  const std::string dir = scratch_dir();
  const std::string path = dir + "/learned.state";
  Outcome out;
  std::vector<unsigned char> last_save;
  int last_saved_trial = 0;
  Controller& c = ie::ilc_storage();
  const ie::MethodRun run = runner.run("ilc", hw, cell.trigger(), setup, [&](const ie::TrialResult& r) {
    out.state_hashes.push_back(c.state_hash());
    if (!r.aborted) {  // the product's rule: a completed trial replaces the file
      const st::FileError e = ilc::test::save_learned_state(c, path);
      EXPECT_EQ(e.status, st::StoreStatus::kOk) << st::describe(e);
      last_save = ilc::test::learned_state_bytes(c);
      out.saves.push_back(last_save);
      last_saved_trial = r.trial;
    }
    if (r.trial == kFaultTrial) {
      out.checked_after_fault = true;
      out.last_saved_trial = last_saved_trial;
      st::FileError e;
      const std::vector<unsigned char> disk = ilc::test::read_learned_state(path, e);
      EXPECT_EQ(e.status, st::StoreStatus::kOk) << st::describe(e);
      out.disk_equals_last_save = !last_save.empty() && disk == last_save;
      out.disk_intact = ilc::test::learned_state_intact(c, disk);
      out.memory_finite = c.table().all_finite();
      out.memory_idle = c.training().phase() == decltype(c.training().phase())::kIdle;
    }
  });
  out.trials = run.trials;
  out.injected_at = bench.injected_at();
  out.stop_at = bench.stop_at;
  out.stop_ok = bench.stop_ok;
  out.drives_zero_at = bench.drives_zero_at;
  out.cycles_to_stop = bench.cycles_to_stop;
  out.setpoints_after_stop = bench.setpoints_after_stop;
  out.syncs_after_stop = bench.syncs_after_stop;
  out.master_frames_after_kill = bench.master_frames_after_kill;
  out.replayed = bench.replayed;
  out.flooded = bench.flooded;
  out.master_rx_dropped = cell.master_endpoint().statistics().rx_dropped;
  out.master = cell.master().counters();
  out.cell = cell.hardware().counters();
  for (std::size_t j = 0; j < dict::kDriveCount; ++j) out.drive_faults[j] = cell.slaves().drive(j).fault_code();
  EXPECT_TRUE(bench.injected()) << fault.name << ": the fault never came (trial " << kFaultTrial << " shorter than "
                                << kFaultCycle << " cycles?)";
  std::system(("rm -rf " + dir).c_str());
  return out;
}

// The same trials with nothing wrong (computed once).
const Outcome& clean_run() {
  static const Outcome clean = [] {
    Fault none{"none", [](Bench&) {}, {}};
    return run_fault(none);
  }();
  return clean;
}

// ---------------------------------------------------------------- the table

struct Row {
  std::string fault, behaviour, to_stop, to_drives_zero, after_stop, state;
};

std::map<int, Row>& rows() {
  static std::map<int, Row> r;
  return r;
}

std::string cycles_ms(std::uint64_t cycles, Nanos d) {
  return std::to_string(cycles) + (cycles == 1 ? " cycle" : " cycles") + " / " + fixed1(ms(d)) + " ms";
}
std::string after(Nanos from, Nanos to) { return to == hal::kNever ? "never" : fixed1(ms(to - from)) + " ms"; }

std::string state_text(const Outcome& o) {
  if (!o.checked_after_fault) return "not checked";
  const bool ok = o.disk_equals_last_save && o.disk_intact;
  return std::string(ok ? "yes" : "NO") + ": trial " + std::to_string(o.last_saved_trial) +
         "'s save, byte for byte, CRC valid" + (o.memory_finite && o.memory_idle ? "; in memory finite, idle" : "; in memory NOT safe");
}

// The trial after the fault: did the controller carry on?
std::string next_trial_text(const Outcome& o) {
  if (o.trials.size() < static_cast<std::size_t>(kFaultTrial + 1)) return "";
  const ie::TrialResult& n = o.trials[static_cast<std::size_t>(kFaultTrial)];
  return n.aborted ? "; trial " + std::to_string(n.trial) + " fails: " + n.abort_reason
                   : "; trial " + std::to_string(n.trial) + " runs (network restarted, drives fault-reset)";
}

// The common checks of a fault that stops the trial.
void expect_safe_stop(const Outcome& o, bool stop_sent) {
  ASSERT_GE(o.trials.size(), static_cast<std::size_t>(kFaultTrial));
  const ie::TrialResult& t = o.trials[static_cast<std::size_t>(kFaultTrial - 1)];
  EXPECT_TRUE(t.aborted) << "the fault trial must be aborted";
  for (int i = 0; i < kFaultTrial - 1; ++i) EXPECT_FALSE(o.trials[static_cast<std::size_t>(i)].aborted) << o.trials[static_cast<std::size_t>(i)].abort_reason;
  ASSERT_NE(o.stop_at, hal::kNever) << "no safe stop";
  EXPECT_LE(o.stop_at - o.injected_at, kStopBound);
  EXPECT_EQ(o.stop_ok, stop_sent);
  EXPECT_EQ(o.setpoints_after_stop, 0u) << "an enabling set-point after the safe stop";
  EXPECT_EQ(o.syncs_after_stop, 0u) << "a SYNC after the safe stop, before the network was started again";
  EXPECT_TRUE(o.checked_after_fault);
  EXPECT_TRUE(o.disk_equals_last_save) << "the state on disk is not the last completed trial's";
  EXPECT_TRUE(o.disk_intact);
  EXPECT_EQ(o.last_saved_trial, kFaultTrial - 1);
  EXPECT_TRUE(o.memory_finite);
  EXPECT_TRUE(o.memory_idle);
  if (o.trials.size() > static_cast<std::size_t>(kFaultTrial)) {
    EXPECT_FALSE(o.trials[static_cast<std::size_t>(kFaultTrial)].aborted)
        << "the trial after the fault: " << o.trials[static_cast<std::size_t>(kFaultTrial)].abort_reason;
  }
}

Row stop_row(const std::string& fault, const Outcome& o) {
  const ie::TrialResult& t = o.trials[static_cast<std::size_t>(kFaultTrial - 1)];
  Row r;
  r.fault = fault;
  r.behaviour = "aborts trial " + std::to_string(t.trial) + " (" + t.abort_reason + "); safe stop " +
                (o.stop_ok ? "sent (halt set-points, NMT pre-operational)"
                           : "cannot be sent: the drives stop on their own RPDO timeout") +
                (o.stop_ok && o.drives_zero_at < o.stop_at ? ", lost on the bus: the drives had stopped on their RPDO timeout"
                                                           : "") +
                next_trial_text(o);
  r.to_stop = o.stop_at == hal::kNever ? "none" : cycles_ms(o.cycles_to_stop, o.stop_at - o.injected_at);
  r.to_drives_zero = after(o.injected_at, o.drives_zero_at);
  r.after_stop = std::to_string(o.setpoints_after_stop) + " set-points, " + std::to_string(o.syncs_after_stop) + " SYNCs";
  r.state = state_text(o);
  return r;
}

std::string escape(const std::string& s) {
  std::string o;
  for (char ch : s) {
    if (ch == '|') o += "\\|";
    else o += ch;
  }
  return o;
}

std::string table_markdown() {
  std::ostringstream t;
  t << "| Fault (how it is made) | What the controller does | Fault to safe stop | Fault to every drive at zero "
       "| After the stop | Learned state on disk intact |\n";
  t << "|---|---|---|---|---|---|\n";
  for (const auto& [order, r] : rows())
    t << "| " << escape(r.fault) << " | " << escape(r.behaviour) << " | " << escape(r.to_stop) << " | "
      << escape(r.to_drives_zero) << " | " << escape(r.after_stop) << " | " << escape(r.state) << " |\n";
  return t.str();
}

// Writes the table once every test has run (a failed row still writes what it measured).
class TableWriter : public ::testing::Environment {
 public:
  void TearDown() override {
    if (rows().empty()) return;  // a filtered run of other tests
    std::ofstream f(ILC_FAULT_TABLE);
    f << table_markdown();
    f.close();
    EXPECT_TRUE(f) << "cannot write " << ILC_FAULT_TABLE;
    std::printf("fault table written to %s\n%s", ILC_FAULT_TABLE, table_markdown().c_str());
  }
};
const auto* const kTableWriter = ::testing::AddGlobalTestEnvironment(new TableWriter);

}  // namespace

// ---------------------------------------------------------------- the faults

TEST(FaultFigures, DriveHeartbeatLoss) {
  Fault f{"heartbeat loss: drive 3's heartbeat stops (its PDOs go on)",
          [](Bench& b) { b.cell().medium().set_faults(drop_all(dict::heartbeat_cob(3))); },
          [](Bench& b) { b.cell().medium().clear_faults(); }};
  const Outcome o = run_fault(f);
  expect_safe_stop(o, true);
  EXPECT_GE(o.master.nodes_lost, 1u);
  EXPECT_EQ(o.drives_zero_at, o.stop_at) << "NMT pre-operational reaches the drives with the stop";
  rows()[1] = stop_row(f.name, o);
}

TEST(FaultFigures, CameraHeartbeatLoss) {
  Fault f{"heartbeat loss: the camera's heartbeat stops (its PDOs go on)",
          [](Bench& b) { b.cell().medium().set_faults(drop_all(dict::heartbeat_cob(dict::kCameraNode))); },
          [](Bench& b) { b.cell().medium().clear_faults(); }};
  const Outcome o = run_fault(f);
  expect_safe_stop(o, true);
  EXPECT_GE(o.master.nodes_lost, 1u);
  EXPECT_EQ(o.drives_zero_at, o.stop_at);
  rows()[2] = stop_row(f.name, o);
}

TEST(FaultFigures, BusOff) {
  Fault f{"bus-off: the controller's CAN controller goes bus-off",
          [](Bench& b) { b.cell().master_endpoint().set_bus_off(true); },
          [](Bench& b) { b.cell().master_endpoint().set_bus_off(false); }};
  const Outcome o = run_fault(f);
  expect_safe_stop(o, false);  // nothing can be sent: the drives stop by themselves
  ASSERT_NE(o.drives_zero_at, hal::kNever);
  EXPECT_LE(o.drives_zero_at - o.injected_at, dict::kRpdoTimeout);
  rows()[3] = stop_row(f.name, o);
}

TEST(FaultFigures, LinkDown) {
  Fault f{"link down (ENETDOWN): the interface goes down",
          [](Bench& b) { b.cell().medium().set_link_up(false); },
          [](Bench& b) { b.cell().medium().set_link_up(true); }};
  const Outcome o = run_fault(f);
  expect_safe_stop(o, false);
  ASSERT_NE(o.drives_zero_at, hal::kNever);
  EXPECT_LE(o.drives_zero_at - o.injected_at, dict::kRpdoTimeout);
  rows()[4] = stop_row(f.name, o);
}

TEST(FaultFigures, FrameStorm) {
  // A babbling node floods a high-priority id (0x001) at full bus load: no
  // frame of a lower priority - every frame of the cell and the controller -
  // wins arbitration while it lasts. The in-process bus has no arbitration,
  // so that is what it is made to do: lose every frame.
  Fault f{"frame storm, bus saturated: a babbling node floods id 0x001 at full bus load (every other frame loses "
          "arbitration: in-process, every other frame is lost)",
          [](Bench& b) { b.cell().medium().set_faults(drop_all(0, 0)); },
          [](Bench& b) { b.cell().medium().clear_faults(); }};
  const Outcome o = run_fault(f);
  expect_safe_stop(o, true);  // sent, and lost on the bus
  ASSERT_NE(o.drives_zero_at, hal::kNever);
  EXPECT_LE(o.drives_zero_at - o.injected_at, dict::kRpdoTimeout);
  rows()[5] = stop_row(f.name, o);
}

TEST(FaultFigures, FrameFloodIntoTheReceiveQueues) {
  // The same babbler as the in-process bus can carry it: SYNC-id frames
  // without data (0x080, DLC 0: every node's filter passes them) at 20
  // frames per ms, what a 1 Mbit/s bus carries of them. Nothing is lost on
  // the medium; the receivers' queues (256 frames) overflow while their
  // owner is not reading.
  Fault f{"frame storm, receive queues: a babbling node sends SYNC-id frames without data (0x080, DLC 0), 20 per ms, "
          "and every receiver gets them (in-process: no arbitration, only the receive queues fill)",
          [](Bench& b) {
            b.flood = hal::CanFrame::classic(dict::kCobSync, {}).value();
            b.flood_per_ms = 20;
            b.flooding = true;
          },
          [](Bench& b) { b.flooding = false; }};
  const Outcome o = run_fault(f);
  ASSERT_GE(o.trials.size(), static_cast<std::size_t>(kFaultTrial));
  std::printf("flooded %llu frames; master: %llu unexpected frames, rx_dropped %llu\n",
              static_cast<unsigned long long>(o.flooded), static_cast<unsigned long long>(o.master.unexpected_frames),
              static_cast<unsigned long long>(o.master_rx_dropped));
  EXPECT_GT(o.flooded, 0u);
  if (o.stop_at != hal::kNever) {
    expect_safe_stop(o, true);
    rows()[6] = stop_row(f.name, o);
  } else {
    for (const auto& t : o.trials) EXPECT_FALSE(t.aborted) << t.abort_reason;
    EXPECT_TRUE(o.disk_intact && o.disk_equals_last_save);
    const bool same = o.state_hashes == clean_run().state_hashes;
    EXPECT_TRUE(same) << "the flood changed what was learned";
    Row r;
    r.fault = f.name;
    r.behaviour = "no stop: " + std::to_string(o.master.unexpected_frames) + " flood frames read and ignored, " +
                  std::to_string(o.master_rx_dropped) +
                  " lost to the controller's full receive queue between its cycles (no heartbeat gap reached 150 ms); "
                  "every trial completes, " +
                  (same ? "learning bit-identical to a run without it" : "learning DIFFERS from a run without it");
    r.to_stop = "- (no stop needed)";
    r.to_drives_zero = "-";
    r.after_stop = "-";
    r.state = std::string(o.disk_intact && o.disk_equals_last_save ? "yes" : "NO") + ": trial " +
              std::to_string(o.last_saved_trial) + "'s save, CRC valid";
    rows()[6] = r;
  }
}

TEST(FaultFigures, CellKilledMidTrial) {
  Fault f{"the cell process killed mid-trial: every node of the cell falls silent at once",
          [](Bench& b) { b.cell().kill_cell(); }, {}, kFaultTrial};
  const Outcome o = run_fault(f);
  expect_safe_stop(o, true);
  EXPECT_EQ(o.drives_zero_at, hal::kNever) << "a dead cell is not serviced";
  Row r = stop_row(f.name, o);
  r.to_drives_zero = "- (the cell is gone)";
  rows()[7] = r;
}

TEST(FaultFigures, StaleAndDuplicateFrames) {
  // Every TPDO1 twice, and every drive feedback once more one period later,
  // answering the SYNC before: counted, dropped; the run is the clean one.
  Fault f{"stale and duplicate frames: every TPDO1 delivered twice, every drive feedback replayed one period later "
          "(the previous SYNC's counter)",
          [](Bench& b) {
            hal::LoopbackFaults d;
            d.applies_to = hal::CanFilter::standard(dict::kCobTpdo1Base, 0x780);
            d.duplicate_ppm = 1'000'000;
            b.cell().medium().set_faults(d);
            b.replaying = true;
          },
          [](Bench& b) {
            b.cell().medium().clear_faults();
            b.replaying = false;
          }};
  const Outcome o = run_fault(f);
  const Outcome& clean = clean_run();
  ASSERT_EQ(o.trials.size(), static_cast<std::size_t>(kTrials));
  for (const auto& t : o.trials) EXPECT_FALSE(t.aborted) << t.abort_reason;
  EXPECT_EQ(o.stop_at, hal::kNever);
  EXPECT_GT(o.master.duplicate_replies, 0u);
  EXPECT_GT(o.master.stale_replies, 0u);
  EXPECT_EQ(o.state_hashes, clean.state_hashes) << "stale or duplicate frames changed what was learned";
  for (std::size_t i = 0; i < o.trials.size() && i < clean.trials.size(); ++i)
    EXPECT_EQ(o.trials[i].rms_mm, clean.trials[i].rms_mm) << "trial " << i + 1;
  EXPECT_TRUE(o.disk_intact);
  EXPECT_EQ(o.last_saved_trial, kFaultTrial);  // trial 3 completed and saved
  EXPECT_TRUE(o.disk_equals_last_save);
  Row r;
  r.fault = f.name;
  r.behaviour = "no stop: " + std::to_string(o.master.duplicate_replies) + " duplicates and " +
                std::to_string(o.master.stale_replies) + " stale replies counted and dropped; every trial completes, " +
                (o.state_hashes == clean.state_hashes ? "learning bit-identical to a run without them"
                                                      : "learning DIFFERS from a run without them");
  r.to_stop = "- (no stop needed)";
  r.to_drives_zero = "-";
  r.after_stop = "-";
  r.state = std::string(o.disk_intact && o.disk_equals_last_save ? "yes" : "NO") + ": trial " +
            std::to_string(o.last_saved_trial) + "'s save (it completed), CRC valid";
  rows()[8] = r;
}

TEST(FaultFigures, DriveFaultMidTrial) {
  // Drive 3 detects an over-current (CiA 402 EMCY 0x2310, error register
  // generic + current): EMCY, statusword 0x18, zero velocity.
  Fault f{"a drive fault mid-trial: drive 3 reports over-current (EMCY 0x2310, statusword 0x18)",
          [](Bench& b) { b.cell().fault_drive(2, 0x2310, 0x03); }, {}};
  const Outcome o = run_fault(f);
  expect_safe_stop(o, true);
  EXPECT_GE(o.cell.drive_faults, 1u);
  EXPECT_EQ(o.drives_zero_at, o.stop_at);
  rows()[9] = stop_row(f.name, o);
}

TEST(FaultFigures, ControllerKilledMidSave) {
  // (1) The cell's side, on the simulated clock: the controller dies mid-trial
  // (it stops sending anything); the drives stop on their own supervision.
  Fault f{"the controller killed mid-save (SIGKILL while the state file is replaced)",
          [](Bench& b) {
            b.controller_killed = true;
            b.killed_at = b.injected_at();
          },
          {}, kFaultTrial};
  const Outcome o = run_fault(f);
  ASSERT_EQ(o.trials.size(), static_cast<std::size_t>(kFaultTrial));
  EXPECT_TRUE(o.trials.back().aborted);
  EXPECT_EQ(o.stop_at, hal::kNever) << "a dead controller stops nothing";
  EXPECT_EQ(o.master_frames_after_kill, 0u);
  ASSERT_NE(o.drives_zero_at, hal::kNever) << "the drives must stop without their master";
  EXPECT_LE(o.drives_zero_at - o.injected_at, dict::kRpdoTimeout);
  ASSERT_GE(o.saves.size(), 2u);
  for (std::uint16_t code : o.drive_faults) EXPECT_EQ(code, dict::emcy_code::kRpdoTimeout);

  // (2) The disk, for real: a child saves the last two states in turn, and is
  // killed at seeded random instants; every load is one of them, complete.
  const std::vector<unsigned char>& older = o.saves[o.saves.size() - 2];
  const std::vector<unsigned char>& newer = o.saves.back();
  const std::string dir = scratch_dir();
  const std::string path = dir + "/learned.state";
  ASSERT_EQ(ilc::test::write_learned_state(older, path).status, st::StoreStatus::kOk);
  // How long one replacement takes here, only to spread the kills over the
  // first replacements of each child (a forked child is slower at first:
  // copy-on-write), so that kills land before, in and after its rename.
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < 3; ++k) ASSERT_EQ(ilc::test::write_learned_state(older, path).status, st::StoreStatus::kOk);
  const auto save_us = std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - t0).count() / 3;
  const std::uint64_t spread = static_cast<std::uint64_t>(std::max<long long>(6 * save_us, 5000));
  constexpr int kKills = 24;
  int old_loads = 0, new_loads = 0, unreadable = 0;
  std::uint64_t s = 0x5EEDF00Dull;
  bool on_disk_is_older = true;
  for (int i = 0; i < kKills; ++i) {
    const std::vector<unsigned char>& first = on_disk_is_older ? newer : older;  // a real change first
    const std::vector<unsigned char>& second = on_disk_is_older ? older : newer;
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      for (int k = 0;; ++k) (void)ilc::test::write_learned_state((k % 2) ? second : first, path);
    }
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    ::usleep(static_cast<useconds_t>(100 + (s >> 33) % spread));
    ::kill(pid, SIGKILL);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    st::FileError e;
    const std::vector<unsigned char> disk = ilc::test::read_learned_state(path, e);
    const bool intact = e.status == st::StoreStatus::kOk && ilc::test::learned_state_intact(ie::ilc_storage(), disk);
    const bool changed = intact && disk != (on_disk_is_older ? older : newer);
    if (intact && (disk == older || disk == newer)) {
      changed ? ++new_loads : ++old_loads;
      on_disk_is_older = disk == older;
    } else {
      ++unreadable;
    }
  }
  auto temporaries = [&] {
    int n = 0;
    if (DIR* d = ::opendir(dir.c_str())) {
      while (const dirent* e = ::readdir(d)) n += std::string(e->d_name).rfind("learned.state.tmp.", 0) == 0 ? 1 : 0;
      ::closedir(d);
    }
    return n;
  };
  const int leftovers = temporaries();  // at most the last killed writer's: each save removes the dead ones'
  EXPECT_LE(leftovers, 1);
  // The restarted controller's first save removes what the killed one left.
  ASSERT_EQ(ilc::test::write_learned_state(newer, path).status, st::StoreStatus::kOk);
  EXPECT_EQ(temporaries(), 0) << "a killed writer's temporary file stays after the next save";
  std::printf("one replacement ~%lld us; %d kills: %d loaded the state before the kill's save, %d the next one, "
              "%d unreadable; %d temporary file(s) left by the last killed save\n",
              static_cast<long long>(save_us), kKills, old_loads, new_loads, unreadable, leftovers);
  EXPECT_EQ(unreadable, 0);
  EXPECT_EQ(old_loads + new_loads, kKills);
  std::system(("rm -rf " + dir).c_str());

  Row r;
  r.fault = f.name;
  r.behaviour = "nothing (it is dead): no SYNC, set-point or NMT command after the kill (" +
                std::to_string(o.master_frames_after_kill) +
                "); every drive stops on its RPDO timeout (fault, EMCY 0x8250), before its master-heartbeat "
                "consumer (150 ms) would";
  r.to_stop = "- (no controller)";
  r.to_drives_zero = after(o.injected_at, o.drives_zero_at);
  r.after_stop = "-";
  r.state = std::string(unreadable == 0 ? "yes" : "NO") + ": " + std::to_string(kKills) +
            " SIGKILLs at random points of the replacement, every load the old or the new state, never unreadable; "
            "the next save removes the killed writer's temporary file";
  rows()[10] = r;
}
