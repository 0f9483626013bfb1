#include "ilc/experiment/bounds_file.hpp"

#include <cstdio>

#include "ilc/experiment/numeric_csv.hpp"
#include "ilc/sim/demonstration.hpp"

namespace ilc::experiment {
namespace {

constexpr int kElements = sim::kFeatures * sim::kJoints;

std::string element_name(int i) {
  const int l = i / sim::kJoints;
  const int c = i % sim::kJoints;
  return std::string(l % 2 == 0 ? "u" : "v") + std::to_string(l / 2 + 1) + "_q" + std::to_string(c + 1);
}

JacobianBoundsTable check(const NumericCsv& csv, const std::string& name, const TeachGeometry& g) {
  const std::size_t rows = csv.rows.size();
  const std::size_t end_line = csv.lines.empty() ? 1 : csv.lines.back();
  if (rows != static_cast<std::size_t>(g.samples) || rows < 2)
    throw InputFileError(name, end_line, 0, "",
                         std::to_string(rows) + " sample rows, the configured length needs exactly " +
                             std::to_string(g.samples) + " (k = 0 .. " + std::to_string(g.samples - 1) + ")");
  const std::vector<std::string>& cols = bounds_file_columns();
  const double pitch = g.camera.pixel_pitch;
  JacobianBoundsTable t;
  t.file = name;
  t.lower.resize(rows);
  t.upper.resize(rows);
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
      t.lower[k](i / sim::kJoints, i % sim::kJoints) = lo * pitch;
      t.upper[k](i / sim::kJoints, i % sim::kJoints) = hi * pitch;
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

JacobianBoundsTable parse_bounds_file(std::string_view text, const std::string& name, const TeachGeometry& geometry) {
  return check(parse_numeric_csv(text, name, bounds_file_columns()), name, geometry);
}

JacobianBoundsTable read_bounds_file(const std::string& path, const TeachGeometry& geometry) {
  return check(read_numeric_csv(path, bounds_file_columns()), path, geometry);
}

std::string bounds_file_text(const sim::Demonstration& demonstration, double pixel_pitch) {
  std::string out = join_header(bounds_file_columns()) + "\n";
  char buf[40];
  for (std::size_t k = 0; k < demonstration.samples(); ++k) {
    out += std::to_string(k);
    for (const sim::ImageJacobian* j : {&demonstration.jacobian_min(k), &demonstration.jacobian_max(k)}) {
      for (int i = 0; i < kElements; ++i) {
        std::snprintf(buf, sizeof buf, ",%.17g", (*j)(i / sim::kJoints, i % sim::kJoints) / pixel_pitch);
        out += buf;
      }
    }
    out += '\n';
  }
  return out;
}

}  // namespace ilc::experiment
