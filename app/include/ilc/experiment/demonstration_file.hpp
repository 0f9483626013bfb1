// A recorded demonstration as a file (docs/teach.md): the camera's four image
// points at each of the K samples, in pixels.
//
//   t_s,u1_px,v1_px,u2_px,v2_px,u3_px,v3_px,u4_px,v4_px
//   0.000000000,412.345600,201.000100,...
//
// t_s: the sample's time [s]; consecutive rows must differ by the sample
// period tau within kTimeStepTolerance. u_i, v_i: image point i in pixels,
// (0, 0) the top-left corner of the sensor, (width_px, height_px) the
// bottom-right: u_px = width_px / 2 + u / pixel_pitch, v_px = height_px / 2 +
// v / pixel_pitch, where (u, v) are the metres on the sensor the camera's
// PDOs carry (1e-9 m per bit; SensorGeometry::to_pixels / from_pixels).
// Every point must lie on the sensor (0 <= u_px <= width_px, 0 <= v_px <=
// height_px) and the file must have exactly K rows (at least 2).
//
// A teach through two cameras has camera 2's four points after camera 1's:
//
//   t_s,u1_px,...,v4_px,c2u1_px,c2v1_px,...,c2v4_px
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "ilc/experiment/teach_geometry.hpp"

namespace ilc::experiment {

inline constexpr const char* kDemonstrationFileHeader = "t_s,u1_px,v1_px,u2_px,v2_px,u3_px,v3_px,u4_px,v4_px";
inline constexpr const char* kTwoCameraDemonstrationFileHeader =
    "t_s,u1_px,v1_px,u2_px,v2_px,u3_px,v3_px,u4_px,v4_px,c2u1_px,c2v1_px,c2u2_px,c2v2_px,c2u3_px,c2v3_px,c2u4_px,c2v4_px";

struct RecordedDemonstration {
  std::string file;                   // where it was read from
  int cameras = 1;                    // 1 or 2: 8 or 16 features per sample
  std::vector<double> time;           // t_s of each sample [s]
  std::vector<AnyFeatures> features;  // x_d(k) [m on the sensor], converted from the file's pixels
};

// Parses a demonstration file's text (`name`: what messages call it) against
// `geometry`; the header's column count says one camera (9) or two (17). Throws InputFileError (numeric_csv.hpp) naming the line and column.
RecordedDemonstration parse_demonstration_file(std::string_view text, const std::string& name,
                                               const TeachGeometry& geometry);
// Reads and parses `path`. Throws InputFileError.
RecordedDemonstration read_demonstration_file(const std::string& path, const TeachGeometry& geometry);

// The file's text for features [m on the sensor] at t = k tau, pixels with 6
// decimals (1e-6 px: 1e-11 m at 10 um, a hundredth of the PDO's resolution),
// t_s with 9.
// N = 8 (one camera) or 16 (two).
template <int N>
std::string demonstration_file_text(const std::vector<FeaturesOf<N>>& features, double tau, const SensorGeometry& sensor);

}  // namespace ilc::experiment
