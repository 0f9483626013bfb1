#include "ilc/experiment/demonstration_file.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "ilc/experiment/numeric_csv.hpp"

namespace ilc::experiment {
namespace {

std::vector<std::string> split_header(const char* text) {
  std::vector<std::string> h;
  std::string cell;
  for (const char* c = text;; ++c) {
    if (*c == ',' || *c == '\0') {
      h.push_back(cell);
      cell.clear();
      if (*c == '\0') break;
    } else {
      cell += *c;
    }
  }
  return h;
}

const std::vector<std::string>& header(int cameras) {
  static const std::vector<std::string> h[2] = {split_header(kDemonstrationFileHeader),
                                                split_header(kTwoCameraDemonstrationFileHeader)};
  return h[cameras == 2 ? 1 : 0];
}

// Two cameras when the first line has the 17 columns of that header; else
// one, against whose header the parser names any mismatch.
int cameras_of(std::string_view text) {
  const std::string_view first = text.substr(0, text.find('\n'));
  std::size_t commas = 0;
  for (char c : first) commas += c == ',' ? 1 : 0;
  return commas + 1 == header(2).size() ? 2 : 1;
}

std::string num(double d) {
  std::ostringstream o;
  o.precision(9);
  o << d;
  return o.str();
}

RecordedDemonstration check(const NumericCsv& csv, const std::string& name, const TeachGeometry& g, int cameras) {
  const int n = cameras * kFeaturesPerCamera;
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
  d.cameras = cameras;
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
    AnyFeatures px(n);
    for (int i = 0; i < n; ++i) {
      const double v = r[static_cast<std::size_t>(i) + 1];
      const double limit = i % 2 == 0 ? width : height;
      if (!(v >= 0.0 && v <= limit))
        throw InputFileError(name, line, static_cast<std::size_t>(i) + 2, header(cameras)[static_cast<std::size_t>(i) + 1],
                             num(v) + " px is off the sensor (0 .. " + num(limit) + " px)");
      px(i) = v;
    }
    d.time.push_back(r[0]);
    AnyFeatures m(n);
    for (int c = 0; c < cameras; ++c)  // each camera's eight (the same sensor)
      m.segment<kFeaturesPerCamera>(c * kFeaturesPerCamera) =
          g.sensor.from_pixels<kFeaturesPerCamera>(px.segment<kFeaturesPerCamera>(c * kFeaturesPerCamera));
    d.features.push_back(m);
  }
  return d;
}

}  // namespace

RecordedDemonstration parse_demonstration_file(std::string_view text, const std::string& name,
                                               const TeachGeometry& geometry) {
  const int cameras = cameras_of(text);
  return check(parse_numeric_csv(text, name, header(cameras)), name, geometry, cameras);
}

RecordedDemonstration read_demonstration_file(const std::string& path, const TeachGeometry& geometry) {
  const std::string text = read_numeric_csv_text(path);
  const int cameras = cameras_of(text);
  return check(parse_numeric_csv(text, path, header(cameras)), path, geometry, cameras);
}

template <int N>
std::string demonstration_file_text(const std::vector<FeaturesOf<N>>& features, double tau, const SensorGeometry& sensor) {
  static_assert(N == kFeatures || N == kTwoCameraFeatures, "one or two cameras");
  std::string out = std::string(N == kFeatures ? kDemonstrationFileHeader : kTwoCameraDemonstrationFileHeader) + "\n";
  char buf[64];
  for (std::size_t k = 0; k < features.size(); ++k) {
    std::snprintf(buf, sizeof buf, "%.9f", static_cast<double>(k) * tau);
    out += buf;
    const FeaturesOf<N> px = sensor.to_pixels<N>(features[k]);
    for (int i = 0; i < N; ++i) {
      std::snprintf(buf, sizeof buf, ",%.6f", px(i));
      out += buf;
    }
    out += '\n';
  }
  return out;
}

template std::string demonstration_file_text<kFeatures>(const std::vector<FeaturesOf<kFeatures>>&, double,
                                                        const SensorGeometry&);
template std::string demonstration_file_text<kTwoCameraFeatures>(const std::vector<FeaturesOf<kTwoCameraFeatures>>&,
                                                                 double, const SensorGeometry&);

}  // namespace ilc::experiment
