#pragma once
// Bifurcations along a family of periodic orbits (periodic_orbit_family.hpp) from the Floquet
// multipliers, and the switch onto the branch that crosses the family at a branch point.
//
// Multipliers. The monodromy M of an orbit of a system with a first integral I has the
// trivial pair at +1 (the flow direction f(x0), and the family direction: a Jordan block).
// It is removed exactly, not by picking the two eigenvalues closest to 1 (at a branch point
// another pair is there too): on the section n . dx = 0 at fixed energy grad I . dx = 0
// (orthonormal basis B), the reduced return map is P = B^T (I - f n^T / (n . f)) M B, of size
// 2N - 2, whose eigenvalues are the non-trivial multipliers. They are grouped into pairs
// (lambda, 1 / lambda), the largest modulus first with the one closest to its inverse; each
// pair's trace t = Re(lambda + lambda') is 2 cos(theta) on the unit circle, beyond +-2 on the
// real axis. The traces are listed in decreasing order. Along a family M is orbit_monodromy's:
// at the orbit's best-conditioned mesh point, from the flow's variational equations when the
// problem has them; `error` says how well the result keeps the Hamiltonian structure.
//
// Test functions. Pair k of the ordered list passes through +1 where t_k - 2 changes sign (a
// branch point: a new family of the same period crosses this one) and through -1 where
// t_k + 2 does (a period doubling). Between two orbits of the family with a sign change, the
// crossing is located by find_root on the family's parameter s, each trial orbit corrected at
// its s from the interpolation of the two. Folds in s come from the continuation itself.
//
// Branch switching. At a branch point of a family that lies in the fixed set of a reflection
// R (diagonal of +-1, R f(R x) = f(x), e.g. the CR3BP's z -> -z with the planar family in
// z = p_z = 0), M commutes with R, and the multiplier 1 of the pair that crossed has its
// eigenvector v0 in R's -1 subspace: the direction that breaks the symmetry. Transported
// along the orbit by the linearized flow (collocation_variation) it is periodic, the new
// branch's tangent; the first orbit on it is corrected with its component along it fixed
// (correct_periodic_orbit_along), and the branch is continued from there. The two signs of
// the amplitude give the two mirror-image branches (R maps one onto the other).

#include <Eigen/Core>
#include <complex>
#include <string>
#include <vector>

#include "escape/continuation/periodic_orbit_family.hpp"
#include "escape/core/root_finding.hpp"

namespace escape {

struct FloquetMultipliers {
  // All 2N eigenvalues of the monodromy, largest modulus first.
  std::vector<std::complex<double>> all;
  // The non-trivial pairs (lambda, lambda'), lambda' ~ 1 / lambda, in the order of traces.
  std::vector<std::pair<std::complex<double>, std::complex<double>>> pairs;
  std::vector<double> traces;  // Re(lambda + lambda') of each pair, decreasing
  // The trivial pair, both 1 for an exact monodromy: the multiplier of the flow direction,
  // f . M f / |f|^2, and det(M) (the product of `all`) over it and the pairs' product. (The two
  // eigenvalues of M closest to 1 are a Jordan block's: an error e of M splits them by ~sqrt(e).)
  std::pair<double, double> trivial{1.0, 1.0};
  // How far the multipliers are from the structure of a Hamiltonian orbit: the largest of
  // |lambda lambda' - 1| over the pairs and |t - 1| over the trivial pair.
  double error = 0.0;
};

// The multipliers of `orbit` from its monodromy at x(0) (e.g. collocation_monodromy of the same
// problem). Throws std::invalid_argument for a monodromy of another size than the problem's, or
// an orbit whose initial state lies on the section tangentially (n . f(x0) = 0).
FloquetMultipliers floquet_multipliers(const PeriodicOrbitProblem& problem,
                                       const PeriodicOrbitSolution& orbit,
                                       const Eigen::MatrixXd& monodromy);

// The same from orbit_monodromy (at its base point, on the section there perpendicular to f):
// what floquet_special_points uses. Throws std::invalid_argument for a size mismatch.
FloquetMultipliers floquet_multipliers(const PeriodicOrbitProblem& problem,
                                       const OrbitMonodromy& monodromy);

enum class FloquetPointType {
  kBranchPoint,     // a pair through +1
  kPeriodDoubling,  // a pair through -1
  kFold,            // s turns back along the family
};
// "branch_point", "period_doubling", "fold".
std::string to_string(FloquetPointType type);

struct FloquetSpecialPoint {
  FloquetPointType type = FloquetPointType::kFold;
  // The sign change is between family.orbits[index - 1] and family.orbits[index] (for a fold:
  // s turned back there, and `orbit` is family.orbits[index]).
  int index = 0;
  int pair = -1;                // the pair (in the order of traces) that crossed; -1 for a fold
  PeriodicOrbitSolution orbit;  // at the located crossing
  Eigen::MatrixXd monodromy;    // orbit_monodromy's, at its base point
  FloquetMultipliers multipliers;
  double test_value = 0.0;  // t - 2 (branch point) or t + 2 (period doubling) at `orbit`
  // How the location stopped (kConverged for a fold, which is not located further).
  RootStop location = RootStop::kConverged;
  int location_iterations = 0;
  std::string message;
  bool located() const { return location == RootStop::kConverged; }
};

struct FloquetBifurcationOptions {
  // The correction of each trial orbit (its mesh size is the family's).
  CollocationOptions collocation;
  // The crossing in s; converged when the bracket is below this (absolute, in s).
  double parameter_tolerance = 1e-13;
  int max_iterations = 60;
  bool branch_points = true;
  bool period_doublings = true;
  bool folds = true;

