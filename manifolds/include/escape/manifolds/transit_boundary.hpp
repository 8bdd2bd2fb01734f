#pragma once
// TransitBoundary: the boundary of transit orbits of energy h on a section, as every method
// returns it, for a model of any number N >= 2 of degrees of freedom (n = 2N - 2 free
// coordinates on the section). The methods answer one question (transit_problem.hpp) in
// different ways:
//   kLinear     the trace of the linear tube / ellipsoid (linear_boundary below);
//   kBisection  bisection along rays with the neck classifier (bisection_boundary.hpp);
//   kManifold   the stable manifold of the damped saddle, shot and continued
//               (stable_manifold_boundary.hpp, stable_manifold_shooting.hpp);
//   kEllipsoid  the nonlinear transition ellipsoid cut by the section, meridian by meridian
//               (nonlinear_transition_ellipsoid.hpp).
// Each point has its direction u from the reference centre c (the linear trace's ellipsoid) in
// normalized coordinates where the trace is the unit sphere (x = c + radius E u, E of the
// boundary's DirectionFrame), its n free coordinates x on the section and its full state;
// what is particular to a method (brackets, shots, meridians) is in that method's details.

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "escape/core/ellipse.hpp"
#include "escape/core/hyper_ellipsoid.hpp"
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
  std::string failure;        // why there is no point
  Eigen::VectorXd direction;  // unit, in the reference's normalized coordinates
  // 2 free coordinates: the angle of direction in [0, 2 pi), as the method placed its ray
  // (the ray's own angle; atan2 of direction where the point was placed afterwards); 0 for
  // more free coordinates, whose directions have no angle.
  double angle = 0.0;
  Eigen::VectorXd point;  // the n free coordinates on the section
  Eigen::VectorXd state;  // the full state of the point (2N coordinates)
  double radius = 0.0;    // distance from the centre, normalized (the linear trace: 1)
  long integrations = 0;  // flights spent on this point
};

// What a boundary computation cost and how it ended, for every method and dimension.
struct BoundarySummary {
  int rays = 0;     // points asked for (rays, directions, meridians or trace samples)
  int rays_ok = 0;  // points found
  int rays_failed = 0;
  long integrations = 0;       // flights of the full (or variational) equations, all included
  long newton_iterations = 0;  // of the method's corrections, where it has them
  int undecided = 0;           // bisection: orbits still in the neck at the time limit
  int retries = 0;             // bisection: re-classifications with a longer time limit
  int threads = 1;
  double tolerance = 0.0;  // the method's, relative to the reference (0 for the linear trace)
  double wall_seconds = 0.0;
  double cpu_seconds = 0.0;  // CPU time of the whole process during the call (all threads)
};

// The normalized coordinates u of a boundary's directions, x = c + r E u, where the linear
// trace (c, shape = E^-T E^-1) is the unit sphere. They differ by a rotation (the axes):
//   kPrincipal  E = axes diag(semi_axes): the N-DOF methods' sphere_directions;
//   kSymmetric  E = shape^(-1/2): the 2-DOF methods' rays at angle theta, u = (cos, sin).
enum class DirectionFrame { kPrincipal, kSymmetric };

struct BisectionDetails;
struct ManifoldDetails;
struct ManifoldShootingDetails;
struct EllipsoidDetails;

struct TransitBoundary {
  BoundaryMethod method = BoundaryMethod::kLinear;
  BoundaryStop stop = BoundaryStop::kEmpty;
  std::string message;  // the stop, in words
  // The linear trace's ellipsoid, of the directions and radii (empty when the trace is).
  HyperEllipsoid reference;
  DirectionFrame frame = DirectionFrame::kPrincipal;
  std::vector<BoundaryPoint> points;
  BoundarySummary summary;
  // What is particular to the method that made the boundary (the others are null).
  std::shared_ptr<const BisectionDetails> bisection;
  // The stable-manifold method: the closed-curve continuation on a planar problem, the
  // shooting along directions (stable_manifold_shooting.hpp) on any other.
  std::shared_ptr<const ManifoldDetails> manifold;
  std::shared_ptr<const ManifoldShootingDetails> manifold_shooting;
  std::shared_ptr<const EllipsoidDetails> ellipsoid;

  int points_ok() const;
  // The boundary is a closed curve: every point was found.
  bool closed() const { return stop == BoundaryStop::kComplete; }
  // The points found, in order, as a curve in the 2 free coordinates of a 2-DOF section.
  Curve curve() const;
  // The same sorted by their angle about the reference centre (for a method whose points
  // are not on equally spaced rays, e.g. the ellipsoid's meridians).
  Curve ordered_curve() const;
  // The found points in the order of ordered_curve (the order of `points` otherwise).
  std::vector<const BoundaryPoint*> ordered_points() const;
  // Their radii in normalized coordinates, in order (for ray_area).
  std::vector<double> radii() const;
  // The reference as the ellipse of a 2-DOF section (its centre and shape); throws
  // std::logic_error for another dimension.
  Ellipse2 reference_ellipse() const;
  // The linear trace's point of direction u: c + E u.
  Eigen::VectorXd linear_point(const Eigen::VectorXd& direction) const;
  // The first failed point's reason ("" when none failed).
  std::string first_failure() const;
};

// Throws std::runtime_error unless at least `needed` points were found (a curve needs 3 for its
// polygons), naming the method, the count, how the method stopped and the first failed point:
// its ray's angle on a section with 2 free coordinates, its direction's index otherwise.
void require_found_points(const TransitBoundary& boundary, int needed);

// A found point's direction, angle and radius from the centre of `reference`, in its
// normalized coordinates.
void place_on_ray(const Ellipse2& reference, BoundaryPoint* point);
// The same for every found point of a boundary, which then has `reference` as its own (and
// frame kSymmetric).
void place_on_rays(TransitBoundary* boundary, const Ellipse2& reference);
// A 2-DOF trace's ellipse as an ellipsoid of 2 free coordinates: the same centre and shape,
// its semi-axes (major, minor) and their unit vectors (the major axis at ellipse.angle()).
HyperEllipsoid hyper_ellipsoid_of(const Ellipse2& ellipse);
// Back: an ellipsoid of 2 free coordinates as the ellipse of the same centre and shape (bit
// for bit the ellipse hyper_ellipsoid_of was given). Throws std::invalid_argument for another
// dimension.
Ellipse2 ellipse_of(const HyperEllipsoid& ellipsoid);
// A 2-DOF reference as a boundary's: the ellipse as an ellipsoid of 2 free coordinates, and
// frame kSymmetric.
void set_reference(TransitBoundary* boundary, const Ellipse2& reference);

// The linear trace as a boundary of `points` points (kEmpty with the reason when the section
// is not reached). A planar problem (transit_problem.hpp): the samples of the trace
// (LinearTransitionBoundary::trace, as `escape transition` prints them), equally spaced in
// angle about the reference centre from its major axis, so not on the rays 2 pi k / points of
// the other methods; throws std::invalid_argument for points < 3. Otherwise: the trace at
// the rays' directions sphere_directions(n, points) (radius 1), so that they pair with the
// N-DOF methods' points; throws std::invalid_argument for points < 1.
TransitBoundary linear_boundary(const TransitProblem& problem, int points);

}  // namespace escape
