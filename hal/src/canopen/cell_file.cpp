#include "ilc/canopen/cell_file.hpp"

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include "ilc/canopen/drive_dictionary.hpp"

namespace ilc::canopen {

namespace dict = hal::dict;

namespace {

std::string_view trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

// A whole number, decimal or 0x hexadecimal, with an optional '-'.
bool parse_integer(std::string_view s, long long& out) {
  bool negative = false;
  if (!s.empty() && s[0] == '-') {
    negative = true;
    s.remove_prefix(1);
  }
  int base = 10;
  if (s.size() > 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) {
    base = 16;
    s.remove_prefix(2);
  }
  if (s.empty() || s.size() > 10) return false;
  long long v = 0;
  for (char c : s) {
    int d = -1;
    if (c >= '0' && c <= '9') d = c - '0';
    if (base == 16 && c >= 'a' && c <= 'f') d = c - 'a' + 10;
    if (base == 16 && c >= 'A' && c <= 'F') d = c - 'A' + 10;
    if (d < 0) return false;
    v = v * base + d;
  }
  out = negative ? -v : v;
  return true;
}

// A positive, finite decimal number ("1000000", "65189.86", "1e6").
bool parse_positive(std::string_view s, double& out) {
  if (s.empty() || s.size() > 40) return false;
  const std::string text(s);
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || errno != 0 || !std::isfinite(v) || !(v > 0.0)) return false;
  out = v;
  return true;
}

// A drive's units from its counts per rad (position) and per rad/s (velocity;
// 0: the position's per second); 0 keeps the project's unit. 1e6 counts give
// exactly the project's resolution (1.0 / 1e6 rounds to the double 1e-6 is).
hal::Cia402Units units_of(double position_counts, double velocity_counts) {
  hal::Cia402Units u;
  if (position_counts > 0.0) u.position_resolution = 1.0 / position_counts;
  if (velocity_counts == 0.0) velocity_counts = position_counts;
  if (velocity_counts > 0.0) {
    u.velocity_resolution = 1.0 / velocity_counts;
    // The largest 0x60FF sent is the master's saturation, 32 rad/s, in these counts (rounded as the codec does).
    const double max_raw = std::round(hal::dict::kTargetVelocityMax / u.velocity_resolution);
    u.velocity_max_raw = max_raw < 2147483647.0 ? static_cast<std::int32_t>(max_raw) : 2147483647;
  }
  return u;
}

struct Type {
  const char* name;
  std::uint8_t size;
  long long min, max;
};
constexpr std::array<Type, 6> kTypes{{{"u8", 1, 0, 0xFF},
                                      {"i8", 1, -0x80, 0x7F},
                                      {"u16", 2, 0, 0xFFFF},
                                      {"i16", 2, -0x8000, 0x7FFF},
                                      {"u32", 4, 0, 0xFFFFFFFFLL},
                                      {"i32", 4, -0x80000000LL, 0x7FFFFFFF}}};

// One node's section as read: its checks and writes, kept apart so the checks go first.
struct NodeSection {
  bool present = false;
  double counts_per_rad = 0.0;             // 0: the project's units
  double velocity_counts_per_rad_s = 0.0;  // 0: counts_per_rad
  std::vector<BootStep> checks;
  std::vector<BootStep> writes;
  std::vector<std::string> keys;  // seen, for duplicates
};

class Parser {
 public:
  explicit Parser(bool world) : world_(world) {}

  CellFile run(std::string_view text) {
    CellFile out;
    std::size_t line_no = 0;
    while (!text.empty() && out.error.empty()) {
      ++line_no;
      const auto nl = text.find('\n');
      std::string_view line = text.substr(0, nl);
      text = nl == std::string_view::npos ? std::string_view{} : text.substr(nl + 1);
      const auto comment = line.find_first_of("#;");
      if (comment != std::string_view::npos) line = line.substr(0, comment);
      line = trim(line);
      if (line.empty()) continue;
      const std::string e = line.front() == '[' ? section(line) : key_value(line);
      if (!e.empty()) out.error = "line " + std::to_string(line_no) + ": " + e;
    }
    if (out.error.empty()) out.error = finish(out.master);
    return out;
  }

