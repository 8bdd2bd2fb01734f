#pragma once
// Families of periodic orbits of an autonomous ODE x' = f(x), x in R^n (any n >= 2), that
// conserves a first integral I(x) (an energy): orthogonal collocation for each orbit and
// pseudo-arclength continuation along the family, parameterized by s = I(x(0)).
//
// Formulation. On the unit interval tau = t / T the orbit solves
//   x'(tau) = T (f(x) + eps g(x)),   x(1) = x(0),   n . x(0) = c,   I(x(0)) = s,
// with g = grad I. The unfolding parameter eps makes the boundary-value problem regular: a
// conservative system has a whole family of orbits at fixed parameters, and the energy
// condition would otherwise duplicate the periodicity condition. Integrating dI/dt =
// eps |grad I|^2 over a period gives eps = 0 at every solution, so it is reported (round-off
// size) as a check. The phase condition puts x(0) on the hyperplane n . x = c (a Poincare
// section crossed transversally by the family), so x(0) is a mesh point of the solution:
// the most accurate value of the collocation polynomial.
//
// Collocation. The period is cut into N mesh intervals; on each, x is a polynomial of degree
// m given by its values at m + 1 equally spaced nodes (the last node shared with the next
// interval, cyclically), and the ODE holds at the m Gauss-Legendre points. The mesh values are
// superconvergent, O(delta^(2m)), delta the interval length. After each accepted step the mesh
// is adapted: the m-th derivative of the collocation polynomial, differenced between intervals,
// estimates |x^(m+1)|, and the new mesh equidistributes delta |x^(m+1)|^(1/(m+1)) (the local
// error's m+1-th root). The Newton matrix is sparse (each collocation row couples one interval
// and the three scalars T, eps, s; three border rows) and factored by a sparse LU.
//
// Multipliers. Condensing each interval's linearized collocation equations gives its transfer
// matrix; their product is the collocation's monodromy matrix of x(0). Its eigenvalue problem
// can be hopeless at x(0): an orbit that passes close to a primary has there a monodromy with
// entries ~1e8 for multipliers ~1e3 (the Kepler shear of the flyby), so every error of it,
// discretization or round-off, moves the small multipliers by O(1). orbit_monodromy therefore
// takes the monodromy at the mesh point where it is smallest (the most normal one, found from
// the collocation's prefix and suffix products), and from the problem's true flow (its
// variational equations) when the problem provides one: there the multipliers keep the
// symplectic structure to ~1e-9 where x(0)'s give lambda_u lambda_s = -3.6.
//
// Continuation. The step is measured in the norm |x|_L2^2 + eps^2 + s^2 over the orbit (the
// period is left out, as its scale differs); the tangent solves the Newton matrix bordered by
// the previous tangent. The step grows by step_growth after a correction in at most
// fast_iterations Newton iterations, shrinks after a slow one, is halved after a failure or a
// tangent turning by more than max_tangent_angle. Orbits at requested values of s are
// corrected there from the interpolated neighbouring points of the family.

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "escape/core/progress.hpp"

namespace escape {

struct PeriodicOrbitProblem {
  int dimension = 0;
  // f(x) into *f and, when jacobian != nullptr, df/dx (n x n) into *jacobian. False when f
  // cannot be evaluated at x (the Newton step then fails).
  std::function<bool(const Eigen::VectorXd& x, Eigen::VectorXd* f, Eigen::MatrixXd* jacobian)>
      field;
  // s = I(x), the family's parameter, and grad I into *gradient (size n).
  std::function<double(const Eigen::VectorXd& x, Eigen::VectorXd* gradient)> integral;
  // Phase condition: section_normal . x(0) = section_offset.
  Eigen::VectorXd section_normal;
  double section_offset = 0.0;
  // Optional: the state transition matrix of the true flow over `duration` from x (n x n, the
  // variational equations of x' = f(x)) into *transition; false with the reason in *failure
  // when the integration fails. orbit_monodromy uses it when it is set.
  std::function<bool(const Eigen::VectorXd& x, double duration, Eigen::MatrixXd* transition,
                     std::string* failure)>
      transition;

