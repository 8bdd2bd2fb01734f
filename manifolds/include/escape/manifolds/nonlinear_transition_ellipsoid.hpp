#pragma once
// The nonlinear transition ellipsoid: the stable manifold W^s of a damped saddle cut by
// {E = h} (E = H - H(z*), or H2 in quadratic mode), a 2-sphere that the linear transition
// ellipsoid E^s ∩ {H2 = h} approximates for small h (Zhong & Ross, sections 3.1.4, 4.1.4
// and the closing remark on "the stable manifold of the saddle point, as foliated by
// energy").
//
// Parametrization. W^s is 3-dimensional; its points near the saddle are those of E^s up to
// second order. Let q(a, b) be the point of polar angle a and azimuth b on the linear
// ellipsoid L(h) (a sphere in H2-normalized coordinates of E^s, with the pole normal to a
// coordinate plane {z_i = const}, so that the linear trace on a section {z_i = c} is a
// latitude). The start point sigma(a, b) = z* + exp(A tau) q(a, b) is L(h) carried forward
// by the linear flow: close to the saddle, hence on W^s up to O(|sigma - z*|^2). Integrated
// backward (nonlinear flow) until E = h (a terminal event; E grows monotonically backward
// under damping), it gives P(a, b), the point of W^s ∩ {E = h} on that orbit: a 2-D family
// over (a, b). The linear flow would bring sigma back exactly onto q after the time tau.
//
// Why this start surface (as stable_manifold_boundary.hpp): the backward flight contracts
// the start error off W^s by exp(-beta1 tau) while only sliding along W^s, and carrying
// L(h) forward keeps every flight near tau even for a weakly damped focus (a small sphere
// would spread at the slow rate delta). Default tau = 14 / beta1.
//
// Accuracy. The points lie on W^s ∩ {E = h} to the start error contracted by the flight
// (tested: pushed off by 1e-7 of their size along the unstable eigenvector, the orbits
// leave the neck on opposite sides) and |E - h| ~ 1e-15 at the event. WHICH point of the
// surface an (a, b) lands on is not controlled: the start surface exp(A tau) L(h) is a
// pancake, thin in the fast stable direction (by exp(-(beta2 - delta) tau), ~1e-7 for the
// rotating ball with c_d = 2), and the nonlinear terms of the flow near the saddle
// (relative size ~1e-3 there) are larger than that thickness, so the backward flights
// reshuffle the points over the surface (on the linearized model they return onto q(a, b)
// up to the growth of round-off, ~1e-3 relative at worst). The points are a correct but
// unevenly spread sample of the surface: plot them as a point cloud or triangulate them
// by their directions (sphere_direction), and order the trace by angle (ordered_curve).
// trace() needs no parametrization: on each meridian it cuts the section between two
// bracketing orbits, with the chord between their (exact) surface points.
//
// The start surface is the chart of the stable subspace (manifolds/src/stable_subspace_chart.hpp),
// as for the stable-manifold boundary.
//
//   TwoDofNonlinearTransitionEllipsoid ellipsoid(*system, saddle, /*energy=*/0.01);
//   TwoDofEllipsoidSurface s = ellipsoid.surface(25, 48);       // W^s ∩ {E = h} on a grid
//   TransitBoundary t = ellipsoid.trace(plane, 128);      // its cut by the section
//   EllipsoidReach r = ellipsoid.reach(0, -1);            // min of x on it: the section
//                                                         // {x = c} is cut iff c > r.value
//   TransitBoundary b = nonlinear_ellipsoid_boundary(problem, 128);  // the same, one call

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "escape/core/dynamical_system.hpp"
#include "escape/core/ellipse.hpp"
#include "escape/core/flow.hpp"
#include "escape/core/progress.hpp"
#include "escape/core/saddle.hpp"
#include "escape/core/section.hpp"
#include "escape/manifolds/energy_section.hpp"
#include "escape/manifolds/transit_boundary.hpp"
#include "escape/manifolds/transit_problem.hpp"