 private:
  std::string section(std::string_view line) {
    if (line.back() != ']') return "a section header ends with ']'";
    const std::string_view name = trim(line.substr(1, line.size() - 2));
    if (name == "cell") {
      current_ = nullptr;
      in_cell_ = true;
      if (cell_seen_) return "[cell] is given twice";
      cell_seen_ = true;
      return "";
    }
    in_cell_ = false;
    if (name == "camera") {
      current_ = &camera_;
      node_ = dict::kCameraNode;
    } else if (name == "camera2") {
      current_ = &camera2_;
      node_ = dict::kCamera2Node;
    } else if (name.substr(0, 6) == "drive " && name.size() == 7 && name[6] >= '1' && name[6] <= '6') {
      node_ = static_cast<std::uint8_t>(name[6] - '0');
      current_ = &drives_[node_ - 1];
    } else {
      return "unknown section " + std::string(line) + " (expected [cell], [drive 1] .. [drive 6], [camera], [camera2])";
    }
    if (current_->present) return std::string(line) + " is given twice";
    current_->present = true;
    return "";
  }

  std::string number(std::string_view key, std::string_view v, long long lo, long long hi, long long& out) {
    if (!parse_integer(v, out)) return std::string(key) + ": '" + std::string(v) + "' is not a whole number";
    if (out < lo || out > hi)
      return std::string(key) + ": " + std::string(v) + " is outside " + std::to_string(lo) + ".." + std::to_string(hi);
    return "";
  }

  // "0xIIII:SS TYPE VALUE"
  std::string sdo_step(std::string_view key, std::string_view v, BootStepKind kind) {
    std::istringstream in{std::string(v)};
    std::string object, type, value, extra;
    if (!(in >> object >> type >> value) || (in >> extra))
      return std::string(key) + " expects 'INDEX:SUB TYPE VALUE', e.g. 0x6060:0 i8 9";
    const auto colon = object.find(':');
    long long index = 0, sub = 0, x = 0;
    if (colon == std::string::npos || !parse_integer(object.substr(0, colon), index) ||
        !parse_integer(object.substr(colon + 1), sub) || index < 1 || index > 0xFFFF || sub < 0 || sub > 0xFF)
      return std::string(key) + ": '" + object + "' is not INDEX:SUB (index 0x0001..0xFFFF, sub-index 0..255)";
    const Type* t = nullptr;
    for (const Type& k : kTypes)
      if (type == k.name) t = &k;
    if (t == nullptr) return std::string(key) + ": unknown type '" + type + "' (u8 i8 u16 i16 u32 i32)";
    if (const std::string e = number(key, value, t->min, t->max, x); !e.empty()) return e;
    add(kind, static_cast<std::uint16_t>(index), static_cast<std::uint8_t>(sub), t->size, x);
    return "";
  }

  void add(BootStepKind kind, std::uint16_t index, std::uint8_t sub, std::uint8_t size, long long value) {
    // Two's complement in `size` bytes: what goes on the bus.
    const std::uint32_t mask = size >= 4 ? 0xFFFFFFFFU : (1U << (8 * size)) - 1;
    const BootStep s{kind, node_, index, sub, size, static_cast<std::uint32_t>(value) & mask};
    (kind == BootStepKind::kExpect ? current_->checks : current_->writes).push_back(s);
  }

