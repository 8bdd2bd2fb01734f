#pragma once
// TransitBoundaryN: the boundary of transit orbits on an N-DOF section at fixed initial energy,
// as the N-DOF methods return it (transit_boundary.hpp in 2 DOF): one point per direction u of
// the sphere S^(2N-3) of rays from the centre of the linear trace, in the trace's normalized
// coordinates (x = c + r E u; r = 1 on the linear trace):
//   kLinear     the linear trace itself (r = 1);
//   kBisection  bisection along the rays with the neck classifier (bisection_boundary_n.hpp);
//   kManifold   the damped saddle's stable manifold, shot from its local part and continued
//               over the directions (stable_manifold_boundary_n.hpp).

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "escape/core/hyper_ellipsoid.hpp"
#include "escape/manifolds/bisection_boundary.hpp"
#include "escape/manifolds/transit_boundary.hpp"

namespace escape {

struct BoundaryPointN {
  bool ok = false;
  std::string failure;        // why the ray failed
  Eigen::VectorXd direction;  // u on S^(n-1), in the trace's normalized coordinates
  Eigen::VectorXd point;      // the free coordinates x (displacements from the saddle)
  Eigen::VectorXd state;      // the full state z on the section (the last transit point)
  double radius = 0.0;        // r of the boundary (the linear trace: 1)
  int integrations = 0;
  BisectionRay ray;  // bisection: bracket, undecided orbits, retries
};

struct ManifoldDetailsN;

struct TransitBoundaryN {
  BoundaryMethod method = BoundaryMethod::kBisection;
  BoundaryStop stop = BoundaryStop::kEmpty;
  std::string message;
  std::vector<BoundaryPointN> points;  // one per direction, in the order of the directions
  HyperEllipsoid reference;            // the linear trace's ellipsoid
  // rays, rays_ok, rays_failed, integrations, threads, tolerance and the times for every
  // method; undecided, retries and search are the bisection's.
  BisectionSummary summary;
  double neck_half_width = 0.0;  // bisection: the neck classifier's
  double time_limit = 0.0;       // the longest flight allowed
  // The stable-manifold method's shots and continuation (null for the others).
  std::shared_ptr<const ManifoldDetailsN> manifold;

  // The linear trace's point of direction u: c + E u.
  Eigen::VectorXd linear_point(const Eigen::VectorXd& direction) const;
};

}  // namespace escape
