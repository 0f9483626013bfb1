#include "ilc/experiment/bounds_file.hpp"

#include <cstdio>

#include "ilc/experiment/numeric_csv.hpp"

namespace ilc::experiment {
namespace {

constexpr int kElements = kFeatures * kJoints;

std::string element_name(int i) {
  const int l = i / kJoints;
  const int c = i % kJoints;
  return std::string(l % 2 == 0 ? "u" : "v") + std::to_string(l / 2 + 1) + "_q" + std::to_string(c + 1);
}

JacobianBoundsTable check(const NumericCsv& csv, const std::string& name, const TeachGeometry& g, bool estimate) {
  const std::size_t rows = csv.rows.size();
  const std::size_t end_line = csv.lines.empty() ? 1 : csv.lines.back();
  if (rows != static_cast<std::size_t>(g.samples) || rows < 2)
    throw InputFileError(name, end_line, 0, "",
                         std::to_string(rows) + " sample rows, the configured length needs exactly " +
                             std::to_string(g.samples) + " (k = 0 .. " + std::to_string(g.samples - 1) + ")");
  const std::vector<std::string>& cols = estimate ? bounds_file_columns_with_estimate() : bounds_file_columns();
  const double pitch = g.sensor.pixel_pitch;
  JacobianBoundsTable t;
  t.file = name;
  t.lower.resize(rows);
  t.upper.resize(rows);
  if (estimate) t.estimate.resize(rows);
  for (std::size_t k = 0; k < rows; ++k) {
    const std::vector<double>& r = csv.rows[k];
    const std::size_t line = csv.lines[k];
    if (r[0] != static_cast<double>(k))
      throw InputFileError(name, line, 1, "k",
                           "expected sample " + std::to_string(k) + " (rows in order k = 0, 1, ..., one per sample)");
    for (int i = 0; i < kElements; ++i) {
      const auto lo_col = static_cast<std::size_t>(1 + i);
      const auto hi_col = static_cast<std::size_t>(1 + kElements + i);
      const double lo = r[lo_col];
      const double hi = r[hi_col];
      if (!(lo <= hi))
        throw InputFileError(name, line, hi_col + 1, cols[hi_col],
                             "the upper bound is below the lower bound " + cols[lo_col]);
      t.lower[k](i / kJoints, i % kJoints) = lo * pitch;
      t.upper[k](i / kJoints, i % kJoints) = hi * pitch;
      if (!estimate) continue;
      const auto est_col = static_cast<std::size_t>(1 + 2 * kElements + i);
      const double est = r[est_col];
      if (!(lo <= est && est <= hi))
        throw InputFileError(name, line, est_col + 1, cols[est_col],
                             "the estimate lies outside its bounds " + cols[lo_col] + " .. " + cols[hi_col]);
      t.estimate[k](i / kJoints, i % kJoints) = est * pitch;
    }
  }
  return t;
}

}  // namespace

const std::vector<std::string>& bounds_file_columns() {
  static const std::vector<std::string> c = [] {
    std::vector<std::string> h{"k"};
    for (int i = 0; i < kElements; ++i) h.push_back("lo_" + element_name(i));
    for (int i = 0; i < kElements; ++i) h.push_back("hi_" + element_name(i));
    return h;
  }();
  return c;
}

const std::vector<std::string>& bounds_file_columns_with_estimate() {
  static const std::vector<std::string> c = [] {
    std::vector<std::string> h = bounds_file_columns();
    for (int i = 0; i < kElements; ++i) h.push_back("est_" + element_name(i));
    return h;
  }();
  return c;
}

namespace {

// Version 2 when the first line has the estimate's columns (more than the 97
// of version 1); the parser then names any header mismatch against it.
bool has_estimate_columns(std::string_view text) {
  const std::string_view first = text.substr(0, text.find('\n'));
  std::size_t commas = 0;
  for (char c : first) commas += c == ',' ? 1 : 0;
  return commas + 1 > bounds_file_columns().size();
}

JacobianBoundsTable parse(std::string_view text, const std::string& name, const TeachGeometry& geometry) {
  const bool estimate = has_estimate_columns(text);
  const auto& header = estimate ? bounds_file_columns_with_estimate() : bounds_file_columns();
  return check(parse_numeric_csv(text, name, header), name, geometry, estimate);
}

}  // namespace

JacobianBoundsTable parse_bounds_file(std::string_view text, const std::string& name, const TeachGeometry& geometry) {
  return parse(text, name, geometry);
}

JacobianBoundsTable read_bounds_file(const std::string& path, const TeachGeometry& geometry) {
  return parse(read_numeric_csv_text(path), path, geometry);
}

std::string bounds_file_text(const JacobianBoundsTable& table, double pixel_pitch) {
  const bool estimate = !table.estimate.empty();
  std::string out = join_header(estimate ? bounds_file_columns_with_estimate() : bounds_file_columns()) + "\n";
  char buf[40];
  for (std::size_t k = 0; k < table.lower.size(); ++k) {
    out += std::to_string(k);
    const ImageJacobian* blocks[] = {&table.lower[k], &table.upper[k], estimate ? &table.estimate[k] : nullptr};
    for (const ImageJacobian* j : blocks) {
      if (j == nullptr) continue;
      for (int i = 0; i < kElements; ++i) {
        std::snprintf(buf, sizeof buf, ",%.17g", (*j)(i / kJoints, i % kJoints) / pixel_pitch);
        out += buf;
      }
    }
    out += '\n';
  }
  return out;
}

}  // namespace ilc::experiment
