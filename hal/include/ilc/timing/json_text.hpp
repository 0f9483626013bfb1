// A string as the inside of a JSON string literal (RFC 8259): quote and
// backslash escaped, control characters as \u00XX. The timing reports'
// JSON files (ilc-timing-bench's loop.json, ilc-cycle-report's latency.json)
// carry titles, notes and file names through it. Hosted (std::string).
#pragma once

#include <cstdio>
#include <string>

namespace ilc::timing {

inline std::string json_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '"' || c == '\\') {
      o += '\\';
      o += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
      o += b;
    } else {
      o += c;
    }
  }
  return o;
}

}  // namespace ilc::timing
