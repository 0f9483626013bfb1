// newlib's assert() calls __assert_func, whose library version formats with fiprintf (stdio
// buffers, reentrancy structures, malloc). This definition replaces it: it prints the failed
// expression over semihosting and stops with a failing exit status. It is only linked when
// something asserts, i.e. in builds without NDEBUG.
#include "line_buffer.hpp"
#include "semihosting.hpp"

namespace {
constexpr int kAssertExitStatus = 71;
}

extern "C" [[noreturn]] void __assert_func(const char* file, int line, const char* function,
                                           const char* expression) {
  ilc::firmware::LineBuffer<256> text;
  text.append("# ASSERT ").append(file != nullptr ? file : "?").append(':');
  text.append_signed(line).append(' ').append(function != nullptr ? function : "?");
  text.append(": ").append(expression != nullptr ? expression : "?").append('\n');
  ilc::firmware::semihosting::write0(text.c_str());
  ilc::firmware::semihosting::exit(kAssertExitStatus);
}