  std::string key_value(std::string_view line) {
    const auto eq = line.find('=');
    if (eq == std::string_view::npos) return "expected KEY = VALUE or [section]";
    const std::string key(trim(line.substr(0, eq)));
    const std::string_view v = trim(line.substr(eq + 1));
    if (v.empty()) return key + " has no value";
    if (!in_cell_ && current_ == nullptr) return key + " before any section";
    if (key != "write" && key != "expect") {
      std::vector<std::string>& seen = in_cell_ ? cell_keys_ : current_->keys;
      for (const std::string& k : seen)
        if (k == key) return key + " is given twice in this section";
      seen.push_back(key);
    }
    long long x = 0;
    if (in_cell_) {
      if (key == "layout") {
        if (v == "standard") {
          layout_ = PdoLayout::kStandard;
        } else if (v == "project") {
          layout_ = PdoLayout::kProject;
        } else {
          return "layout: '" + std::string(v) + "' (standard: CiA 402 PDOs mapped at boot; project: the counter layout)";
        }
        return "";
      }
      if (key == "sync_window_us") {
        if (const std::string e = number(key, v, 0, 1000000, x); !e.empty()) return e;
        sync_window_ = hal::microseconds(x);
        return "";
      }
      if (key == "heartbeat_ms" || key == "slave_timeout_ms" || key == "sdo_timeout_ms") {
        if (const std::string e = number(key, v, 1, 60000, x); !e.empty()) return e;
        const Nanos d = hal::milliseconds(x);
        if (key == "heartbeat_ms") heartbeat_ = d;
        if (key == "slave_timeout_ms") slave_timeout_ = d;
        if (key == "sdo_timeout_ms") sdo_timeout_ = d;
        return "";
      }
      return "unknown key '" + key + "' in [cell] (layout, heartbeat_ms, slave_timeout_ms, sdo_timeout_ms, sync_window_us)";
    }
    const bool drive = dict::is_drive_node(node_);
    if (key == "device_type" || key == "vendor_id" || key == "product_code" || key == "revision") {
      if (const std::string e = number(key, v, 0, 0xFFFFFFFFLL, x); !e.empty()) return e;
      const std::uint8_t sub = key == "vendor_id" ? 1 : key == "product_code" ? 2 : key == "revision" ? 3 : 0;
      add(BootStepKind::kExpect, sub == 0 ? 0x1000 : 0x1018, sub, 4, x);
      return "";
    }
    if (key == "heartbeat_ms") {
      if (const std::string e = number(key, v, 0, 0xFFFF, x); !e.empty()) return e;
      add(BootStepKind::kWrite, 0x1017, 0, 2, x);
      return "";
    }
    if (key == "write") return sdo_step(key, v, BootStepKind::kWrite);
    if (key == "expect") return sdo_step(key, v, BootStepKind::kExpect);
    if (!drive)
      return "unknown key '" + key + (node_ == dict::kCameraNode ? "' in [camera]" : "' in [camera2]") +
             " (device_type, vendor_id, product_code, revision, heartbeat_ms, write, expect)";
    if (key == "master_timeout_ms") {
      if (const std::string e = number(key, v, 0, 0xFFFF, x); !e.empty()) return e;
      add(BootStepKind::kWrite, 0x1016, 1, 4, x == 0 ? 0 : (static_cast<long long>(dict::kMasterNode) << 16 | x));
      return "";
    }
    if (key == "rpdo_timeout_ms") {
      if (const std::string e = number(key, v, 0, 0xFFFF, x); !e.empty()) return e;
      add(BootStepKind::kWrite, 0x1400, 5, 2, x);
      return "";
    }
    if (key == "abort_connection") {
      constexpr std::array<const char*, 4> names{"none", "fault", "disable-voltage", "quick-stop"};
      for (std::size_t i = 0; i < names.size(); ++i) {
        if (v == names[i]) {
          add(BootStepKind::kWrite, 0x6007, 0, 2, static_cast<long long>(i));
          return "";
        }
      }
      return "abort_connection: '" + std::string(v) + "' (none, fault, disable-voltage, quick-stop)";
    }
    if (key == "mode") {
      if (v != "csv" && v != "9") return "mode: only csv (9, cyclic synchronous velocity) is what the master drives";
      add(BootStepKind::kWrite, 0x6060, 0, 1, 9);
      return "";
    }
    if (key == "sync_counter_overflow") {
      if (const std::string e = number(key, v, 0, 240, x); !e.empty()) return e;
      add(BootStepKind::kWrite, 0x1019, 0, 1, x);
      return "";
    }
    if (key == "cycle_period_us" || key == "sync_window_us") {
      if (const std::string e = number(key, v, 0, 0xFFFFFFFFLL, x); !e.empty()) return e;
      add(BootStepKind::kWrite, key == "cycle_period_us" ? 0x1006 : 0x1007, 0, 4, x);
      return "";
    }
    if (key == "counts_per_rad" || key == "velocity_counts_per_rad_s") {
      double c = 0.0;
      if (!parse_positive(v, c)) return key + ": '" + std::string(v) + "' is not a positive number";
      (key == "counts_per_rad" ? current_->counts_per_rad : current_->velocity_counts_per_rad_s) = c;
      return "";
    }
    if (key == "interpolation_period_ms") {
      if (const std::string e = number(key, v, 1, 255, x); !e.empty()) return e;
      add(BootStepKind::kWrite, 0x60C2, 1, 1, x);
      add(BootStepKind::kWrite, 0x60C2, 2, 1, -3);
      return "";
    }
    return "unknown key '" + key + "' in a drive section (device_type, vendor_id, product_code, revision, "
                                   "heartbeat_ms, master_timeout_ms, rpdo_timeout_ms, abort_connection, mode, "
                                   "interpolation_period_ms, sync_counter_overflow, cycle_period_us, sync_window_us, "
                                   "counts_per_rad, velocity_counts_per_rad_s, write, expect)";
  }

