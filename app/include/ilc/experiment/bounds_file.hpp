// The prior knowledge of eq. (23) as a file (docs/teach.md): for each sample
// k of the demonstration, lower and upper bounds of every element of the
// image Jacobian J(k) = d x / d q, in pixels per radian, and optionally the
// Jacobian itself as measured (a probe's file, docs/experiment.md).
//
//   version 1: k,lo_u1_q1,...,lo_v4_q6,hi_u1_q1,...,hi_v4_q6              (1 + 2 x 48 columns)
//   version 2: k,lo_u1_q1,...,hi_v4_q6,est_u1_q1,...,est_v4_q6            (1 + 3 x 48 columns)
//
// Two cameras: after camera 1's 48 elements of each block come camera 2's,
// named c2u1_q1 .. c2v4_q6 (1 + 2 x 96 or 1 + 3 x 96 columns).
// The header says which. Element order: feature u1, v1, u2, ..., v4 (outer;
// then camera 2's c2u1 .. c2v4) times joint q1..q6 (inner) - the order of the controller's bound pattern
// (ilc::JacobianTermBounded: i = l M + c). k runs 0..K-1 in order, one row
// each; every value finite, lo <= hi and, in version 2, lo <= est <= hi. The
// controllers keep every learned element inside [lo, hi] and start from the
// estimate (version 2) or from the lower bound (version 1: the paper's
// initialisation; ILC-NN's Jacobian weights, Broyden's J(0)). Converted to the
// controllers' metres on the sensor per radian with the camera's pixel pitch
// (J_m = J_px * pixel_pitch).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "ilc/experiment/teach_geometry.hpp"
#include "ilc/experiment/trajectory.hpp"

namespace ilc::experiment {

struct JacobianBoundsTable {
  std::string file;
  int cameras = 1;                      // 8 or 16 image features per Jacobian
  std::vector<AnyImageJacobian> lower;  // [m on the sensor / rad], one per sample
  std::vector<AnyImageJacobian> upper;
  std::vector<AnyImageJacobian> estimate;  // version 2 only; empty otherwise
};

// The header's column names of `cameras` (1 or 2) cameras: version 1 (k, the
// 48 lower and the 48 upper bounds per camera), version 2 (the same, then the
// estimates).
const std::vector<std::string>& bounds_file_columns(int cameras = 1);
const std::vector<std::string>& bounds_file_columns_with_estimate(int cameras = 1);

// Parses a bounds file's text against `geometry` (K samples, the pixel
// pitch); the header's column count says the version and the camera count. Throws InputFileError (numeric_csv.hpp) naming the line and column.
JacobianBoundsTable parse_bounds_file(std::string_view text, const std::string& name, const TeachGeometry& geometry);
// Reads and parses `path`. Throws InputFileError.
JacobianBoundsTable read_bounds_file(const std::string& path, const TeachGeometry& geometry);

// The file's text for a table, in pixels per radian with 17 significant
// digits: version 2 when it has an estimate, else version 1.
std::string bounds_file_text(const JacobianBoundsTable& table, double pixel_pitch);

}  // namespace ilc::experiment
