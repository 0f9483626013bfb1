// ilc-log-check: checks a candump -L log of the experiment's bus (see log_check.hpp).
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>

#include "ilc/canopen/log_check.hpp"

namespace {

void usage() {
  std::printf(
      "usage: ilc-log-check [options] LOG\n"
      "Checks a candump -L format log of the experiment's CAN bus (ilc-sim + ilc-train, or\n"
      "ilc-demo --log) against the CANopen dictionary and the control cycle: every frame\n"
      "decodes, every SYNC is answered by the six drives and the camera with its counter and\n"
      "gets six set-points computed for it, every node (controller included) sends heartbeats,\n"
      "no EMCY. LOG may be '-' for stdin. Exit status 0 if the log passes, 1 if not, 2 usage.\n\n"
      "options:\n"
      "  --max-heartbeat-gap MS  fail when a node's heartbeats are further apart (default: report only)\n"
      "  --allow-emcy            EMCY messages are reported, not failures\n"
      "  --no-setpoints          do not require six set-points per SYNC (a log without the controller's RPDOs)\n"
      "  --no-world-node         a cell of six drives and a camera: no heartbeat of 0x11, no trial control\n"
      "  --standard-layout       the drives' PDOs are CiA 402's (controlword + target velocity, statusword +\n"
      "                          position, 6 bytes, no counter): each counts for the last SYNC before it\n"
      "  --max-problems N        problems listed (default 20; all are counted)\n"
      "  --quiet                 print only the verdict\n"
      "  --help                  this text\n");
}

int usage_error(const std::string& m) {
  std::fprintf(stderr, "ilc-log-check: %s\n", m.c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  ilc::canopen::LogCheckOptions o;
  std::string path;
  bool quiet = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto number = [&](long lo, long hi) -> long {
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      const std::string t = argv[++i];
      char* end = nullptr;
      errno = 0;
      const long v = std::strtol(t.c_str(), &end, 10);
      if (t.empty() || *end != '\0' || errno != 0 || v < lo || v > hi)
        throw std::invalid_argument(a + " expects a whole number in " + std::to_string(lo) + ".." +
                                    std::to_string(hi) + ", got '" + t + "'");
      return v;
    };
    try {
      if (a == "--help" || a == "-h") {
        usage();
        return 0;
      } else if (a == "--max-heartbeat-gap") {
        o.max_heartbeat_gap = ilc::hal::milliseconds(number(1, 3'600'000));
      } else if (a == "--allow-emcy") {
        o.allow_emcy = true;
      } else if (a == "--no-setpoints") {
        o.require_setpoints = false;
      } else if (a == "--no-world-node") {
        o.world_node = false;
      } else if (a == "--standard-layout") {
        o.standard_layout = true;
      } else if (a == "--max-problems") {
        o.max_problems = static_cast<std::size_t>(number(0, 1'000'000));
      } else if (a == "--quiet") {
        quiet = true;
      } else if (a.size() > 1 && a[0] == '-') {
        return usage_error("unknown option '" + a + "' (see --help)");
      } else if (path.empty()) {
        path = a;
      } else {
        return usage_error("more than one log given");
      }
    } catch (const std::exception& e) {
      return usage_error(e.what());
    }
  }
  if (path.empty()) return usage_error("no log given (see --help)");
  ilc::canopen::LogCheckReport r;
  if (path == "-") {
    r = ilc::canopen::check_log(std::cin, o);
  } else {
    std::ifstream in(path);
    if (!in) return usage_error("cannot read " + path + ": " + std::strerror(errno));
    r = ilc::canopen::check_log(in, o);
  }
  if (!quiet) std::fputs(r.summary().c_str(), stdout);
  std::printf("%s: %s\n", path.c_str(), r.ok() ? "OK" : "FAILED");
  return r.ok() ? 0 : 1;
}
