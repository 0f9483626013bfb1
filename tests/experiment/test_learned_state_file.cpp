// The experiment library's learned-state file (learned_state_file.hpp), the
// save path of --state: SIGKILL at random points while it saves never leaves
// a file that cannot be loaded (the old state or the new one loads), and the
// loading side refuses what it must with the field named.
#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "ilc/experiment/simulated/simulated_cells.hpp"
#include "ilc/experiment/simulated/simulated_run.hpp"
#include "ilc/experiment/experiment_runner.hpp"
#include "ilc/experiment/experiment_session.hpp"
#include "ilc/experiment/learned_state_file.hpp"
#include "ilc/sim/world.hpp"

namespace ie = ilc::experiment;
namespace fs = std::filesystem;

namespace {

using Ilc = ie::ExperimentRunner::Ilc;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("ilc_state_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Row 0's xdot_d_hat(0) (unbounded) marks which save a state came from.
void mark(Ilc& c, int i) {
  Ilc::Row w = c.row(0);
  w.xdot_d_hat(0) = static_cast<double>(i);
  ASSERT_EQ(c.set_row_weights(0, w), ilc::Status::kOk);
}

struct Experiment {
  ie::ExperimentConfig cfg;
  ilc::sim::World world{ie::world_config_for(cfg)};
  ie::SimulatedRunner runner{cfg, world.demonstration(), world.model()};
};

}  // namespace

// The child saves states 1, 2, 3, ... through save_learned_state_file as fast
// as it can (encode, write, fsync, rename, directory fsync: nearly all its
// time is inside a save); the parent kills it at a random moment and loads
// what is on disk into its own controller. 50 kills.
TEST(LearnedStateFile, SigkillDuringSavesNeverLeavesAnUnloadableState) {
  const fs::path dir = fresh_dir("kill");
  const std::string path = (dir / "ilc.state").string();
  Experiment e;
  e.runner.prepare("ilc");  // configures ilc_storage() for the paper's experiment
  Ilc& c = ie::ilc_storage();
  mark(c, 0);
  ie::save_learned_state_file(path, c);  // the file exists from the start: state 0
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> delay_us(0, 150000);  // a save of 1 MB with fsyncs takes ~10-100 ms here
  int last = 0, kills_mid_run = 0, advanced = 0;
  for (int kill = 0; kill < 50; ++kill) {
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {  // the child: save on, from the state the parent last loaded
      for (int i = last + 1;; ++i) {
        Ilc::Row w = c.row(0);
        w.xdot_d_hat(0) = static_cast<double>(i);
        if (c.set_row_weights(0, w) != ilc::Status::kOk) ::_exit(3);
        try {
          ie::save_learned_state_file(path, c);
        } catch (...) {
          ::_exit(2);
        }
      }
    }
    std::this_thread::sleep_for(std::chrono::microseconds(delay_us(rng)));
    ASSERT_EQ(::kill(pid, SIGKILL), 0);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFSIGNALED(status)) << "the saving child exited by itself: status " << status;
    kills_mid_run += 1;
    // What is on disk loads, and is a state the child wrote (or the one before).
    const std::uint64_t before = c.state_hash();
    bool loaded = false;
    try {
      loaded = ie::load_learned_state_file(path, c);
    } catch (const ie::StateFileError& err) {
      FAIL() << "kill " << kill << ": " << err.what();
    }
    ASSERT_TRUE(loaded) << "kill " << kill << ": the state file is gone";
    const double got = c.row(0).xdot_d_hat(0);
    EXPECT_GE(got, static_cast<double>(last)) << "kill " << kill << ": an older state than before";
    EXPECT_EQ(got, static_cast<double>(static_cast<int>(got))) << "kill " << kill;
    if (got == static_cast<double>(last)) {
      EXPECT_EQ(c.state_hash(), before);  // the old state, bit for bit
    }
    if (static_cast<int>(got) > last) ++advanced;
    last = static_cast<int>(got);
  }
  EXPECT_EQ(kills_mid_run, 50);
  EXPECT_GT(advanced, 0) << "no save ever completed: the kills did not test both outcomes";
  int temporaries = 0;  // what the killed saves left beside the file (hal/storage does not clean them up)
  for (const auto& entry : fs::directory_iterator(dir)) temporaries += entry.path().filename() != "ilc.state" ? 1 : 0;
  std::printf("50 kills: %d found a newer state, %d the one before; %d saves completed; %d temporary files left\n",
              advanced, 50 - advanced, last, temporaries);
  fs::remove_all(dir);
}

TEST(LearnedStateFile, RefusalsNameTheFieldAndLeaveTheControllerAsItWas) {
  const fs::path dir = fresh_dir("refuse");
  const std::string path = (dir / "ilc.state").string();
  ie::ExperimentConfig k2;
  k2.ilc.k2 = 2.5;
  {
    ilc::sim::World world{ie::world_config_for(k2)};
    ie::SimulatedRunner r{k2, world.demonstration(), world.model()};
    r.prepare("ilc");
    ie::save_learned_state_file(path, ie::ilc_storage());
  }
  Experiment e;
  e.runner.prepare("ilc");
  Ilc& c = ie::ilc_storage();
  const std::uint64_t before = c.state_hash();
  try {
    (void)ie::load_learned_state_file(path, c);
    FAIL() << "a state of another ilc.k2 was accepted";
  } catch (const ie::StateFileError& err) {
    EXPECT_NE(std::string(err.what()).find("field 'params' differs"), std::string::npos) << err.what();
  }
  EXPECT_EQ(c.state_hash(), before);
  // No file: a fresh start, nothing changes.
  EXPECT_FALSE(ie::load_learned_state_file((dir / "none.state").string(), c));
  EXPECT_EQ(c.state_hash(), before);
  // A directory is not a state file.
  EXPECT_THROW((void)ie::load_learned_state_file(dir.string(), c), ie::StateFileError);
  EXPECT_THROW(ie::check_state_path(dir.string()), ie::StateFileError);
  EXPECT_THROW(ie::check_state_path((dir / "missing" / "x.state").string()), ie::StateFileError);
  EXPECT_NO_THROW(ie::check_state_path((dir / "new.state").string()));
  fs::remove_all(dir);
}
