#include "escape/core/linear_classifier.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "escape/core/format.hpp"

namespace escape {

std::string to_string(LinearOutcome outcome) {
  switch (outcome) {
    case LinearOutcome::kTransitRight:
      return "transit right";
    case LinearOutcome::kTransitLeft:
      return "transit left";
    case LinearOutcome::kNonTransit:
      return "non-transit";
    case LinearOutcome::kAsymptotic:
      return "asymptotic";
  }
  return "unknown";
}

SaddleFunctionals saddle_functionals(const SymplecticNormalForm& nf) {
  if (nf.damped.damped && !nf.damped.saddle) {
    throw std::invalid_argument("saddle_functionals: " + nf.damped.description);
  }
  if (nf.damped.damped) return {nf.damped.unstable_left, nf.damped.stable_left};
  return {nf.C_inverse.row(0).transpose(), nf.C_inverse.row(nf.degrees_of_freedom).transpose()};
}

SaddleFunctionals saddle_functionals(const SaddleNormalForm& nf) {
  if (nf.damped.type == DampedSaddleType::kNotSaddle) {
    throw std::invalid_argument("saddle_functionals: " + nf.damped.description);
  }
  if (nf.damped.type == DampedSaddleType::kSaddleCenter) {
    return {nf.C_inverse.row(0).transpose(), nf.C_inverse.row(2).transpose()};
  }
  return {nf.damped.unstable_left, nf.damped.stable_left};
}

LinearClassifier::LinearClassifier(SaddleFunctionals functionals, double asymptotic_tolerance)
    : functionals_(std::move(functionals)), tolerance_(asymptotic_tolerance) {
  if (!(asymptotic_tolerance >= 0.0)) {
    throw std::invalid_argument("LinearClassifier: asymptotic_tolerance must be >= 0, got " +
                                format_number(asymptotic_tolerance));
  }
  if (functionals_.unstable.size() == 0 ||
      functionals_.unstable.size() != functionals_.stable.size()) {
    throw std::invalid_argument(
        "LinearClassifier: two functionals of one size expected, got sizes " +
        format_number(static_cast<double>(functionals_.unstable.size())) + " and " +
        format_number(static_cast<double>(functionals_.stable.size())));
  }
}

LinearClassifier::LinearClassifier(const SymplecticNormalForm& normal_form,
                                   double asymptotic_tolerance)
    : LinearClassifier(saddle_functionals(normal_form), asymptotic_tolerance) {}

LinearClassifier::LinearClassifier(const SaddleNormalForm& normal_form, double asymptotic_tolerance)
    : LinearClassifier(saddle_functionals(normal_form), asymptotic_tolerance) {}

SaddleCoefficients LinearClassifier::coefficients(
    const Eigen::Ref<const Eigen::VectorXd>& dz) const {
  if (dz.size() != functionals_.unstable.size()) {
    throw std::invalid_argument("LinearClassifier: a state of " +
                                format_number(static_cast<double>(functionals_.unstable.size())) +
                                " entries expected, got " +
                                format_number(static_cast<double>(dz.size())));
  }
  return {functionals_.unstable.dot(dz), functionals_.stable.dot(dz)};
}

LinearOutcome LinearClassifier::classify(const Eigen::Ref<const Eigen::VectorXd>& dz) const {
  const SaddleCoefficients k = coefficients(dz);
  const double size = dz.norm();
  if (std::abs(k.unstable) <= tolerance_ * size * functionals_.unstable.norm() ||
      std::abs(k.stable) <= tolerance_ * size * functionals_.stable.norm()) {
    return LinearOutcome::kAsymptotic;
  }
  if (k.unstable > 0.0 && k.stable > 0.0) return LinearOutcome::kTransitRight;
  if (k.unstable < 0.0 && k.stable < 0.0) return LinearOutcome::kTransitLeft;
  return LinearOutcome::kNonTransit;
}

}  // namespace escape
