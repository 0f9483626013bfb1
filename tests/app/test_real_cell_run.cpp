// The application's trial loop on a cell that is not the simulator: the
// runner (ilc_app, which does not link sim/) trains over the CANopen master
// and a bus against six drives and a camera around a plant made here - a
// linear camera-robot map - with no sim:: type anywhere, and the result files
// say which figures need the simulator's ground truth (there is none).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "ilc/canopen/cell_hardware.hpp"
#include "ilc/canopen/co_simulation.hpp"
#include "ilc/canopen/describe.hpp"
#include "ilc/canopen/master.hpp"
#include "ilc/canopen/medium_clock.hpp"
#include "ilc/canopen/slave_cell_loop.hpp"
#include "ilc/experiment/experiment_config.hpp"
#include "ilc/experiment/experiment_runner.hpp"
#include "ilc/experiment/experiment_session.hpp"
#include "ilc/experiment/results_writer.hpp"
#include "ilc/experiment/trajectory.hpp"
#include "ilc/hal/loopback_bus.hpp"
#include "ilc/hal/node_filters.hpp"
#include "ilc/loop/clock_trigger.hpp"

namespace ie = ilc::experiment;
namespace co = ilc::canopen;
namespace hal = ilc::hal;

namespace {

constexpr double kTau = 0.02;
constexpr int kSamples = 51;

// x(q) = x0 + A q: four image points about 2 mm from the optical axis, each
// joint moving them by about 1 mm/rad in its own pattern (A has rank 6).
struct LinearCameraPlant {
  static double a(int i, int j) { return 1e-3 * (((i * 7 + j * 3) % 11) - 5) / 5.0 + (i == j ? 1.5e-3 : 0.0); }
  static std::array<double, 8> at(const std::array<double, 6>& q) {
    static constexpr double x0[8] = {-2e-3, -2e-3, 2e-3, -2e-3, 2e-3, 2e-3, -2e-3, 2e-3};
    std::array<double, 8> x{};
    for (int i = 0; i < 8; ++i) {
      x[static_cast<std::size_t>(i)] = x0[i];
      for (int j = 0; j < 6; ++j) x[static_cast<std::size_t>(i)] += a(i, j) * q[static_cast<std::size_t>(j)];
    }
    return x;
  }
  [[nodiscard]] std::array<double, 6> joints() const noexcept { return q; }
  [[nodiscard]] std::array<double, 6> joint_velocities() const noexcept { return w; }
  [[nodiscard]] std::array<double, 8> features() const noexcept { return at(q); }
  [[nodiscard]] bool features_measured() const noexcept { return true; }
  std::array<bool, 6> step(const std::array<double, 6>& u) noexcept {
    std::array<bool, 6> clamped{};
    for (std::size_t j = 0; j < 6; ++j) {
      w[j] = std::fmax(-2.0, std::fmin(2.0, u[j]));
      clamped[j] = w[j] != u[j];
      q[j] += kTau * w[j];
    }
    return clamped;
  }
  std::array<double, 6> q{};
  std::array<double, 6> w{};
};

// A teach on this cell: a smooth joint motion from rest to rest, as the
// camera shows it; the bounds (23) as a probe of this cell gives them: the
// measured Jacobian (here the plant's own) -+ 50 %, training from the estimate.
ie::Trajectory taught_trajectory() {
  std::vector<ie::Features> x(kSamples);
  for (int k = 0; k < kSamples; ++k) {
    const double s = static_cast<double>(k) / (kSamples - 1);
    const double h = s * s * s * (10 - 15 * s + 6 * s * s);  // minimum jerk
    std::array<double, 6> q{};
    for (std::size_t j = 0; j < 6; ++j) q[j] = 0.2 * h * (j % 2 == 0 ? 1.0 : -0.5);
    const auto f = LinearCameraPlant::at(q);
    for (int i = 0; i < 8; ++i) x[static_cast<std::size_t>(k)](i) = f[static_cast<std::size_t>(i)];
  }
  ie::ImageJacobian j;
  for (int i = 0; i < 8; ++i)
    for (int c = 0; c < 6; ++c) j(i, c) = LinearCameraPlant::a(i, c);
  const std::vector<ie::ImageJacobian> lower(kSamples, (j - 0.5 * j.cwiseAbs()).eval());
  const std::vector<ie::ImageJacobian> upper(kSamples, (j + 0.5 * j.cwiseAbs()).eval());
  return ie::Trajectory(kTau, std::move(x), ie::Joints::Zero(), lower, upper, std::vector<ie::ImageJacobian>(kSamples, j));
}

// The master and the cell in one thread on a manual-clock loopback medium.
struct Cell {
  using MediumClock = co::MediumClock<hal::LoopbackMedium>;
  using Slaves = co::SlaveCellLoop<LinearCameraPlant, MediumClock>;
  struct Peer {
    Slaves* slaves;
    std::uint64_t service() noexcept { return slaves->service(); }
    [[nodiscard]] hal::Nanos next_timer() const noexcept { return slaves->next_timer(); }
  };
  using CoSim = co::CoSimulation<hal::LoopbackMedium, Peer>;

  static std::shared_ptr<hal::LoopbackMedium> medium() {
    hal::LoopbackMediumOptions o;
    o.manual_clock = true;
    return hal::LoopbackMedium::create(o);
  }
  static co::SlaveCellConfig slave_config() {
    co::SlaveCellConfig c;
    c.world_node = false;  // a real cell: the master returns the arm through the drives
    return c;
  }
  static co::CellConfig cell_config() {
    co::CellConfig c;
    c.world_node = false;
    return c;
  }

