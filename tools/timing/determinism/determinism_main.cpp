// ilc-determinism: run the fixed scenario (determinism_scenario.hpp) and
// print one "key value" line per quantity: FNV-1a 64-bit hashes of the
// commands, error norms, learned table and state of the paper-sized ILC-NN
// controller (double, float) and of the Broyden baseline (double, float),
// and the training events that prove the scenario cut and extended segments.
//
//   ilc-determinism                 print the report
//   ilc-determinism --expect FILE   also compare it with FILE ('#' lines and
//                                   blank lines ignored): exit 1 and show the
//                                   differing lines if they differ
// Every build (optimisation level, architecture) must print the same report.
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "ilc/timing/determinism_scenario.hpp"

namespace {

std::vector<std::string> significant_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    lines.push_back(line);
  }
  return lines;
}

}  // namespace

int main(int argc, char** argv) {
  const char* expect = nullptr;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--expect") == 0) {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "ilc-determinism: --expect needs a value\n");
        return 2;
      }
      expect = argv[++i];
    } else if (std::strcmp(argv[i], "-h") == 0 || std::strcmp(argv[i], "--help") == 0) {
      std::printf(
          "usage: ilc-determinism [--expect FILE]\n\n"
          "Runs the determinism scenario (docs/timing.md, \"2. Determinism\") and prints its hashes.\n"
          "  --expect FILE  compare them with FILE (tests/loop/expected_hashes.txt); exit 1 on a difference\n"
          "  --help         this text\n");
      return 0;
    } else {
      std::fprintf(stderr, "ilc-determinism: unknown option '%s' (see --help)\n", argv[i]);
      return 2;
    }
  }
  const std::string report = ilc::timing::determinism_report();
  std::fputs(report.c_str(), stdout);
  if (!expect) return 0;

  std::ifstream f(expect);
  if (!f) {
    std::fprintf(stderr, "ilc-determinism: cannot read the expected report '%s'\n", expect);
    return 2;
  }
  std::stringstream buf;
  buf << f.rdbuf();
  const std::vector<std::string> want = significant_lines(buf.str());
  const std::vector<std::string> got = significant_lines(report);
  if (want.empty()) {
    std::fprintf(stderr, "ilc-determinism: '%s' holds no report lines\n", expect);
    return 2;
  }
  int differences = 0;
  const std::size_t n = want.size() > got.size() ? want.size() : got.size();
  for (std::size_t i = 0; i < n; ++i) {
    const std::string w = i < want.size() ? want[i] : "<missing>";
    const std::string g = i < got.size() ? got[i] : "<missing>";
    if (w != g) {
      std::fprintf(stderr, "differs: expected '%s'\n         got      '%s'\n", w.c_str(), g.c_str());
      ++differences;
    }
  }
  if (differences) {
    std::fprintf(stderr, "ilc-determinism: %d line(s) differ from %s\n", differences, expect);
    return 1;
  }
  std::fprintf(stderr, "ilc-determinism: report equals %s (%zu lines)\n", expect, want.size());
  return 0;
}
