#pragma once
// Lyapunov periodic orbits of a conservative index-1 saddle (Zhong & Ross, section 2: the
// periodic orbit S^1_h of the linear system, continued into the nonlinear one).
//
// Method (generic: no symmetry of the model is used, so it works for the stationary and the
// rotating ball and for the PCR3BP alike). In the saddle's normal-form coordinates
// w = C^-1 (z - z*) = (q1, q2, p1, p2) the linear periodic orbit of energy h is
// q1 = p1 = 0, q2 + i p2 = r e^(-i omega_p t), r = sqrt(2 h / omega_p). The section
// Sigma = {q2 = 0} is crossed twice per revolution; start points are taken on it with
// q2 decreasing (p2 < 0), so y = (q1, p1, p2) are the unknowns. The first return to Sigma in
// the same direction after a full revolution is P(y) (time T(y)). Differential correction is
// Newton on the square system
//   q1(P) - q1 = 0,  p1(P) - p1 = 0,  H(z0) - H(z*) - h = 0,
// the p2 component of the periodicity being implied by the other two and energy
// conservation (H is monotone in p2 where the orbit crosses Sigma). The Jacobian is exact:
// the state transition matrix Phi(T) from the variational equations, projected onto Sigma
// with the return-time correction dP/dz0 = (I - f(P) grad(q2)^T / (grad(q2) . f(P))) Phi(T).
//
// Energies are h = H(z) - H(z*), above the saddle (the full Hamiltonian, as
// EnergySection's full mode). For small h the difference would cancel (H(z*) ~ 1.5 for the
// PCR3BP carries a round-off of 3e-16, 3 % of h = 1e-14), so there it is computed as the
// integral of grad H . dz along the segment from z* (Gauss-Legendre), accurate relative to h.
//
//   const Saddle saddle = analyze_saddle(system, guess);
//   LyapunovOrbit orbit = lyapunov_orbit(system, saddle, 0.01);
//   if (orbit.summary.converged()) use(orbit.period, orbit.multipliers);
//
// The family in energy (lyapunov_family) is traced with the pseudo-arclength engine
// (continuation/continuation.hpp) on the same equations with s = h: the family is a smooth
// curve in (y, h) that the engine follows through a fold in h, should one occur, with its
// own step control and stop report.

#include <array>
#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "escape/continuation/branch.hpp"
#include "escape/continuation/continuation.hpp"
#include "escape/core/dynamical_system.hpp"
#include "escape/core/flow.hpp"
#include "escape/core/saddle.hpp"

namespace escape {

struct LyapunovOrbitOptions {
  // Converged when max |F| <= residual_tolerance (normal-form units for the periodicity
  // rows, energy units for the last row), or when the Newton step is below step_tolerance
  // (relative to max(1, |y|)) with max |F| <= 100 residual_tolerance.
  double residual_tolerance = 1e-11;
  // Converged also needs the energy to this tolerance relative to h: |h(z0) - h| <=
  // energy_tolerance * h (the absolute residual_tolerance alone would accept any energy
  // below it, e.g. h = 1e-14).
  double energy_tolerance = 1e-9;
  double step_tolerance = 1e-13;
  int max_iterations = 25;
  // A return to Sigma later than this many linear periods 2 pi / omega_p is a failure.
  double max_period_factor = 4.0;
  // Integration of the orbit and its variational equations (Fehlberg 8 by default: the
  // 20-dimensional variational system is where an explicit high-order method pays off).
  FlowOptions flow = default_flow();

  bool IsValid(std::string* error) const;

  static FlowOptions default_flow() {
    FlowOptions f;
    f.method = FlowMethod::kFehlberg8;
    f.relative_tolerance = 1e-13;
    f.absolute_tolerance = 1e-15;
    return f;
  }
};

enum class LyapunovStop {
  kConverged,         // residual (or step) below tolerance
  kMaxIterations,     // Newton did not converge within max_iterations
  kNoReturn,          // the orbit did not come back to Sigma (integration failure, too long)
  kSingularJacobian,  // the Newton matrix could not be inverted
};

// "converged", "max iterations", "no return to the section", "singular jacobian".
std::string to_string(LyapunovStop stop);

struct LyapunovSummary {
  LyapunovStop stop = LyapunovStop::kNoReturn;
  std::string message;
  int iterations = 0;      // Newton steps taken
  int integrations = 0;    // variational integrations (one per residual evaluation)
  double residual = 0.0;   // max |F| at the returned orbit
  double tolerance = 0.0;  // residual_tolerance used
  // |h(z0) - h| / h at the returned orbit, and energy_tolerance used.
  double energy_error = 0.0;
  double energy_tolerance = 0.0;
  double wall_seconds = 0.0;

