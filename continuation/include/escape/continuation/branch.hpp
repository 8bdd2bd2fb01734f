#pragma once
// Branch: what a continuation run returns. The points of the traced curve F(x, s) = 0 in
// the order they were computed, the special points found between them, and the summary
// of the run (why it stopped, how much work it took).

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace escape {

struct BranchPoint {
  double parameter = 0.0;     // s
  Eigen::VectorXd state;      // x
  double residual = 0.0;      // max |F(x, s)|
  int newton_iterations = 0;  // of the correction that produced this point
  // Pseudo-arclength from the previous point, tangent_prev . (y - y_prev); 0 at the start.
  double step_size = 0.0;
  // Unit tangent (dx, ds) of the branch here, oriented in the direction of travel.
  Eigen::VectorXd tangent;
  // Only with a stability callback: its eigenvalues (sorted by decreasing real part, real
  // parts equal to stability_tolerance counting as equal, then by decreasing imaginary part)
  // and how many have a positive real part.
  Eigen::VectorXcd eigenvalues;
  std::optional<int> unstable_count;

  // ds/d(arclength): its sign change marks a fold.
  double tangent_parameter() const { return tangent(tangent.size() - 1); }
};

enum class SpecialPointType {
  kFold,              // the parameter turns back: ds/d(arclength) changes sign
  kHopf,              // a complex pair crosses the imaginary axis
  kBranchSaddleNode,  // a real eigenvalue crosses zero (branch point or saddle-node)
  kStabilityChange,   // the unstable count changes in a way neither of the above explains
};

// "fold", "hopf", "branch/saddle-node", "stability change".
std::string to_string(SpecialPointType type);

struct SpecialPoint {
  SpecialPointType type = SpecialPointType::kFold;
  double parameter = 0.0;
  Eigen::VectorXd state;
  Eigen::VectorXd tangent;
  // Index in Branch::points of the first point past the special point: it lies between
  // points[step - 1] and points[step].
  int step = 0;
  // True when the location converged: the bracket shrank to
  // ContinuationOptions::location_tolerance, or (folds) ds/d(arclength) vanished exactly at
  // the reported point. The width of the final bracket along the branch (pseudo-arclength)
  // either way.
  bool located = false;
  double arclength_bracket = 0.0;
  // Stability changes only: the unstable counts on both sides, and the eigenvalues at the
  // reported point (the first one with the new count).
  std::optional<int> unstable_before;
  std::optional<int> unstable_after;
  Eigen::VectorXcd eigenvalues;
};

enum class ContinuationStopReason {
  kTargetReached,         // the last point is at s = target_parameter exactly
  kClosedLoop,            // the branch came back to its start point
  kMaxSteps,              // max_steps accepted steps
  kStepSizeBelowMinimum,  // the corrector kept failing while the step was halved
  kCorrectorFailed,       // the start point itself could not be corrected
  kParameterLeftBounds,   // the last point is on parameter_min or parameter_max
  // The branch reached an end of the problem's parameter_range (where F is defined, e.g. a
  // model's c_h >= 0): the last point is on an included end, or within min_step of an
  // excluded one.
  kParameterRangeEnd,
};

// "target reached", "closed loop", "max steps", "step size below minimum",
// "corrector failed", "parameter left bounds", "parameter range end".
std::string to_string(ContinuationStopReason reason);

struct ContinuationSummary {
  ContinuationStopReason stop_reason = ContinuationStopReason::kCorrectorFailed;
  std::string message;        // what happened at the end, with the numbers
  std::string corrector;      // name of the corrector used, e.g. "newton"
  int steps = 0;              // accepted steps (points - 1)
  int rejected_steps = 0;     // steps retried with half the arclength
  int newton_iterations = 0;  // all corrector iterations: steps, rejections, locations
  int special_points = 0;
  double max_residual = 0.0;  // max over the points of max |F|
  double arclength = 0.0;     // sum of the step sizes
  double final_step_size = 0.0;
  double wall_time_seconds = 0.0;

  // One line: stop reason, steps, iterations, special points, residual, wall time.
  std::string BriefReport() const;
};

struct Branch {
  std::string parameter_name = "s";
  std::vector<std::string> state_names;  // one per state component
  std::vector<BranchPoint> points;
  std::vector<SpecialPoint> special_points;  // in the order met along the branch
  ContinuationSummary summary;
};

}  // namespace escape
