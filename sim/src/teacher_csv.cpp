#include "ilc/sim/teacher_csv.hpp"

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>

namespace ilc::sim {

namespace {

constexpr std::array<const char*, 8> kColumns = {"start_s", "duration_s", "d1", "d2", "d3", "d4", "d5", "d6"};

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

// Shortens what a message quotes from the file.
std::string quoted(const std::string& s) {
  return "'" + (s.size() > 40 ? s.substr(0, 40) + "..." : s) + "'";
}

double parse_cell(const std::string& raw, const std::string& where) {
  const std::string cell = trim(raw);
  if (cell.empty()) throw TeacherCsvError(where + ": empty cell, expected a number");
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(cell.c_str(), &end);
  if (end == cell.c_str() || *end != '\0') throw TeacherCsvError(where + ": " + quoted(cell) + " is not a number");
  if (!std::isfinite(v)) throw TeacherCsvError(where + ": " + quoted(cell) + " is not finite");
  return v;
}

}  // namespace

std::vector<Submovement> parse_teacher_csv(std::istream& in, const std::string& name) {
  std::vector<Submovement> rows;
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string at = name + ":" + std::to_string(n);
    if (n == 1) {
      if (line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
      if (line != kTeacherCsvHeader) {
        throw TeacherCsvError(at + ": the header must be exactly '" + std::string(kTeacherCsvHeader) + "', got " +
                              quoted(line));
      }
      continue;
    }
    if (trim(line).empty()) continue;
    std::vector<std::string> cells;
    std::size_t from = 0;
    for (;;) {
      const std::size_t comma = line.find(',', from);
      cells.push_back(line.substr(from, comma == std::string::npos ? std::string::npos : comma - from));
      if (comma == std::string::npos) break;
      from = comma + 1;
    }
    if (cells.size() != kColumns.size()) {
      throw TeacherCsvError(at + ": " + std::to_string(cells.size()) + " cells, expected " +
                            std::to_string(kColumns.size()) + " (" + kTeacherCsvHeader + ")");
    }
    if (rows.size() == kMaxTeacherRows) {
      throw TeacherCsvError(at + ": more than " + std::to_string(kMaxTeacherRows) + " sub-movement rows");
    }
    std::array<double, 8> v{};
    for (std::size_t i = 0; i < cells.size(); ++i) {
      v[i] = parse_cell(cells[i], at + ": column " + std::to_string(i + 1) + " (" + kColumns[i] + ")");
    }
    if (!(v[1] > 0.0)) {
      throw TeacherCsvError(at + ": column 2 (duration_s): the duration must be > 0, got " + quoted(trim(cells[1])));
    }
    Submovement s;
    s.start = v[0];
    s.duration = v[1];
    for (int j = 0; j < kJoints; ++j) s.displacement(j) = v[static_cast<std::size_t>(2 + j)];
    rows.push_back(s);
  }
  if (in.bad()) throw TeacherCsvError(name + ": read error after line " + std::to_string(n));
  if (n == 0) throw TeacherCsvError(name + ":1: empty file, expected the header '" + std::string(kTeacherCsvHeader) + "'");
  if (rows.empty()) throw TeacherCsvError(name + ": no sub-movement rows after the header");
  return rows;
}

std::vector<Submovement> read_teacher_csv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw TeacherCsvError(path + ": cannot open (" + std::strerror(errno) + ")");
  return parse_teacher_csv(in, path);
}

std::string format_teacher_csv(const std::vector<Submovement>& submovements) {
  std::string text = std::string(kTeacherCsvHeader) + "\n";
  for (const Submovement& s : submovements) {
    char b[32];
    auto cell = [&](double v, bool last) {
      std::snprintf(b, sizeof b, "%.17g", v);
      text += b;
      text += last ? "\n" : ",";
    };
    cell(s.start, false);
    cell(s.duration, false);
    for (int j = 0; j < kJoints; ++j) cell(s.displacement(j), j + 1 == kJoints);
  }
  return text;
}

void write_teacher_csv(const std::string& path, const std::vector<Submovement>& submovements) {
  const std::string text = format_teacher_csv(submovements);
  // Written beside the target and renamed over it, so a failed write never
  // leaves a truncated teacher where a complete one is expected.
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  const bool written = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  const bool closed = std::fclose(f) == 0;
  if (!written || !closed || std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write " + path + ": " + reason);
  }
}

}  // namespace ilc::sim
