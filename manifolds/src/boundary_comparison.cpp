#include "escape/manifolds/boundary_comparison.hpp"

// Boost.Geometry 1.74 trips GCC 12's -Wmaybe-uninitialized inside its rescale policy
// (a false positive in library code instantiated here).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
// Boost.Geometry 1.74 still includes <boost/detail/no_exceptions_support.hpp>, which prints a
// deprecation #pragma message on every build; the replacement is Boost's business.
#define BOOST_ALLOW_DEPRECATED_HEADERS

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <boost/geometry.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "escape/core/format.hpp"

namespace escape {
namespace {

using BoostPoint = boost::geometry::model::d2::point_xy<double>;
using BoostPolygon = boost::geometry::model::polygon<BoostPoint>;

void require_curve(const Curve& c, const char* what) {
  if (c.size() < 3) {
    throw std::invalid_argument(std::string(what) +
                                ": a closed curve needs at least 3 points, got " +
                                format_number(c.size()));
  }
}

double point_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

double directed(const Curve& from, const Curve& to) {
  double worst = 0.0;
  for (const auto& p : from) {
    double best = INFINITY;
    for (std::size_t k = 0; k < to.size(); ++k) {
      best = std::min(best, point_segment(p, to[k], to[(k + 1) % to.size()]));
    }
    worst = std::max(worst, best);
  }
  return worst;
}

BoostPolygon to_polygon(const Curve& c) {
  BoostPolygon poly;
  for (const auto& p : c) boost::geometry::append(poly.outer(), BoostPoint(p[0], p[1]));
  boost::geometry::append(poly.outer(), BoostPoint(c.front()[0], c.front()[1]));
  boost::geometry::correct(poly);  // orientation and closure as Boost expects
  return poly;
}

}  // namespace

double hausdorff_distance(const Curve& a, const Curve& b) {
  require_curve(a, "hausdorff_distance");
  require_curve(b, "hausdorff_distance");
  return std::max(directed(a, b), directed(b, a));
}

double polygon_area(const Curve& c) {
  require_curve(c, "polygon_area");
  double twice = 0.0;
  for (std::size_t k = 0; k < c.size(); ++k) {
    const auto& p = c[k];
    const auto& q = c[(k + 1) % c.size()];
    twice += p[0] * q[1] - q[0] * p[1];
  }
  return 0.5 * std::abs(twice);
}

double ray_area(const std::vector<double>& radii, const Ellipse2& reference) {
  if (radii.empty()) throw std::invalid_argument("ray_area: no rays");
  double sum_r2 = 0.0;
  for (double r : radii) sum_r2 += r * r;
  const double jacobian = 1.0 / std::sqrt(reference.shape.determinant());  // normalized -> section
  return jacobian * std::numbers::pi * sum_r2 / static_cast<double>(radii.size());
}

double max_radial_distance(const std::vector<double>& radii) {
  if (radii.empty()) throw std::invalid_argument("max_radial_distance: no rays");
  double worst = 0.0;
  for (double r : radii) worst = std::max(worst, std::abs(r - 1.0));
  return worst;
}

double distance_to_ellipse(const Ellipse2& ellipse, const Eigen::Vector2d& x) {
  // In the principal frame, semi-axes e0 >= e1, the point reflected into the first quadrant
  // (y0, y1) >= 0 (D. Eberly, Distance from a point to an ellipse, an ellipsoid, or a
  // hyperellipsoid, 2013).
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(ellipse.shape);
  const Eigen::Vector2d axes = ellipse.semi_axes();
  const double e0 = axes[0], e1 = axes[1];
  const Eigen::Vector2d d = x - ellipse.center;
  const double y0 = std::abs(eig.eigenvectors().col(0).dot(d));
  const double y1 = std::abs(eig.eigenvectors().col(1).dot(d));
  if (y1 > 0.0) {
    if (y0 == 0.0) return std::abs(y1 - e1);
    const double z0 = y0 / e0, z1 = y1 / e1;
    double g = z0 * z0 + z1 * z1 - 1.0;
    if (g == 0.0) return 0.0;
    // The nearest point is (r0 y0 / (s + r0), y1 / (s + 1)) for the root s of the
    // decreasing G(s) = (r0 z0 / (s + r0))^2 + (z1 / (s + 1))^2 - 1 in [z1 - 1, s1]:
    // bisection until the midpoint is an end (at most ~1100 halvings of a double).
    const double r0 = (e0 / e1) * (e0 / e1);
    const double n0 = r0 * z0;
    double s0 = z1 - 1.0;
    double s1 = g < 0.0 ? 0.0 : std::hypot(n0, z1) - 1.0;
    double s = 0.0;
    for (int i = 0; i < 1100; ++i) {
      s = 0.5 * (s0 + s1);
      if (s == s0 || s == s1) break;
      const double q0 = n0 / (s + r0), q1 = z1 / (s + 1.0);
      g = q0 * q0 + q1 * q1 - 1.0;
      if (g > 0.0) {
        s0 = s;
      } else if (g < 0.0) {
        s1 = s;
      } else {
        break;
      }
    }
    const double x0 = r0 * y0 / (s + r0);
    // Near the major axis inside, s + 1 is a difference of nearly equal numbers: the nearest
    // point's ordinate then comes from the ellipse's equation instead.
    const double x1 = s + 1.0 >= 0.5 ? y1 / (s + 1.0)
                                     : e1 * std::sqrt(std::max(0.0, 1.0 - (x0 / e0) * (x0 / e0)));
    return std::hypot(x0 - y0, x1 - y1);
  }
  // On the major axis: inside the evolute's cusp the nearest point is off the axis.
  const double numerator = e0 * y0, denominator = e0 * e0 - e1 * e1;
  if (numerator < denominator) {
    const double t = numerator / denominator;
    return std::hypot(e0 * t - y0, e1 * std::sqrt(1.0 - t * t));
  }
  return std::abs(y0 - e0);
}

double overlap_area(const Curve& a, const Curve& b) {
  require_curve(a, "overlap_area");
  require_curve(b, "overlap_area");
  std::vector<BoostPolygon> parts;
  boost::geometry::intersection(to_polygon(a), to_polygon(b), parts);
  double area = 0.0;
  for (const auto& part : parts) area += boost::geometry::area(part);
  return area;
}

Curve normalize(const Curve& curve, const Ellipse2& reference) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(reference.shape);
  const Eigen::Matrix2d to_unit = eig.operatorSqrt();  // shape^(1/2): the ellipse -> unit circle
  Curve out;
  out.reserve(curve.size());
  for (const auto& p : curve) out.push_back(to_unit * (p - reference.center));
  return out;
}

BoundaryComparison compare_boundaries(const Curve& first, const Curve& second,
                                      const Ellipse2& reference) {
  BoundaryComparison c;
  c.relative_hausdorff =
      hausdorff_distance(normalize(first, reference), normalize(second, reference));
  c.area_first = polygon_area(first);
  c.area_second = polygon_area(second);
  c.area_overlap = overlap_area(first, second);
  const double ref_area = reference.area();
  c.relative_area_first = c.area_first / ref_area;
  c.relative_area_second = c.area_second / ref_area;
  c.relative_area_overlap = c.area_overlap / ref_area;
  return c;
}

}  // namespace escape
