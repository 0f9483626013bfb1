#include "ilc/sim/world_config.hpp"

#include <cmath>
#include <string>

#include "ilc/sim/image_feature_model.hpp"

namespace ilc::sim {

namespace {

template <typename Build>
auto build_or_config_error(const char* field, Build build) {
  try {
    return build();
  } catch (const ConfigError&) {
    throw;
  } catch (const std::exception& e) {
    throw ConfigError(std::string(field) + ": " + e.what());
  }
}

}  // namespace

void validate(const WorldConfig& c) {
  if (!std::isfinite(c.tau) || !(c.tau > 0.0)) throw ConfigError("tau must be finite and > 0 [s]");
  if (c.samples < 2) throw ConfigError("samples (K) must be >= 2");
  if (!std::isfinite(c.jacobian_bound_fraction) || c.jacobian_bound_fraction < 0.0 ||
      c.jacobian_bound_fraction >= 1.0) {
    throw ConfigError("jacobian_bound_fraction must satisfy 0 <= fraction < 1");
  }
  if (!std::isfinite(c.view_margin_px) || c.view_margin_px < 0.0) {
    throw ConfigError("view_margin_px must be finite and >= 0");
  }
  const ArmKinematics arm = build_or_config_error("arm", [&] { return ArmKinematics(c.arm); });
  const HeldCube cube = build_or_config_error("cube", [&] { return HeldCube(c.cube); });
  const PinholeCamera camera = build_or_config_error("camera", [&] { return PinholeCamera(c.camera); });
  build_or_config_error("sampling", [&] { return CameraSampler(c.sampling, c.camera.pixel_pitch); });
  build_or_config_error("drives", [&] { return JointDrives(c.drives, c.arm.limits); });
  build_or_config_error("reset", [&] {
    check_trial_reset_parameters(c.reset);
    return 0;
  });
  const ImageFeatureModel model(arm, cube, camera);
  const Demonstration demo = build_or_config_error(
      "demonstration", [&] { return Demonstration::record(c.demonstration, model, c.tau, c.samples, c.jacobian_bound_fraction); });
  for (std::size_t k = 0; k < demo.samples(); ++k) {
    if (!camera.inside_sensor(demo.x_d(k), c.view_margin_px)) {
      const FeatureVector px = camera.to_pixels(demo.x_d(k));
      std::string where;
      for (int i = 0; i < kFeaturePoints; ++i) {
        where += " (" + std::to_string(px(2 * i)) + ", " + std::to_string(px(2 * i + 1)) + ")";
      }
      throw ConfigError("demonstration leaves the camera view (margin " + std::to_string(c.view_margin_px) +
                        " px) at sample " + std::to_string(k) + "; feature pixels" + where);
    }
    if (!camera.project(demo.corners(k)).facing_camera) {
      throw ConfigError("demonstration turns the feature face away from the camera at sample " + std::to_string(k));
    }
    for (int j = 0; j < kJoints; ++j) {
      if (std::fabs(demo.theta_dot_d(k)(j)) > c.drives.velocity_limit(j)) {
        throw ConfigError("demonstration joint " + std::to_string(j + 1) + " speed " +
                          std::to_string(demo.theta_dot_d(k)(j)) + " rad/s at sample " + std::to_string(k) +
                          " exceeds drives.velocity_limit " + std::to_string(c.drives.velocity_limit(j)));
      }
    }
  }
}

}  // namespace ilc::sim
