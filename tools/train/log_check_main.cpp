// ilc-log-check: checks a candump -L log of the experiment's bus (see log_check.hpp).
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>

#include "ilc/canopen/log_check.hpp"
#include "ilc/experiment/command_line.hpp"
#include "ilc/experiment/experiment_options.hpp"

namespace {

void usage() {
  std::printf(
      "usage: ilc-log-check [options] LOG\n"
      "Checks a candump -L format log of the experiment's CAN bus (ilc-sim + ilc-train, or\n"
      "ilc-demo --log) against the CANopen dictionary and the control cycle: every frame\n"
      "decodes, every SYNC is answered by the six drives and the camera(s) with its counter and\n"
      "gets six set-points computed for it, every node (controller included) sends heartbeats,\n"
      "no EMCY. LOG may be '-' for stdin. Exit status 0 if the log passes, 1 if not, 2 usage.\n\n"
      "options:\n"
      "  --max-heartbeat-gap MS  fail when a node's heartbeats are further apart (default: report only)\n"
      "  --allow-emcy            EMCY messages are reported, not failures\n"
      "  --no-setpoints          do not require six set-points per SYNC (a log without the controller's RPDOs)\n"
      "  --no-world-node         a cell of six drives and a camera: no heartbeat of 0x11, no trial control\n"
      "  --cameras N             1 (default) or 2: the second camera 0x12 (cell.cameras = 2) must answer\n"
      "                          every SYNC too and send heartbeats; with 1 its frames are unknown\n"
      "  --standard-layout       the drives' PDOs are CiA 402's (controlword + target velocity, statusword +\n"
      "                          position, 6 bytes, no counter): each counts for the last SYNC before it\n"
      "  --max-problems N        problems listed (default 20; all are counted)\n"
      "  --quiet                 print only the verdict\n"
      "  --help                  this text\n");
}

constexpr ilc::experiment::Program kProgram{"ilc-log-check"};

}  // namespace

int main(int argc, char** argv) {
  ilc::canopen::LogCheckOptions o;
  std::string path;
  bool quiet = false;
  ilc::experiment::CommandLine cl;
  auto number = [](const char* option, long lo, long hi) {
    return [=](const std::string& v) { return ilc::experiment::parse_whole_number(option, v, lo, hi); };
  };
  cl.option("--max-heartbeat-gap", [&, n = number("--max-heartbeat-gap", 1, 3'600'000)](const std::string& v) {
    o.max_heartbeat_gap = ilc::hal::milliseconds(n(v));
  });
  cl.flag("--allow-emcy", [&] { o.allow_emcy = true; });
  cl.flag("--no-setpoints", [&] { o.require_setpoints = false; });
  cl.flag("--no-world-node", [&] { o.world_node = false; });
  cl.option("--cameras", [&, n = number("--cameras", 1, 2)](const std::string& v) {
    o.cameras = static_cast<std::size_t>(n(v));
  });
  cl.flag("--standard-layout", [&] { o.standard_layout = true; });
  cl.option("--max-problems", [&, n = number("--max-problems", 0, 1'000'000)](const std::string& v) {
    o.max_problems = static_cast<std::size_t>(n(v));
  });
  cl.flag("--quiet", [&] { quiet = true; });
  cl.positional([&](const std::string& a) {
    if (!path.empty()) throw std::invalid_argument("more than one log given");
    path = a;
  });
  if (const int rc = cl.parse_for_main(argc, argv, nullptr, kProgram, usage); rc >= 0) return rc;
  if (path.empty()) return kProgram.fail("no log given (see --help)");
  ilc::canopen::LogCheckReport r;
  if (path == "-") {
    r = ilc::canopen::check_log(std::cin, o);
  } else {
    std::ifstream in(path);
    if (!in) return kProgram.fail("cannot read " + path + ": " + std::strerror(errno));
    r = ilc::canopen::check_log(in, o);
  }
  if (!quiet) std::fputs(r.summary().c_str(), stdout);
  // The summary's heartbeat line lists the one-camera cell's nodes; the second camera's are counted
  // (and their gaps checked) all the same, and shown here.
  if (!quiet && o.cameras >= 2) {
    const ilc::canopen::HeartbeatStats& h = r.heartbeats[ilc::hal::dict::kCamera2Node];
    std::printf("camera 2 heartbeats: %02X:%llu%s(max gap %.0f ms)\n", static_cast<unsigned>(ilc::hal::dict::kCamera2Node),
                static_cast<unsigned long long>(h.count), h.boot_up ? "+boot " : " ", static_cast<double>(h.max_gap) * 1e-6);
  }
  std::printf("%s: %s\n", path.c_str(), r.ok() ? "OK" : "FAILED");
  return r.ok() ? 0 : 1;
}
