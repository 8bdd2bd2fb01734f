#pragma once
// Classification of initial conditions of the linearized system (Zhong & Ross, sections
// 2, 3.1.2 and 4.1.3), in any number N of degrees of freedom: an orbit transits to the right,
// to the left, does not transit, or is asymptotic, according to the signs of its two saddle
// coefficients.
//
// Conservative: the normal-form coordinates q1, p1 (q1 > 0 escapes to the right as
// t -> +inf, p1 > 0 came from the left as t -> -inf): the rows q1 and p1 of C^-1.
// Dissipative: k1 = n . dz and k2 = m . dz, the coefficients of the unstable eigenvector
// u1 and of the fastest stable eigenvector u2 of A = M + D (u1 points right, u2 left, as
// u+ and u- of the conservative case), so the same sign rules apply: both positive, transit
// to the right; both negative, to the left; opposite, no transit; one (numerically) zero,
// asymptotic.

#include <Eigen/Core>
#include <string>

#include "escape/core/normal_form.hpp"
#include "escape/core/symplectic_normal_form.hpp"

namespace escape {

enum class LinearOutcome { kTransitRight, kTransitLeft, kNonTransit, kAsymptotic };

std::string to_string(LinearOutcome outcome);

// Row vectors whose dot products with a displacement dz give the two coefficients.
struct SaddleFunctionals {
  Eigen::VectorXd unstable;  // k1 = unstable . dz (q1 conservative)
  Eigen::VectorXd stable;    // k2 = stable . dz (p1 conservative)
};

// From the normal form: its damped spectrum's left eigenvectors, or the rows q1, p1 of C^-1.
// Throws std::invalid_argument, with the spectrum's description, when the damped
// linearization is not a saddle.
SaddleFunctionals saddle_functionals(const SymplecticNormalForm& normal_form);
SaddleFunctionals saddle_functionals(const SaddleNormalForm& normal_form);

struct SaddleCoefficients {
  double unstable = 0.0;  // q1 (conservative) or k1 (dissipative)
  double stable = 0.0;    // p1 (conservative) or k2 (dissipative)
};

class LinearClassifier {
 public:
  // `asymptotic_tolerance`: an orbit is asymptotic when a coefficient is below this
  // fraction of |functional| |dz|. Throws std::invalid_argument for a negative tolerance or
  // functionals that are empty or of different sizes.
  explicit LinearClassifier(SaddleFunctionals functionals, double asymptotic_tolerance = 1e-12);
  explicit LinearClassifier(const SymplecticNormalForm& normal_form,
                            double asymptotic_tolerance = 1e-12);
  explicit LinearClassifier(const SaddleNormalForm& normal_form,
                            double asymptotic_tolerance = 1e-12);

  // Throw std::invalid_argument when dz is not of the functionals' size.
  SaddleCoefficients coefficients(const Eigen::Ref<const Eigen::VectorXd>& dz) const;
  LinearOutcome classify(const Eigen::Ref<const Eigen::VectorXd>& dz) const;

  const SaddleFunctionals& functionals() const { return functionals_; }
  const Eigen::VectorXd& unstable_functional() const { return functionals_.unstable; }
  const Eigen::VectorXd& stable_functional() const { return functionals_.stable; }

 private:
  SaddleFunctionals functionals_;
  double tolerance_;
};

}  // namespace escape
