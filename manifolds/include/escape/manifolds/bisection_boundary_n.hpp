#pragma once
// The nonlinear transition boundary on an N-DOF section at fixed initial energy, by the rays
// of the 2-DOF bisection (bisection_boundary.hpp) over the sphere S^(2N-3) of directions.
//
// The rays leave the centre c of the linear trace (a (2N-3)-ellipsoid in the n = 2N-2 free
// coordinates) in its normalized coordinates, where the trace is the unit sphere:
//   x(u, r) = c + r E u,   E = axes diag(semi_axes),   |u| = 1,
// so r = 1 is the linear trace along every ray and the tolerance is relative to its size.
// The directions u are sphere_directions(n, rays) (hyper_ellipsoid.hpp): a Halton sequence
// mapped through the inverse normal distribution and normalized, deterministic and
// quasi-uniform on S^(n-1) for every n (for N = 3, n = 4: S^3), and the same directions as the
// trace's own samples (HyperEllipsoid::sample), so a nonlinear point and its linear
// counterpart share u. Each ray is searched as in 2 DOF (BisectionOptions: secant or
// bisection, tolerance in r, undecided retries, threads), on the N-DOF neck classifier.

#include "escape/manifolds/bisection_boundary.hpp"
#include "escape/manifolds/transit_boundary.hpp"
#include "escape/manifolds/transit_problem_n.hpp"

namespace escape {

// Throws std::invalid_argument for invalid options (options.center is 2-DOF only and must be
// unset), an empty linear trace, a neck that does not contain the section, or a centre that
// is not a transit orbit. Method kBisection, the rays' brackets and the neck in `bisection`.
TransitBoundary bisection_boundary(const TransitProblemN& problem,
                                   const BisectionOptions& options = {});

}  // namespace escape