namespace escape {

struct TwoDofNonlinearEllipsoidOptions {
  EnergyMode mode = EnergyMode::kFull;
  double forward_time = 0.0;  // tau of the start surface; 0: 14 / beta1
  double time_limit = 0.0;    // backward flight limit; 0: 4 tau + 20 / beta2
  // The pole of surface()'s and point()'s sphere is normal to {z_i = const}, i = this.
  int pole_coordinate = 0;
  // trace(): the latitude is solved until the bracket in a is below angle_tolerance [rad],
  // the section residual |z_i - c| below section_tolerance, or the chord between the two
  // bracketing points of W^s ∩ {E = h} below chord_tolerance (both relative to the linear
  // ellipsoid's extent along z_i); the trace point is then the chord's cut by the section
  // (on the surface up to the chord's sagitta, ~ chord^2).
  double angle_tolerance = 1e-13;
  double section_tolerance = 1e-13;
  double chord_tolerance = 1e-6;
  int max_trace_iterations = 60;
  // reach(): Newton on the sphere chart stops when the step is below this [rad] (the
  // extreme value is then exact to second order in it).
  double reach_tolerance = 1e-7;
  int max_reach_iterations = 20;
  int threads = 0;  // for surface() and trace(); 0: all hardware threads
  FlowOptions flow;

  bool IsValid(std::string* error) const;
};

// One orbit of W^s: from its start point near the saddle backward to E = h.
struct TwoDofEllipsoidPoint {
  double polar = 0.0;    // a
  double azimuth = 0.0;  // b
  bool ok = false;
  std::string failure;           // why there is no point (the flight did not reach E = h)
  State linear = State::Zero();  // z* + q(a, b), on the linear ellipsoid L(h)
  State start = State::Zero();   // sigma(a, b) = z* + exp(A tau) q(a, b)
  State state = State::Zero();   // P(a, b): on W^s with E(P) = h
  double flight_time = 0.0;      // backward, from sigma to P
  double energy_residual = 0.0;  // E(P) - h
};

struct EllipsoidSurfaceSummary {
  int points = 0;
  int points_ok = 0;
  long integrations = 0;
  double forward_time = 0.0;
  double max_energy_residual = 0.0;  // max |E(P) - h| over the points
  double min_flight_time = 0.0;
  double max_flight_time = 0.0;
  int threads = 0;
  double wall_seconds = 0.0;

  std::string BriefReport() const;
};

// The surface on a grid: rows i = 0..rows-1 at polar angles a_i = pi i / (rows - 1) (poles
// included), columns j = 0..columns-1 at azimuths b_j = 2 pi j / columns.
struct TwoDofEllipsoidSurface {
  int rows = 0;
  int columns = 0;
  std::vector<TwoDofEllipsoidPoint> points;  // row-major
  EllipsoidSurfaceSummary summary;

  const TwoDofEllipsoidPoint& at(int i, int j) const {
    return points[static_cast<std::size_t>(i * columns + j)];
  }
};

// Per meridian, beside its BoundaryPoint: where on the meridian the section was cut.
struct EllipsoidMeridian {
  double azimuth = 0.0;  // b, in the frame whose pole is normal to the section
  double polar = 0.0;    // the latitude a found on this meridian
  double flight_time = 0.0;
  int iterations = 0;             // backward flights on this meridian
  double section_residual = 0.0;  // z_i(P) - c
  double energy_residual = 0.0;   // E(P) - h
  bool toward_saddle = false;     // the velocity crosses the section towards the saddle
  // N DOF: the direction u asked for (the trace's normalized coordinates) and the meridian's
  // direction v on the latitude sphere, orthogonal to the pole (empty in 2 DOF).
  Eigen::VectorXd direction;
  Eigen::VectorXd meridian;
};

struct EllipsoidTraceSummary {
  int points = 0;
  int points_ok = 0;
  long integrations = 0;
  bool closed = false;  // every meridian cut the section
  double max_section_residual = 0.0;
  double max_energy_residual = 0.0;
  double toward_saddle_fraction = 0.0;  // among the points found
  int threads = 0;
  double wall_seconds = 0.0;

