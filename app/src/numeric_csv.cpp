#include "ilc/experiment/numeric_csv.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

namespace ilc::experiment {
namespace {

std::string where(const std::string& file, std::size_t line, std::size_t column, const std::string& name) {
  // (appended piecewise: GCC 12 warns falsely (-Wrestrict) about ":" + std::string)
  std::string w = file;
  if (line > 0) w.append(1, ':').append(std::to_string(line));
  if (line > 0 && column > 0) {
    w.append(1, ':').append(std::to_string(column));
    if (!name.empty()) w.append(" (").append(name).append(1, ')');
  }
  return w;
}

// What a message quotes from the file: short, and without control bytes.
std::string quoted(std::string_view s) {
  std::string q;
  for (char c : s.substr(0, 40)) q += (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) ? '?' : c;
  return "'" + q + (s.size() > 40 ? "...'" : "'");
}

std::string_view trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> cells;
  std::size_t from = 0;
  for (;;) {
    const std::size_t comma = line.find(',', from);
    cells.push_back(line.substr(from, comma == std::string_view::npos ? std::string_view::npos : comma - from));
    if (comma == std::string_view::npos) return cells;
    from = comma + 1;
  }
}

// A finite decimal number, or the reason it is not one. strtod alone would
// also take "nan", "inf", hexadecimal floats and a number with text after it.
std::string parse_number(std::string_view raw, double& out) {
  const std::string_view cell = trim(raw);
  if (cell.empty()) return "empty cell, expected a number";
  for (char c : cell) {
    const bool decimal = (c >= '0' && c <= '9') || c == '.' || c == '-' || c == '+' || c == 'e' || c == 'E';
    if (!decimal) {
      const std::string lower = [&] {
        std::string l(cell);
        for (char& ch : l) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
        return l;
      }();
      const std::string_view unsigned_part = std::string_view(lower).substr(lower[0] == '-' || lower[0] == '+');
      if (unsigned_part == "nan" || unsigned_part.rfind("nan(", 0) == 0 || unsigned_part == "inf" ||
          unsigned_part == "infinity")
        return quoted(cell) + " is not finite";
      return quoted(cell) + " is not a number";
    }
  }
  const std::string text(cell);
  char* end = nullptr;
  errno = 0;
  const double d = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0') return quoted(cell) + " is not a number";
  if (errno == ERANGE) {
    return quoted(cell) + (std::fabs(d) > 1 ? " overflows a double (beyond 1.8e308)"
                                            : " underflows: below the smallest normal double, 2.2e-308");
  }
  if (!std::isfinite(d)) return quoted(cell) + " is not finite";
  out = d;
  return {};
}

}  // namespace

InputFileError::InputFileError(const std::string& file, std::size_t line, std::size_t column,
                               const std::string& column_name, const std::string& reason)
    : std::runtime_error(where(file, line, column, column_name) + ": " + reason), line_(line), column_(column) {}

std::string join_header(const std::vector<std::string>& header) {
  std::string h;
  for (const std::string& c : header) h += (h.empty() ? "" : ",") + c;
  return h;
}

NumericCsv parse_numeric_csv(std::string_view text, const std::string& name, const std::vector<std::string>& header) {
  const std::string expected = join_header(header);
  if (text.size() > kMaxNumericCsvBytes)
    throw InputFileError(name, 0, 0, "", "larger than " + std::to_string(kMaxNumericCsvBytes) + " bytes");
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.remove_prefix(3);
  if (trim(text).find_first_not_of("\r\n") == std::string_view::npos)
    throw InputFileError(name, 0, 0, "", "empty file, expected the header '" + expected + "' and data rows");
  NumericCsv csv;
  std::size_t line_no = 0;
  std::size_t from = 0;
  while (from < text.size()) {
    const std::size_t nl = text.find('\n', from);
    std::string_view line = text.substr(from, nl == std::string_view::npos ? std::string_view::npos : nl - from);
    from = nl == std::string_view::npos ? text.size() : nl + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const std::vector<std::string_view> cells = split(line);
    // A NUL would cut the text where C functions read it: name where it is.
    for (std::size_t c = 0; c < cells.size(); ++c) {
      if (cells[c].find('\0') != std::string_view::npos)
        throw InputFileError(name, line_no, c + 1, c < header.size() ? header[c] : "", "a NUL character");
    }
    if (line_no == 1) {
      for (std::size_t c = 0; c < std::max(cells.size(), header.size()); ++c) {
        const std::string got = c < cells.size() ? std::string(trim(cells[c])) : std::string();
        if (c >= header.size())
          throw InputFileError(name, 1, c + 1, "", "the header has " + std::to_string(cells.size()) +
                                                       " columns, expected " + std::to_string(header.size()) + ": '" +
                                                       expected + "'");
        if (c >= cells.size() || got != header[c])
          throw InputFileError(name, 1, c + 1, header[c],
                               (c >= cells.size() ? std::string("missing") : "got " + quoted(got)) +
                                   ", the header must be exactly '" + expected + "'");
      }
      continue;
    }
    if (trim(line).empty()) continue;
    if (cells.size() != header.size()) {
      const std::size_t col = std::min(cells.size(), header.size()) + (cells.size() > header.size() ? 1 : 0);
      throw InputFileError(name, line_no, col, col <= header.size() ? header[col - 1] : "",
                           std::to_string(cells.size()) + " cells, expected " + std::to_string(header.size()) + " (" +
                               expected + ")");
    }
    std::vector<double> row(header.size());
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const std::string e = parse_number(cells[c], row[c]);
      if (!e.empty()) throw InputFileError(name, line_no, c + 1, header[c], e);
    }
    csv.rows.push_back(std::move(row));
    csv.lines.push_back(line_no);
  }
  return csv;
}

std::string read_numeric_csv_text(const std::string& path) {
  if (path.empty()) throw InputFileError("(empty path)", 0, 0, "", "no file given");
  if (path.find('\0') != std::string::npos) throw InputFileError(path, 0, 0, "", "the path contains a NUL character");
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw InputFileError(path, 0, 0, "", std::string("cannot open: ") + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) throw InputFileError(path, 0, 0, "", "is a directory, not a CSV file");
  if (!S_ISREG(st.st_mode)) throw InputFileError(path, 0, 0, "", "is not a regular file");
  if (static_cast<unsigned long long>(st.st_size) > kMaxNumericCsvBytes)
    throw InputFileError(path, 0, 0, "", "larger than " + std::to_string(kMaxNumericCsvBytes) + " bytes");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputFileError(path, 0, 0, "", std::string("cannot open: ") + std::strerror(errno));
  std::ostringstream content;
  content << in.rdbuf();
  if (in.bad()) throw InputFileError(path, 0, 0, "", "read error");
  return content.str();
}

NumericCsv read_numeric_csv(const std::string& path, const std::vector<std::string>& header) {
  return parse_numeric_csv(read_numeric_csv_text(path), path, header);
}

}  // namespace ilc::experiment
