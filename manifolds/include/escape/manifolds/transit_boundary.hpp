#pragma once
// TransitBoundary: the boundary of transit orbits of energy h on a section, as every method
// returns it. The methods answer one question (transit_problem.hpp) in different ways:
//   kLinear     the trace of the linear tube / ellipsoid (linear_boundary below);
//   kBisection  bisection along rays with the neck classifier (bisection_boundary.hpp);
//   kManifold   the stable manifold of the damped saddle, shot and continued
//               (stable_manifold_boundary.hpp);
//   kEllipsoid  the nonlinear transition ellipsoid cut by the section, meridian by meridian
//               (nonlinear_transition_ellipsoid.hpp).
// Each point has its direction from the reference centre (the linear trace's ellipse, in its
// normalized coordinates where the trace is the unit sphere), its coordinates on the section
// and its full state; what is particular to a method (brackets, shots, meridians) is in that
// method's details.

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "escape/core/ellipse.hpp"
#include "escape/core/types.hpp"
#include "escape/manifolds/boundary_comparison.hpp"

namespace escape {

class TransitProblem;

enum class BoundaryMethod { kLinear, kBisection, kManifold, kEllipsoid };

std::string to_string(BoundaryMethod method);
// "linear", "bisection", "manifold", "ellipsoid"; throws std::invalid_argument otherwise.
BoundaryMethod parse_boundary_method(const std::string& text);

// Why a boundary computation stopped.
enum class BoundaryStop {
  kComplete,         // every point was found
  kPartial,          // some points failed (each says why)
  kEmpty,            // the boundary does not reach the section: no transit through it
  kNoStart,          // no start point was found (no transit centre, no point of W^s)
  kTraceIncomplete,  // the manifold's trace did not close (see the method's details)
};

std::string to_string(BoundaryStop stop);

struct BoundaryPoint {
  bool ok = false;
  std::string failure;          // why there is no point
  Eigen::VectorXd direction;    // unit, in normalized coordinates
  double angle = 0.0;           // of direction (2 free coordinates)
  Eigen::VectorXd point;        // free coordinates on the section
  State state = State::Zero();  // the full state of the point
  double radius = 0.0;          // distance from the centre, normalized
  long integrations = 0;        // flights spent on this point
};

struct BoundaryCost {
  long integrations = 0;       // flights of the full (or variational) equations
  long newton_iterations = 0;  // of the method's corrections, where it has them
  double wall_seconds = 0.0;
  double cpu_seconds = 0.0;  // CPU time of the whole process during the call (all threads)
  int threads = 1;
};

struct BisectionDetails;
struct ManifoldDetails;
struct EllipsoidDetails;

struct TransitBoundary {
  BoundaryMethod method = BoundaryMethod::kLinear;
  BoundaryStop stop = BoundaryStop::kEmpty;
  std::string message;     // the stop, in words
  double tolerance = 0.0;  // relative to the reference (0 for the linear trace)
  Ellipse2 reference;      // of the directions and radii
  std::vector<BoundaryPoint> points;
  BoundaryCost cost;
  // What is particular to the method that made the boundary (the others are null).
  std::shared_ptr<const BisectionDetails> bisection;
  std::shared_ptr<const ManifoldDetails> manifold;
  std::shared_ptr<const EllipsoidDetails> ellipsoid;

  int points_ok() const;
  // The boundary is a closed curve: every point was found.
  bool closed() const { return stop == BoundaryStop::kComplete; }
  // The points found, in order, as a curve in the 2 free coordinates of a 2-DOF section.
  Curve curve() const;
  // The same sorted by their angle about the reference centre (for a method whose points
  // are not on equally spaced rays, e.g. the ellipsoid's meridians).
  Curve ordered_curve() const;
  // Their radii in normalized coordinates, in order (for ray_area).
  std::vector<double> radii() const;
  // The first failed point's reason ("" when none failed).
  std::string first_failure() const;
};

// A found point's direction, angle and radius from the centre of `reference`, in its
// normalized coordinates.
void place_on_ray(const Ellipse2& reference, BoundaryPoint* point);
// The same for every found point of a boundary, which then has `reference` as its own.
void place_on_rays(TransitBoundary* boundary, const Ellipse2& reference);

// The linear trace as a boundary: the `points` samples of the trace (LinearTransitionBoundary
// ::trace, as `escape transition` prints them), equally spaced in angle about the reference
// centre from its major axis, so not on the rays 2 pi k / points of the other methods
// (kEmpty with the reason when the section is not reached). Throws std::invalid_argument
// for points < 3.
TransitBoundary linear_boundary(const TransitProblem& problem, int points);

}  // namespace escape
