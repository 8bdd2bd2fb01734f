#include "escape/manifolds/transit_boundary.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "escape/core/format.hpp"
#include "escape/manifolds/stable_manifold_boundary.hpp"
#include "escape/manifolds/transit_problem.hpp"
#include "planar_transit.hpp"

namespace escape {

std::string to_string(BoundaryMethod method) {
  switch (method) {
    case BoundaryMethod::kLinear:
      return "linear";
    case BoundaryMethod::kBisection:
      return "bisection";
    case BoundaryMethod::kManifold:
      return "manifold";
    case BoundaryMethod::kEllipsoid:
      return "ellipsoid";
  }
  return "unknown";
}

BoundaryMethod parse_boundary_method(const std::string& text) {
  for (BoundaryMethod method : {BoundaryMethod::kBisection, BoundaryMethod::kManifold,
                                BoundaryMethod::kEllipsoid, BoundaryMethod::kLinear}) {
    if (text == to_string(method)) return method;
  }
  throw std::invalid_argument("boundary method '" + text +
                              "' is not one of: bisection, manifold, ellipsoid, linear");
}

std::string to_string(BoundaryStop stop) {
  switch (stop) {
    case BoundaryStop::kComplete:
      return "complete";
    case BoundaryStop::kPartial:
      return "partial";
    case BoundaryStop::kEmpty:
      return "empty";
    case BoundaryStop::kNoStart:
      return "no start";
    case BoundaryStop::kTraceIncomplete:
      return "trace incomplete";
  }
  return "unknown";
}

int TransitBoundary::points_ok() const {
  return static_cast<int>(
      std::count_if(points.begin(), points.end(), [](const BoundaryPoint& p) { return p.ok; }));
}

Curve TransitBoundary::curve() const {
  Curve out;
  for (const BoundaryPoint& p : points) {
    if (!p.ok) continue;
    if (p.point.size() != 2) {
      throw std::logic_error("TransitBoundary::curve: the section has " +
                             format_number(static_cast<long>(p.point.size())) +
                             " free coordinates, a curve needs 2");
    }
    out.emplace_back(p.point[0], p.point[1]);
  }
  return out;
}

std::vector<const BoundaryPoint*> TransitBoundary::ordered_points() const {
  std::vector<const BoundaryPoint*> found;
  for (const BoundaryPoint& p : points) {
    if (p.ok) found.push_back(&p);
  }
  std::stable_sort(found.begin(), found.end(), [](const BoundaryPoint* a, const BoundaryPoint* b) {
    return a->angle < b->angle;
  });
  return found;
}

Curve TransitBoundary::ordered_curve() const {
  Curve out;
  for (const BoundaryPoint* p : ordered_points()) out.emplace_back(p->point[0], p->point[1]);
  return out;
}

std::vector<double> TransitBoundary::radii() const {
  std::vector<double> out;
  for (const BoundaryPoint& p : points) {
    if (p.ok) out.push_back(p.radius);
  }
  return out;
}

void require_found_points(const TransitBoundary& b, int needed) {
  const int ok = b.points_ok();
  if (ok >= needed) return;
  std::string message = to_string(b.method) + " found only " + format_number(ok) + " of " +
                        format_number(static_cast<long>(b.points.size())) + " boundary points";
  if (b.stop != BoundaryStop::kComplete && b.stop != BoundaryStop::kPartial) {
    message += " (" + (b.manifold ? b.manifold->summary.trace_message : b.message) + ")";
  }
  const bool angles = b.reference.dimension() == 2;
  for (std::size_t k = 0; k < b.points.size(); ++k) {
    const BoundaryPoint& p = b.points[k];
    if (p.ok) continue;
    message += "; first failure (" +
               (angles ? "ray at angle " + format_number(p.angle)
                       : "direction " + format_number(static_cast<long>(k))) +
               "): " + p.failure;
    break;
  }
  throw std::runtime_error(message);
}

std::string TransitBoundary::first_failure() const {
  for (const BoundaryPoint& p : points) {
    if (!p.ok) return p.failure;
  }
  return {};
}

Ellipse2 TransitBoundary::reference_ellipse() const {
  if (reference.dimension() != 2) {
    throw std::logic_error("TransitBoundary::reference_ellipse: the reference has " +
                           format_number(static_cast<long>(reference.dimension())) +
                           " free coordinates, an ellipse 2");
  }
  return ellipse_of(reference);
}

Ellipse2 ellipse_of(const HyperEllipsoid& ellipsoid) {
  if (ellipsoid.dimension() != 2) {
    throw std::invalid_argument("ellipse_of: an ellipse has 2 coordinates, this ellipsoid " +
                                format_number(static_cast<long>(ellipsoid.dimension())));
  }
  Ellipse2 out;
  out.center = ellipsoid.center;
  out.shape = ellipsoid.shape;
  return out;
}

Eigen::VectorXd TransitBoundary::linear_point(const Eigen::VectorXd& direction) const {
  if (frame == DirectionFrame::kPrincipal) {
    return reference.center + reference.axes * reference.semi_axes.asDiagonal() * direction;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(reference.shape);
  return reference.center + eig.operatorInverseSqrt() * direction;
}

HyperEllipsoid hyper_ellipsoid_of(const Ellipse2& ellipse) {
  HyperEllipsoid e;
  e.center = ellipse.center;
  e.shape = ellipse.shape;
  e.semi_axes = ellipse.semi_axes();
  const double a = ellipse.angle();
  e.axes = Eigen::Matrix2d{{std::cos(a), -std::sin(a)}, {std::sin(a), std::cos(a)}};
  return e;
}

void set_reference(TransitBoundary* boundary, const Ellipse2& reference) {
  boundary->reference = hyper_ellipsoid_of(reference);
  boundary->frame = DirectionFrame::kSymmetric;
}

void place_on_ray(const Ellipse2& reference, BoundaryPoint* point) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(reference.shape);
  const Eigen::Vector2d w =
      eig.operatorSqrt() * (Eigen::Vector2d(point->point[0], point->point[1]) - reference.center);
  point->radius = w.norm();
  point->angle = std::atan2(w[1], w[0]);
  if (point->angle < 0.0) point->angle += 2.0 * std::numbers::pi;
  point->direction = point->radius > 0.0 ? Eigen::VectorXd(w / point->radius)
                                         : Eigen::VectorXd(Eigen::Vector2d::Zero());
}

void place_on_rays(TransitBoundary* boundary, const Ellipse2& reference) {
  set_reference(boundary, reference);
  for (BoundaryPoint& p : boundary->points) {
    if (p.ok) place_on_ray(reference, &p);
  }
}

namespace {

TransitBoundary planar_linear_boundary(const PlanarTransit& problem, int points) {
  if (points < 3) {
    throw std::invalid_argument("linear_boundary: need at least 3 points, got " +
                                format_number(points));
  }
  const auto start = std::chrono::steady_clock::now();
  const TwoDofSectionTrace trace = problem.linear_trace(points);
  TransitBoundary b;
  b.method = BoundaryMethod::kLinear;
  b.summary.rays = points;
  if (trace.empty) {
    b.stop = BoundaryStop::kEmpty;
    b.message = trace.reason;
  } else {
    b.stop = BoundaryStop::kComplete;
    b.message = "the linear trace: an ellipse";
    set_reference(&b, trace.ellipse);
    for (std::size_t k = 0; k < trace.points.size(); ++k) {
      BoundaryPoint p;
      p.ok = true;
      p.point = trace.points[k];
      p.state = problem.saddle().state() + trace.states[k];
      place_on_ray(trace.ellipse, &p);
      b.points.push_back(std::move(p));
    }
  }
  b.summary.rays_ok = b.points_ok();
  b.summary.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return b;
}

TransitBoundary general_linear_boundary(const TransitProblem& problem, int rays) {
  if (rays < 1) {
    throw std::invalid_argument("linear_boundary (N DOF): need at least 1 direction, got " +
                                format_number(rays));
  }
  const auto start = std::chrono::steady_clock::now();
  TransitBoundary b;
  b.method = BoundaryMethod::kLinear;
  b.summary.rays = rays;
  const SectionTrace& trace = problem.linear_trace();
  if (trace.empty) {
    b.stop = BoundaryStop::kEmpty;
    b.message = trace.reason;
    return b;
  }
  b.reference = trace.ellipsoid;
  b.frame = DirectionFrame::kPrincipal;
  for (const Eigen::VectorXd& u : sphere_directions(trace.ellipsoid.dimension(), rays)) {
    BoundaryPoint p;
    p.ok = true;
    p.direction = u;
    p.radius = 1.0;
    p.point = b.linear_point(u);
    p.state = problem.saddle().state() + trace.displacement(p.point);
    b.points.push_back(std::move(p));
  }
  b.stop = BoundaryStop::kComplete;
  b.message = "the linear trace at " + format_number(rays) + " directions";
  b.summary.rays_ok = rays;
  b.summary.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return b;
}

}  // namespace

TransitBoundary linear_boundary(const TransitProblem& problem, int points) {
  if (const PlanarTransit* planar = detail::planar_form(problem))
    return planar_linear_boundary(*planar, points);
  return general_linear_boundary(problem, points);
}

}  // namespace escape
