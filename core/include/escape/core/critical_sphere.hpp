#pragma once
// The critical objects of the N-DOF linear transition geometry (the 2-DOF critical circle
// S^1_h and critical surface of transition_boundary.hpp, in any number of degrees of
// freedom):
//   - the critical sphere S^(2N-3)_h = {k1 = k2 = 0, H2 = h}: the initial conditions of
//     energy h with no saddle component (conservative: q1 = p1 = 0, the centre manifold's
//     states of energy h, every orbit of which stays near the saddle; damped: the
//     focus-type asymptotic initial conditions);
//   - the side of the critical surface {q1 = p1} of the normal form: negative on its left
//     part (right-going transits start there), positive on its right part.
// On the subspace {k1 = k2 = 0} (dimension 2N - 2) H2 is positive definite at an index-1
// saddle x center^(N-1) (the centre part of the normal form; with damping its tilted
// analogue), so S_h is an ellipsoid there, sampled from quasi-uniform directions.

#include <Eigen/Core>
#include <vector>

#include "escape/core/linear_classifier.hpp"

namespace escape {

// `count` states dz of S_h (k1 = k2 = 0 to round-off, H2(dz) = h). Throws
// std::invalid_argument for sizes that disagree, h <= 0 or not finite, count < 1, or an H2
// that is not positive definite on {k1 = k2 = 0}.
std::vector<Eigen::VectorXd> critical_sphere(const Eigen::MatrixXd& hessian,
                                             const SaddleFunctionals& functionals, double energy,
                                             int count);

// q1 - p1 (normal-form coordinates) of a displacement: < 0 on the left part of the critical
// surface, > 0 on the right (as LinearTransitionBoundary::critical_side in 2 DOF).
double critical_side(const SymplecticNormalForm& normal_form, const Eigen::VectorXd& dz);

}  // namespace escape