  std::string finish(MasterConfig& m) {
    for (std::size_t j = 0; j < drives_.size(); ++j)
      if (!drives_[j].present) return "[drive " + std::to_string(j + 1) + "] is missing (a cell has six drives)";
    if (!camera_.present) return "[camera] is missing";
    // [camera2] makes it a two-camera cell: the second camera 0x12 is a slave too.
    m = MasterConfig::cell(world_, camera2_.present ? 2 : 1);
    if (heartbeat_ > 0) m.heartbeat_period = heartbeat_;
    if (slave_timeout_ > 0) m.slave_heartbeat_timeout = slave_timeout_;
    if (sdo_timeout_ > 0) m.ack_timeout = sdo_timeout_;
    m.layout = layout_;
    m.sync_window = sync_window_;
    for (std::size_t j = 0; j < drives_.size(); ++j) {
      const NodeSection& d = drives_[j];
      if (d.counts_per_rad == 0.0 && d.velocity_counts_per_rad_s == 0.0) continue;  // the project's units, untouched
      if (layout_ != PdoLayout::kStandard)
        return "[drive " + std::to_string(j + 1) + "]: counts_per_rad needs layout = standard (the project layout's "
               "units are fixed)";
      m.units[j] = units_of(d.counts_per_rad, d.velocity_counts_per_rad_s);
    }
    const std::string full = "more than " + std::to_string(BootConfiguration::kMaxSteps) + " SDO steps in all";
    for (std::size_t n = 0; n < drives_.size() + 2; ++n) {
      const NodeSection& s = n < drives_.size() ? drives_[n] : n == drives_.size() ? camera_ : camera2_;
      for (const std::vector<BootStep>* list : {&s.checks, &s.writes})
        for (const BootStep& b : *list)
          if (!m.boot.add(b)) return full;
      if (n < drives_.size() && layout_ == PdoLayout::kStandard) {
        // The standard CiA 402 layout, after the file's own writes: RPDO1 controlword +
        // target velocity, TPDO1 statusword + position actual (docs/can.md).
        const auto node = static_cast<std::uint8_t>(n + 1);
        if (!m.boot.map_pdo(node, 0x1400, 0x1600, dict::drive_setpoint_cob(node), drive_od::kStandardRpdo1.data(),
                            static_cast<std::uint8_t>(drive_od::kStandardRpdo1.size())) ||
            !m.boot.map_pdo(node, 0x1800, 0x1A00, dict::drive_feedback_cob(node), drive_od::kStandardTpdo1.data(),
                            static_cast<std::uint8_t>(drive_od::kStandardTpdo1.size())))
          return full;
      }
    }
    return "";
  }

  bool world_;
  bool in_cell_ = false;
  bool cell_seen_ = false;
  std::vector<std::string> cell_keys_;
  NodeSection* current_ = nullptr;
  std::uint8_t node_ = 0;
  std::array<NodeSection, dict::kDriveCount> drives_{};
  NodeSection camera_{};
  NodeSection camera2_{};  // optional: the second camera (0x12) of a two-camera cell
  Nanos heartbeat_ = 0, slave_timeout_ = 0, sdo_timeout_ = 0, sync_window_ = 0;
  PdoLayout layout_ = PdoLayout::kStandard;  // the default: what a stock CiA 402 drive speaks
};

}  // namespace

CellFile parse_cell_file(std::string_view text, bool with_world_node) { return Parser(with_world_node).run(text); }

CellFile load_cell_file(const std::string& path, bool with_world_node) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    CellFile f;
    f.error = "cannot read " + path + ": " + std::strerror(errno);
    return f;
  }
  std::ostringstream text;
  text << in.rdbuf();
  CellFile f = parse_cell_file(text.str(), with_world_node);
  if (!f.ok()) f.error = path + ": " + f.error;
  return f;
}

}  // namespace ilc::canopen