  std::string BriefReport() const;
};

struct EllipsoidDetails {
  EllipsoidTraceSummary summary;
  std::vector<EllipsoidMeridian> meridians;  // one per point of the boundary
};

// The largest distance, in the reference's normalized coordinates, from `points` (u, v) to
// the closed curve given by its radii on equally spaced rays from the reference's centre
// (angles 2 pi k / N, as bisection_boundary.hpp's rays), measured along each point's ray,
// with the radii interpolated trigonometrically in the angle (spectrally accurate for a
// smooth star-shaped curve). Compares an unevenly sampled trace with a bisection boundary
// without chord errors. Throws std::invalid_argument for fewer than 3 radii.
double radial_deviation(const std::vector<Eigen::Vector2d>& points,
                        const std::vector<double>& ray_radii, const Ellipse2& reference);

// The extreme value of z_i over the surface (direction -1: minimum, +1: maximum).
struct EllipsoidReach {
  bool converged = false;
  std::string failure;
  int coordinate = 0;
  int direction = -1;
  double value = 0.0;           // z_i - z*_i at the extreme, a displacement
  double linear_value = 0.0;    // the same on the linear ellipsoid L(h)
  State state = State::Zero();  // the extreme point of W^s ∩ {E = h}
  int iterations = 0;
  long integrations = 0;
  double last_step = 0.0;
};

class StableSubspaceChart;
struct SphereFrame;

class TwoDofNonlinearTransitionEllipsoid {
 public:
  // The system is the fixed-size system of a 2-DOF model (make_system builds it for one): the
  // flights run on the 2-DOF flow. Throws std::invalid_argument for another system, a saddle
  // of other than 2 degrees of freedom, h <= 0, invalid options, or a saddle without damping
  // (its stable set near the saddle is the 2-D tube, not a 3-D W^s).
  TwoDofNonlinearTransitionEllipsoid(const DynamicalSystem& system, const Saddle& saddle,
                                     double energy,
                                     const TwoDofNonlinearEllipsoidOptions& options = {});

  double energy() const { return energy_; }
  double forward_time() const { return tau_; }
  double time_limit() const { return time_limit_; }
  // E(z): H - H(z*) (full) or H2(z - z*) (quadratic).
  double energy_of(const State& z) const;
  // The direction on the unit sphere of L(h)'s parametrization (frame of
  // options.pole_coordinate) of z - z* projected onto E^s along the unstable eigenvector:
  // for points of the surface, a star-shaped deformation of L(h), a chart of the sphere.
  Eigen::Vector3d sphere_direction(const State& z) const;

  // One orbit, in the frame of options.pole_coordinate.
  TwoDofEllipsoidPoint point(double polar, double azimuth) const;
  // Throws std::invalid_argument unless rows >= 3 and columns >= 3.
  TwoDofEllipsoidSurface surface(int rows, int columns) const;
  // The trace on the section (`points` meridians at azimuths 2 pi k / points; method
  // kEllipsoid, details in `ellipsoid`; kEmpty where no meridian reaches the section). Its
  // points' directions are taken about the origin of the section's free coordinates (the
  // saddle); place_on_rays puts them on the rays of a reference. A failed meridian's `point`
  // is where the linear ellipsoid cuts the section on it (nonlinear_ellipsoid_boundary turns
  // it into the failed point's direction and angle). Throws std::invalid_argument if
  // points < 3.
  TransitBoundary trace(const SectionPlane& plane, int points) const;
  // The extreme of z_i (i a position or momentum index 0..3) over W^s ∩ {E = h}, by Newton
  // with finite-difference derivatives on a chart around the linear extreme. Reliable only
  // where the parametrization is not scrambled near that point: otherwise Newton can stop
  // at a local extreme of z_i(P(a, b)) (seen for the rotating ball at c_d = 5.1, h = 0.01,
  // where it reported -0.72 cm although the section x = -2 cm is still cut). Check the
  // result against trace() before relying on it.
  EllipsoidReach reach(int coordinate, int direction) const;

 private:
  using Frame = SphereFrame;
  Frame frame(int coordinate) const;
  TwoDofEllipsoidPoint shoot(const Frame& f, double polar, double azimuth) const;
  TwoDofEllipsoidPoint shoot_direction(const Eigen::Vector3d& y) const;

