// Fuzz target: the recorded demonstration's parser (sim/include/ilc/
// experiment/demonstration_file.hpp) on arbitrary file contents, against a
// 3-sample geometry (so that a seed of a valid file stays small). Invariants:
// it either throws InputFileError - whose message starts with the file's name
// and, when it names a line, that line exists in the input - or returns
// exactly K samples whose times advance by tau within the tolerance and whose
// points are finite and on the sensor; nothing else escapes.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz_check.hpp"
#include "ilc/experiment/demonstration_file.hpp"
#include "ilc/experiment/numeric_csv.hpp"

namespace ie = ilc::experiment;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  ie::TeachGeometry g = ie::builtin_teach_geometry();
  g.samples = 3;
  try {
    const ie::RecordedDemonstration d = ie::parse_demonstration_file(text, "fuzz.csv", g);
    ILC_FUZZ_CHECK(d.features.size() == 3 && d.time.size() == 3);
    const double hw = 0.5 * g.sensor.width_px * g.sensor.pixel_pitch;
    const double hh = 0.5 * g.sensor.height_px * g.sensor.pixel_pitch;
    for (std::size_t k = 0; k < d.features.size(); ++k) {
      ILC_FUZZ_CHECK(std::isfinite(d.time[k]));
      if (k > 0) ILC_FUZZ_CHECK(std::fabs(d.time[k] - d.time[k - 1] - g.tau) <= ie::kTimeStepTolerance);
      ILC_FUZZ_CHECK(d.features[k].allFinite());
      ILC_FUZZ_CHECK((d.cameras == 1 || d.cameras == 2) && d.features[k].rows() == 8 * d.cameras);
      for (int i = 0; i < d.features[k].rows(); ++i) ILC_FUZZ_CHECK(std::fabs(d.features[k](i)) <= (i % 2 == 0 ? hw : hh) * (1 + 1e-12));
    }
  } catch (const ie::InputFileError& e) {
    const std::string what = e.what();
    ILC_FUZZ_CHECK(what.rfind("fuzz.csv", 0) == 0);
    if (e.line() > 0) {
      std::size_t lines = 1;
      for (char c : text) lines += c == '\n' ? 1 : 0;
      ILC_FUZZ_CHECK(e.line() <= lines);
    }
  }
  return 0;
}
