#include "ilc/sim/demonstration_check.hpp"

#include <cmath>
#include <cstdio>
#include <vector>

#include "ilc/sim/image_feature_model.hpp"

namespace ilc::sim {

namespace {

std::string number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

DemonstrationProblem problem(DemonstrationFault fault, std::size_t k, double tau, int joint, double value,
                             double limit, const std::string& detail, const std::string& camera = {}) {
  DemonstrationProblem p;
  p.fault = fault;
  p.sample = k;
  p.joint = joint;
  p.value = value;
  p.limit = limit;
  p.message = "demonstration sample " + std::to_string(k) + " (t = " + number(static_cast<double>(k) * tau) +
              " s): " + camera + describe(fault) + ": " + detail;
  return p;
}

}  // namespace

const char* describe(DemonstrationFault fault) {
  switch (fault) {
    case DemonstrationFault::kJointLimit: return "joint limit";
    case DemonstrationFault::kNotInFront: return "not in front of the camera";
    case DemonstrationFault::kOffSensorMargin: return "off the sensor margin";
    case DemonstrationFault::kFaceTurnedAway: return "face turned away";
    case DemonstrationFault::kTooFastVelocity: return "too fast for the drives";
    case DemonstrationFault::kTooFastAcceleration: return "too fast for the drives: acceleration";
  }
  return "unknown";
}

const char* key(DemonstrationFault fault) {
  switch (fault) {
    case DemonstrationFault::kJointLimit: return "joint_limit";
    case DemonstrationFault::kNotInFront: return "not_in_front";
    case DemonstrationFault::kOffSensorMargin: return "off_sensor_margin";
    case DemonstrationFault::kFaceTurnedAway: return "face_turned_away";
    case DemonstrationFault::kTooFastVelocity: return "too_fast_velocity";
    case DemonstrationFault::kTooFastAcceleration: return "too_fast_acceleration";
  }
  return "unknown";
}

std::optional<DemonstrationProblem> find_demonstration_problem(const WorldConfig& c) {
  validate_fields(c);
  // One view per camera: camera 1, then camera 2 if configured. The corners
  // come from camera 1's model (the cube is the same for both).
  const ImageFeatureModel model(ArmKinematics(c.arm), HeldCube(c.cube), PinholeCamera(c.camera));
  std::vector<PinholeCamera> cameras{model.camera()};
  if (c.camera2) cameras.emplace_back(*c.camera2);
  const bool name_camera = cameras.size() > 1;
  const JointLimits& lim = c.arm.limits;
  for (std::size_t k = 0; k < static_cast<std::size_t>(c.samples); ++k) {
    const JointMotion m = evaluate_demonstration(c.demonstration, static_cast<double>(k) * c.tau);
    for (int j = 0; j < kJoints; ++j) {
      const double q = m.theta(j);
      if (!(q >= lim.lower(j) && q <= lim.upper(j))) {
        const double bound = q < lim.lower(j) ? lim.lower(j) : lim.upper(j);
        return problem(DemonstrationFault::kJointLimit, k, c.tau, j, q, bound,
                       "joint " + std::to_string(j + 1) + " at " + number(q) + " rad, outside its limits [" +
                           number(lim.lower(j)) + ", " + number(lim.upper(j)) + "] rad");
      }
    }
    const CornerMatrix corners = model.corners_in_world(m.theta);
    for (std::size_t ci = 0; ci < cameras.size(); ++ci) {
      const PinholeCamera& camera = cameras[ci];
      const CameraParameters& cp = camera.parameters();
      const FeatureFrame f = camera.project(corners);
      // With two cameras the message says which one ("camera 2: off the sensor
      // margin: ..."); a one-camera world's messages are as they always were.
      auto camera_problem = [&](DemonstrationFault fault, double value, double limit, const std::string& detail) {
        const std::string which = name_camera ? "camera " + std::to_string(ci + 1) + ": " : std::string();
        DemonstrationProblem p = problem(fault, k, c.tau, -1, value, limit, detail, which);
        p.camera = static_cast<int>(ci);
        return p;
      };
      if (!f.in_front) {
        return camera_problem(DemonstrationFault::kNotInFront, f.depth.minCoeff(), cp.focal_length,
                              "a corner lies " + number(f.depth.minCoeff()) +
                                  " m along the optical axis (the focal length is " + number(cp.focal_length) +
                                  " m)");
      }
      if (!camera.inside_sensor(f.image, c.view_margin_px)) {
        const FeatureVector px = camera.to_pixels(f.image);
        std::string where;
        for (int i = 0; i < kFeaturePoints; ++i) {
          where += " (" + number(px(2 * i)) + ", " + number(px(2 * i + 1)) + ")";
        }
        return camera_problem(DemonstrationFault::kOffSensorMargin, 0.0, c.view_margin_px,
                              "a feature is closer than " + number(c.view_margin_px) + " px to the edge of the " +
                                  std::to_string(cp.width_px) + " x " + std::to_string(cp.height_px) +
                                  " px sensor; feature pixels" + where);
      }
      if (!f.facing_camera) {
        return camera_problem(DemonstrationFault::kFaceTurnedAway, 0.0, 0.0,
                              "the camera sees the back of the feature face");
      }
    }
    for (int j = 0; j < kJoints; ++j) {
      const double v = m.theta_dot(j);
      const double vmax = c.drives.velocity_limit(j);
      if (std::fabs(v) > vmax) {
        return problem(DemonstrationFault::kTooFastVelocity, k, c.tau, j, v, vmax,
                       "joint " + std::to_string(j + 1) + " speed " + number(std::fabs(v)) +
                           " rad/s exceeds the drives' velocity limit " + number(vmax) + " rad/s");
      }
    }
    for (int j = 0; j < kJoints; ++j) {
      const double a = m.theta_ddot(j);
      const double amax = c.drives.acceleration_limit(j);
      if (std::isfinite(amax) && std::fabs(a) > amax) {
        return problem(DemonstrationFault::kTooFastAcceleration, k, c.tau, j, a, amax,
                       "joint " + std::to_string(j + 1) + " accelerates at " + number(std::fabs(a)) +
                           " rad/s^2, beyond the drives' acceleration limit " + number(amax) + " rad/s^2");
      }
    }
  }
  return std::nullopt;
}

}  // namespace ilc::sim
