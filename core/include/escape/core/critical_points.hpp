#pragma once
// All equilibria (critical points of the flow) of a system inside a box of positions,
// with their type.
//
// Method: a grid of starting positions q0 covers the box; at each, the momenta are first
// solved from the position part of the equilibrium condition, dH/dp (q0, p) = 0 (Newton
// in p; exact in one step when H is quadratic in p, e.g. p = 0 for a mechanical system,
// p = (-y, x) in the rotating frame), then the full equilibrium f(z) = 0 is solved with
// Ceres from (q0, p0). Converged solutions inside the box are deduplicated by position.
//
// Type from the eigenvalues of M = J Hess H (the conservative part):
//   saddle x center (index-1 saddle: +-lambda, +-i omega), center x center, saddle x
//   saddle (two real pairs), complex saddle (a quartet +-a +-i b), degenerate (a zero
//   eigenvalue, or a pattern that fits none of these);
// and, when the system is damped, from the eigenvalues of A = M + D: the number of
// eigenvalues with positive real part (sink, index-1 saddle, ...), or non-hyperbolic.

#include <Eigen/Core>
#include <array>
#include <complex>
#include <string>
#include <vector>

#include "escape/core/dynamical_system.hpp"
#include "escape/core/equilibrium.hpp"
#include "escape/core/model_registry.hpp"
#include "escape/core/parameters.hpp"
#include "escape/core/types.hpp"

namespace escape {

enum class CriticalPointType {
  kSaddleCenter,   // +-lambda, +-i omega_p
  kCenterCenter,   // +-i omega_1, +-i omega_2
  kSaddleSaddle,   // +-lambda_1, +-lambda_2
  kComplexSaddle,  // +-a +-i b, a, b != 0
  kDegenerate,     // a zero eigenvalue or an unclassifiable spectrum
};

// Type of a critical point of the damped linearization A = M + D.
enum class DampedPointType {
  kConservative,   // D = 0: the M type is the whole story
  kSink,           // all eigenvalues Re < 0
  kIndex1Saddle,   // one Re > 0, three Re < 0
  kIndex2Saddle,   // two Re > 0, two Re < 0
  kIndex3Saddle,   // three Re > 0, one Re < 0
  kSource,         // all Re > 0
  kNonHyperbolic,  // some eigenvalue with Re = 0 (within tolerance)
};

std::string to_string(CriticalPointType type);
std::string to_string(DampedPointType type);

// Classification of the spectrum of a Hamiltonian matrix M. An eigenvalue counts as real
// (imaginary, zero) when its imaginary (real, both) part is <= tolerance * max |eig|.
CriticalPointType classify_hamiltonian_spectrum(const Matrix4& M, double tolerance = 1e-8);
// Classification of A = M + D; `conservative` selects kConservative.
DampedPointType classify_damped_spectrum(const Matrix4& A, bool conservative,
                                         double tolerance = 1e-8);

// An axis-aligned box of positions (q1, q2).
struct PositionBox {
  Eigen::Vector2d lower = Eigen::Vector2d::Constant(-1.0);
  Eigen::Vector2d upper = Eigen::Vector2d::Constant(1.0);

  bool contains(const Eigen::Vector2d& q, double margin = 0.0) const;
  double diagonal() const { return (upper - lower).norm(); }
  bool IsValid(std::string* error) const;
};

struct CriticalPointOptions {
  // Starting positions per axis: grid_points^2 starts, cell centres of a regular grid.
  int grid_points = 9;
  // Newton steps for dH/dp (q0, p) = 0 at each start.
  int momentum_iterations = 20;
  // Two solutions are the same critical point when their positions differ by at most
  // duplicate_tolerance * box diagonal (max norm).
  double duplicate_tolerance = 1e-7;
  // Relative tolerance for real / imaginary / zero eigenvalues (see classify_*).
  double spectrum_tolerance = 1e-8;
  EquilibriumOptions equilibrium;

  bool IsValid(std::string* error) const;
};

struct CriticalPoint {
  State state = State::Zero();
  double energy = 0.0;    // H at the point
  double residual = 0.0;  // max |f| at the point
  CriticalPointType type = CriticalPointType::kDegenerate;
  DampedPointType damped_type = DampedPointType::kConservative;
  std::array<std::complex<double>, 4> eigenvalues_M{};  // sorted by real, then imaginary part
  std::array<std::complex<double>, 4> eigenvalues_A{};
  int unstable_dimension_A = 0;  // eigenvalues of A with Re > 0
  int starts = 0;                // grid starts that converged to this point
  std::string name;              // the model's name for it ("" if it has none)
};

struct CriticalPointsSummary {
  int starts = 0;        // grid starts tried
  int converged = 0;     // starts whose solve met the residual tolerance
  int failed = 0;        // starts that did not converge (or hit a singularity)
  int outside_box = 0;   // converged starts that left the box
  int from_named = 0;    // points found only from the model's named guesses
  double seconds = 0.0;  // wall time
  std::string BriefReport() const;
};

struct CriticalPointsResult {
  std::vector<CriticalPoint> points;  // ordered by q1, then q2
  CriticalPointsSummary summary;

  // The point with the given name; throws std::invalid_argument listing the names.
  const CriticalPoint& named(const std::string& name) const;
  int count(CriticalPointType type) const;
};

// Throws std::invalid_argument for an invalid box or options.
CriticalPointsResult critical_points(const TwoDofSystem& system, const PositionBox& box,
                                     const CriticalPointOptions& options = {});

// The same for a registered model with the given parameter values; the model's named
// equilibria are solved from their guesses too, name the points they land on, and are
// added if the grid missed them (counted in summary.from_named).
CriticalPointsResult critical_points(const ModelEntry& model, const ParameterValues& values,
                                     const PositionBox& box,
                                     const CriticalPointOptions& options = {});

}  // namespace escape
