#pragma once
// The boundary of transit orbits of initial energy h on a section, computed as the stable
// manifold W^s of the damped saddle cut by {H = h} and the section (the paper's closing
// suggestion: "the stable manifold of the saddle point, as foliated by energy").
//
// On the parameterization (start_surface kParameterization, the default). K: R^3 -> R^4,
// the parameterization of W^s to order N with its conjugate dynamics R
// (stable_manifold_parameterization.hpp), covers the section's part of W^s where the section
// is near the saddle. There a ray needs no flight: Newton in s in R^3 on
//   K_i(s) = target (the section),  E(K(s)) = h,  angle(w(K(s))) = theta
// with DK exact, continued around the rays from the one nearest the start. The start is the
// last section crossing of the orbit K(phi_R^t(s0)) of the linear trace point s0 of ray 0
// (the flights' "first backward crossing"), and every solution is checked to be its orbit's
// last crossing (the orbit of R by its linear part, the side of the section on K truncated
// at degree 10). A solution is kept where the a-posteriori estimate of the distance of K to
// W^s over a cylinder |s1| <= a, |(s2, s3)| <= b containing it (the forward orbits stay in
// it) is below parameterization_trust x tolerance x the reference's minor semi-axis; the
// other rays are flown as below, from K as the start surface where K is trusted on it (then
// without the refinement), else from the quadratic graph. A system whose vector field cannot
// be recorded as a tape falls back to the flights (summary.parameterization_message).
//
// Shooting. Starting points near the saddle are taken on the linear transition ellipsoid
// L(h) = E^s ∩ {H2 = h} carried forward by the linear flow for a time tau. On L, sphere
// angles (a, b) with the pole normal to the section make the linear trace the latitude
// a = a0. The start point is
//   sigma(b, s) = z* + x + g(x) u1,   x = s exp(A tau) q(a0, b),   q(a0, b) in L(h),
// i.e. the linear trace point of azimuth b on the ellipsoid of energy s^2 h, carried
// forward, lifted by the quadratic term g of W^s as a graph over E^s along the unstable
// eigenvector u1 (start_order = 2; see quadratic_graph in the source). (The scale s plays the role
// of the flight time in a formulation by angles and flight time: it moves the start along the slow
// decay and controls the energy at the section, which the second angle could not: energies at the
// section vary only weakly across one L(h).) Each sigma is integrated backward (nonlinear) until
// its first crossing of the section, at P(b, s); the flight time is fixed by that crossing. The
// boundary is the solution set of the single equation
//   r1(b, s) = E(P) - h = 0                (E = H - H(z*), or H2 in quadratic mode)
// a closed curve in the (b, s) plane, and its image P is the boundary on the section.
// Jacobians are exact, from the variational equations (plus the event-time correction).
//
// Start. The linear predictor (b, s) = (b_lin(0), 1) can be far off in the nonlinear
// problem (on the rotating ball, ~1 rad in b and ~30 % in s), so the start point is found
// in one unknown only: for a fixed azimuth b, r1 is a monotone function of the scale s
// (the energy at the section grows with s), and a safeguarded Newton iteration in s
// converges from s = 1. Azimuths are tried in turn (the linear one first) until one works.
//
// Trace. Pseudo-arclength continuation of r1 = 0 in (b, s): tangent predictor, corrector
// on [r1; t . (y - y_pred)] = 0, step adapted to the Newton iteration count and limited so
// that the image turns by at most 2 pi / trace_points about the reference centre. The
// curve is complete when the unwrapped polar angles of P about the reference centre span
// 2 pi (usually: the image has turned once around). Implemented here rather than with
// continue_branch: each evaluation is one variational shot giving r1, its gradient and the
// image angle together, closure is decided on the image, and the shots are reused below.
//
// Rays. The output is resampled onto N rays of angle theta_k = 2 pi k / N from the
// reference ellipse's centre (as the bisection boundary, to compare vertex by vertex):
// a cubic Hermite predictor in the image angle from the two trace points around theta_k,
// then Newton on
//   r1 = E(P) - h,  r2 = angle(w(P)) - theta_k   (w: normalized reference coordinates).
//
// The start surface is the chart of the stable subspace (manifolds/src/stable_subspace_chart.hpp)
// that the nonlinear transition ellipsoid uses too.
//
// Why this start surface: a sigma is off the true W^s by O(|sigma - z*|^3) (O(^2) with
// start_order = 1), and the backward flight contracts that error by exp(-beta1 T), T the
// flight to the first crossing, while the parametrization only slides along W^s. A tiny sphere
// around the saddle would need very long flights when the focus is weakly damped (its points spread
// at the slow rate delta), and round-off grows like exp(beta2 tau) along the manifold; carrying the
// linear ellipsoid forward keeps every flight near tau. The default tau = 14 / beta1 balances the
// two. A test checks that the curve does not change when the start surface is moved 4 times closer
// to the saddle along the fastest direction (tau -> tau + ln 4 / beta2). With a weakly damped
// focus the start points stay at |x| ~ sqrt(h) however large tau is, and the first crossing
// can come after T << tau (summary.min_flight_time): on the PCR3BP (L1, c_h = 0.05,
// h = 1e-4) T ~ 3.7 / beta1 and the curve would be off by ~1e-4. There the rays' start points
// are refined onto W^s by forward flights (refine_start; Shooter::refine_onto_manifold),
// which brings the PCR3BP to 2e-10 of bisection.
//
// The image may run back and forth along the boundary before it has covered it, where the
// start surface meets some orbits of W^s twice (the rotating ball at c_d = 2, 3).
//
// Valid for damped saddles (a 3-dimensional stable subspace); the conservative boundary is
// the stable tube of the Lyapunov orbit instead.

