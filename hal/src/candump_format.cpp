#include "ilc/hal/candump_format.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace ilc::hal {
namespace {

constexpr char kHex[] = "0123456789ABCDEF";

// Appends text; a Writer that ran out of room stays failed.
struct Writer {
  std::span<char> out;
  std::size_t pos = 0;
  bool ok = true;
  void put(char c) {
    if (pos + 1 >= out.size()) {  // keep one byte for the NUL
      ok = false;
      return;
    }
    out[pos++] = c;
  }
  void hex(std::uint64_t value, int digits) {
    for (int i = digits - 1; i >= 0; --i) put(kHex[(value >> (4 * i)) & 0xF]);
  }
  void dec(std::uint64_t value, int min_digits) {
    char tmp[24];
    int n = 0;
    do {
      tmp[n++] = static_cast<char>('0' + value % 10);
      value /= 10;
    } while (value != 0);
    for (int i = n; i < min_digits; ++i) put('0');
    while (n > 0) put(tmp[--n]);
  }
  void text(std::string_view s) {
    for (char c : s) put(c);
  }
  std::size_t finish() {
    if (!ok || out.empty()) return 0;
    out[pos] = '\0';
    return pos;
  }
};

void append_frame(Writer& w, const CanFrame& f) {
  if (f.is_error()) {
    w.hex(0x20000000U | f.id(), 8);
  } else if (f.is_extended()) {
    w.hex(f.id(), 8);
  } else {
    w.hex(f.id(), 3);
  }
  w.put('#');
  if (f.is_remote()) {
    w.put('R');
    if (f.remote_dlc() != 0) w.put(static_cast<char>('0' + f.remote_dlc()));
    return;
  }
  if (f.is_fd()) {
    const FdFlags flags = f.fd_flags();
    w.put('#');
    w.put(kHex[(flags.bit_rate_switch ? 1 : 0) | (flags.error_state_indicator ? 2 : 0)]);
  }
  for (std::uint8_t b : f.data()) w.hex(b, 2);
}

}  // namespace

std::size_t format_candump_frame(std::span<char> out, const CanFrame& frame) {
  Writer w{out};
  append_frame(w, frame);
  return w.finish();
}

std::size_t format_candump_line(std::span<char> out, Nanos timestamp, std::string_view interface,
                                const CanFrame& frame) {
  if (interface.empty() || interface.size() > 15) return 0;
  if (std::any_of(interface.begin(), interface.end(), [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\0'; })) {
    return 0;
  }
  const std::int64_t ns = timestamp;
  if (ns < 0) return 0;
  Writer w{out};
  w.put('(');
  w.dec(static_cast<std::uint64_t>(ns / 1000000000), 10);
  w.put('.');
  w.dec(static_cast<std::uint64_t>((ns % 1000000000) / 1000), 6);  // candump prints tv_usec
  w.text(") ");
  w.text(interface);
  w.put(' ');
  append_frame(w, frame);
  w.put('\n');
  return w.finish();
}

CandumpWriter::CandumpWriter(std::FILE* stream, std::string_view interface) : stream_(stream) {
  // A name that does not fit is not truncated (that would log the wrong
  // interface): interface_length_ stays 0 and every write() fails.
  if (interface.size() < sizeof(interface_)) {
    interface_length_ = interface.size();
    std::memcpy(interface_, interface.data(), interface_length_);
  }
}

CandumpWriter::~CandumpWriter() {
  bool pending = false;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    pending = used_ > 0;
  }
  // Only when something is buffered: after flush() the caller may have closed the stream.
  if (pending) (void)flush();  // a failure is counted in lost_; nobody is left to ask
}

bool CandumpWriter::write(Nanos timestamp, const CanFrame& frame) {
  char line[kMaxCandumpLineLength];
  const std::size_t n = format_candump_line(line, timestamp, std::string_view(interface_, interface_length_), frame);
  std::unique_lock<std::mutex> lock(mutex_);
  if (n == 0 || stream_ == nullptr) {
    ++lost_;
    return false;
  }
  bool ok = true;
  while (used_ + n > kBufferBytes) {  // full: write it out (another thread may refill it meanwhile)
    lock.unlock();
    ok = flush() && ok;
    lock.lock();
  }
  std::memcpy(buffers_[static_cast<std::size_t>(active_)].data() + used_, line, n);
  used_ += n;
  ++buffered_lines_;
  return ok;
}

bool CandumpWriter::flush() {
  const std::lock_guard<std::mutex> io(io_mutex_);
  const char* data = nullptr;
  std::size_t size = 0, lines = 0;
  {
    // Take the active buffer; appends go on into the other one meanwhile.
    const std::lock_guard<std::mutex> lock(mutex_);
    if (stream_ == nullptr) return used_ == 0;
    data = buffers_[static_cast<std::size_t>(active_)].data();
    size = used_;
    lines = buffered_lines_;
    active_ ^= 1;
    used_ = 0;
    buffered_lines_ = 0;
  }
  const bool ok = write_out(data, size);
  const std::lock_guard<std::mutex> lock(mutex_);
  if (ok) {
    lines_ += lines;
  } else {
    lost_ += lines;
  }
  return ok;
}

bool CandumpWriter::write_out(const char* data, std::size_t size) {
  bool ok = true;
  if (size > 0) {
    const int fd = ::fileno(stream_);
    if (fd >= 0) {
      // Whatever stdio holds goes first (the caller may have written a header).
      ok = std::fflush(stream_) == 0;
      std::size_t done = 0;
      while (ok && done < size) {
        const ssize_t w = ::write(fd, data + done, size - done);
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) ok = false;
        else done += static_cast<std::size_t>(w);
      }
    } else {  // a memory stream (open_memstream, fmemopen): no descriptor
      ok = std::fwrite(data, 1, size, stream_) == size;
    }
  }
  return std::fflush(stream_) == 0 && ok && std::ferror(stream_) == 0;
}

std::size_t CandumpWriter::lines_written() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return lines_;
}

std::size_t CandumpWriter::lines_lost() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return lost_;
}

}  // namespace ilc::hal