  bool IsValid(std::string* error) const;
};

// The special points of `family` (continued on `problem`), in the family's order. A crossing
// whose location fails is still listed, with location != kConverged and the reason in its
// message, at the better end of the last bracket. Throws std::invalid_argument for invalid
// options.
std::vector<FloquetSpecialPoint> floquet_special_points(
    const PeriodicOrbitProblem& problem, const PeriodicFamily& family,
    const FloquetBifurcationOptions& options = {});

// The multipliers of each orbit (floquet_multipliers of orbit_monodromy).
std::vector<FloquetMultipliers> orbit_multipliers(const PeriodicOrbitProblem& problem,
                                                  const std::vector<PeriodicOrbitSolution>& orbits);

// The same with the multipliers of family.orbits computed already (orbit_multipliers); throws
// std::invalid_argument also when there are not as many as orbits.
std::vector<FloquetSpecialPoint> floquet_special_points(
    const PeriodicOrbitProblem& problem, const PeriodicFamily& family,
    const std::vector<FloquetMultipliers>& multipliers,
    const FloquetBifurcationOptions& options = {});

// The symmetry-breaking direction at a branch point of a family in the fixed set of the
// reflection R = diag(reflection) (entries +-1): v0 in R's -1 subspace with (M - I) v0 ~ 0,
// unit length, its largest component positive, transported along the orbit; `orbit` is the
// branch point's orbit with these values (evaluate it with at(tau)). `residual` is
// |(M - I) v0|, `commutator` max |R M R - M| (large: the family is not R-symmetric).
struct BranchDirection {
  Eigen::VectorXd initial;
  PeriodicOrbitSolution orbit;
  double residual = 0.0;
  double commutator = 0.0;
};
// Throws std::invalid_argument for a reflection of the wrong size, with entries other than
// +-1 or without a -1 entry.
BranchDirection symmetry_breaking_direction(const PeriodicOrbitProblem& problem,
                                            const PeriodicOrbitSolution& orbit,
                                            const Eigen::VectorXd& reflection);

struct BranchSwitchOptions {
  // The first orbit's component along the direction (L2 over tau, the problem's units); its
  // sign chooses between the two mirror-image branches.
  double amplitude = 1e-3;
  // The new branch is followed to continuation.target (continuation.collocation is used for
  // the first orbit too).
  PeriodicFamilyOptions continuation;
  // The direction is refused when the family is not R-symmetric to this (max |R M R - M|
  // relative to max(1, max |M|)).
  double symmetry_tolerance = 1e-8;
};

struct BranchSwitch {
  BranchDirection direction;
  PeriodicOrbitCorrection first;  // the first orbit on the new branch
  PeriodicFamily branch;          // continued from it (empty when `first` failed)
  bool ok = false;
  std::string message;
};

// From the branch point's orbit onto the crossing branch, then along it. Throws
// std::invalid_argument as symmetry_breaking_direction, for a zero amplitude, invalid options,
// or a family that is not R-symmetric (commutator above symmetry_tolerance).
BranchSwitch switch_branch(const PeriodicOrbitProblem& problem,
                           const PeriodicOrbitSolution& branch_point,
                           const Eigen::VectorXd& reflection, const BranchSwitchOptions& options);

}  // namespace escape