  const TwoDofSystem& system_;
  TwoDofSaddle saddle_;  // the fixed-size form (two_dof_saddle)
  double energy_;
  TwoDofNonlinearEllipsoidOptions options_;
  double saddle_energy_ = 0.0;
  double tau_ = 0.0;
  double time_limit_ = 0.0;
  std::shared_ptr<const StableSubspaceChart> chart_;  // internal: stable_subspace_chart.hpp
  std::shared_ptr<const Frame> frame_;                // of options.pole_coordinate
};

// The nonlinear transition ellipsoid of the problem (its energy and energy mode) cut by the
// problem's section in `points` meridians, on the rays of the problem's reference.
TransitBoundary nonlinear_ellipsoid_boundary(const TransitProblem& problem, int points,
                                             TwoDofNonlinearEllipsoidOptions options);

// --- Any number N >= 2 of degrees of freedom, on the N-DOF layer (DynamicalSystem, Saddle,
// flow.hpp's DOP853). The same construction one dimension at a time: E^s has dimension
// 2N-1, the linear ellipsoid L(h) = E^s ∩ {H2 = h} is the (2N-2)-sphere of y in S^(2N-2),
// q(y) = B S y (B an orthonormal basis of E^s = {n . dz = 0}, S = sqrt(h) Q^(-1/2), Q = B^T
// Hess H B / 2), the start point z* + exp(A tau) q(y) lifted along u1 by the quadratic graph
// of W^s and refined onto W^s by forward flights (refine_rates), and P(y) the point of its
// backward orbit where E = h. The 2-DOF start (tau = 14 / beta1, no lift, no refinement) fails
// in 3 DOF: over the long flight the centre modes turn by their nonlinear frequency shift, so
// a meridian's image no longer crosses the section (the spatial CR3BP); the short default tau
// (5 / beta1) avoids that twist and the refinement restores the accuracy that the short
// backward flight alone would lose (docs/nonlinear.md). With the pole normal to the section's
// coordinate z_f, the linear trace on {z_f = z*_f + d} is the latitude (2N-3)-sphere cos a = d /
// |g| (g the row of B S for z_f), and on it the linear trace's point of direction u (x = c + E u, E
// = axes diag(semi_axes), the N-DOF methods' frame kPrincipal) is y = cos a0 pole + sin a0 v(u),
// v(u) = K (sin a0 F B S K)^-1 (E u + c - c_lat) normalized (K an orthonormal basis of the
// pole's complement, F the free rows, c_lat the latitude's centre: an orthogonal map, as the
// latitude and the trace are both unit spheres of their coordinates). The meridian of u is
// the great half-circle a -> cos a pole + sin a v(u), a in [0, pi], and trace() cuts the
// section on it as the 2-DOF trace does on its meridians (the same bracket, bisection, root
// finder and chord; the chord resolved relative to the trace's smallest semi-axis). Needs E to
// decrease along orbits (internal damping) and damping strong enough that the start surface
// is a cross-section of the flow on W^s; elsewhere meridians fail, each saying why. A point's
// direction and radius are its own (w = E^-1 (x - c), radius |w|, direction w / |w|), not u: the
// meridian's cut is near u's ray but not on it, so compare with the bisection along the point's own
// direction.
//
//   const TransitProblem problem = make_transit_problem(entry, values, "L1", 0, -0.01, 1e-4);
//   TransitBoundary b = nonlinear_ellipsoid_boundary(problem, 64);  // sphere_directions(2N-2, 64)
//
// The 2-DOF class above stays for 2-DOF models: its flights run on the 2-DOF flow (CVODES
// Adams by default, which the N-DOF layer does not have) and it has the surface's sphere
// chart and reach() that its study uses.

struct NonlinearEllipsoidOptions {
  double forward_time = 0.0;  // tau of the start surface; 0: 5 / beta1
  double time_limit = 0.0;    // backward flight limit; 0: 4 tau + 20 / beta2
  // The meridian's latitude, as TwoDofNonlinearEllipsoidOptions: angle [rad]; section residual
  // relative to the linear ellipsoid's extent along the section's coordinate; chord relative
  // to the linear trace's smallest semi-axis.
  double angle_tolerance = 1e-13;
  double section_tolerance = 1e-13;
  double chord_tolerance = 1e-6;
  int max_trace_iterations = 60;
  // The start points are refined onto W^s by forward flights of refine_rates / beta1 (in
  // stages of 3 / beta1): each moves along u1 until its forward orbit ends on the quadratic
  // graph of W^s, which contracts the graph's third-order error by exp(-refine_rates); 0: no
  // refinement (the backward flight alone contracts it, by exp(-beta1 tau)).
  double refine_rates = 12.0;
  int threads = 0;            // 0: all hardware threads
  ProgressCallback progress;  // after each meridian of trace()
  FlowOptions flow = dop853_flow_options();

