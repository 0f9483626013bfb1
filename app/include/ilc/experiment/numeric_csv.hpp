// A strict CSV file of numbers with a fixed header: what the teaching files
// (a recorded demonstration, a bounds file: docs/teach.md) are read with.
//
//   line 1      the header, exactly the expected column names, comma-separated
//               (a UTF-8 byte-order mark before it is ignored)
//   line 2..    one row per line: as many cells as header columns, each a
//               finite decimal number (spaces and tabs around it are allowed)
// Lines end in "\n" or "\r\n"; blank lines are skipped. Everything else is an
// error that names the file, the line and the column (1-based, with the
// column's name): a missing or unreadable file, a directory, an empty file, a
// file over kMaxNumericCsvBytes, a wrong header, a NUL byte, too few or too
// many cells, an empty cell, text that is not a number, NaN, Inf, and a
// number beyond a double's range (overflow or underflow).
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace ilc::experiment {

// what(): "FILE: reason", "FILE:LINE: reason" or "FILE:LINE:COLUMN (name): reason".
class InputFileError : public std::runtime_error {
 public:
  InputFileError(const std::string& file, std::size_t line, std::size_t column, const std::string& column_name,
                 const std::string& reason);
  [[nodiscard]] std::size_t line() const { return line_; }      // 0: the file as a whole
  [[nodiscard]] std::size_t column() const { return column_; }  // 0: the line as a whole

 private:
  std::size_t line_;
  std::size_t column_;
};

inline constexpr std::size_t kMaxNumericCsvBytes = 64u << 20;

struct NumericCsv {
  std::vector<std::vector<double>> rows;  // each has header.size() values
  std::vector<std::size_t> lines;         // the file line of each row (1-based)
};

// `text` is the file's content, `name` what messages call it. Throws InputFileError.
NumericCsv parse_numeric_csv(std::string_view text, const std::string& name, const std::vector<std::string>& header);

// Reads `path` whole (refusing a directory and anything that is not a regular
// file), then parse_numeric_csv. Throws InputFileError.
NumericCsv read_numeric_csv(const std::string& path, const std::vector<std::string>& header);
// The reading part alone (for a file whose header says which format it is).
std::string read_numeric_csv_text(const std::string& path);

// The header as one line: the names joined by commas.
std::string join_header(const std::vector<std::string>& header);

}  // namespace ilc::experiment
