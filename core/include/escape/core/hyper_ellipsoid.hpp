#pragma once
// Ellipsoids in R^n, as they arise from a quadratic energy constraint on n free coordinates:
// the trace of an N-DOF transition tube or ellipsoid on a section (n = 2N - 2: a
// (2N-3)-dimensional ellipsoid, the hyper-ellipse generalizing the 2-DOF ellipse of
// ellipse.hpp, which it equals for n = 2).

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace escape {

struct HyperEllipsoid {
  Eigen::VectorXd center;
  // (x - center)^T shape (x - center) = 1 on the surface; symmetric positive definite.
  Eigen::MatrixXd shape;
  Eigen::VectorXd semi_axes;  // sorted, largest first
  Eigen::MatrixXd axes;       // unit principal axes (columns), in the order of semi_axes

  int dimension() const { return static_cast<int>(center.size()); }
  // The volume of the solid ellipsoid, pi^(n/2) / Gamma(n/2 + 1) prod(semi_axes) (for n = 2
  // the area pi a b).
  double volume() const;
  // (x - c)^T shape (x - c): < 1 inside, 1 on, > 1 outside.
  double level(const Eigen::VectorXd& x) const;
  // The surface point of the unit direction y (|y| = 1, in principal coordinates):
  // center + axes diag(semi_axes) y.
  Eigen::VectorXd point(const Eigen::VectorXd& unit) const;
  // `count` points on the surface: images of quasi-uniform unit directions of S^(n-1)
  // (equally spaced angles for n = 2; otherwise a Halton sequence through the inverse normal
  // distribution, normalized), deterministic.
  std::vector<Eigen::VectorXd> sample(int count) const;
};

// Deterministic quasi-uniform unit vectors of S^(n-1) (as HyperEllipsoid::sample uses).
// Throws std::invalid_argument for n < 2 or count < 1.
std::vector<Eigen::VectorXd> sphere_directions(int n, int count);

// The region {x : x^T Q x / 2 + b . x + c0 <= 0} with Q symmetric positive definite, as an
// ellipsoid, or nothing when the region is empty. Throws std::domain_error when Q is not
// positive definite and std::invalid_argument when the sizes disagree.
std::optional<HyperEllipsoid> hyper_ellipsoid_from_quadratic(const Eigen::MatrixXd& Q,
                                                             const Eigen::VectorXd& b, double c0);

}  // namespace escape
