// The candump log checker (hal: ilc/canopen/log_check.hpp): it passes the
// in-process cell's complete log, and each kind of damage the HIL test must
// catch makes it fail.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "ilc/canopen/log_check.hpp"
#include "ilc/experiment/simulated/simulated_cells.hpp"
#include "ilc/experiment/simulated/simulated_run.hpp"
#include "ilc/experiment/experiment_runner.hpp"
#include "ilc/experiment/experiment_session.hpp"
#include "ilc/sim/in_process_cell.hpp"

namespace ie = ilc::experiment;
using ilc::canopen::check_log;
using ilc::canopen::LogCheckOptions;
using ilc::canopen::LogCheckReport;

namespace {

// A short real run of the cell (1 ILC trial + 1 Broyden trial) as candump lines.
const std::vector<std::string>& good_log() {
  static const std::vector<std::string> lines = [] {
    char* buf = nullptr;
    std::size_t len = 0;
    std::FILE* mem = open_memstream(&buf, &len);
    {
      ie::ExperimentConfig cfg;
      cfg.trials = 1;
      const ilc::sim::WorldConfig wc = ie::world_config_for(cfg);
      ilc::sim::World reference(wc);
      ie::SimulatedRunner runner(cfg, reference.demonstration(), reference.model());
      ilc::sim::InProcessCellOptions o;
      o.log = mem;
      ilc::sim::InProcessCell cell(wc, o);
      EXPECT_TRUE(cell.bring_up());
      (void)ie::run_methods_in_process(runner, cell);
      cell.shut_down();
    }
    std::fclose(mem);
    std::vector<std::string> out;
    std::istringstream in(std::string(buf, len));
    std::free(buf);
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
  }();
  return lines;
}

LogCheckReport check(const std::vector<std::string>& lines, LogCheckOptions o = {}) {
  std::string text;
  for (const auto& l : lines) text += l + "\n";
  std::istringstream in(text);
  return check_log(in, o);
}

// The log with `edit` applied to the n-th line (0-based) whose text contains `needle`.
std::vector<std::string> edited(const std::string& needle, int n,
                                const std::function<void(std::vector<std::string>&, std::size_t)>& edit) {
  std::vector<std::string> lines = good_log();
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].find(needle) != std::string::npos && n-- == 0) {
      edit(lines, i);
      return lines;
    }
  }
  ADD_FAILURE() << "no line with " << needle;
  return lines;
}

bool mentions(const LogCheckReport& r, const std::string& what) {
  for (const auto& p : r.problems)
    if (p.find(what) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST(LogCheck, PassesTheCellsLog) {
  // The slaves keep their 50 ms grid; the master's heartbeat goes out at its
  // loop's first look at the bus after it is due, at most one 20 ms cycle late.
  const LogCheckReport r = check(good_log(), {.max_heartbeat_gap = ilc::hal::milliseconds(70)});
  EXPECT_TRUE(r.ok()) << r.summary();
  EXPECT_GT(r.syncs, 250u);
  EXPECT_EQ(r.cycles_fully_answered, r.syncs);
  EXPECT_EQ(r.setpoints, 6 * r.syncs);
  EXPECT_GT(r.heartbeats[0x7F].count, 5u);
}

TEST(LogCheck, FailsForAMissingReply) {
  const auto r = check(edited(" 184#", 40, [](auto& l, std::size_t i) { l.erase(l.begin() + static_cast<long>(i)); }));
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.cycles_missing_replies, 1u);
  EXPECT_TRUE(mentions(r, "not answered by every node")) << r.summary();
}

TEST(LogCheck, FailsForAMissingCameraPoint) {
  const auto r = check(edited(" 390#", 7, [](auto& l, std::size_t i) { l.erase(l.begin() + static_cast<long>(i)); }));
  EXPECT_EQ(r.cycles_missing_replies, 1u);
}

TEST(LogCheck, FailsForASetpointOfAnotherSync) {
  // Move drive 5's set-point of one cycle behind the next SYNC: it now claims the previous cycle.
  const auto r = check(edited(" 205#", 30, [](auto& l, std::size_t i) {
    std::size_t j = i + 1;
    while (j < l.size() && l[j].find(" 080#") == std::string::npos) ++j;
    const std::string moved = l[i];
    l.erase(l.begin() + static_cast<long>(i));
    l.insert(l.begin() + static_cast<long>(j), moved);  // just after the next SYNC
  }));
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.setpoints_wrong_sync, 1u);
  EXPECT_EQ(r.cycles_missing_setpoints, 1u);
}

TEST(LogCheck, FailsWithoutTheControllersHeartbeat) {
  std::vector<std::string> lines;
  for (const auto& l : good_log())
    if (l.find(" 77F#") == std::string::npos) lines.push_back(l);
  const auto r = check(lines);
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(mentions(r, "no heartbeat from node 7F")) << r.summary();
}

TEST(LogCheck, FailsForAHeartbeatGapWhenAsked) {
  std::vector<std::string> lines;
  int dropped = 0;
  for (const auto& l : good_log()) {
    if (l.find(" 703#") != std::string::npos && dropped < 3 && l.find("#05") != std::string::npos) {
      ++dropped;  // three consecutive heartbeats of drive 3 lost: a 200 ms gap
      continue;
    }
    lines.push_back(l);
  }
  EXPECT_TRUE(check(lines).ok());
  const auto r = check(lines, {.max_heartbeat_gap = ilc::hal::milliseconds(150)});
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.heartbeat_gaps_too_long, 1u);
}

TEST(LogCheck, FailsForMalformedLinesAndFrames) {
  auto r = check(edited(" 080#", 3, [](auto& l, std::size_t i) { l[i] = "(12.5) vcan0 080#01"; }));
  EXPECT_EQ(r.malformed_lines, 1u);
  // a SYNC with counter 0, a feedback of the wrong length, an id outside the dictionary
  r = check(edited(" 080#", 5, [](auto& l, std::size_t i) { l[i] = l[i].substr(0, l[i].find('#') + 1) + "00"; }));
  EXPECT_EQ(r.undecodable_frames, 1u);
  r = check(edited(" 182#", 5, [](auto& l, std::size_t i) { l[i] = l[i].substr(0, l[i].size() - 2); }));
  EXPECT_EQ(r.undecodable_frames, 1u);
  r = check(edited(" 182#", 5, [](auto& l, std::size_t i) { l.insert(l.begin() + static_cast<long>(i), "(0000000001.000000) loopback 123#00"); }));
  EXPECT_EQ(r.unknown_frames, 1u);
  EXPECT_FALSE(r.ok());
}

TEST(LogCheck, FailsForEmcyUnlessAllowed) {
  const auto lines = edited(" 182#", 5, [](auto& l, std::size_t i) {
    l.insert(l.begin() + static_cast<long>(i), "(0000000001.000000) loopback 083#3082110000000000");
  });
  EXPECT_FALSE(check(lines).ok());
  EXPECT_EQ(check(lines).emcy_errors, 1u);
  EXPECT_TRUE(check(lines, {.allow_emcy = true}).ok());
}
