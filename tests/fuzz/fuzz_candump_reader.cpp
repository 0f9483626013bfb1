// Fuzz target: the candump log reader (hal/candump_reader.hpp) on arbitrary
// text. Besides the sanitizers' checks: every record it accepts is one the
// writer can print again, and printing then reading gives the same record (the
// frame, the interface, the time to the microsecond candump prints).
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <string_view>

#include "fuzz_check.hpp"
#include "ilc/hal/candump_format.hpp"
#include "ilc/hal/candump_reader.hpp"

using namespace ilc::hal;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::istringstream in(text);
  CandumpReader reader(in);
  CandumpRecord rec;
  for (int guard = 0; guard < 100000; ++guard) {
    const CandumpReader::Step step = reader.next(rec);
    if (step.outcome == CandumpReader::Outcome::EndOfInput) break;
    (void)step.describe();
    if (step.outcome != CandumpReader::Outcome::Record) continue;
    ILC_FUZZ_CHECK(rec.timestamp >= 0);
    char line[kMaxCandumpLineLength];
    const std::size_t n = format_candump_line(line, rec.timestamp, rec.interface_name(), rec.frame);
    if (n == 0) continue;  // an interface name the writer refuses (e.g. a control character)
    auto again = parse_candump_line(std::string_view(line, n));
    ILC_FUZZ_CHECK(again.ok());
    ILC_FUZZ_CHECK(again.value().frame == rec.frame);
    ILC_FUZZ_CHECK(again.value().interface_name() == rec.interface_name());
    ILC_FUZZ_CHECK(again.value().timestamp == rec.timestamp / 1000 * 1000);
  }
  // The line parser alone, on the whole input as one line.
  (void)parse_candump_line(std::string_view(text));
  return 0;
}
