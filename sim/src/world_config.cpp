#include "ilc/sim/world_config.hpp"

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include "ilc/sim/demonstration_check.hpp"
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
    const std::string prefix = std::string(field) + ": ";
    const std::string what = e.what();
    throw ConfigError(what.rfind(prefix, 0) == 0 ? what : prefix + what);
  }
}

}  // namespace

int recording_latency_frames(const WorldConfig& c) {
  return c.demonstration_latency == DemonstrationLatency::kCamera ? c.sampling.latency_frames : 0;
}

void validate_fields(const WorldConfig& c) {
  if (!std::isfinite(c.tau) || !(c.tau > 0.0)) throw ConfigError("tau must be finite and > 0 [s]");
  if (c.samples < 2) throw ConfigError("samples (K) must be >= 2");
  if (!std::isfinite(c.jacobian_bound_fraction) || c.jacobian_bound_fraction < 0.0 ||
      c.jacobian_bound_fraction >= 1.0) {
    throw ConfigError("jacobian_bound_fraction must satisfy 0 <= fraction < 1");
  }
  if (!std::isfinite(c.view_margin_px) || c.view_margin_px < 0.0) {
    throw ConfigError("view_margin_px must be finite and >= 0");
  }
  if (c.transport != Transport::kIdeal && c.transport != Transport::kCanOpen) {
    throw ConfigError("transport is not one of ideal, canopen");
  }
  if (c.demonstration_latency != DemonstrationLatency::kCamera && c.demonstration_latency != DemonstrationLatency::kNone) {
    throw ConfigError("demonstration_latency is not one of camera, none");
  }
  build_or_config_error("arm", [&] { return ArmKinematics(c.arm); });
  build_or_config_error("cube", [&] { return HeldCube(c.cube); });
  build_or_config_error("camera", [&] { return PinholeCamera(c.camera); });
  build_or_config_error("sampling", [&] { return CameraSampler(c.sampling, c.camera.pixel_pitch); });
  if (c.camera2) {
    build_or_config_error("camera2", [&] { return PinholeCamera(*c.camera2); });
    build_or_config_error("sampling", [&] { return CameraSampler(c.sampling, c.camera2->pixel_pitch); });
  }
  build_or_config_error("drives", [&] { return JointDrives(c.drives, c.arm.limits); });
  build_or_config_error("reset", [&] {
    check_trial_reset_parameters(c.reset);
    return 0;
  });
  if (recording_latency_frames(c) >= c.samples) {
    throw ConfigError("sampling.latency_frames must be below samples (K) to record the demonstration through the camera");
  }
  // The spec itself (finite numbers, durations > 0); the motion is judged by validate().
  build_or_config_error("demonstration", [&] { return evaluate_demonstration(c.demonstration, 0.0); });
}

void validate(const WorldConfig& c) {
  validate_fields(c);
  if (const std::optional<DemonstrationProblem> p = find_demonstration_problem(c)) throw ConfigError(p->message);
  // Every pose passed; recording also computes the Jacobians and bounds (23),
  // per camera.
  const ImageFeatureModel model(ArmKinematics(c.arm), HeldCube(c.cube), PinholeCamera(c.camera));
  build_or_config_error("demonstration", [&] {
    return Demonstration::record(c.demonstration, model, c.tau, c.samples, c.jacobian_bound_fraction,
                                 recording_latency_frames(c));
  });
  if (c.camera2) {
    const ImageFeatureModel model2(ArmKinematics(c.arm), HeldCube(c.cube), PinholeCamera(*c.camera2));
    build_or_config_error("demonstration", [&] {
      try {
        return Demonstration::record(c.demonstration, model2, c.tau, c.samples, c.jacobian_bound_fraction,
                                     recording_latency_frames(c));
      } catch (const std::exception& e) {
        throw std::invalid_argument(std::string("camera 2: ") + e.what());
      }
    });
  }
}

}  // namespace ilc::sim
