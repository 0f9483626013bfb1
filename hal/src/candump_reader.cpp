#include "ilc/hal/candump_reader.hpp"

#include <cstring>
#include <limits>

namespace ilc::hal {
namespace {

constexpr std::size_t kReaderLineLimit = 4096;

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

bool is_digit(char c) { return c >= '0' && c <= '9'; }

// The latest time a Nanos (int64 ns since the epoch) holds with any
// fraction: 9223372035.999999999 s (year 2262).
constexpr std::int64_t kMaxTimestampSeconds = std::numeric_limits<std::int64_t>::max() / 1000000000 - 1;

// Parses "<seconds>.<6|9 digits>" between the parentheses.
CandumpError parse_timestamp(std::string_view s, Nanos& out) {
  const std::size_t dot = s.find('.');
  if (dot == std::string_view::npos || dot == 0) return CandumpError::kBadTimestamp;
  const std::string_view secs = s.substr(0, dot);
  const std::string_view frac = s.substr(dot + 1);
  if (frac.size() != 6 && frac.size() != 9) return CandumpError::kBadTimestamp;
  std::int64_t seconds = 0;
  bool too_late = false;
  for (char c : secs) {
    if (!is_digit(c)) return CandumpError::kBadTimestamp;
    // Stop accumulating once past the limit: seconds * 10 must never overflow.
    if (!too_late) seconds = seconds * 10 + (c - '0');
    too_late = too_late || seconds > kMaxTimestampSeconds;
  }
  std::int64_t fraction = 0;
  for (char c : frac) {
    if (!is_digit(c)) return CandumpError::kBadTimestamp;
    fraction = fraction * 10 + (c - '0');
  }
  if (too_late) return CandumpError::kTimestampOutOfRange;
  if (frac.size() == 6) fraction *= 1000;
  out = Nanos(seconds * 1000000000 + fraction);
  return CandumpError::kOk;
}

// Hex bytes with optional '.' separators (as lib.c accepts). Returns the byte
// count, or -1 (bad digit / odd count) or -2 (more than max bytes).
int parse_hex_bytes(std::string_view s, std::uint8_t* out, std::size_t max) {
  std::size_t n = 0;
  std::size_t i = 0;
  while (i < s.size()) {
    if (s[i] == '.') {
      ++i;
      continue;
    }
    if (i + 1 >= s.size()) return -1;
    const int hi = hex_value(s[i]);
    const int lo = hex_value(s[i + 1]);
    if (hi < 0 || lo < 0) return -1;
    if (n == max) return -2;
    out[n++] = static_cast<std::uint8_t>(hi << 4 | lo);
    i += 2;
  }
  return static_cast<int>(n);
}

Result<CanFrame, CandumpError> parse_frame_text(std::string_view s) {
  const std::size_t hash = s.find('#');
  if (hash == std::string_view::npos) return CandumpError::kBadSeparator;
  if (hash != 3 && hash != 8) return CandumpError::kBadId;
  std::uint32_t word = 0;
  for (std::size_t i = 0; i < hash; ++i) {
    const int v = hex_value(s[i]);
    if (v < 0) return CandumpError::kBadId;
    word = word << 4 | static_cast<std::uint32_t>(v);
  }
  std::string_view rest = s.substr(hash + 1);
  std::uint8_t data[kMaxFdLength];

  if (hash == 8 && (word & 0x20000000U) != 0) {  // error frame
    if (word & 0xC0000000U) return CandumpError::kBadId;
    const int n = parse_hex_bytes(rest, data, kMaxClassicLength);
    if (n == -2) return CandumpError::kBadErrorFrame;
    if (n < 0) return CandumpError::kBadData;
    auto f = CanFrame::error(word & kMaxExtendedId, std::span<const std::uint8_t>(data, static_cast<std::size_t>(n)));
    if (!f.ok()) return CandumpError::kBadErrorFrame;
    return f.value();
  }
  const IdFormat format = hash == 8 ? IdFormat::Extended : IdFormat::Standard;
  if (format == IdFormat::Standard ? word > kMaxStandardId : word > kMaxExtendedId) return CandumpError::kBadId;

  if (!rest.empty() && (rest[0] == 'R' || rest[0] == 'r')) {
    std::uint8_t dlc = 0;
    if (rest.size() == 2) {
      const int v = hex_value(rest[1]);
      if (v < 0 || v > 8) return CandumpError::kBadRemote;
      dlc = static_cast<std::uint8_t>(v);
    } else if (rest.size() > 2) {
      return CandumpError::kBadRemote;
    }
    auto f = CanFrame::remote(word, dlc, format);
    if (!f.ok()) return CandumpError::kBadRemote;
    return f.value();
  }
  if (!rest.empty() && rest[0] == '#') {  // CAN FD
    if (rest.size() < 2) return CandumpError::kBadData;
    const int flags = hex_value(rest[1]);
    if (flags < 0) return CandumpError::kBadData;
    const int n = parse_hex_bytes(rest.substr(2), data, kMaxFdLength);
    if (n == -2) return CandumpError::kTooLong;
    if (n < 0) return CandumpError::kBadData;
    if (!is_valid_fd_length(static_cast<std::size_t>(n))) return CandumpError::kBadFdLength;
    // Bit 2 (FDF) only marks the frame as FD, which '##' already says.
    auto f = CanFrame::fd(word, std::span<const std::uint8_t>(data, static_cast<std::size_t>(n)), format,
                          FdFlags{(flags & 1) != 0, (flags & 2) != 0});
    if (!f.ok()) return CandumpError::kBadFdLength;
    return f.value();
  }
  const int n = parse_hex_bytes(rest, data, kMaxClassicLength);
  if (n == -2) return CandumpError::kTooLong;
  if (n < 0) return CandumpError::kBadData;
  auto f = CanFrame::classic(word, std::span<const std::uint8_t>(data, static_cast<std::size_t>(n)), format);
  if (!f.ok()) return CandumpError::kTooLong;
  return f.value();
}

}  // namespace

std::string_view to_string(CandumpError e) {
  switch (e) {
    case CandumpError::kOk: return "ok";
    case CandumpError::kNotARecord: return "line does not start with '('";
    case CandumpError::kBadTimestamp: return "bad timestamp (expected (<seconds>.<6 or 9 digits>))";
    case CandumpError::kBadInterface: return "bad interface name (1..15 printable characters)";
    case CandumpError::kBadSeparator: return "bad field separator (expected single spaces and '#')";
    case CandumpError::kBadId: return "bad CAN id (3 hex digits <= 7FF, or 8 hex digits)";
    case CandumpError::kBadData: return "bad data (hex byte pairs expected)";
    case CandumpError::kTooLong: return "too many data bytes for the frame kind";
    case CandumpError::kBadFdLength: return "CAN FD length not one of 0..8,12,16,20,24,32,48,64";
    case CandumpError::kBadRemote: return "bad remote request (R or R0..R8)";
    case CandumpError::kBadErrorFrame: return "bad error frame (at most 8 data bytes)";
    case CandumpError::kTrailingGarbage: return "unexpected text after the frame";
    case CandumpError::kLineTooLong: return "line too long";
    case CandumpError::kTimestampOutOfRange:
      return "timestamp out of range (at most 9223372035.999999999 s, the int64 nanosecond limit)";
  }
  return "unknown";
}

Result<CandumpRecord, CandumpError> parse_candump_line(std::string_view line) {
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.remove_suffix(1);
  if (line.empty() || line[0] != '(') return CandumpError::kNotARecord;
  if (line.size() > kReaderLineLimit) return CandumpError::kLineTooLong;
  const std::size_t close = line.find(')');
  if (close == std::string_view::npos) return CandumpError::kBadTimestamp;
  CandumpRecord record;
  if (const CandumpError e = parse_timestamp(line.substr(1, close - 1), record.timestamp); e != CandumpError::kOk)
    return e;

  std::string_view rest = line.substr(close + 1);
  if (rest.size() < 2 || rest[0] != ' ' || rest[1] == ' ') return CandumpError::kBadSeparator;
  rest.remove_prefix(1);
  const std::size_t space = rest.find(' ');
  if (space == std::string_view::npos) return CandumpError::kBadSeparator;
  const std::string_view iface = rest.substr(0, space);
  if (iface.empty() || iface.size() > 15) return CandumpError::kBadInterface;
  // A NUL or control character would cut or garble the name where it is used
  // (interface_name() stops at a NUL); no kernel interface name has one.
  for (char c : iface)
    if (static_cast<unsigned char>(c) < 0x21 || c == 0x7F) return CandumpError::kBadInterface;
  std::memcpy(record.interface.data(), iface.data(), iface.size());
  rest.remove_prefix(space + 1);

  std::string_view frame_text = rest;
  const std::size_t tail = rest.find(' ');
  if (tail != std::string_view::npos) {
    frame_text = rest.substr(0, tail);
    const std::string_view extra = rest.substr(tail);
    if (extra != " T" && extra != " R") return CandumpError::kTrailingGarbage;
  }
  if (frame_text.empty()) return CandumpError::kBadSeparator;
  auto frame = parse_frame_text(frame_text);
  if (!frame.ok()) return frame.status();
  record.frame = frame.value();
  return record;
}

std::string CandumpReader::Step::describe() const {
  std::string s = "line " + std::to_string(line) + ": ";
  switch (outcome) {
    case Outcome::Record: return s + "record";
    case Outcome::EndOfInput: return s + "end of input";
    case Outcome::Malformed: return s + std::string(to_string(error));
  }
  return s;
}

CandumpReader::Step CandumpReader::next(CandumpRecord& record) {
  while (std::getline(in_, buffer_)) {
    ++line_;
    if (buffer_.empty() || buffer_[0] != '(') {
      ++skipped_;
      continue;
    }
    auto parsed = parse_candump_line(buffer_);
    if (!parsed.ok()) return Step{Outcome::Malformed, line_, parsed.status()};
    record = parsed.value();
    return Step{Outcome::Record, line_, CandumpError::kOk};
  }
  return Step{Outcome::EndOfInput, line_, CandumpError::kOk};
}

}  // namespace ilc::hal
