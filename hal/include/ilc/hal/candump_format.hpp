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

#include <array>
#include <cstddef>
#include <cstdio>
#include <mutex>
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
std::size_t format_candump_line(std::span<char> out, Nanos timestamp, std::string_view interface,
                                const CanFrame& frame);

// Appends lines to a stdio stream, whole records only.
//
// Lines are collected in a fixed buffer (kBufferBytes, no allocation) and
// handed to the stream in chunks of whole lines, each followed by fflush; for
// a stream with a file descriptor (fileno >= 0) the chunk goes out with
// write(2) directly, after fflush of anything stdio still holds, so the file
// only ever grows by whole records. A process killed at any moment (SIGKILL,
// a crash, a power cut aside) leaves a log that ends after a complete line: at
// most the buffered lines are missing, never half of one. (stdio's own buffer
// would be flushed whenever it fills, at any byte, and leave half a record.)
// One writer may be shared by threads: lines keep the order of the write()
// calls, and while one thread writes a full buffer out (slow on a network
// share) the others go on appending to a second buffer instead of waiting
// for the I/O - the cycle loop (which sends the master's heartbeat) must not
// stall behind the log.
// Call flush() - or destroy the writer - before the stream is closed.
class CandumpWriter {
 public:
  static constexpr std::size_t kBufferBytes = 16384;

  // `interface` must be a valid name (1..15 characters, no whitespace), else
  // every write() fails.
  CandumpWriter(std::FILE* stream, std::string_view interface);
  ~CandumpWriter();  // flushes what is buffered (errors then only in lines_lost())
  CandumpWriter(const CandumpWriter&) = delete;
  CandumpWriter& operator=(const CandumpWriter&) = delete;

  // Buffers one line, writing the buffer out first when the line does not fit.
  // False if the line could not be formatted, or writing the buffer failed
  // (those lines are lost and counted).
  bool write(Nanos timestamp, const CanFrame& frame);
  // Writes the buffered lines to the stream and flushes it. False on any error
  // since the last flush (a short write, or the stream's error indicator).
  bool flush();
  // Lines that reached the stream (flushed).
  [[nodiscard]] std::size_t lines_written() const;
  // Lines that could not be formatted or written (full disk, closed pipe, ...).
  [[nodiscard]] std::size_t lines_lost() const;

 private:
  bool write_out(const char* data, std::size_t size);  // to the stream; io_mutex_ held

  mutable std::mutex mutex_;  // the active buffer and the counters
  std::mutex io_mutex_;       // the stream: one chunk at a time, in order
  std::FILE* stream_;
  char interface_[16] = {};
  std::size_t interface_length_ = 0;
  std::array<std::array<char, kBufferBytes>, 2> buffers_{};
  int active_ = 0;                 // the buffer write() appends to
  std::size_t used_ = 0;           // bytes in the active buffer
  std::size_t buffered_lines_ = 0;  // lines in the active buffer
  std::size_t lines_ = 0;          // flushed
  std::size_t lost_ = 0;
};

}  // namespace ilc::hal
