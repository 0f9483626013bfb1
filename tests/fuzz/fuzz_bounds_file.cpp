// Fuzz target: the bounds file's parser (app/include/ilc/experiment/
// bounds_file.hpp) on arbitrary file contents, against a 2-sample geometry
// (a valid seed stays small). Invariants: it either throws InputFileError
// whose message starts with the file's name, or returns K finite lower and
// upper Jacobians with lower <= upper element by element; nothing else escapes.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz_check.hpp"
#include "ilc/experiment/bounds_file.hpp"
#include "ilc/experiment/numeric_csv.hpp"

namespace ie = ilc::experiment;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  ie::TeachGeometry g = ie::builtin_teach_geometry();
  g.samples = 2;
  try {
    const ie::JacobianBoundsTable t = ie::parse_bounds_file(text, "fuzz.csv", g);
    ILC_FUZZ_CHECK(t.lower.size() == 2 && t.upper.size() == 2);
    for (std::size_t k = 0; k < t.lower.size(); ++k) {
      ILC_FUZZ_CHECK(t.lower[k].allFinite() && t.upper[k].allFinite());
      ILC_FUZZ_CHECK((t.cameras == 1 || t.cameras == 2) && t.lower[k].rows() == 8 * t.cameras &&
                     t.upper[k].rows() == t.lower[k].rows());
      ILC_FUZZ_CHECK((t.lower[k].array() <= t.upper[k].array()).all());
    }
  } catch (const ie::InputFileError& e) {
    ILC_FUZZ_CHECK(std::string(e.what()).rfind("fuzz.csv", 0) == 0);
  }
  return 0;
}
