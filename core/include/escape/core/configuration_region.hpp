#pragma once
// Position-space pictures of the linear transition geometry (Zhong & Ross, sections 3.1.2,
// 3.1.3, 4.1.2, 4.1.3):
//   - the projection of the boundary onto positions: the strip S of the conservative tube
//     (two for a gyroscopic system: S1 of the stable, S2 of the unstable tube) or the
//     ellipse of transition of the dissipative ellipsoid;
//   - the wedge of velocity at a position inside it;
//   - the zero-velocity curve and the projection of the critical circle S^1_h (a segment
//     without rotation, an ellipse with it).
// All positions are displacements from the equilibrium, in canonical coordinates.
//
// Method (the paper's discriminant, generically): at position x the momenta of boundary
// points solve l_q . x + l_p . p = 0 and H2(x, p) = h, a line meeting an ellipse. They
// exist iff the discriminant is >= 0, i.e. x^T W x <= 1: an ellipse when W is positive
// definite, a strip when W has rank one. The two intersection momenta bound the wedge.
// The ellipse of transition is the ellipsoid's own projection (the same W, without the
// discriminant's cancellation, so that a very thin ellipse under strong damping stays one).

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "escape/core/ellipse.hpp"
#include "escape/core/hyper_ellipsoid.hpp"
#include "escape/core/linear_classifier.hpp"
#include "escape/core/transition_boundary.hpp"

namespace escape {

enum class RegionShape { kEllipse, kStrip };

struct ConfigurationRegion {
  RegionShape shape = RegionShape::kEllipse;
  Eigen::Matrix2d W = Eigen::Matrix2d::Zero();  // region: x^T W x <= 1
  Ellipse2 ellipse;                             // kEllipse: the ellipse of transition
  Eigen::Vector2d strip_direction = Eigen::Vector2d::UnitX();  // kStrip: unit, along the strip
  Eigen::Vector2d strip_normal = Eigen::Vector2d::UnitY();     // kStrip: unit normal
  double strip_half_width = 0.0;  // kStrip: |strip_normal . x| <= half width

  bool contains(const Eigen::Vector2d& x) const { return x.dot(W * x) <= 1.0; }
};

// Throws std::invalid_argument if the projection is neither an ellipse nor a strip.
ConfigurationRegion configuration_region(const LinearTransitionBoundary& boundary);

// Which asymptotic condition bounds a wedge on one side: the stable one (k1 = 0, the
// boundary of transit orbits) or the vanishing of the fastest stable coefficient (k2 = 0;
// the unstable tube p1 = 0 in the conservative case).
enum class WedgeBoundary { kStable, kUnstable };

// One wedge: the momenta p(phi), phi in (arc_start, arc_start + arc_length), of energy h at
// the position are transits in direction `transit`; the velocities they give fill it.
struct VelocityWedge {
  double arc_start = 0.0;
  double arc_length = 0.0;
  LinearOutcome transit = LinearOutcome::kTransitRight;
  std::array<Eigen::Vector2d, 2> boundary_momenta{};  // at arc start and end
  std::array<Eigen::Vector2d, 2> boundary_velocities{};
  std::array<double, 2> boundary_angles{};  // atan2 of the boundary velocities
  std::array<WedgeBoundary, 2> boundary_kinds{};

  bool arc_contains(double phi) const;
};

// The wedges of velocity at a position. At energy h the momenta there form an ellipse
// p(phi) = momentum_center + momentum_axes (cos phi, sin phi); the curves k1 = 0 and k2 = 0
// cut it into arcs, and the arcs with k1 k2 > 0 are the wedges. Where k2 keeps one sign
// (e.g. on the paper's bounding lines n1, n2 away from the saddle) there is one wedge,
// bounded by two stable asymptotic orbits, exactly as in the paper's figures; closer to
// the saddle a right-going and a left-going wedge can both appear.
struct VelocityWedges {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  Eigen::Vector2d momentum_center = Eigen::Vector2d::Zero();
  Eigen::Matrix2d momentum_axes = Eigen::Matrix2d::Zero();
  std::vector<VelocityWedge> wedges;

  bool empty() const { return wedges.empty(); }
  Eigen::Vector2d momentum_at(double phi) const;
  State state_at(double phi) const;  // the displacement (x, p(phi))
  // The wedge containing momentum angle phi strictly inside, or nullptr.
  const VelocityWedge* wedge_at(double phi) const;
};

// Throws std::invalid_argument if no momentum of energy h exists at x (outside the
// zero-velocity curve's allowed region).
VelocityWedges velocity_wedges(const LinearTransitionBoundary& boundary, const Eigen::Vector2d& x);

// The zero-velocity curve {x : x^T V x / 2 = h}, V the amended potential's Hessian.
struct ZeroVelocityCurve {
  Eigen::Matrix2d V = Eigen::Matrix2d::Zero();
  double energy = 0.0;
  // Points of the two branches with first principal coordinate in [-extent, extent].
  std::vector<std::vector<Eigen::Vector2d>> branches(double extent, int points) const;
};

ZeroVelocityCurve zero_velocity_curve(const TwoDofLinearization& linearization, double energy);

// Positions of the critical circle S^1_h (the periodic orbit of the conservative system).
std::vector<Eigen::Vector2d> periodic_orbit_projection(const LinearTransitionBoundary& boundary,
                                                       int points = 256);

// --- Any number N >= 2 of degrees of freedom.
//
// The same pictures for any number N >= 2 of degrees of freedom, the generalizations of the
// strip and the ellipse of transition and of the wedge of velocity:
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

struct RegionOfTransition {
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
RegionOfTransition transit_region(const Eigen::MatrixXd& hessian,
                                  const SaddleFunctionals& functionals, double energy);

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