  bool converged() const { return stop == LyapunovStop::kConverged; }
  std::string BriefReport() const;
};

struct LyapunovOrbit {
  double energy = 0.0;       // h = H(z0) - H(z*) (the value reached, not the target)
  double hamiltonian = 0.0;  // H(z0), the model's own value
  double period = 0.0;
  State initial_state = State::Zero();  // z0 on Sigma (not a displacement)
  Eigen::Vector3d section_coordinates = Eigen::Vector3d::Zero();  // y = (q1, p1, p2)
  Matrix4 monodromy = Matrix4::Identity();                        // Phi(T) at z0
  // Eigenvalues of the monodromy: lambda_u (largest modulus), the trivial pair (the two
  // closest to 1, larger first), 1 / lambda_u. Product 1 and the pair at 1 up to round-off.
  std::array<std::complex<double>, 4> multipliers{};
  double stability_index = 0.0;  // (lambda_u + 1 / lambda_u) / 2 (real part)
  // max |z(T) - z0| over the four components (the p2 row is not among the Newton
  // equations: this checks it).
  double periodicity_residual = 0.0;
  LyapunovSummary summary;
};

// Differential correction of the Lyapunov orbit of energy h > 0 from `guess` (section
// coordinates y, e.g. of a nearby orbit of the family) or, without one, from the linear
// orbit (0, 0, -sqrt(2 h / omega_p)). Single shooting over a period amplifies an error in q1
// by exp(lambda T) (~2000 for the ball and the PCR3BP L1), so without a guess, when the
// linear orbit is too far, h is quartered until the linear guess converges and the family is
// continued from there to h (the summary's message says from where; its integrations count
// all of it). Throws std::invalid_argument for h <= 0 or not finite,
// invalid options, or a system that is not conservative. Numerical failure is reported in
// the summary.
LyapunovOrbit lyapunov_orbit(const DynamicalSystem& system, const Saddle& saddle, double energy,
                             const LyapunovOrbitOptions& options = {},
                             const std::optional<Eigen::Vector3d>& guess = std::nullopt);

// The state on the orbit's section with section coordinates y (normal form).
State lyapunov_section_state(const Saddle& saddle, const Eigen::Vector3d& y);

struct LyapunovFamilyOptions {
  LyapunovOrbitOptions orbit;
  // Pseudo-arclength settings; target_parameter is set to the end energy by
  // lyapunov_family. Steps are measured in (y, h), both in normal-form units.
  ContinuationOptions continuation = default_continuation();
  // 0: report every point of the branch, each corrected at its own energy from the point
  // (the branch's corrector tolerance is absolute); N >= 2: report N orbits at energies
  // evenly spaced in [h_start, h_end], each corrected at its energy from the branch
  // (interpolated guess).
  int orbits = 0;

  bool IsValid(std::string* error) const;

  static ContinuationOptions default_continuation() {
    ContinuationOptions c;
    c.initial_step = 1e-3;
    c.max_step = 2e-2;
    c.min_step = 1e-10;
    c.corrector.residual_tolerance = 1e-10;
    c.corrector.max_iterations = 8;
    c.detect_closure = false;
    c.max_steps = 400;
    return c;
  }
};

struct LyapunovFamily {
  std::vector<LyapunovOrbit> orbits;  // in order of the branch (or of the energies)
  Branch branch;                      // the pseudo-arclength branch in (y, h)
  // True when the branch reached h_end and every reported orbit converged.
  bool complete = false;
  std::string message;
  double wall_seconds = 0.0;
};

// The family from h_start to h_end (both > 0, different). The first orbit is corrected from
// the linear guess at h_start (take it small, where the linear orbit is close). Throws
// std::invalid_argument as lyapunov_orbit; a first orbit that does not converge gives an
// empty family with complete = false and the reason in `message`.
LyapunovFamily lyapunov_family(const DynamicalSystem& system, const Saddle& saddle, double h_start,
                               double h_end, const LyapunovFamilyOptions& options = {});

}  // namespace escape
