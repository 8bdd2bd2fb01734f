#pragma once
// Corrector: the interface of the step that brings a predicted point y = (x, s) back onto
// the branch. It solves the square bordered system
//   F(x, s) = 0,  normal . (y - anchor) = 0
// of n + 1 equations in n + 1 unknowns. Pseudo-arclength continuation uses the previous
// tangent as the normal and the predictor as the anchor (the hyperplane through the
// predictor orthogonal to the tangent cuts the branch transversally, even at a fold); a
// natural-parameter solve at s = s* uses normal e_s and an anchor with s = s*.
//
// Implementations: NewtonCorrector (newton_corrector.hpp), CeresCorrector
// (ceres_corrector.hpp).

#include <Eigen/Core>
#include <limits>
#include <string>

#include "escape/continuation/problem.hpp"

namespace escape {

struct CorrectorOptions {
  // Converged when max |F| <= residual_tolerance and the constraint holds to the same
  // tolerance (relative to max(1, |anchor|)).
  double residual_tolerance = 1e-12;
  int max_iterations = 10;

  // False (and the reason, naming the value, in *error) if an option is out of range.
  bool IsValid(std::string* error) const;
};

// The hyperplane normal . (y - anchor) = 0 that closes the system; both have size n + 1.
struct HyperplaneConstraint {
  Eigen::VectorXd normal;
  Eigen::VectorXd anchor;
};

// How a correction stopped.
enum class CorrectionStop {
  kConverged,         // residual and constraint within the tolerance
  kEvaluationFailed,  // F could not be evaluated (the message has the reason)
  kSingular,          // the bordered Jacobian is singular
  kNotFinite,         // the update is not finite
  kMaxIterations,     // not within the tolerance after max_iterations
};

std::string to_string(CorrectionStop stop);

struct CorrectionResult {
  CorrectionStop stop = CorrectionStop::kMaxIterations;
  bool converged() const { return stop == CorrectionStop::kConverged; }
  Eigen::VectorXd solution;                                   // y = (x, s) at the last iterate
  int iterations = 0;                                         // Newton steps (or Ceres iterations)
  double residual = std::numeric_limits<double>::infinity();  // max |F| at `solution`
  std::string message;  // why it did not converge (empty on success)
};

class Corrector {
 public:
  virtual ~Corrector() = default;

  // A short name for reports, e.g. "newton".
  virtual std::string name() const = 0;

  // Solves the bordered system from `guess`. Numerical failure (no convergence, an
  // evaluation that failed, a singular system) is reported in the result, never thrown.
  virtual CorrectionResult correct(const ContinuationProblem& problem, const Eigen::VectorXd& guess,
                                   const HyperplaneConstraint& constraint,
                                   const CorrectorOptions& options) const = 0;
};

}  // namespace escape
