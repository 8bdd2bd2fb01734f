#pragma once
// The stable-manifold boundary by shooting, in any number N >= 2 of degrees of freedom: the
// boundary of transit orbits on a section at fixed initial energy h as the stable manifold W^s
// of the damped index-1 saddle (dimension 2N-1) cut by the energy and the section, a
// (2N-3)-sphere in the 2N-2 free coordinates, found direction by direction on the rays of the
// bisection (bisection_boundary.hpp: the same directions u, the same radii r), so that the two
// compare point by point. stable_manifold_boundary(problem) runs it on every problem without a
// planar form; on a planar 2-DOF problem it runs the closed-curve continuation of
// stable_manifold_boundary.hpp instead.
//
// Start surface. On the stable subspace E^s = {n . dz = 0} the linear section piece
// E^s ∩ {dz_f = d} is affine in the free coordinates, dz = offset + map x (the linear trace's
// closure, linear_section_trace.hpp); with x = c + E zeta (zeta in the trace's normalized
// coordinates, |zeta| = 1 on the linear trace) a start point is
//   sigma(zeta) = z* + y + (b^T G b / 2) u1,   y = exp(A tau) dz(c + E zeta),   b = B^T y,
// the linear section point carried forward by the linear flow for tau, lifted along the
// unstable eigenvector u1 by the quadratic graph G of W^s over E^s (B an orthonormal basis of
// E^s; A_s^T G + G A_s - beta1 G = F, F_ij = n . F2(b_i, b_j), as in 2 DOF), and refined onto
// W^s by forward flights (refine_start): sigma moves along u1 until its forward orbit over
// refine_rates / beta1 ends on the quadratic graph, which contracts the graph's O(|y|^3) error
// by exp(-refine_rates). Its backward orbit's first crossing of the section is P(zeta). Being
// the linear flow's image of a section, the start surface is transverse to the flow wherever
// the section is, so no two start points lie on one orbit near the trace.
//
// Why a short tau (3 / beta1) with the refinement rather than a long one without: the backward
// flight turns the centre modes by their nonlinear frequency shift times the flight time, and
// over 14 / beta1 (the 2-DOF default) that twist makes the map zeta -> w(P) so far from the
// identity that Newton needs many halved steps (the rotating saddle with its quartic term);
// over 3 / beta1 it converges in 3 to 5 iterations per direction from the neighbour's
// solution, and the refinement keeps the accuracy.
//
// Equations of a direction u (unit, in the trace's normalized coordinates w = E^-1 (x - c),
// where the linear trace is the unit sphere):
//   (E(P) - h) / h = 0,   T_u^T w(P) = 0 (T_u an orthonormal basis of u's complement),
// 2N-2 equations in the 2N-2 unknowns zeta, with u . w(P) > 0; the radius is r = u . w(P).
// Newton with exact Jacobians (the variational equations, the refinement's gradient and the
// event-time correction), steps limited to 0.5, halved while the residual grows. Converged
// when |E - h| <= tolerance h and |T_u^T w| <= tolerance.
//
// Continuation over the directions. The first direction starts from its linear trace point
// (zeta = u) after a scalar Newton iteration on the energy along zeta = rho u; its section
// point lies on some direction u0 (where the flight lands), for which it is an exact solution.
// The directions are visited along a nearest-neighbour tour from the one nearest u0, cut
// into `chunks` pieces: their first directions are continued one after the other, then the
// pieces in parallel. Each direction starts from the nearest direction solved before it (in
// its piece, or a piece's first), with the Newton step of its own equations from that
// neighbour's last shot as predictor (no extra flight); where Newton fails from there, it is
// approached through midpoints. The pieces do not depend on the thread count, so neither do
// the points.
//
// Damped saddles only: without damping the stable set of energy h is the stable manifold of
// the centre manifold's orbits (the tube), not of the saddle.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "escape/core/flow.hpp"
#include "escape/core/progress.hpp"
#include "escape/manifolds/stable_manifold_boundary.hpp"
#include "escape/manifolds/transit_boundary.hpp"
#include "escape/manifolds/transit_problem.hpp"

namespace escape {

struct ManifoldShootingOptions {
  int rays = 256;  // directions on S^(2N-3), sphere_directions(2N-2, rays)
  // Newton stops when |E - h| <= tolerance * h and |T_u^T w| <= tolerance (normalized units).
  double tolerance = 1e-10;
  double forward_time = 0.0;  // tau of the start surface; 0: 3 / beta1
  double time_limit = 0.0;    // of each backward flight; 0: 4 tau + 20 / beta2
  int max_newton_iterations = 20;
  // Midpoints inserted towards a direction whose Newton iteration fails from its neighbour.
  int max_halvings = 5;
  // Pieces of the directions' tour, each continued on one thread (at most rays).
  int chunks = 16;
  // kAuto refines the start points when beta1 tau < 10 (always with the default tau): the
  // backward flight alone then contracts the start surface's error by less than exp(-10).
  // kOff relies on the flight alone, so it wants a long forward_time (and a flight that is
  // not cut short by an early crossing).
  StartRefinement refine_start = StartRefinement::kAuto;
  double refine_rates = 12.0;
  int threads = 0;            // 0: all hardware threads
  ProgressCallback progress;  // after each direction
  FlowOptions flow = dop853_flow_options();

  bool IsValid(std::string* error) const;
};

// Per direction: the solution's unknowns and how it was reached.
struct ManifoldShot {
  // zeta: the start point's linear preimage on the section, in the trace's normalized
  // coordinates (the unit sphere is the linear trace).
  Eigen::VectorXd start;
  double flight_time = 0.0;
  int newton_iterations = 0;
  int shots = 0;                 // backward flights, each with the variational equations
  int halvings = 0;              // midpoints inserted on the way from the neighbour
  int neighbour = -1;            // the direction it was continued from (-1: the first direction)
  double energy_residual = 0.0;  // (E - h) / h
  double ray_residual = 0.0;     // |T_u^T w|
  bool refined = false;          // start points refined onto W^s by forward flights
  double refinement = 0.0;       // last correction along u1, relative to |sigma - z*|
};

struct ManifoldShootingSummary {
  int rays = 0;
  int rays_ok = 0;
  long shots = 0;                    // backward variational flights
  long refinement_integrations = 0;  // forward flights of the refinement
  long newton_iterations = 0;
  int halvings = 0;
  int refined_rays = 0;
  double max_refinement = 0.0;
  double forward_time = 0.0;  // tau
  double tolerance = 0.0;
  // The first direction: rho (zeta = rho u) found by the scalar iteration on the energy, its
  // shots, and its flight.
  double start_scale = 0.0;
  int start_shots = 0;
  double start_flight_time = 0.0;
  double min_flight_time = 0.0;  // over the solved directions
  int chunks = 0;
  int threads = 1;
  double wall_seconds = 0.0;
  double cpu_seconds = 0.0;  // CPU time of the whole process during the call (all threads)

  std::string BriefReport() const;
};

struct ManifoldShootingDetails {
  ManifoldShootingSummary summary;
  std::vector<ManifoldShot> rays;  // in the order of the directions
  double time_limit = 0.0;         // of each backward flight
};

// The boundary (method kManifold, details in `manifold_shooting`).
// Throws std::invalid_argument for invalid options, a saddle without damping, an empty linear
// trace, or a linear transition ellipsoid that does not reach the section.
TransitBoundary stable_manifold_boundary(const TransitProblem& problem,
                                         const ManifoldShootingOptions& options);

}  // namespace escape
