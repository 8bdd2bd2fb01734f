#pragma once
// The worst-case error of the linear picture on a section: the points of the nonlinear
// transit boundary farthest from and nearest to the linear trace, located between the rays,
// for a model of any number N >= 2 of degrees of freedom (n = 2N - 2 free coordinates).
//
// In the trace's normalized coordinates w = E^-1 (x - c) the linear trace is the unit sphere
// S^(n-1) (the unit circle for N = 2), and the boundary point on the ray of direction u lies
// at radius r(u), so its distance from the trace is |r(u) - 1| (the nearest point of a sphere
// is on the same ray). The largest of these is the directed Hausdorff distance from the
// boundary to the trace; a sampled boundary only bounds it from below, by its rays.
//
// r(u) in any direction is one ray of the bisection search (BisectionRaySearch,
// bisection_boundary.hpp): the nonlinear truth, to its tolerance in r, whatever method made the
// samples (bisection, the stable manifold, the nonlinear ellipsoid).
//
// Global, then local. The samples (the boundary's own rays, already paid for) are the
// global phase, with bisection rays added where the directions leave gaps wider than
// max_spacing (failed rays, the uneven meridians of the nonlinear ellipsoid, a coarse
// boundary). Between two rays h apart a curve with |r''| <= M exceeds the larger of its two
// samples by at most M h^2 / 8, so a sampled local maximum of |r - 1| lower than the best
// sample by more than that cannot hold the global one. The candidates are the local extrema
// of |r - 1| among the samples' neighbours within `margin` of the best one, margin =
// 2 max(M h^2 / 8) over the samples (M from their second divided differences, hence the
// factor 2). Each candidate is polished by NLopt's LN_BOBYQA (a bound-constrained quadratic
// model, derivative-free: a ray gives r, not its gradient), from the sample, inside its
// neighbourhood:
//   farthest  maximize |r - 1| until the step in the angles is below angle_tolerance;
//   nearest   where r - 1 changes sign between two neighbours the boundary crosses the
//             trace: minimize (r - 1)^2 (smooth at the crossing, where |r - 1| has a kink)
//             from the secant estimate between them, until |r - 1| <= the ray tolerance (or
//             the angle tolerance); without a crossing, minimize |r - 1| as above.
// At a smooth maximum an error d in the angle changes r by |r''| d^2 / 2 only, so r is
// found to the ray tolerance long before the angle is; at a crossing the angle is found to
// (ray tolerance) / |r'|. Each objective evaluation is one ray solve (about 10 flights).
//
// The two shapes of the direction space, one algorithm:
//   n = 2 (the circle): the rays by their angle theta; neighbours are the two adjacent rays;
//     gaps wider than max_spacing get equally spaced rays; the search is over theta in the
//     bracket of the two neighbour rays.
//   n > 2 (the sphere S^(n-1)): neighbours are the k = 2n nearest samples by angle (arc
//     length on the sphere); gaps are found against a dense set of probe directions
//     (sphere_directions, 8 per sample, at least 1024): a probe farther than max_spacing / 2
//     from every ray gets a ray of its own; the search is over n - 1 angles t of geodesic
//     normal coordinates centred on the candidate, u(t) = cos|t| u0 + sin|t| T t / |t| (T an
//     orthonormal basis of the tangent space at u0: the chart has no pole near the search),
//     in the box |t_i| <= rho, rho = the angle to the candidate's n-th nearest neighbour; a
//     crossing is searched along the great circle between its two samples, by one angle.

#include <Eigen/Core>
#include <numbers>
#include <optional>
#include <string>

#include "escape/manifolds/bisection_boundary.hpp"
#include "escape/manifolds/transit_boundary.hpp"
#include "escape/manifolds/transit_problem.hpp"

namespace escape {

// How the search for one extremum stopped.
enum class ExtremumStop {
  kAngleTolerance,    // NLopt: the step in the angles fell below angle_tolerance
  kOnTheTrace,        // nearest: |r - 1| <= the ray tolerance, the boundary meets the trace
  kConverged,         // NLopt's generic success
  kBracketResolved,   // the samples' bracket is already narrower than angle_tolerance
  kMaxEvaluations,    // max_evaluations ray solves without converging
  kRoundoffLimited,   // NLopt: round-off (here: the rays' noise) stopped the progress
  kRayFailed,         // a ray solve failed (the message gives its reason); best point kept
  kOptimizerFailure,  // NLopt failed otherwise (the message says how)
};

// "angle tolerance", "on the trace", "converged", "bracket resolved",
// "max evaluations", "roundoff limited", "ray failed", "optimizer failure".
std::string to_string(ExtremumStop stop);
// The stops that locate the extremum to the stated tolerances.
bool converged(ExtremumStop stop);

struct LinearErrorOptions {
  // The widest gap of the global phase on the circle, and on a sphere S^(n-1), n > 2 (the
  // angle between neighbouring directions that 128 quasi-uniform rays on S^3 keep).
  static constexpr double kCircleMaxSpacing = 2.0 * std::numbers::pi / 32.0;
  static constexpr double kSphereMaxSpacing = 1.0;

