#include "escape/core/linear_classifier_n.hpp"

#include <cmath>
#include <stdexcept>

#include "escape/core/format.hpp"

namespace escape {

SaddleFunctionals saddle_functionals(const SymplecticNormalForm& nf) {
  SaddleFunctionals f;
  if (nf.damped.damped) {
    f.unstable = nf.damped.unstable_left;
    f.stable = nf.damped.stable_left;
  } else {
    f.unstable = nf.C_inverse.row(0).transpose();
    f.stable = nf.C_inverse.row(nf.degrees_of_freedom).transpose();
  }
  return f;
}

LinearOutcome classify_linear(const SaddleFunctionals& f, const Eigen::VectorXd& dz,
                              double asymptotic_tolerance) {
  if (dz.size() != f.unstable.size() || dz.size() != f.stable.size()) {
    throw std::invalid_argument(
        "classify_linear: a state of " + format_number(static_cast<double>(f.unstable.size())) +
        " entries expected, got " + format_number(static_cast<double>(dz.size())));
  }
  const double k1 = f.unstable.dot(dz), k2 = f.stable.dot(dz);
  const double size = dz.norm();
  if (std::abs(k1) <= asymptotic_tolerance * f.unstable.norm() * size ||
      std::abs(k2) <= asymptotic_tolerance * f.stable.norm() * size) {
    return LinearOutcome::kAsymptotic;
  }
  if (k1 > 0.0 && k2 > 0.0) return LinearOutcome::kTransitRight;
  if (k1 < 0.0 && k2 < 0.0) return LinearOutcome::kTransitLeft;
  return LinearOutcome::kNonTransit;
}

}  // namespace escape
