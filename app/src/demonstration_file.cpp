#include "ilc/experiment/demonstration_file.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "ilc/experiment/numeric_csv.hpp"

namespace ilc::experiment {
namespace {

const std::vector<std::string>& header() {
  static const std::vector<std::string> h = {"t_s",   "u1_px", "v1_px", "u2_px", "v2_px",
                                             "u3_px", "v3_px", "u4_px", "v4_px"};
  return h;
}

std::string num(double d) {
  std::ostringstream o;
  o.precision(9);
  o << d;
  return o.str();
}

RecordedDemonstration check(const NumericCsv& csv, const std::string& name, const TeachGeometry& g) {
  const std::size_t rows = csv.rows.size();
  const std::size_t end_line = csv.lines.empty() ? 1 : csv.lines.back();
  if (rows < 2)
    throw InputFileError(name, end_line, 0, "", std::to_string(rows) + " sample row(s), a demonstration needs at least 2");
  if (rows != static_cast<std::size_t>(g.samples))
    throw InputFileError(name, end_line, 0, "",
                         std::to_string(rows) + " sample rows, the configured length needs exactly " +
                             std::to_string(g.samples) + " (t = 0 .. " + num((g.samples - 1) * g.tau) + " s)");
  const double width = static_cast<double>(g.sensor.width_px);
  const double height = static_cast<double>(g.sensor.height_px);
  RecordedDemonstration d;
  d.file = name;
  d.time.reserve(rows);
  d.features.reserve(rows);
  for (std::size_t k = 0; k < rows; ++k) {
    const std::vector<double>& r = csv.rows[k];
    const std::size_t line = csv.lines[k];
    if (k > 0) {
      const double step = r[0] - csv.rows[k - 1][0];
      if (!(std::fabs(step - g.tau) <= kTimeStepTolerance))
        throw InputFileError(name, line, 1, "t_s",
                             "the time advances by " + num(step) + " s from the row before, expected the sample period " +
                                 num(g.tau) + " s (within " + num(kTimeStepTolerance) + " s)");
    }
    Features px;
    for (int i = 0; i < kFeatures; ++i) {
      const double v = r[static_cast<std::size_t>(i) + 1];
      const double limit = i % 2 == 0 ? width : height;
      if (!(v >= 0.0 && v <= limit))
        throw InputFileError(name, line, static_cast<std::size_t>(i) + 2, header()[static_cast<std::size_t>(i) + 1],
                             num(v) + " px is off the sensor (0 .. " + num(limit) + " px)");
      px(i) = v;
    }
    d.time.push_back(r[0]);
    d.features.push_back(g.sensor.from_pixels(px));
  }
  return d;
}

}  // namespace

RecordedDemonstration parse_demonstration_file(std::string_view text, const std::string& name,
                                               const TeachGeometry& geometry) {
  return check(parse_numeric_csv(text, name, header()), name, geometry);
}

RecordedDemonstration read_demonstration_file(const std::string& path, const TeachGeometry& geometry) {
  return check(read_numeric_csv(path, header()), path, geometry);
}

std::string demonstration_file_text(const std::vector<Features>& features, double tau, const SensorGeometry& sensor) {
  std::string out = std::string(kDemonstrationFileHeader) + "\n";
  char buf[64];
  for (std::size_t k = 0; k < features.size(); ++k) {
    std::snprintf(buf, sizeof buf, "%.9f", static_cast<double>(k) * tau);
    out += buf;
    const Features px = sensor.to_pixels(features[k]);
    for (int i = 0; i < kFeatures; ++i) {
      std::snprintf(buf, sizeof buf, ",%.6f", px(i));
      out += buf;
    }
    out += '\n';
  }
  return out;
}

}  // namespace ilc::experiment