  bool IsValid(std::string* error) const;
};

struct CollocationOptions {
  // The Newton matrix's LU grows faster than N (1000 intervals of a 4-dimensional orbit:
  // ~0.3 GB, 5000: more than 4 GB); no orbit needs nearly as many (the Lyapunov family to its
  // collision orbit: 80).
  static constexpr int kMaxIntervals = 1000;
  int intervals = 40;  // N, 3 .. kMaxIntervals
  int degree = 6;      // m, Gauss-Legendre points per interval
  bool adapt_mesh = true;
  // Newton converged when the step is below step_tolerance and the residual below
  // residual_tolerance, both relative to the orbit's size max |x| over the nodes (the period's
  // step relative to T).
  double step_tolerance = 1e-11;
  double residual_tolerance = 1e-10;
  // The orbit's size is taken as at least this (absolute, in x's units): below it the
  // tolerances are absolute, tolerance * scale_floor, as round-off in f near an
  // equilibrium is absolute and no tiny orbit gets below it relative to its own size.
  double scale_floor = 0.0;
  int max_iterations = 10;

  bool IsValid(std::string* error) const;
};

// One orbit on its mesh.
struct PeriodicOrbitSolution {
  Eigen::VectorXd mesh;  // N + 1 points in [0, 1], mesh(0) = 0, mesh(N) = 1
  Eigen::MatrixXd
      values;  // n x (N m): node values, interval j's nodes in columns j m ... j m + m - 1
  int degree = 0;
  double period = 0.0;
  double unfolding = 0.0;  // eps (0 at an exact solution)
  double parameter = 0.0;  // s
  double residual = 0.0;   // max |F| relative to the orbit's size
  int newton_iterations = 0;

  int intervals() const { return static_cast<int>(mesh.size()) - 1; }
  Eigen::VectorXd initial_state() const { return values.col(0); }
  // x(tau) of the collocation polynomial, tau in [0, 1] (taken modulo 1).
  Eigen::VectorXd at(double tau) const;
};

// Monodromy matrix of the orbit at x(0) (n x n) from the collocation's transfer matrices.
// Throws std::invalid_argument for a solution of another dimension than the problem's.
Eigen::MatrixXd collocation_monodromy(const PeriodicOrbitProblem& problem,
                                      const PeriodicOrbitSolution& orbit);

// The monodromy matrix of the orbit at its best-conditioned point (see the header comment).
struct OrbitMonodromy {
  Eigen::MatrixXd matrix;  // Phi(T) at `state`
  Eigen::VectorXd state;   // the base point x(tau), a mesh value of the orbit
  double tau = 0.0;        // its phase, orbit.mesh[mesh_point]
  int mesh_point = 0;
  // True: from problem.transition (the flow's variational equations); false: the
  // collocation's transfer matrices (no transition, or its integration failed: `message`).
  bool from_flow = false;
  std::string message;
};
// Throws std::invalid_argument for a solution of another dimension than the problem's.
OrbitMonodromy orbit_monodromy(const PeriodicOrbitProblem& problem,
                               const PeriodicOrbitSolution& orbit);

// The solution of the orbit's linearized equations v' = T df/dx(x) v from v(0) = v0, at the
// collocation nodes (the same transfer matrices as the monodromy): n x (N m), laid out as
// PeriodicOrbitSolution::values, so that a copy of the orbit with these values evaluates v(tau)
// by at(). Throws std::invalid_argument for a dimension mismatch.
Eigen::MatrixXd collocation_variation(const PeriodicOrbitProblem& problem,
                                      const PeriodicOrbitSolution& orbit,
                                      const Eigen::VectorXd& v0);

enum class PeriodicOrbitStop {
  kConverged,
  kMaxIterations,     // Newton did not converge within max_iterations
  kDiverged,          // the Newton step grew, or the residual became non-finite
  kEvaluationFailed,  // the field could not be evaluated
  kSingularJacobian,  // the sparse LU failed
};
std::string to_string(PeriodicOrbitStop stop);

struct PeriodicOrbitCorrection {
  PeriodicOrbitSolution orbit;
  PeriodicOrbitStop stop = PeriodicOrbitStop::kDiverged;
  std::string message;
  bool converged() const { return stop == PeriodicOrbitStop::kConverged; }
};

// Newton at fixed s = parameter from a guess x(tau), tau in [0, 1], of period `period`,
// sampled on a uniform mesh. Throws std::invalid_argument for an invalid problem or options.
PeriodicOrbitCorrection correct_periodic_orbit(const PeriodicOrbitProblem& problem,
                                               const std::function<Eigen::VectorXd(double)>& guess,
                                               double period, double parameter,
                                               const CollocationOptions& options = {});

// The same from an orbit of the family (on its own mesh).
PeriodicOrbitCorrection correct_periodic_orbit(const PeriodicOrbitProblem& problem,
                                               const PeriodicOrbitSolution& guess, double parameter,
                                               const CollocationOptions& options = {});

// Newton with s free and the orbit's component along a direction fixed: the solution x of
// the same boundary-value problem with <x - reference, d>_L2 = amplitude (d = direction
// normalized in the L2 norm over tau, the continuation's norm), from the predictor
// reference + amplitude d. This is the first step onto a branch that crosses the reference's
// family at a branch point, where the fixed-s problem is singular: d is the new branch's
// direction there. The reference's mesh is kept when it has options' degree and intervals.
// Throws std::invalid_argument for an invalid problem or options, a zero or non-finite
// direction or amplitude.
PeriodicOrbitCorrection correct_periodic_orbit_along(
    const PeriodicOrbitProblem& problem, const PeriodicOrbitSolution& reference,
    const std::function<Eigen::VectorXd(double)>& direction, double amplitude,
    const CollocationOptions& options = {});

struct PeriodicFamilyOptions {
  CollocationOptions collocation;
  // Follow the family from the start towards s = target (stops exactly there).
  double target = 0.0;
  // Orbits corrected at these values of s on the way (they need not be sorted; those the
  // family does not pass are left out).
  std::vector<double> report_parameters;
  double initial_step = 1e-3;
  double min_step = 1e-9;
  double max_step = 0.1;
  double step_growth = 2.0;  // after at most fast_iterations Newton iterations
  int fast_iterations = 5;
  double step_shrink = 0.5;        // after a failure
  double max_tangent_angle = 0.3;  // radians
  // Each accepted step keeps its orbit (N m n values): more steps than this would not fit in
  // memory on a fine mesh, and no family needs them (the Lyapunov family to its end: 111).
  static constexpr int kMaxSteps = 10000;
  int max_steps = 400;  // 1 .. kMaxSteps
  // Called each time the family passes orbits of report_parameters, with how many of them
  // are corrected (progress.hpp).
  ProgressCallback progress;

