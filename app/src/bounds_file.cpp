#include "ilc/experiment/bounds_file.hpp"

#include <cstdio>
#include <stdexcept>

#include "ilc/experiment/numeric_csv.hpp"

namespace ilc::experiment {
namespace {

constexpr int kCameraElements = kFeaturesPerCamera * kJoints;  // one camera's 48

std::string element_name(int i) {
  const int l = i / kJoints;
  const int c = i % kJoints;
  const int point = (l % kFeaturesPerCamera) / 2 + 1;
  return std::string(l >= kFeaturesPerCamera ? "c2" : "") + (l % 2 == 0 ? "u" : "v") + std::to_string(point) + "_q" +
         std::to_string(c + 1);
}

JacobianBoundsTable check(const NumericCsv& csv, const std::string& name, const TeachGeometry& g, int cameras,
                          bool estimate) {
  const int kElements = cameras * kCameraElements;
  const int features = cameras * kFeaturesPerCamera;
  const std::size_t rows = csv.rows.size();
  const std::size_t end_line = csv.lines.empty() ? 1 : csv.lines.back();
  if (rows != static_cast<std::size_t>(g.samples) || rows < 2)
    throw InputFileError(name, end_line, 0, "",
                         std::to_string(rows) + " sample rows, the configured length needs exactly " +
                             std::to_string(g.samples) + " (k = 0 .. " + std::to_string(g.samples - 1) + ")");
  const std::vector<std::string>& cols = estimate ? bounds_file_columns_with_estimate(cameras) : bounds_file_columns(cameras);
  const double pitch = g.sensor.pixel_pitch;
  JacobianBoundsTable t;
  t.file = name;
  t.cameras = cameras;
  t.lower.assign(rows, AnyImageJacobian::Zero(features, kJoints));
  t.upper.assign(rows, AnyImageJacobian::Zero(features, kJoints));
  if (estimate) t.estimate.assign(rows, AnyImageJacobian::Zero(features, kJoints));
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

namespace {

std::vector<std::string> columns(int cameras, bool estimate) {
  const int n = cameras * kCameraElements;
  std::vector<std::string> h{"k"};
  for (int i = 0; i < n; ++i) h.push_back("lo_" + element_name(i));
  for (int i = 0; i < n; ++i) h.push_back("hi_" + element_name(i));
  for (int i = 0; estimate && i < n; ++i) h.push_back("est_" + element_name(i));
  return h;
}

int checked_cameras(int cameras) {
  if (cameras != 1 && cameras != 2) throw std::invalid_argument("bounds file: 1 or 2 cameras, not " + std::to_string(cameras));
  return cameras;
}

}  // namespace

const std::vector<std::string>& bounds_file_columns(int cameras) {
  static const std::vector<std::string> c[2] = {columns(1, false), columns(2, false)};
  return c[checked_cameras(cameras) - 1];
}

const std::vector<std::string>& bounds_file_columns_with_estimate(int cameras) {
  static const std::vector<std::string> c[2] = {columns(1, true), columns(2, true)};
  return c[checked_cameras(cameras) - 1];
}

namespace {

// The layout the first line's column count says: one camera's 97 (version 1)
// or 145 (version 2) columns, two cameras' 193 or 289; any other count is
// taken as the nearest one camera layout, so that the parser names the header
// mismatch against it.
struct Layout {
  int cameras = 1;
  bool estimate = false;
};
Layout layout_of(std::string_view text) {
  const std::string_view first = text.substr(0, text.find('\n'));
  std::size_t commas = 0;
  for (char c : first) commas += c == ',' ? 1 : 0;
  const std::size_t n = commas + 1;
  if (n == bounds_file_columns(2).size()) return {2, false};
  if (n == bounds_file_columns_with_estimate(2).size()) return {2, true};
  return {1, n > bounds_file_columns(1).size()};
}

JacobianBoundsTable parse(std::string_view text, const std::string& name, const TeachGeometry& geometry) {
  const Layout l = layout_of(text);
  const auto& header = l.estimate ? bounds_file_columns_with_estimate(l.cameras) : bounds_file_columns(l.cameras);
  return check(parse_numeric_csv(text, name, header), name, geometry, l.cameras, l.estimate);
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
  const int cameras = table.cameras;
  const int kElements = checked_cameras(cameras) * kCameraElements;
  std::string out = join_header(estimate ? bounds_file_columns_with_estimate(cameras) : bounds_file_columns(cameras)) + "\n";
  char buf[40];
  for (std::size_t k = 0; k < table.lower.size(); ++k) {
    out += std::to_string(k);
    const AnyImageJacobian* blocks[] = {&table.lower[k], &table.upper[k], estimate ? &table.estimate[k] : nullptr};
    for (const AnyImageJacobian* j : blocks) {
      if (j != nullptr && j->rows() != cameras * kFeaturesPerCamera)
        throw std::invalid_argument("bounds file: a Jacobian of " + std::to_string(j->rows()) + " rows in a table of " +
                                    std::to_string(cameras) + " camera(s)");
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
