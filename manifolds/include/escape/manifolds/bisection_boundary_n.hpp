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
// bisection, tolerance in r, undecided retries, threads), on the neck classifier.

#include <memory>

#include "escape/manifolds/bisection_boundary.hpp"
#include "escape/manifolds/transit_boundary.hpp"
#include "escape/manifolds/transit_problem_n.hpp"

namespace escape {

// The search along one ray of any direction, set up once for a problem (the neck classifier
// and the classification of the start point, the trace's centre): what bisection_boundary
// runs on its rays, for callers that need the boundary in directions of their own (e.g.
// linear_error.hpp). The 2-DOF BisectionRaySearch of bisection_boundary.hpp for N DOF.
// `options.rays` is checked but not used. The problem must outlive the search. solve() may be
// called from several threads at once.
class BisectionRaySearchN {
 public:
  // Throws as bisection_boundary does.
  explicit BisectionRaySearchN(const TransitProblemN& problem,
                               const BisectionOptions& options = {});
  ~BisectionRaySearchN();
  BisectionRaySearchN(BisectionRaySearchN&&) noexcept;
  BisectionRaySearchN& operator=(BisectionRaySearchN&&) noexcept;

  // The boundary point on the ray of unit direction u (in the trace's principal normalized
  // coordinates, x = c + r axes diag(semi_axes) u). A ray that fails is reported in the
  // point, not thrown; a direction of the wrong size, not finite or of zero length throws
  // std::invalid_argument (a direction not of unit length is normalized).
  BisectionRayPoint solve(const Eigen::VectorXd& direction) const;

  const BisectionOptions& options() const;
  double neck_half_width() const;
  double time_limit() const;
  // What classifying the start point cost (integrations, retries of undecided orbits).
  int start_integrations() const;
  int start_retries() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Throws std::invalid_argument for invalid options (options.center is 2-DOF only and must be
// unset), an empty linear trace, a neck that does not contain the section, or a centre that
// is not a transit orbit. Method kBisection, the rays' brackets and the neck in `bisection`.
TransitBoundary bisection_boundary(const TransitProblemN& problem,
                                   const BisectionOptions& options = {});

}  // namespace escape
