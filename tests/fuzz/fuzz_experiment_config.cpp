// Fuzz target: the experiment's configuration parser (sim/include/ilc/
// experiment/experiment_config.hpp): load_config_file on arbitrary file contents and
// apply_setting on arbitrary key/value pairs. Invariants: a rejected file or
// setting leaves the configuration exactly as it was (describe() compares
// every key), an accepted one leaves finite numbers within their documented
// ranges, and describe()/validate() work on whatever was accepted.
//
// Input: byte 0 selects the mode; file mode: the rest is the file (handed to
// load_config_file through a memfd, no disk); setting mode: "key=value" pairs
// separated by '\n' (a '\0' inside stays, as in a file).
#include <sys/mman.h>
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "ilc/experiment/experiment_config.hpp"
#include "fuzz_check.hpp"

namespace ie = ilc::experiment;

namespace {

void check_sane(const ie::ExperimentConfig& c) {
  ILC_FUZZ_CHECK(c.trials >= 1 && c.trials <= 10000);
  ILC_FUZZ_CHECK(!c.methods.empty());
  for (double v : {c.ilc.k2, c.ilc.f, c.ilc.f_j, c.ilc.eps_m, c.ilc.eps_d, c.ilc.eps_f, c.ilc.solver_damping,
                   c.ilc.innovation_pole, c.broyden.s, c.broyden.k,
                   c.broyden.solver_damping, c.noise_px, c.bound_fraction, c.drive_lag_s})
    ILC_FUZZ_CHECK(std::isfinite(v));
  ILC_FUZZ_CHECK(c.ilc.eps_f >= 1e-15 && c.ilc.eps_m > 0 && c.ilc.eps_d > 0);
  ILC_FUZZ_CHECK(c.out_dir.find('\0') == std::string::npos && !c.out_dir.empty());
  (void)ie::validate(c);
}

int memfd() {
  static const int fd = ::memfd_create("ilc_fuzz_config", MFD_CLOEXEC);
  return fd;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  ie::ExperimentConfig cfg;
  if (data[0] & 1) {  // a whole file
    const int fd = memfd();
    if (fd < 0 || ::ftruncate(fd, 0) != 0 || ::pwrite(fd, text.data(), text.size(), 0) != static_cast<ssize_t>(text.size()))
      return 0;
    const std::string path = "/proc/self/fd/" + std::to_string(fd);
    const std::string before = ie::describe(cfg);
    const std::string e = ie::load_config_file(cfg, path);
    if (!e.empty()) ILC_FUZZ_CHECK(ie::describe(cfg) == before);
  } else {  // settings one by one
    std::size_t start = 0;
    for (int items = 0; items < 8 && start <= text.size(); ++items) {  // bounded work per input
      std::size_t end = text.find('\n', start);
      if (end == std::string::npos) end = text.size();
      const std::string item = text.substr(start, end - start);
      const std::size_t eq = item.find('=');
      const std::string key = eq == std::string::npos ? item : item.substr(0, eq);
      const std::string value = eq == std::string::npos ? std::string() : item.substr(eq + 1);
      const std::string before = ie::describe(cfg);
      const std::string e = ie::apply_setting(cfg, key, value);
      if (!e.empty()) ILC_FUZZ_CHECK(ie::describe(cfg) == before);
      if (value.find('\0') != std::string::npos || key.find('\0') != std::string::npos) ILC_FUZZ_CHECK(!e.empty());
      start = end + 1;
    }
  }
  check_sane(cfg);
  return 0;
}
