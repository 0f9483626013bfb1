#include "ilc/sim/demonstration.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "ilc/sim/jacobian_bounds.hpp"

namespace ilc::sim {

namespace {

void check_spec(const DemonstrationSpec& spec) {
  if (!spec.start_joints.allFinite()) throw std::invalid_argument("demonstration: start_joints are not finite");
  for (std::size_t i = 0; i < spec.submovements.size(); ++i) {
    const Submovement& s = spec.submovements[i];
    const std::string which = "demonstration: sub-movement " + std::to_string(i);
    if (!std::isfinite(s.start)) throw std::invalid_argument(which + " start is not finite");
    if (!std::isfinite(s.duration) || !(s.duration > 0.0)) {
      throw std::invalid_argument(which + " duration must be finite and > 0");
    }
    if (!s.displacement.allFinite()) throw std::invalid_argument(which + " displacement is not finite");
  }
}

JointMotion evaluate_checked(const DemonstrationSpec& spec, double t) {
  JointMotion m;
  m.theta = spec.start_joints;
  for (const Submovement& s : spec.submovements) {
    const double r = (t - s.start) / s.duration;
    if (r <= 0.0) continue;
    if (r >= 1.0) {
      m.theta += s.displacement;
      continue;
    }
    const double r2 = r * r;
    const double r3 = r2 * r;
    const double pos = r3 * (10.0 - 15.0 * r + 6.0 * r2);
    const double vel = 30.0 * r2 * (1.0 - 2.0 * r + r2) / s.duration;  // 30 r^2 (1-r)^2 / T
    const double acc = 60.0 * r * (1.0 - 3.0 * r + 2.0 * r2) / (s.duration * s.duration);  // 60 r (1-r)(1-2r) / T^2
    m.theta += pos * s.displacement;
    m.theta_dot += vel * s.displacement;
    m.theta_ddot += acc * s.displacement;
  }
  return m;
}

}  // namespace

DemonstrationSpec demonstration_preset(DemonstrationPreset preset) {
  DemonstrationSpec spec;
  // Start pose: elbow up, forearm tilted down, wrist bent so the flange +z
  // axis (and the feature face) points roughly along world +x, toward the camera.
  spec.start_joints << 0.0, 1.0, -3.17, 0.0, 0.6, 0.0;
  auto sub = [](double start, double duration, double j1, double j2, double j3, double j4, double j5, double j6) {
    Submovement s;
    s.start = start;
    s.duration = duration;
    s.displacement << j1, j2, j3, j4, j5, j6;
    return s;
  };
  spec.submovements = {
      sub(0.00, 1.60, 0.30, 0.35, -0.20, 0.30, -0.15, 0.15),
      sub(1.00, 1.80, -0.65, -0.50, 0.25, -0.80, 0.20, -0.25),
      sub(2.30, 1.60, 0.15, 0.20, 0.25, 0.00, -0.35, 0.00),
      sub(3.40, 1.60, 0.15, 0.00, -0.25, 0.20, 0.25, 0.10),
  };
  if (preset == DemonstrationPreset::kSmallSlow) {
    for (Submovement& s : spec.submovements) s.displacement /= 3.0;
  } else if (preset != DemonstrationPreset::kSweepAndLift) {
    throw std::invalid_argument("demonstration: unknown preset");
  }
  return spec;
}

JointMotion evaluate_demonstration(const DemonstrationSpec& spec, double t) {
  check_spec(spec);
  if (!std::isfinite(t)) throw std::invalid_argument("demonstration: time is not finite");
  return evaluate_checked(spec, t);
}

Demonstration Demonstration::record(const DemonstrationSpec& spec, const ImageFeatureModel& model, double tau,
                                    int samples, double jacobian_bound_fraction, int recording_latency_frames) {
  check_spec(spec);
  if (!std::isfinite(tau) || !(tau > 0.0)) throw std::invalid_argument("demonstration: tau must be finite and > 0");
  if (samples < 2) throw std::invalid_argument("demonstration: need at least 2 samples");
  if (recording_latency_frames < 0 || recording_latency_frames >= samples) {
    throw std::invalid_argument("demonstration: recording latency must be in 0..samples-1 frames");
  }
  Demonstration d;
  d.spec_ = spec;
  d.tau_ = tau;
  d.bound_fraction_ = jacobian_bound_fraction;
  d.recording_latency_ = recording_latency_frames;
  const auto n = static_cast<std::size_t>(samples);
  d.x_d_.resize(n);
  d.xdot_d_.resize(n);
  d.theta_d_.resize(n);
  d.theta_dot_d_.resize(n);
  d.theta_ddot_d_.resize(n);
  d.corners_.resize(n);
  d.jacobian_.resize(n);
  d.jacobian_min_.resize(n);
  d.jacobian_max_.resize(n);
  // The teacher's pose, image and Jacobian at every sample (ground truth).
  std::vector<FeatureVector> image(n);
  std::vector<ImageJacobian> jacobian(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::string at = "demonstration sample " + std::to_string(k) + ": ";
    const JointMotion m = evaluate_checked(spec, static_cast<double>(k) * tau);
    for (int j = 0; j < kJoints; ++j) {
      const JointLimits& lim = model.arm().parameters().limits;
      if (!(m.theta(j) >= lim.lower(j) && m.theta(j) <= lim.upper(j))) {
        throw std::invalid_argument(at + "joint " + std::to_string(j + 1) + " outside its joint limits");
      }
    }
    const FeatureFrame f = model.features(m.theta);
    if (!f.in_front) throw std::invalid_argument(at + "a feature point is not in front of the camera");
    d.theta_d_[k] = m.theta;
    d.theta_dot_d_[k] = m.theta_dot;
    d.theta_ddot_d_[k] = m.theta_ddot;
    d.corners_[k] = model.corners_in_world(m.theta);
    image[k] = f.image;
    jacobian[k] = model.jacobian(m.theta);
  }
  // What the camera recorded: at sample k the frame of sample k - L (the
  // trial's first frame before that, as CameraSampler reports it), and the
  // Jacobian and bounds (23) of that same pose. For L = 0 this is the identity.
  const auto latency = static_cast<std::size_t>(recording_latency_frames);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t seen = k >= latency ? k - latency : 0;
    d.x_d_[k] = image[seen];
    d.jacobian_[k] = jacobian[seen];
    const JacobianBounds b = jacobian_bounds(d.jacobian_[k], jacobian_bound_fraction);
    d.jacobian_min_[k] = b.lower;
    d.jacobian_max_[k] = b.upper;
  }
  for (std::size_t k = 0; k + 1 < n; ++k) d.xdot_d_[k] = (d.x_d_[k + 1] - d.x_d_[k]) / tau;
  d.xdot_d_[n - 1] = d.xdot_d_[n - 2];
  return d;
}