  bool IsValid(std::string* error) const;
};

// One orbit of W^s in N DOF: from its start point near the saddle backward to E = h.
struct EllipsoidPoint {
  bool ok = false;
  std::string failure;     // why there is no point (the flight did not reach E = h)
  Eigen::VectorXd sphere;  // y on S^(2N-2)
  double polar = 0.0;      // a, on a meridian (0 off one)
  Eigen::VectorXd linear;  // z* + q(y), on L(h)
  Eigen::VectorXd start;   // z* + exp(A tau) q(y)
  Eigen::VectorXd state;   // P(y): on W^s with E(P) = h
  double flight_time = 0.0;
  double energy_residual = 0.0;  // E(P) - h
  int refinement_flights = 0;    // forward flights that refined the start onto W^s
};

struct EllipsoidSurface {
  std::vector<EllipsoidPoint> points;  // at sphere_directions(2N - 1, count)
  EllipsoidSurfaceSummary summary;
};

class NonlinearTransitionEllipsoid {
 public:
  // The problem's energy, energy mode and section. Throws std::invalid_argument for invalid
  // options, an equilibrium that is not an index-1 saddle, a saddle without damping, H2 not
  // positive on E^s, or an empty linear trace. Keeps a reference to the problem.
  explicit NonlinearTransitionEllipsoid(const TransitProblem& problem,
                                        const NonlinearEllipsoidOptions& options = {});

  double forward_time() const { return tau_; }
  double time_limit() const { return time_limit_; }
  // 2N - 1: the sphere coordinates y of L(h) (unit vectors of this size).
  int sphere_size() const { return static_cast<int>(to_linear_.cols()); }
  // The unit vector of the sphere whose z_f is largest on L(h), and that largest z_f - z*_f.
  const Eigen::VectorXd& pole() const { return pole_; }
  double pole_extent() const { return pole_extent_; }

  // One orbit from the sphere point y (unit, sphere_size() entries; normalized here).
  EllipsoidPoint point(const Eigen::VectorXd& sphere) const;
  // The surface W^s ∩ {E = h} at `count` quasi-uniform points of the sphere. Throws
  // std::invalid_argument for count < 1.
  EllipsoidSurface surface(int count) const;
  // The unit direction v, orthogonal to the pole, of the meridian through the linear trace's
  // point of direction u (unit, 2N-2 entries, frame kPrincipal).
  Eigen::VectorXd meridian(const Eigen::VectorXd& direction) const;
  // The trace on the problem's section, one meridian per direction (method kEllipsoid,
  // details in `ellipsoid`, reference the linear trace, frame kPrincipal; a failed meridian
  // keeps its asked direction and has no point). Throws std::invalid_argument for no
  // directions or one that is not a unit vector of 2N-2 entries.
  TransitBoundary trace(const std::vector<Eigen::VectorXd>& directions) const;

 private:
  // Moves p->start along u1 onto W^s (options.refine_rates); false with p->failure set when a
  // flight fails.
  bool refine_onto_manifold(EllipsoidPoint* p) const;

  const TransitProblem& problem_;
  NonlinearEllipsoidOptions options_;
  double tau_ = 0.0;
  double time_limit_ = 0.0;
  Eigen::MatrixXd to_linear_;  // y -> q(y) = B S y
  Eigen::MatrixXd to_start_;   // y -> exp(A tau) B S y
  Eigen::MatrixXd basis_;      // B
  Eigen::MatrixXd graph_;      // G of the quadratic graph of W^s over E^s
  Eigen::VectorXd unstable_;   // u1
  Eigen::VectorXd pole_;
  double pole_extent_ = 0.0;
  Eigen::MatrixXd latitude_basis_;     // K: the pole's complement
  double start_polar_ = 0.0;           // a0 of the linear trace
  Eigen::MatrixXd trace_to_latitude_;  // (sin a0 F B S K)^-1
  Eigen::VectorXd latitude_center_;    // c_lat = cos a0 F B S pole
};

// The problem's nonlinear transition ellipsoid cut by its section on the meridians of the
// directions sphere_directions(2N-2, rays) (those of bisection_boundary.hpp). Throws as
// NonlinearTransitionEllipsoid and for rays < 1.
TransitBoundary nonlinear_ellipsoid_boundary(const TransitProblem& problem, int rays,
                                             const NonlinearEllipsoidOptions& options);
// The same with the default options of the problem's method: the 2-DOF one on a planar
// problem (transit_problem.hpp), the N-DOF one otherwise.
TransitBoundary nonlinear_ellipsoid_boundary(const TransitProblem& problem, int points);

}  // namespace escape
