#pragma once
// The nonlinear boundary of transit orbits on a section at fixed initial energy, by
// bisection along rays (Zhong & Ross, section 4.3; Zhong, Virgin & Ross 2018), for a model
// of any number N >= 2 of degrees of freedom.
//
// Rays leave a transit point (by default the centre of the linear trace, an ellipsoid in the
// n = 2N - 2 free coordinates of the section) in its normalized coordinates, where the linear
// trace is the unit sphere: x(u, r) = c + r E u with |u| = 1, so r = 1 is the linear trace
// along every ray and the tolerance is relative to its size. The frame of u
// (transit_boundary.hpp, DirectionFrame) is the problem's (transit_problem.hpp):
//   planar (2 DOF, a section plane)  E = shape^(-1/2) (kSymmetric), the rays at angles
//                                    2 pi k / rays, u = (cos theta, sin theta) (see
//                                    boundary_comparison.hpp);
//   any other                        E = axes diag(semi_axes) (kPrincipal), the directions
//                                    sphere_directions(n, rays) (hyper_ellipsoid.hpp): Halton
//                                    points through the inverse normal distribution,
//                                    normalized; the same as the trace's own samples, so a
//                                    nonlinear point and its linear counterpart share u.
// Along each ray a transit / non-transit bracket is found near r = initial_radius and
// narrowed to `tolerance` in r. Energetically forbidden points count as outside. Rays run in
// parallel threads.
//
// Two ways to narrow the bracket (BisectionOptions::search):
//   kSecant (default): a safeguarded one-sided secant on the neck classifier's transit
//     indicator +-exp(-lambda T_exit) (neck_classifier.hpp), which near the boundary is
//     proportional to the distance from it, with a different slope on each side; the
//     secant uses the two latest points of the side nearest the boundary, falls back to
//     bisection when the bracket stops halving, and ends with a probe on the far side so
//     that the final bracket is a true transit / non-transit pair of width <= tolerance.
//     About 10 integrations per boundary point instead of about 35.
//   kBisection: plain bisection of a bracket grown from r = initial_radius by `expansion`
//     (the paper's method, kept as the reference).
// An undecided orbit (still in the neck at the time limit) fails its ray, unless
// `undecided_retries` > 0: then it is classified again with the time limit multiplied by 4,
// up to that many times. Off by default: with the default limit 60 / lambda an orbit is
// undecided only within ~exp(-60) of the boundary, and a shorter limit is the caller's
// explicit choice (e.g. `escape boundary --time-limit`). Orbits are classified by a neck
// classifier whose bounding sections contain the section (TransitProblem::neck), unless the
// options give the neck.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "escape/core/ellipse.hpp"
#include "escape/core/progress.hpp"
#include "escape/manifolds/neck_classifier.hpp"
#include "escape/manifolds/transit_boundary.hpp"
#include "escape/manifolds/transit_problem.hpp"

namespace escape {

enum class BoundarySearch { kSecant, kBisection };

std::string to_string(BoundarySearch search);

struct BisectionOptions {
  int rays = 128;
  double tolerance = 1e-10;  // in units of the reference ellipse (relative to its size)
  double initial_radius = 1.0;
  double expansion = 1.5;  // bracket growth factor when r = initial_radius still transits
  int max_expansions = 30;
  int threads = 0;  // 0: all hardware threads
  BoundarySearch search = BoundarySearch::kSecant;
  // kSecant: the first bracket is [r0 - d, r0] or [r0, r0 + d] with d = bracket_step * r0,
  // the step doubling until the bracket holds (at most max_expansions times).
  double bracket_step = 0.05;
  int undecided_retries = 0;  // re-classifications with a 4x longer time limit
  // Transit point to start from; default the reference ellipse's centre.
  std::optional<Eigen::Vector2d> center;
  // The neck: neck.half_width > 0 sets it; 0, neck_factor x the largest |xi| on the linear
  // trace (TransitProblem::neck). neck.time_limit 0: 60 / lambda.
  NeckOptions neck = NeckOptions{0.0, 0.0, NeckOptions::DefaultFlow()};
  double neck_factor = TransitProblem::kNeckWidthFactor;
  // Called after each ray (progress.hpp).
  ProgressCallback progress;

  bool IsValid(std::string* error) const;
};

// Per ray, beside its BoundaryPoint: the final bracket width (reference units) and the
// orbits that stayed undecided or were retried.
struct BisectionRay {
  double bracket = 0.0;
  int undecided = 0;  // orbits still undecided after all retries (then the ray failed)
  int retries = 0;    // re-classifications of undecided orbits with a longer time limit
};

// What is particular to the bisection (the boundary's summary has the counts and times).
struct BisectionDetails {
  BoundarySearch search = BoundarySearch::kSecant;
  std::vector<BisectionRay> rays;  // one per point of the boundary
  double neck_half_width = 0.0;
  double time_limit = 0.0;
};

// The summary of a bisection boundary in one line (its message).
std::string bisection_report(const BoundarySummary& summary, BoundarySearch search);

// One ray of the boundary: its point (ok = false with the reason where the ray failed) and
// its bracket, undecided orbits and retries.
struct BisectionRayPoint {
  BoundaryPoint point;
  BisectionRay ray;
};

// The search along one ray of any direction, set up once for a problem (the neck classifier
// and the classification of the start point): what bisection_boundary runs on its rays, for
// callers that need the boundary in directions of their own (e.g. linear_error.hpp).
// `options.rays` is checked but not used. The problem must outlive the search. solve() may be
// called from several threads at once.
class BisectionRaySearch {
 public:
  // Throws as bisection_boundary does.
  explicit BisectionRaySearch(const TransitProblem& problem, const BisectionOptions& options = {});
  ~BisectionRaySearch();
  BisectionRaySearch(BisectionRaySearch&&) noexcept;
  BisectionRaySearch& operator=(BisectionRaySearch&&) noexcept;

  // The boundary point on the ray of unit direction u (in the frame of the problem's rays,
  // from options.center or the trace's centre). A ray that fails (an undecided orbit, no
  // non-transit point) is reported in the point, not thrown; a direction of the wrong size,
  // not finite or of zero length throws std::invalid_argument (a direction not of unit length
  // is normalized). With 2 free coordinates the point's angle is that of u, in [0, 2 pi).
  BisectionRayPoint solve(const Eigen::VectorXd& direction) const;
  // The same at u = (cos angle, sin angle), for a section of 2 free coordinates; a non-finite
  // angle or another dimension throws std::invalid_argument.
  BisectionRayPoint solve(double angle) const;

  int dimension() const;  // of the directions: the section's free coordinates, 2N - 2
  DirectionFrame frame() const;
  const BisectionOptions& options() const;
  double neck_half_width() const;
  double time_limit() const;
  // What classifying the start point cost (integrations, retries of undecided orbits).
  int start_integrations() const;
  int start_retries() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One ray: BisectionRaySearch(problem, options).solve(angle).
BisectionRayPoint bisection_ray(const TransitProblem& problem, double angle,
                                const BisectionOptions& options = {});

// The boundary (method kBisection, details in `bisection`). Throws std::invalid_argument for
// invalid options (options.center is a planar problem's section point, refused for another), an
// empty linear trace (no reference), a neck that does not contain the section, or a start
// point that is not a transit (the message says what it is instead).
TransitBoundary bisection_boundary(const TransitProblem& problem,
                                   const BisectionOptions& options = {});

}  // namespace escape
