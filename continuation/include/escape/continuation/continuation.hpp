#pragma once
// Pseudo-arclength continuation of a branch F(x, s) = 0 from a start point (x0, s0).
//
//   ContinuationProblem problem;
//   problem.function = ...;                 // F and [dF/dx | dF/ds]
//   ContinuationOptions options;
//   options.target_parameter = 3.0;
//   const Branch branch = continue_branch(problem, x0, s0, options);
//   std::cout << branch.summary.BriefReport() << "\n";
//
// Each step predicts along the unit tangent t (the null vector of the n x (n+1) Jacobian,
// oriented by the previous tangent), y_pred = y + h t, and corrects on the hyperplane
// t . (y - y_pred) = 0. The branch is followed through folds (s turns back), which are
// located on the way, as are changes of stability when the problem has a stability
// callback. The step h grows after fast corrections and is halved after a failed one.

#include <Eigen/Core>
#include <limits>
#include <optional>
#include <string>

#include "escape/continuation/branch.hpp"
#include "escape/continuation/corrector.hpp"
#include "escape/continuation/problem.hpp"
#include "escape/core/parameters.hpp"
#include "escape/core/progress.hpp"

namespace escape {

// Which way to leave the start point when there is no target parameter.
enum class ContinuationDirection { kIncreasingParameter, kDecreasingParameter };

struct ContinuationOptions {
  // Stop exactly at s = target_parameter (the first time the branch gets there); the
  // branch leaves the start towards it. Without a target, `direction` decides.
  std::optional<double> target_parameter;
  ContinuationDirection direction = ContinuationDirection::kIncreasingParameter;
  // Stop on the bound (the last point lies on it) when the branch leaves [min, max].
  double parameter_min = -std::numeric_limits<double>::infinity();
  double parameter_max = std::numeric_limits<double>::infinity();
  // Where F is defined at all (a model's parameter range, e.g. c_h >= 0; unbounded by
  // default). s0 and the target must lie in it. A branch that gets to an included end stops
  // exactly on it, like on parameter_min / max, found from the predictor that crosses it
  // rather than by halving the step against a model that cannot be evaluated beyond it; an
  // excluded end (mu > 0) cannot be landed on, so the predictor goes at most halfway to it
  // and the branch stops once it is within min_step of it. Either is kParameterRangeEnd,
  // unless parameter_min / max is at least as tight (then kParameterLeftBounds).
  ParameterRange parameter_range;

  // Pseudo-arclength step in the Euclidean norm of y = (x, s).
  double initial_step = 1e-2;
  double min_step = 1e-8;
  double max_step = 1e-1;
  double step_growth = 1.5;  // after a correction of <= fast_iterations
  int fast_iterations = 3;
  double step_shrink = 0.5;  // after a failed or rejected step
  // A step whose tangent turns by more than this (radians) is rejected: it may have
  // jumped to another branch.
  double max_tangent_angle = 0.5;
  int max_steps = 1000;  // at most kMaxStepsLimit: the points are kept in memory
  static constexpr int kMaxStepsLimit = 100000;

  CorrectorOptions corrector;

  // Special points are located along the branch to this pseudo-arclength.
  bool detect_folds = true;
  bool detect_stability_changes = true;  // needs ContinuationProblem::stability
  double location_tolerance = 1e-10;
  int max_location_iterations = 100;  // at most kMaxLocationIterationsLimit
  static constexpr int kMaxLocationIterationsLimit = 10000;
  // An eigenvalue is unstable when Re > tolerance * max(1, max |eig|), and real when
  // |Im| <= the same bound.
  double stability_tolerance = 1e-9;

  // Closed loop: the branch crosses back through the hyperplane orthogonal to the start
  // tangent, near the start, and a correction on that hyperplane lands within
  // closure_tolerance (Euclidean, in (x, s)) of the start point.
  bool detect_closure = true;
  double closure_tolerance = 1e-6;

  // Called after each accepted step with (steps, max_steps); empty: no reports.
  ProgressCallback progress;

  // False (and the reason, naming the value, in *error) if an option is out of range.
  bool IsValid(std::string* error) const;
};

// The smallest min_step continue_branch accepts from the start (x0, s0): 16 eps |(x0, s0)|,
// the spacing of doubles there (a shorter step would not move the predictor).
double step_resolution(const Eigen::VectorXd& x0, double s0);

// Traces the branch through (x0, s0); x0 need not solve F = 0 exactly (it is first
// corrected at s = s0). Throws std::invalid_argument for invalid options, a problem
// without a function, a non-finite or empty start, s0 outside the bounds or the parameter
// range, a target equal to s0, or a min_step below step_resolution(x0, s0);
// numerical outcomes (corrector failures, min step) end up in branch.summary.
Branch continue_branch(const ContinuationProblem& problem, const Eigen::VectorXd& x0, double s0,
                       const ContinuationOptions& options = {});
// The same with another corrector (e.g. CeresCorrector).
Branch continue_branch(const ContinuationProblem& problem, const Eigen::VectorXd& x0, double s0,
                       const ContinuationOptions& options, const Corrector& corrector);

}  // namespace escape
