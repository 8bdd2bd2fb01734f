#pragma once
// Position-space pictures of the N-DOF linear transition geometry, the generalizations of the
// strip and the ellipse of transition and of the wedge of velocity (configuration_region.hpp):
//   - the region of transition: the positions x (displacements) at which the boundary
//     {k1 = 0, H2 = h} has points, i.e. the projection of the tube or ellipsoid to
//     configuration space: {x : x^T W x <= 1}, an N-dimensional ellipsoid when W is positive
//     definite (damped), a cylinder over a lower-dimensional ellipsoid when W is singular
//     (the conservative tube: the strip in 2 DOF);
//   - the velocity cone at a position x inside it: the momenta of energy h there form an
//     (N-1)-dimensional ellipsoid p = c + P y, |y| = 1; k1 and k2 are affine in y, and the
//     transits are the y with k1 k2 > 0 (right: both positive). Their velocities
//     qdot = dH2/dp fill the cone, bounded by stable asymptotic directions (k1 = 0).
//
// Method. At x, min over p of H2(x, p) subject to k1 = l_q . x + l_p . p = 0 is the quadratic
// form x^T G x / 2 with G = S + g g^T / (l_p^T H_pp^-1 l_p), S = H_qq - H_qp H_pp^-1 H_pq (the
// Schur complement) and g = l_q - H_qp H_pp^-1 l_p: the boundary has points at x iff that
// minimum is <= h, so W = G / (2h).

#include <Eigen/Core>
#include <vector>

#include "escape/core/hyper_ellipsoid.hpp"
#include "escape/core/linear_classifier.hpp"

namespace escape {

struct TransitRegionN {
  Eigen::MatrixXd W;  // region: x^T W x <= 1 (positive semi-definite)
  int rank = 0;       // of W: N for an ellipsoid, less for a cylinder
  bool bounded() const { return rank == static_cast<int>(W.rows()); }
  // bounded(): the region as an ellipsoid; otherwise the ellipsoid of the cross-section in
  // the range of W, in the coordinates of range_basis.
  HyperEllipsoid ellipsoid;
  Eigen::MatrixXd range_basis;  // N x rank, orthonormal: the bounded directions
  Eigen::MatrixXd null_basis;   // N x (N - rank): the directions along which it is unbounded

  bool contains(const Eigen::VectorXd& x) const { return x.dot(W * x) <= 1.0; }
};

// Throws std::invalid_argument for sizes that disagree, h <= 0, an H2 not convex in the
// momenta, or a W that is not positive semi-definite (the projection is then unbounded in a
// hyperbolic way: neither an ellipsoid nor a cylinder).
TransitRegionN transit_region(const Eigen::MatrixXd& hessian, const SaddleFunctionals& functionals,
                              double energy);

struct VelocityCone {
  Eigen::VectorXd position;         // x
  Eigen::VectorXd momentum_center;  // c
  Eigen::MatrixXd momentum_axes;    // P: the momenta of energy h are c + P y, |y| = 1
  // k1 = unstable_normal . y + unstable_offset and k2 likewise, on the momentum ellipsoid.
  Eigen::VectorXd unstable_normal, stable_normal;
  double unstable_offset = 0.0, stable_offset = 0.0;
  Eigen::MatrixXd velocity_map;  // qdot = velocity_map * (x, p)

  bool empty() const { return momentum_axes.size() == 0; }
  Eigen::VectorXd momentum(const Eigen::VectorXd& y) const;
  Eigen::VectorXd velocity(const Eigen::VectorXd& y) const;
  LinearOutcome outcome(const Eigen::VectorXd& y) const;  // by the signs of k1, k2
  // The boundary of the cone on the momentum ellipsoid: `count` unit y with k1 = 0 (an
  // (N-2)-sphere cut by the plane; empty when the plane misses the sphere).
  std::vector<Eigen::VectorXd> stable_boundary(int count) const;
};

// The momenta of energy h at position x and their transit cone. Empty (momentum_axes of size
// 0) where no momentum has energy h. Throws as transit_region, and for an x of the wrong
// size.
VelocityCone velocity_cone(const Eigen::MatrixXd& hessian, const Eigen::MatrixXd& A,
                           const SaddleFunctionals& functionals, const Eigen::VectorXd& x,
                           double energy);

}  // namespace escape