Demonstration Demonstration::with_desired_features(const std::vector<FeatureVector>& x_d) const {
  if (x_d.size() != x_d_.size()) {
    throw std::invalid_argument("demonstration: " + std::to_string(x_d.size()) + " recorded samples, expected " +
                                std::to_string(x_d_.size()));
  }
  for (std::size_t k = 0; k < x_d.size(); ++k) {
    if (!x_d[k].allFinite()) {
      throw std::invalid_argument("demonstration: recorded sample " + std::to_string(k) + " is not finite");
    }
  }
  Demonstration d = *this;
  const std::size_t n = x_d.size();
  d.x_d_ = x_d;
  for (std::size_t k = 0; k + 1 < n; ++k) d.xdot_d_[k] = (d.x_d_[k + 1] - d.x_d_[k]) / tau_;
  d.xdot_d_[n - 1] = d.xdot_d_[n - 2];
  return d;
}

Demonstration Demonstration::with_jacobian_bounds(const std::vector<ImageJacobian>& lower,
                                                  const std::vector<ImageJacobian>& upper) const {
  if (lower.size() != x_d_.size() || upper.size() != x_d_.size()) {
    throw std::invalid_argument("demonstration: bounds for " + std::to_string(lower.size()) + "/" +
                                std::to_string(upper.size()) + " samples, expected " + std::to_string(x_d_.size()));
  }
  for (std::size_t k = 0; k < lower.size(); ++k) {
    for (int l = 0; l < kFeatures; ++l) {
      for (int m = 0; m < kJoints; ++m) {
        const double lo = lower[k](l, m);
        const double hi = upper[k](l, m);
        if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo <= hi)) {
          throw std::invalid_argument("demonstration: bounds of sample " + std::to_string(k) + ", element (" +
                                      std::to_string(l + 1) + ", " + std::to_string(m + 1) +
                                      ") are not finite with lower <= upper");
        }
      }
    }
  }
  Demonstration d = *this;
  d.jacobian_min_ = lower;
  d.jacobian_max_ = upper;
  d.given_bounds_ = true;
  d.jacobian_prior_.clear();  // an estimate belongs to the bounds it came with
  return d;
}