#include <optional>
#include <string>
#include <vector>

#include "escape/core/ellipse.hpp"
#include "escape/core/flow.hpp"
#include "escape/core/progress.hpp"
#include "escape/core/saddle.hpp"
#include "escape/manifolds/transit_boundary.hpp"
#include "escape/manifolds/transit_problem.hpp"

namespace escape {

// Whether the rays' start points are refined onto W^s by forward flights (see
// refine_rates). kAuto: where the traced curve's shortest flight T has beta1 T < 10, i.e.
// where the flight alone contracts the start surface's error by less than exp(-10).
enum class StartRefinement { kAuto, kOff, kOn };

// Where the boundary's points come from. kParameterization: solved on the parameterization
// K of W^s (stable_manifold_parameterization.hpp) without flights where its error estimate
// trusts it, and the remaining rays flown from K as the start surface (where K is trusted
// there; else from the quadratic graph). kQuadraticGraph: flights from the quadratic graph
// (start_order) with the refinement (refine_start) for every ray. A system whose vector
// field cannot be recorded as a tape falls back to kQuadraticGraph.
enum class StartSurface { kParameterization, kQuadraticGraph };

struct ManifoldBoundaryOptions {
  int points = 256;
  // Newton stops when |r1| <= tolerance * h and |r2| <= tolerance (reference units).
  double tolerance = 1e-10;
  // Start surface: 1, the linear stable subspace; 2, with the quadratic term of W^s as a
  // graph over it (the start error drops from O(eps^2) to O(eps^3)).
  int start_order = 2;
  StartSurface start_surface = StartSurface::kParameterization;
  int parameterization_order = 20;  // N, the degree of K
  // K is trusted where its estimated distance to W^s is at most parameterization_trust x
  // tolerance x the reference's minor semi-axis.
  double parameterization_trust = 1.0;
  // Linear forward time tau of the start surface; 0: 14 / beta1.
  double forward_time = 0.0;
  double time_limit = 0.0;  // backward flight limit; 0: 4 tau + 20 / beta2
  int max_newton_iterations = 15;
  // (b, s) of a nearby solution, e.g. a family member's ray 0 (manifold_boundary_family.hpp):
  // the scalar start iteration tries it before the linear azimuths.
  std::optional<Eigen::Vector2d> start_guess;
  // Refinement of the ray shots' start points: each start point is moved along the unstable
  // eigenvector until its forward orbit over tf = refine_rates / beta1 ends on the quadratic
  // graph of W^s, which contracts the start surface's O(|x|^3) error by exp(-beta1 tf). For
  // weakly damped foci, where the backward flights are short (the PCR3BP).
  StartRefinement refine_start = StartRefinement::kAuto;
  double refine_rates = 12.0;
  // A ray's Newton iteration ends without a further shot when its step in (b, s) is at
  // most 0.1 sqrt(tolerance): the residual after it is second order in the step, so the
  // point is moved along the shot's sensitivities (dP) instead. Off: every point is
  // verified by a shot with residuals below the tolerance.
  bool linear_final_step = true;
  // The trace turns by at most 2 pi / trace_points per step around the reference centre.
  int trace_points = 32;
  // The rays (independent once the trace exists) run on this many threads; 0: all hardware
  // threads (as bisection_boundary). The start and the trace are sequential.
  int threads = 0;
  // Called after each ray (progress.hpp); the start and the trace come before the first.
  ProgressCallback progress;
  // Newton tolerance of the trace (which only predicts the rays); tolerance if that is larger.
  double trace_tolerance = 1e-8;
  int max_trace_steps = 2000;
  // The shots (state + 2 tangents): native DOP853 by default, 1.5-2.4x less CPU than CVODES
  // Adams on the benchmark cases (tests/benchmarks/boundary_benchmark.cpp).
  FlowOptions flow = DefaultFlow();

  static FlowOptions DefaultFlow();