  // The ray search: its tolerance is the tolerance in r, its neck and time limit those of
  // the rays; `threads` run the local searches in parallel (0: all hardware threads).
  // `rays` is not used; `center` must be unset (the distance is measured from the trace
  // along rays from its own centre).
  BisectionOptions bisection;
  double angle_tolerance = 1e-6;  // radians, NLopt's xtol_abs (each angle)
  // The widest gap between the rays of the global phase (radians, the angle between
  // neighbouring directions): wider gaps between the samples get bisection rays. Unset:
  // kCircleMaxSpacing for n = 2, kSphereMaxSpacing for n > 2; pi or more: the samples alone.
  std::optional<double> max_spacing;
  int max_evaluations = 40;  // ray solves per local search
  int max_candidates = 3;    // brackets searched per extremum, the best samples first

  bool IsValid(std::string* error) const;
};

struct LinearErrorExtremum {
  bool found = false;  // some ray of the search succeeded (point, distances below are set)
  // The boundary point: direction (and for n = 2 its angle), radius r (normalized), section
  // coordinates and state, from the bisection ray in that direction.
  BoundaryPoint point;
  double distance = 0.0;         // |r - 1|: from the linear trace, in units of its size
  double signed_distance = 0.0;  // r - 1: > 0 outside the linear trace, < 0 inside
  // From the trace in section coordinates: to its nearest point for n = 2, along the ray
  // (|r - 1| |E u|, the radial error of linear_comparison.hpp) for n > 2.
  double section_distance = 0.0;
  double sampled_distance = 0.0;  // |r - 1| of the global phase's best ray
  Eigen::VectorXd sampled_direction;
  double sampled_angle = 0.0;  // n = 2: the angle of sampled_direction
  // n = 2: the bracket of the winning search, by angle (unwrapped: lower may be < 0).
  double lower = 0.0;
  double upper = 0.0;
  // n > 2: the bound rho of the winning search's angles (radians).
  double neighbourhood = 0.0;
  int candidates = 0;   // brackets searched
  int evaluations = 0;  // ray solves, all candidates
  long integrations = 0;
  ExtremumStop stop = ExtremumStop::kRayFailed;
  std::string message;  // the stop in words; a failed search's reason

  bool converged() const { return escape::converged(stop); }
};

struct LinearErrorSummary {
  LinearErrorExtremum farthest;
  LinearErrorExtremum nearest;
  std::string algorithm;          // the local optimizer, e.g. "LN_BOBYQA"
  int dimension = 0;              // n: free coordinates of the section (directions on S^(n-1))
  int samples = 0;                // points of the given boundary used as the global phase
  int filled = 0;                 // bisection rays solved to fill its gaps wider than max_spacing
  double max_spacing = 0.0;       // the one used (radians)
  double margin = 0.0;            // of |r - 1| below the best sample that still makes a candidate
  double radius_tolerance = 0.0;  // the rays' tolerance in r
  double angle_tolerance = 0.0;
  int evaluations = 0;  // ray solves: the gaps' and both extrema's
  long integrations = 0;
  double wall_seconds = 0.0;
  double cpu_seconds = 0.0;  // of the whole process during the call (all threads)
  int threads = 1;

  bool converged() const { return farthest.converged() && nearest.converged(); }
  // The farthest point's stop, or the nearest's when only that one did not converge.
  ExtremumStop stop() const;
  std::string BriefReport() const;
};

// Locates the farthest and nearest points of the problem's nonlinear boundary from its
// linear trace, seeded by the found points of `samples` (any method's boundary of this
// problem, e.g. bisection_boundary(problem)): their directions and radii are taken from
// their section coordinates against the problem's linear trace (a planar problem's
// reference ellipse in its symmetric frame, angles as its rays have them; otherwise the
// trace ellipsoid in its principal frame, directions as its rays have them).
// Throws std::invalid_argument for invalid options, fewer than 3 found points (n + 1 for
// n > 2), or a problem whose bisection cannot start (as the ray search).
LinearErrorSummary locate_linear_error(const TransitProblem& problem,
                                       const TransitBoundary& samples,
                                       const LinearErrorOptions& options = {});

}  // namespace escape
