#include "ilc/experiment/trajectory.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace ilc::experiment {
namespace {

std::string element(std::size_t k, int l, int m) {
  return "sample " + std::to_string(k) + ", element (" + std::to_string(l + 1) + ", " + std::to_string(m + 1) + ")";
}

template <typename Jacobian>
void check_count(const std::vector<Jacobian>& v, std::size_t n, const char* what) {
  if (v.size() != n)
    throw std::invalid_argument(std::string("trajectory: ") + what + " of " + std::to_string(v.size()) +
                                " samples, the trajectory has " + std::to_string(n));
}

}  // namespace

template <int N>
BasicTrajectory<N>::BasicTrajectory(double tau, std::vector<Features> x_d, const Joints& start, std::vector<ImageJacobian> lower,
                       std::vector<ImageJacobian> upper, std::vector<ImageJacobian> estimate)
    : tau_(tau), x_d_(std::move(x_d)), start_(start), lower_(std::move(lower)), upper_(std::move(upper)),
      estimate_(std::move(estimate)) {
  if (!(std::isfinite(tau_) && tau_ > 0.0)) throw std::invalid_argument("trajectory: the sample period must be finite and > 0");
  const std::size_t n = x_d_.size();
  if (n < 2) throw std::invalid_argument("trajectory: " + std::to_string(n) + " sample(s), at least 2 are needed");
  if (!start_.allFinite()) throw std::invalid_argument("trajectory: the start joints are not finite");
  for (std::size_t k = 0; k < n; ++k)
    if (!x_d_[k].allFinite()) throw std::invalid_argument("trajectory: desired features of sample " + std::to_string(k) + " not finite");
  const bool bounds = !lower_.empty() || !upper_.empty() || !estimate_.empty();
  if (bounds) {
    check_count(lower_, n, "lower bounds");
    check_count(upper_, n, "upper bounds");
  }
  if (!estimate_.empty()) check_count(estimate_, n, "an estimate");
  for (std::size_t k = 0; k < (bounds ? n : 0); ++k)
    for (int l = 0; l < N; ++l)
      for (int m = 0; m < kJoints; ++m) {
        const double lo = lower_[k](l, m), hi = upper_[k](l, m);
        if (!std::isfinite(lo) || !std::isfinite(hi) || lo > hi)
          throw std::invalid_argument("trajectory: bounds (23) of " + element(k, l, m) + " not finite or lower above upper");
        if (!estimate_.empty()) {
          const double e = estimate_[k](l, m);
          if (!std::isfinite(e) || e < lo || e > hi)
            throw std::invalid_argument("trajectory: Jacobian estimate of " + element(k, l, m) + " outside its bounds");
        }
      }
  xdot_d_.resize(n);
  for (std::size_t k = 0; k + 1 < n; ++k) xdot_d_[k] = (x_d_[k + 1] - x_d_[k]) / tau_;
  xdot_d_[n - 1] = xdot_d_[n - 2];
}

namespace {

template <typename Fixed, typename Any>
std::vector<Fixed> fixed_copy(const std::vector<Any>& v, const char* what) {
  std::vector<Fixed> out(v.size());
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (v[k].rows() != Fixed::RowsAtCompileTime)
      throw std::invalid_argument(std::string(what) + " of " + std::to_string(v[k].rows()) + " image features, " +
                                  std::to_string(Fixed::RowsAtCompileTime) + " expected (" +
                                  std::to_string(Fixed::RowsAtCompileTime / kFeaturesPerCamera) + " camera(s))");
    out[k] = v[k];
  }
  return out;
}

}  // namespace

template <int N>
std::vector<FeaturesOf<N>> fixed_features(const std::vector<AnyFeatures>& v, const char* what) {
  return fixed_copy<FeaturesOf<N>>(v, what);
}
template <int N>
std::vector<ImageJacobianOf<N>> fixed_jacobians(const std::vector<AnyImageJacobian>& v, const char* what) {
  return fixed_copy<ImageJacobianOf<N>>(v, what);
}
template std::vector<FeaturesOf<kFeatures>> fixed_features<kFeatures>(const std::vector<AnyFeatures>&, const char*);
template std::vector<FeaturesOf<kTwoCameraFeatures>> fixed_features<kTwoCameraFeatures>(const std::vector<AnyFeatures>&,
                                                                                        const char*);
template std::vector<ImageJacobianOf<kFeatures>> fixed_jacobians<kFeatures>(const std::vector<AnyImageJacobian>&,
                                                                            const char*);
template std::vector<ImageJacobianOf<kTwoCameraFeatures>> fixed_jacobians<kTwoCameraFeatures>(
    const std::vector<AnyImageJacobian>&, const char*);

template class BasicTrajectory<kFeatures>;
template class BasicTrajectory<kTwoCameraFeatures>;

}  // namespace ilc::experiment
