#pragma once
// The Lyapunov periodic orbit of energy h of one centre mode of a conservative index-1 saddle
// in N >= 2 DOF (Zhong & Ross, section 2: the periodic orbit S^1_h of the linear system,
// continued into the nonlinear one; for N = 2 the saddle's one Lyapunov orbit), for the stable
// tube (stable_tube.hpp). The family of a centre mode, with its multipliers and special points,
// is centre_mode_family.hpp.
//
// Generic: no symmetry of the model is used, so it works for every saddle x centre^(N-1) of the
// library's models (ball, arch, ship, PCR3BP, the spatial CR3BP) and plugins. In the saddle's
// normal-form coordinates w = C^-1 (z - z*) = (q1, .., qN, p1, .., pN) the linear periodic orbit
// of mode k (1 .. N-1, of frequency omega_k) and energy h is q_k + i p_k = r e^(-i omega_k t),
// r = sqrt(2 h / omega_k), every other coordinate 0. The section Sigma = {q_k = 0} is crossed
// twice per revolution; the orbit's initial state is taken on it with q_k decreasing
// (p_k < 0), and y = w without q_k (2N - 1 coordinates, (q1, p1, p2) for N = 2) are its section
// coordinates.
//
// The start is found by orthogonal collocation (from the linear orbit at h, or continued
// from a smaller energy) in the normal-form coordinates (continuation/
// periodic_orbit_family.hpp): the boundary-value problem of the whole orbit, with the
// unfolding parameter that a conservative system needs, the phase condition q_k(0) = 0 and
// the energy condition h(w(0)) = h. The multipliers come from the variational equations
// integrated over the period (for a collocation orbit from its best-conditioned point,
// orbit_monodromy). The trivial pair is the multiplier of the flow direction,
// f . M f / |f|^2, and the one the product of M's middle eigenvalues leaves: each of the
// pair's eigenvalues is a Jordan block's, split by the square root of M's error (their
// product is not). multiplier_error = max(|lambda_u lambda_s - 1|, |trivial - 1|); an orbit
// above multiplier_tolerance is not converged ("multipliers inaccurate").
//
// The collocation orbit is finished by differential correction (single shooting): Newton on
// the square system of 2N - 1 equations
//   w_i(P) - w_i = 0 for every i but q_k and p_k,  H(z0) - H(z*) - h = 0,
// P(y) the first return to Sigma in the same direction after a full revolution (time T(y)),
// the p_k component of the periodicity being implied by the others and energy conservation.
// Its Jacobian is exact: the state transition matrix Phi(T) from the variational equations,
// projected onto Sigma with the return-time correction
// dP/dz0 = (I - f(P) grad(q_k)^T / (grad(q_k) . f(P))) Phi(T).
//
// Energies are h = H(z) - H(z*), above the saddle (the full Hamiltonian, as
// EnergySection's full mode). For small h the difference would cancel (H(z*) ~ 1.5 for the
// PCR3BP carries a round-off of 3e-16, 3 % of h = 1e-14), so there it is computed as the
// integral of grad H . dz along the segment from z* (Gauss-Legendre), accurate relative to h.
//
// On a TwoDofSystem the kernel runs on the fixed-size 2-DOF types, on any other system on
// dynamic ones (the same operations).
//
//   const Saddle saddle = analyze_saddle(system, guess);
//   LyapunovOrbitOptions options;
//   options.mode = centre_mode_in_plane(saddle, 2);  // centre_mode_family.hpp; 1 for N = 2
//   LyapunovOrbit orbit = lyapunov_orbit(system, saddle, 0.01, options);
//   if (orbit.summary.converged()) use(orbit.period, orbit.multipliers);

#include <array>
#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "escape/core/dynamical_system.hpp"
#include "escape/core/flow.hpp"
#include "escape/core/saddle.hpp"