Demonstration Demonstration::with_jacobian_prior(const std::vector<ImageJacobian>& estimate) const {
  if (estimate.size() != x_d_.size()) {
    throw std::invalid_argument("demonstration: " + std::to_string(estimate.size()) + " Jacobian estimates for " +
                                std::to_string(x_d_.size()) + " samples");
  }
  for (std::size_t k = 0; k < estimate.size(); ++k) {
    for (int l = 0; l < kFeatures; ++l) {
      for (int m = 0; m < kJoints; ++m) {
        const double v = estimate[k](l, m);
        if (!std::isfinite(v) || v < jacobian_min_[k](l, m) || v > jacobian_max_[k](l, m)) {
          throw std::invalid_argument("demonstration: Jacobian estimate of sample " + std::to_string(k) +
                                      ", element (" + std::to_string(l + 1) + ", " + std::to_string(m + 1) +
                                      ") is not finite inside its bounds");
        }
      }
    }
  }
  Demonstration d = *this;
  d.jacobian_prior_ = estimate;
  return d;
}

const ImageJacobian& Demonstration::jacobian_start(std::size_t k) const {
  check(k);
  return jacobian_prior_.empty() ? jacobian_min_[k] : jacobian_prior_[k];
}

void Demonstration::check(std::size_t k) const {
  if (k >= x_d_.size()) {
    throw std::out_of_range("demonstration: sample " + std::to_string(k) + " outside 0.." +
                            std::to_string(x_d_.size() - 1));
  }
}

double Demonstration::time(std::size_t k) const {
  check(k);
  return static_cast<double>(k) * tau_;
}
const FeatureVector& Demonstration::x_d(std::size_t k) const {
  check(k);
  return x_d_[k];
}
const FeatureVector& Demonstration::xdot_d(std::size_t k) const {
  check(k);
  return xdot_d_[k];
}
const JointVector& Demonstration::theta_d(std::size_t k) const {
  check(k);
  return theta_d_[k];
}
const JointVector& Demonstration::theta_dot_d(std::size_t k) const {
  check(k);
  return theta_dot_d_[k];
}
const JointVector& Demonstration::theta_ddot_d(std::size_t k) const {
  check(k);
  return theta_ddot_d_[k];
}
const CornerMatrix& Demonstration::corners(std::size_t k) const {
  check(k);
  return corners_[k];
}
Vector3 Demonstration::point1(std::size_t k) const {
  check(k);
  return corners_[k].col(0);
}
const ImageJacobian& Demonstration::jacobian(std::size_t k) const {
  check(k);
  return jacobian_[k];
}
const ImageJacobian& Demonstration::jacobian_min(std::size_t k) const {
  check(k);
  return jacobian_min_[k];
}
const ImageJacobian& Demonstration::jacobian_max(std::size_t k) const {
  check(k);
  return jacobian_max_[k];
}

}  // namespace ilc::sim
