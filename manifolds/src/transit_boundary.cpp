#include "escape/manifolds/transit_boundary.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "escape/core/format.hpp"
#include "escape/manifolds/transit_problem.hpp"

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

Curve TransitBoundary::ordered_curve() const {
  std::vector<const BoundaryPoint*> found;
  for (const BoundaryPoint& p : points) {
    if (p.ok) found.push_back(&p);
  }
  std::stable_sort(found.begin(), found.end(), [](const BoundaryPoint* a, const BoundaryPoint* b) {
    return a->angle < b->angle;
  });
  Curve out;
  for (const BoundaryPoint* p : found) out.emplace_back(p->point[0], p->point[1]);
  return out;
}

std::vector<double> TransitBoundary::radii() const {
  std::vector<double> out;
  for (const BoundaryPoint& p : points) {
    if (p.ok) out.push_back(p.radius);
  }
  return out;
}

std::string TransitBoundary::first_failure() const {
  for (const BoundaryPoint& p : points) {
    if (!p.ok) return p.failure;
  }
  return {};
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
  boundary->reference = reference;
  for (BoundaryPoint& p : boundary->points) {
    if (p.ok) place_on_ray(reference, &p);
  }
}

TransitBoundary linear_boundary(const TransitProblem& problem, int points) {
  if (points < 3) {
    throw std::invalid_argument("linear_boundary: need at least 3 points, got " +
                                format_number(points));
  }
  const auto start = std::chrono::steady_clock::now();
  const SectionTrace trace = problem.linear_trace(points);
  TransitBoundary b;
  b.method = BoundaryMethod::kLinear;
  if (trace.empty) {
    b.stop = BoundaryStop::kEmpty;
    b.message = trace.reason;
  } else {
    b.stop = BoundaryStop::kComplete;
    b.message = "the linear trace: an ellipse";
    b.reference = trace.ellipse;
    for (std::size_t k = 0; k < trace.points.size(); ++k) {
      BoundaryPoint p;
      p.ok = true;
      p.point = trace.points[k];
      p.state = problem.saddle().state() + trace.states[k];
      place_on_ray(b.reference, &p);
      b.points.push_back(std::move(p));
    }
  }
  b.cost.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return b;
}

}  // namespace escape
