#pragma once
// Comparing two closed boundary curves on a section (e.g. the linear trace and a
// nonlinear boundary): Hausdorff distance, the area of each region and of their overlap.
// Section coordinates mix positions and momenta, so the relative measures are taken in the
// normalized coordinates of a reference ellipse (normally the linear trace), where it is
// the unit circle: a relative Hausdorff distance of 1e-3 means 0.1 % of the trace's size
// in every direction. A sampled boundary's distance from the linear trace is read off its
// rays; the located worst case between the rays is linear_error.hpp's.

#include <Eigen/Core>
#include <vector>

#include "escape/core/ellipse.hpp"

namespace escape {

using Curve = std::vector<Eigen::Vector2d>;

// Symmetric Hausdorff distance between two closed polylines (point-to-segment distances).
double hausdorff_distance(const Curve& a, const Curve& b);

// Area enclosed by a closed polyline (absolute value of the shoelace formula).
double polygon_area(const Curve& curve);

// Area inside a boundary given by its radii on N rays equally spaced in angle about the
// reference centre, in the reference's normalized coordinates (as bisection_boundary and
// stable_manifold_boundary return it): the trapezoidal rule of r^2 / 2, spectrally accurate
// for a smooth star-shaped curve, times the normalization's Jacobian (section coordinates).
double ray_area(const std::vector<double>& radii, const Ellipse2& reference);

// The largest |r - 1| over radii in the reference's normalized coordinates: a sampled
// boundary's largest distance from the linear trace (the unit circle there), in units of the
// trace's size.
double max_radial_distance(const std::vector<double>& radii);

// The Euclidean distance from x to the ellipse curve (inside or outside), exact to rounding
// (Eberly's bisection on the nearest point's Lagrange parameter, run to the last bit).
double distance_to_ellipse(const Ellipse2& ellipse, const Eigen::Vector2d& x);

// Area of the intersection of the two regions (Boost.Geometry; non-convex allowed).
double overlap_area(const Curve& a, const Curve& b);

struct BoundaryComparison {
  double relative_hausdorff = 0.0;  // in reference units
  double area_first = 0.0;          // in section coordinates
  double area_second = 0.0;
  double area_overlap = 0.0;
  double relative_area_first = 0.0;  // area / area of the reference ellipse
  double relative_area_second = 0.0;
  double relative_area_overlap = 0.0;
};

// Throws std::invalid_argument for curves with fewer than 3 points.
BoundaryComparison compare_boundaries(const Curve& first, const Curve& second,
                                      const Ellipse2& reference);

// The curve in the reference ellipse's normalized coordinates.
Curve normalize(const Curve& curve, const Ellipse2& reference);

}  // namespace escape
