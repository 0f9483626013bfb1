// The cube the arm holds (and the teacher held during the demonstration).
//
// The gripper holds the cube with its centre at `centre_in_flange` (the tool
// offset, flange frame). The feature face is the face whose outward normal is
// the flange +z axis (the approach direction, pointed at the camera); its four
// corners are the image features. Corner order (flange x, y relative to the
// cube centre): point 1 = (+h, +h), point 2 = (-h, +h), point 3 = (-h, -h),
// point 4 = (+h, -h), h = edge / 2, i.e. counter-clockwise about flange +z.
#pragma once

#include "ilc/sim/types.hpp"

namespace ilc::sim {

struct CubeParameters {
  double edge = 0.1;                                      // [m]
  Vector3 centre_in_flange = Vector3(0.0, 0.0, 0.15);     // tool offset [m]
};

class HeldCube {
 public:
  // Throws std::invalid_argument for a non-positive or non-finite edge or a
  // non-finite offset.
  explicit HeldCube(const CubeParameters& parameters);

  const CubeParameters& parameters() const { return parameters_; }

  // Feature corners in the flange frame (constant).
  const CornerMatrix& corners_in_flange() const { return corners_in_flange_; }

  // Feature corners in the world (= robot base) frame for a flange pose.
  CornerMatrix corners_in_world(const Pose& flange_pose) const;

 private:
  CubeParameters parameters_;
  CornerMatrix corners_in_flange_;
};

}  // namespace ilc::sim