  bool IsValid(std::string* error) const;
};

// Why the trace of r1 = 0 stopped.
enum class ManifoldTraceStop {
  kClosed,        // its image covered every angle about the reference centre
  kNoStart,       // the scalar Newton iteration in s found no start point
  kImageStands,   // the image does not move along the curve at the start
  kMaxSteps,      // max_trace_steps reached
  kStepTooSmall,  // the step fell below its minimum
};

std::string to_string(ManifoldTraceStop stop);

// Per ray, beside its BoundaryPoint: the unknowns and residuals of its Newton iteration.
struct ManifoldRay {
  double azimuth = 0.0;       // b
  double scale = 1.0;         // s
  double flight_time = 0.0;   // backward, from the start surface to the section
  int newton_iterations = 0;  // of the ray correction
  double energy_residual = 0.0;
  double angle_residual = 0.0;
  double refinement = 0.0;  // last refinement correction of u, relative to |sigma - z*|
  // Ended by a linear step (the residuals above are those of the last shot, before it).
  bool linear_final_step = false;
  double final_step = 0.0;  // |step| in (b, s) of that last step
  // Solved on the parameterization at s = chart_point (no flight; b, s and the flight time
  // are then unused, newton_iterations those in s).
  bool on_chart = false;
  Eigen::Vector3d chart_point = Eigen::Vector3d::Zero();
};

struct ManifoldBoundarySummary {
  int points = 0;
  int points_ok = 0;
  long integrations = 0;  // backward shots, each with the variational equations
  long newton_iterations = 0;
  int linear_final_steps = 0;  // rays ended by a linear step (see the options)
  double forward_time = 0.0;
  double tolerance = 0.0;
  // Start: the azimuth the scalar Newton iteration in s converged at (the linear
  // predictor's azimuth, unless it failed there), the scale found, the iterations it took,
  // how many azimuths were tried, and the linear predictor's (b, s) for comparison.
  double start_azimuth = 0.0;
  double start_scale = 0.0;
  double linear_azimuth = 0.0;
  int start_iterations = 0;
  int start_attempts = 0;
  bool started_from_guess = false;  // the options' start_guess converged
  // Backward flights of the start point and the shortest of a boundary point. The start
  // surface's O(eps^2) error shrinks by exp(-beta1 T) over a flight T, and the first
  // crossing can come well before tau (a focus turns the orbit back to the section early):
  // beta1 * min_flight_time is the accuracy's exponent.
  double start_flight_time = 0.0;
  double min_flight_time = 0.0;
  double trace_min_flight_time = 0.0;  // over the traced curve (decides kAuto)
  // Start-point refinement: whether the rays used it, its forward flights, and the largest
  // last Newton correction of u (relative to |sigma - z*|) over the rays.
  bool refined = false;
  long refinement_integrations = 0;
  double max_refinement = 0.0;
  // Trace: accepted and rejected pseudo-arclength steps, and why it stopped.
  int trace_steps = 0;
  int trace_rejected = 0;
  ManifoldTraceStop trace_stop = ManifoldTraceStop::kNoStart;
  std::string trace_message;  // the stop in words, with its numbers
  bool closed = false;        // the trace went once around and every ray converged
  int threads = 1;            // used by the rays
  // The parameterization (start_surface kParameterization): its order (0: not built, see
  // parameterization_message), the time to build it, the rays solved on it without flights,
  // their Newton iterations in s, and the error estimate over the trusted cylinder (the
  // distance to W^s, state units). Whether the flown rays started from K.
  int parameterization_order = 0;
  double parameterization_seconds = 0.0;
  std::string parameterization_message;
  int chart_points = 0;
  long chart_newton_iterations = 0;
  double chart_error = 0.0;
  bool start_on_parameterization = false;
  double wall_seconds = 0.0;

  std::string BriefReport() const;
};

struct ManifoldDetails {
  ManifoldBoundarySummary summary;
  std::vector<ManifoldRay> points;  // one per point of the boundary
};

// The distance to W^s below which the parameterization's error estimate trusts K:
// parameterization_trust x tolerance x the reference's minor semi-axis (the scale of the
// rays' residuals).
double parameterization_trust_distance(const TransitProblem& problem,
                                       const ManifoldBoundaryOptions& options);

// The boundary (method kManifold, details in `manifold`). Throws std::invalid_argument for
// invalid options, a saddle without damping, or an empty linear trace (no reference).
TransitBoundary stable_manifold_boundary(const TransitProblem& problem,
                                         const ManifoldBoundaryOptions& options);
// The same with the default options of the problem's method: this 2-DOF one on a planar
// problem (transit_problem.hpp), the N-DOF one (stable_manifold_shooting.hpp) otherwise.
TransitBoundary stable_manifold_boundary(const TransitProblem& problem);

}  // namespace escape
