// Writing the can-utils log format, byte-for-byte as `candump -L` prints it and
// as `canplayer -I` reads it:
//   (1436509052.249713) vcan0 123#DEADBEEF
// Frame text (can-utils lib.c sprint_canframe):
//   123#11223344        standard id: 3 upper-case hex digits
//   1234ABCD#11         extended id: 8 hex digits
//   123#R  123#R4       remote request (DLC printed when non-zero)
//   123##1DEADBEEF      CAN FD: '##', one flags nibble (BRS=1, ESI=2), data
//   20000004#0004...    error frame: 8 digits with CAN_ERR_FLAG (0x20000000) set
// The timestamp is the wall clock with 6 decimals, seconds zero-padded to 10 digits.
// Formatting never allocates: the caller passes the buffer.
#pragma once

#include <cstddef>
#include <cstdio>
#include <span>
#include <string_view>

#include "ilc/hal/can_frame.hpp"
#include "ilc/hal/time.hpp"

namespace ilc::hal {

// Longest line: "(" 10+ "." 6 ") " ifname(15) " " 8 "##" 1 + 128 "\n" + NUL, with room to spare.
inline constexpr std::size_t kMaxCandumpLineLength = 200;

// Frame text only ("123#DEADBEEF"), no newline. Returns the characters written (a
// NUL terminator follows), or 0 when the buffer is too small.
std::size_t format_candump_frame(std::span<char> out, const CanFrame& frame);

// A whole log line including the trailing '\n'. Returns 0 if the buffer is too
// small, the interface name is empty/too long (> 15) or contains whitespace, or
// the timestamp is before the epoch.
std::size_t format_candump_line(std::span<char> out, RealtimeTime timestamp, std::string_view interface,
                                const CanFrame& frame);

// Appends lines to a stdio stream (a FILE* so nothing allocates per frame).
class CandumpWriter {
 public:
  // `interface` must be a valid name (1..15 characters, no whitespace), else
  // every write() fails.
  CandumpWriter(std::FILE* stream, std::string_view interface);
  // False if the line could not be formatted or written.
  bool write(RealtimeTime timestamp, const CanFrame& frame);
  [[nodiscard]] std::size_t lines_written() const { return lines_; }

 private:
  std::FILE* stream_;
  char interface_[16] = {};
  std::size_t interface_length_ = 0;
  std::size_t lines_ = 0;
};

}  // namespace ilc::hal
