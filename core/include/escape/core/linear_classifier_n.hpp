#pragma once
// Classification of initial conditions of the linearized N-DOF system by the signs of the two
// saddle coefficients, as in 2 DOF (linear_classifier.hpp): k1 = l . dz (the normal-form q1
// without damping, the coefficient n . dz of the unstable eigenvector with it) and k2 (p1, or
// m . dz of the fastest stable eigenvector, which points left). Both positive: transit to the
// right; both negative: to the left; opposite: no transit; one (numerically) zero: asymptotic.

#include <Eigen/Core>

#include "escape/core/linear_classifier.hpp"
#include "escape/core/symplectic_normal_form.hpp"

namespace escape {

struct SaddleFunctionals {
  Eigen::VectorXd unstable;  // k1 = unstable . dz
  Eigen::VectorXd stable;    // k2 = stable . dz
};

// From the normal form: its damped spectrum's left eigenvectors, or the rows q1, p1 of C^-1.
SaddleFunctionals saddle_functionals(const SymplecticNormalForm& normal_form);

// `asymptotic_tolerance`: a coefficient below this fraction of |functional| |dz| counts as
// zero. Throws std::invalid_argument when the sizes disagree.
LinearOutcome classify_linear(const SaddleFunctionals& functionals, const Eigen::VectorXd& dz,
                              double asymptotic_tolerance = 1e-12);

}  // namespace escape
