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