namespace escape {

struct LyapunovOrbitOptions {
  // The centre mode k, 1 .. N-1 (the normal form's q_k: omegas ascending; for N = 2 the one
  // centre mode). It must have a positive Krein sign (its orbits lie above the saddle's
  // energy).
  int mode = 1;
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
  // Converged also needs the multipliers' error (LyapunovSummary::multiplier_error) at most
  // this.
  double multiplier_tolerance = 1e-6;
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
  kConverged,              // residual (or step) below tolerance
  kMaxIterations,          // Newton did not converge within max_iterations
  kNoReturn,               // the orbit did not come back to Sigma (integration failure, too long)
  kSingularJacobian,       // the Newton matrix could not be inverted
  kNotPeriodic,            // converged by collocation, but the initial state integrated over the
                           // period misses itself by more than the family's periodicity_tolerance
  kInaccurateMultipliers,  // the orbit converged, its multipliers miss the Hamiltonian
                           // structure by more than multiplier_tolerance
};

// "converged", "max iterations", "no return to the section", "singular jacobian", "not
// periodic on the flow", "multipliers inaccurate".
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
  // max(|lambda_u lambda_s - 1|, |trivial - 1|) of the multipliers, and multiplier_tolerance.
  double multiplier_error = 0.0;
  double multiplier_tolerance = 0.0;
  double wall_seconds = 0.0;

  bool converged() const { return stop == LyapunovStop::kConverged; }
  std::string BriefReport() const;
};

// From the collocation (when the differential correction does not improve its orbit),
// summary.residual is the collocation residual relative to the orbit's size in normal-form
// units and summary.tolerance the collocation's residual_tolerance; from the differential
// correction, the shooting residual.
struct LyapunovOrbit {
  double energy = 0.0;       // h = H(z0) - H(z*) (the value reached, not the target)
  double hamiltonian = 0.0;  // H(z0), the model's own value
  double period = 0.0;
  int mode = 1;  // the centre mode k
  // z0 on Sigma (not a displacement); q_k decreasing there near the saddle (far along a
  // family the collocation's start stays on Sigma, its direction may turn).
  Eigen::VectorXd initial_state;
  Eigen::VectorXd section_coordinates;  // y = w without q_k
  Eigen::MatrixXd monodromy;            // Phi(T) at z0
  // lambda_u (the monodromy's eigenvalue of largest modulus), the trivial pair (larger
  // first, see above), lambda_s (smallest modulus), from the monodromy at multiplier_state
  // (z0 for an orbit of the differential correction).
  std::array<std::complex<double>, 4> multipliers{};
  // N > 2: the 2N - 4 other middle eigenvalues (the other centre modes' pairs; the trivial
  // pair is the two middle eigenvalues nearest 1), farthest from 1 first.
  std::vector<std::complex<double>> other_multipliers;
  Eigen::VectorXd multiplier_state;
  double stability_index = 0.0;  // (lambda_u + 1 / lambda_u) / 2 (real part)
  // max |z(T) - z0| over the 2N components (the p_k row is not among the Newton equations:
  // this checks it).
  double periodicity_residual = 0.0;
  LyapunovSummary summary;
};

// The Lyapunov orbit of energy h > 0. With `guess` (section coordinates y, e.g. of a nearby
// orbit of the family): differential correction from it, nothing else. Without one: the
// orbit is found on the family by collocation (from the linear orbit at h, or at a quarter
// of h, a sixteenth, ... when the linear orbit is too far, continued from there to h) and
// finished by differential correction (the summary's message says how; its iterations and
// integrations count all of it). Throws std::invalid_argument for h <= 0 or not finite,
// invalid options, a mode outside 1 .. N-1 or of negative Krein sign, a saddle of another
// size than the system, a guess that is not finite or not of 2N - 1 entries, or a system that
// is not conservative. Numerical failure is reported in the summary.
LyapunovOrbit lyapunov_orbit(const DynamicalSystem& system, const Saddle& saddle, double energy,
                             const LyapunovOrbitOptions& options = {},
                             const std::optional<Eigen::VectorXd>& guess = std::nullopt);

// The state on mode k's section with section coordinates y (normal form, 2N - 1 entries).
// Throws std::invalid_argument for a mode outside 1 .. N-1 or a y of another size.
Eigen::VectorXd lyapunov_section_state(const Saddle& saddle, int mode, const Eigen::VectorXd& y);

}  // namespace escape
