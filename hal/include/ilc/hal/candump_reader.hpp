// Reading can-utils log files (candump -l / -L output, canplayer -I input).
// Like canplayer, lines that do not start with '(' are skipped (comments, blank
// lines). Every other line must be a well-formed record; a malformed one is
// reported with its line number and the reason, and reading can continue.
// Accepted: 6 or 9 decimals in the timestamp, the frame forms listed in
// candump_format.hpp, optional '.' separators between data bytes, lower-case hex,
// the FDF flag (4) in the FD flags nibble as newer kernels report it, and a trailing
// " T" / " R" direction marker (candump -x).
// Rejected with a reason: anything else, including ids that do not fit 11 bits,
// odd hex digits, > 8 classic bytes, FD lengths that are not valid FD lengths,
// and times a Nanos cannot hold (more than 9223372035.999999999 s: the
// seconds may have any number of digits, but must not overflow int64 ns).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <istream>
#include <string>
#include <string_view>

#include "ilc/hal/can_frame.hpp"
#include "ilc/hal/result.hpp"
#include "ilc/hal/time.hpp"

namespace ilc::hal {

enum class CandumpError : std::uint8_t {
  kOk,
  kNotARecord,        // does not start with '(' (the reader skips these; parse_candump_line reports them)
  kBadTimestamp,      // not "(<seconds>.<6 or 9 digits>)"
  kBadInterface,      // missing, longer than 15 characters, or with a NUL/control character
  kBadSeparator,      // no single space between fields, or no '#'
  kBadId,             // not 3 or 8 hex digits, or out of range
  kBadData,           // non-hex or odd number of digits
  kTooLong,           // more data bytes than the frame kind allows
  kBadFdLength,       // FD payload length that CAN FD cannot carry (e.g. 11)
  kBadRemote,         // malformed remote request (DLC > 8, data after R)
  kBadErrorFrame,     // error frame with more than 8 bytes
  kTrailingGarbage,   // extra text after the frame (other than " T" / " R")
  kLineTooLong,       // longer than the reader's line limit
  kTimestampOutOfRange,  // seconds beyond what a Nanos holds (> 9223372035, year 2262)
};
[[nodiscard]] std::string_view to_string(CandumpError e);

struct CandumpRecord {
  Nanos timestamp{};
  std::array<char, 16> interface{};  // NUL-terminated
  CanFrame frame;
  [[nodiscard]] std::string_view interface_name() const { return std::string_view(interface.data()); }
};

// Parses one line (without the newline; a trailing '\r' or '\n' is tolerated).
[[nodiscard]] Result<CandumpRecord, CandumpError> parse_candump_line(std::string_view line);

class CandumpReader {
 public:
  enum class Outcome : std::uint8_t { Record, EndOfInput, Malformed };
  struct Step {
    Outcome outcome = Outcome::EndOfInput;
    std::size_t line = 0;  // 1-based line number of the record or the malformed line
    CandumpError error = CandumpError::kOk;
    // "line 12: bad CAN id" - for messages.
    [[nodiscard]] std::string describe() const;
  };

  explicit CandumpReader(std::istream& in) : in_(in) {}
  // Reads up to the next record. On Malformed, the next call continues after it.
  Step next(CandumpRecord& record);
  [[nodiscard]] std::size_t lines_read() const { return line_; }
  [[nodiscard]] std::size_t lines_skipped() const { return skipped_; }

 private:
  std::istream& in_;
  std::string buffer_;
  std::size_t line_ = 0;
  std::size_t skipped_ = 0;
};

}  // namespace ilc::hal