  bool IsValid(std::string* error) const;

  // For a family that grows from a saddle's centre at tiny amplitude (the Lyapunov families,
  // planar and spatial), in normal-form units: min_step 1e-10, and round-off in f near the
  // saddle is ~1e-16 absolute, so orbits of amplitude below 1e-4 are converged to absolute
  // tolerances (collocation.scale_floor = 1e-4).
  static PeriodicFamilyOptions from_a_saddle_centre() {
    PeriodicFamilyOptions c;
    c.initial_step = 1e-3;
    c.max_step = 0.1;
    c.min_step = 1e-10;
    c.max_steps = 400;
    c.collocation.scale_floor = 1e-4;
    return c;
  }
};

enum class PeriodicFamilyStop {
  kTargetReached,         // the last orbit is at s = target
  kMaxSteps,              // max_steps accepted steps
  kStepSizeBelowMinimum,  // the corrector kept failing while the step was halved
  kStartFailed,           // the start orbit could not be corrected
};
// "target reached", "max steps", "step size below minimum", "start failed".
std::string to_string(PeriodicFamilyStop stop);

struct PeriodicFamilySummary {
  PeriodicFamilyStop stop = PeriodicFamilyStop::kStartFailed;
  std::string message;
  int steps = 0;              // accepted steps
  int rejected_steps = 0;     // failed corrections and tangent jumps, retried with a shorter step
  int newton_iterations = 0;  // all of them, reported orbits included
  double max_residual = 0.0;
  double arclength = 0.0;
  double wall_seconds = 0.0;
  std::string BriefReport() const;
};

struct PeriodicFamily {
  std::vector<PeriodicOrbitSolution> orbits;    // the start and every accepted step
  std::vector<PeriodicOrbitSolution> reported;  // at report_parameters, in the order passed
  // Folds: s turned back between orbits[i - 1] and orbits[i], for each i listed (the family
  // is followed through them).
  std::vector<int> folds;
  PeriodicFamilySummary summary;
};

// Continues the family from `start` (an orbit converged at its s) to options.target, through
// folds in s.
// Throws std::invalid_argument for invalid options or a target equal to the start's s.
PeriodicFamily continue_periodic_family(const PeriodicOrbitProblem& problem,
                                        const PeriodicOrbitSolution& start,
                                        const PeriodicFamilyOptions& options);

}  // namespace escape
