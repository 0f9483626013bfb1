// The teacher's motion as a CSV file: one minimum-jerk sub-movement
// (demonstration.hpp) per row, the form `sim.demonstration = FILE` reads and
// the random teacher generator writes.
//
//   start_s,duration_s,d1,d2,d3,d4,d5,d6
//   0,1.6,0.3,0.35,-0.2,0.3,-0.15,0.15
//   1,1.8,-0.65,-0.5,0.25,-0.8,0.2,-0.25
//
// - The first line is exactly the header above (a UTF-8 byte-order mark and a
//   trailing '\r' are tolerated, nothing else).
// - Every other non-blank line has exactly 8 cells: start [s], duration [s],
//   and the displacements of joints 1..6 [rad]. Cells may carry spaces around
//   the number; each is a finite number as strtod reads it in the C locale
//   (no NaN, no Inf, no overflow, nothing after the number). duration > 0. Blank lines are ignored; there are no
//   comments.
// - At least one row, at most kMaxTeacherRows.
// The start pose is not in the file (it is sim.start_joints). Errors name the
// file, the line and the column: "teacher.csv:3: column 4 (d2): 'abc' is not a number".
#pragma once

#include <cstddef>
#include <istream>
#include <stdexcept>
#include <string>
#include <vector>

#include "ilc/sim/demonstration.hpp"

namespace ilc::sim {

inline constexpr const char* kTeacherCsvHeader = "start_s,duration_s,d1,d2,d3,d4,d5,d6";
inline constexpr std::size_t kMaxTeacherRows = 1000;

class TeacherCsvError : public std::runtime_error {
 public:
  explicit TeacherCsvError(const std::string& what) : std::runtime_error(what) {}
};

// Parses the rows of `in`; `name` is the file name used in error messages.
// Throws TeacherCsvError.
std::vector<Submovement> parse_teacher_csv(std::istream& in, const std::string& name);

// Reads and parses the file at `path` (relative paths: to the current
// directory). Throws TeacherCsvError, also when it cannot be opened or read.
std::vector<Submovement> read_teacher_csv(const std::string& path);

// The header and one row per sub-movement, numbers with 17 significant digits
// so that parsing the text gives the same doubles bit for bit.
std::string format_teacher_csv(const std::vector<Submovement>& submovements);

// Writes format_teacher_csv() to `path`.tmp and renames it over `path`, so a
// failed write never leaves a truncated file at `path`. Throws
// std::runtime_error naming the path if it cannot be written completely.
void write_teacher_csv(const std::string& path, const std::vector<Submovement>& submovements);

}  // namespace ilc::sim