  Cell()
      : medium_(medium()),
        medium_clock{medium_.get()},
        master_bus(medium_, "master"),
        cell_bus(medium_, "cell"),
        slaves(plant, cell_bus, medium_clock, slave_config(), 0),
        peer{&slaves},
        cosim(*medium_, peer),
        bus(cosim, master_bus),
        clock(cosim),
        master(bus, co::MasterConfig::cell(false)),
        hardware(master, clock, image, cell_config()),
        trigger(clock) {
    EXPECT_EQ(master_bus.set_filters(hal::consumed_filters(hal::NodeRole::Master).value().view()), hal::Status::kOk);
    EXPECT_EQ(cell_bus.set_filters(hal::cell_filters(false).value().view()), hal::Status::kOk);
  }

  std::shared_ptr<hal::LoopbackMedium> medium_;
  MediumClock medium_clock;
  hal::LoopbackBus master_bus;
  hal::LoopbackBus cell_bus;
  LinearCameraPlant plant;
  Slaves slaves;
  Peer peer;
  CoSim cosim;
  CoSim::Bus bus;
  CoSim::Clock clock;
  co::Master master;
  co::CellImage image;
  co::CellHardware<CoSim::Clock> hardware;
  ilc::loop::ClockTrigger<CoSim::Clock> trigger;
};

ie::RunSetup setup_for(Cell& cell) {
  ie::RunSetup setup;
  setup.executor.period = hal::dict::kControlPeriod;
  setup.executor.start_delay = hal::dict::kControlPeriod;
  setup.fault_text = [&cell] { return co::describe(cell.master.fault()); };
  setup.clear_fault = [&cell] { cell.master.clear_fault(); };
  return setup;
}

}  // namespace

TEST(RealCellRun, TheRunnerTrainsOverTheBusWithoutASimulatorOrAGroundTruth) {
  // The configuration shipped for a real cell (its set-points act one period
  // later over the bus than the paper's model: tools/experiment/real-cell.conf).
  ie::ExperimentConfig cfg;
  ASSERT_EQ(ie::load_config_file(cfg, ILC_SOURCE_DIR "/tools/experiment/real-cell.conf"), "");
  cfg.trials = 6;
  cfg.methods = {"ilc", "broyden"};
  const ie::Trajectory trajectory = taught_trajectory();
  ie::ExperimentRunner runner(cfg, trajectory);  // no ground truth: a real cell
  EXPECT_FALSE(runner.has_ground_truth());
  runner.prepare_all();
  Cell cell;
  ASSERT_TRUE(cell.hardware.bring_up()) << co::describe(cell.master.fault());
  const std::vector<ie::NamedRun> runs =
      ie::run_methods(runner, cell.hardware, cell.trigger, setup_for(cell), [](const ie::TrialResult&) {});
  cell.hardware.shut_down();

  ASSERT_EQ(runs.size(), 2u);
  for (const ie::NamedRun& nr : runs) {
    SCOPED_TRACE(nr.method);
    ASSERT_EQ(nr.run.trials.size(), 6u);
    for (const ie::TrialResult& t : nr.run.trials) {
      EXPECT_FALSE(t.aborted) << t.abort_reason;
      EXPECT_FALSE(t.has_cartesian);
      EXPECT_TRUE(std::isnan(t.rms_mm) && std::isnan(t.max_mm));
      EXPECT_TRUE(std::isfinite(t.max_feature_err));
      EXPECT_GT(t.samples_tracked, 0);
      for (const ie::SampleError& e : t.samples) EXPECT_TRUE(e.cartesian.array().isNaN().all());
      // Every trial starts where the teach began (returned through the drives).
      EXPECT_LE((t.first_joints - trajectory.start_joints()).cwiseAbs().maxCoeff(), 2e-3);
    }
  }
  // ILC-NN learns from the image errors alone: it trains the whole trajectory
  // into Omega_D, and its last trial's image error is below half its first's.
  const ie::MethodRun& ilc = runs[0].run;
  EXPECT_EQ(runs[0].method, "ilc");
  EXPECT_EQ(ilc.trials.back().samples_tracked, kSamples);
  EXPECT_LT(ilc.trials.back().max_feature_err, 0.5 * ilc.trials.front().max_feature_err);
  EXPECT_GT(ilc.first_trial_all_in_omega_d, 0);

  // The files say what needs the simulator instead of inventing it.
  const std::string summary = ie::summary_table(runs, cfg);
  EXPECT_NE(summary.find("n/a: the Cartesian errors"), std::string::npos) << summary;
  const std::string trials = ie::trials_csv(runs);
  EXPECT_NE(trials.find("ilc,1,"), std::string::npos);
  EXPECT_EQ(trials.find("nan"), std::string::npos) << trials;
  const std::string errors = ie::errors_csv(ilc.trials.back());
  EXPECT_NE(errors.find("\n0.00,,,,"), std::string::npos) << errors.substr(0, 200);
  EXPECT_EQ(ie::progress_line(ilc.trials.back(), cfg.trials).find("nan"), std::string::npos);
}

TEST(RealCellRun, ARunnerRefusesATrajectoryWithoutBounds) {
  std::vector<ie::Features> x(3, ie::Features::Zero());
  const ie::Trajectory path(kTau, x, ie::Joints::Zero(), {}, {});
  EXPECT_FALSE(path.has_bounds());
  EXPECT_THROW(ie::ExperimentRunner(ie::ExperimentConfig{}, path), std::invalid_argument);
}
