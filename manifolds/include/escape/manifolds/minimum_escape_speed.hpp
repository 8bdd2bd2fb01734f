#pragma once
// The smallest kick that escapes: the minimum over directions of the threshold speed
// (threshold_speed.hpp) at a configuration q0 (kick_problem.hpp), with the velocity that
// achieves it.
//
// The directions are unit vectors of S^(N-1), charted by N - 1 hyperspherical angles
// (direction_from_angles; one angle in 2 DOF). The threshold speed is a function of them with
// kinks (where the first escape window changes) and jumps (where one closes), so the search is
// derivative-free, with NLopt in two stages, each in an orthogonal frame that maps the centre
// of its box of angles to the stage's centre direction (away from the chart's poles):
//   1. global: GN_DIRECT_L (default; deterministic) or GN_CRS2_LM (random, seeded) over the
//      whole sphere, centred on the direction from q0 towards the saddle, for
//      global_evaluations threshold speeds at global_tolerance;
//   2. local: LN_BOBYQA (default), LN_COBYLA or LN_NELDERMEAD from the best direction found,
//      within local_radius of it in every angle, at the threshold's own tolerance, until the
//      angles move by less than angle_tolerance, the speed by less than speed_tolerance
//      (relative), or local_evaluations threshold speeds.
// docs/escape.md explains the choice.
// A direction with no escape up to the scan's bound counts as the bound (a lower bound of its
// threshold; it cannot be the minimum unless no direction escapes, which is reported). An
// undecided orbit stops the search (NLopt's forced stop), reported with its direction.
// How the minimum is known to be the smallest: along each direction the scan from the
// energetic bound (with its resolution, threshold_speed.hpp); over directions, the global
// stage's coverage (a basin narrower than DIRECT's cells after global_evaluations can be
// missed) and the local stage's convergence.
//
//   const MinimumEscapeSpeed m = minimum_escape_speed(problem);
//   m.speed, m.velocity, m.state, m.transit_time, m.stages[0].algorithm, m.stages[1].stop

#include <Eigen/Core>
#include <string>
#include <vector>

#include "escape/core/progress.hpp"
#include "escape/manifolds/kick_problem.hpp"
#include "escape/manifolds/threshold_speed.hpp"

namespace escape {

enum class GlobalSearch { kDirectL, kCrs2Lm };
enum class LocalSearch { kBobyqa, kCobyla, kNelderMead, kNone };

// NLopt's names: "GN_DIRECT_L", "GN_CRS2_LM", "LN_BOBYQA", "LN_COBYLA", "LN_NELDERMEAD", "none".
std::string to_string(GlobalSearch search);
std::string to_string(LocalSearch search);

// How an NLopt stage stopped: nlopt::result, by its name.
enum class OptimizerStop {
  kSuccess,
  kStopValueReached,
  kFtolReached,
  kXtolReached,
  kMaxEvaluationsReached,
  kMaxTimeReached,
  kFailure,
  kInvalidArguments,
  kOutOfMemory,
  kRoundoffLimited,
  kForcedStop,
};

// "SUCCESS", "STOPVAL_REACHED", "FTOL_REACHED", "XTOL_REACHED", "MAXEVAL_REACHED",
// "MAXTIME_REACHED", "FAILURE", "INVALID_ARGS", "OUT_OF_MEMORY", "ROUNDOFF_LIMITED",
// "FORCED_STOP".
std::string to_string(OptimizerStop stop);

struct OptimizerStage {
  std::string algorithm;  // NLopt's name
  int evaluations = 0;    // threshold speeds computed
  OptimizerStop stop = OptimizerStop::kFailure;
  double best_speed = 0.0;
  Eigen::VectorXd best_direction;  // of best_speed (empty if none converged)
};

struct MinimumEscapeOptions {
  // The most threshold speeds a stage may compute (each is a scan of orbits).
  static constexpr int kMaxEvaluationsLimit = 100000;

  ThresholdOptions threshold;  // the local stage's threshold speeds (and the final one)
  GlobalSearch global = GlobalSearch::kDirectL;
  int global_evaluations = 48;     // 3 .. kMaxEvaluationsLimit
  double global_tolerance = 1e-6;  // the threshold's relative tolerance in the global stage
  LocalSearch local = LocalSearch::kBobyqa;
  int local_evaluations = 60;  // 2 .. kMaxEvaluationsLimit (unless local is kNone)
  // [rad]; 0: twice the spacing of global_evaluations points spread evenly over the box of
  // N - 1 angles (volume 2 pi^(N-1)): 2 (2 pi^(N-1) / global_evaluations)^(1/(N-1)), at most
  // pi; 4 pi / global_evaluations in 2 DOF.
  double local_radius = 0.0;
  double angle_tolerance = 1e-7;   // [rad]
  double speed_tolerance = 1e-11;  // relative change of the best speed
  unsigned seed = 1;               // GN_CRS2_LM's random numbers
  // Called after each threshold speed with (computed, at most global_evaluations +
  // local_evaluations, or + 1 without a local stage); empty: no reports.
  ProgressCallback progress;

  bool IsValid(std::string* error) const;
};

enum class MinimumStop {
  kConverged,          // both stages ran; the final threshold converged
  kEscapesAtRest,      // q0 at rest escapes: the minimum is 0
  kNoEscapeUpToBound,  // no direction escapes up to the scan's bound
  kUndecided,          // an undecided orbit stopped the search (message)
  kFailed,             // a threshold search failed otherwise, or NLopt did (message)
};

// "converged", "escapes at rest", "no escape up to the bound", "undecided", "failed".
std::string to_string(MinimumStop stop);

struct MinimumEscapeSpeed {
  MinimumStop stop = MinimumStop::kFailed;
  std::string message;
  double speed = 0.0;          // |qdot| of the minimizing kick
  Eigen::VectorXd velocity;    // qdot = speed x direction, one entry per degree of freedom
  Eigen::VectorXd direction;   // unit; empty when q0 escapes from rest
  std::vector<double> angles;  // of the direction (angles_of)
  Eigen::VectorXd state;       // (q0, p(velocity)): the minimizing initial state, 2N entries
  double transit_time = 0.0;   // when that orbit crosses the neck (EscapeResult::transit_time)
  ThresholdSpeed threshold;    // along the minimizing direction (bracket, v_E, scan)
  std::vector<OptimizerStage> stages;  // global, then local
  int evaluations = 0;                 // threshold speeds computed in all
  long integrations = 0;               // orbits classified in all
  double wall_seconds = 0.0;

  bool converged() const {
    return stop == MinimumStop::kConverged || stop == MinimumStop::kEscapesAtRest;
  }
};

// The unit direction of N - 1 hyperspherical angles (N = angles.size() + 1):
//   d_1 = cos a_1, d_k = sin a_1 ... sin a_(k-1) cos a_k, d_N = sin a_1 ... sin a_(N-1),
// in 2 DOF (cos a, sin a). Throws std::invalid_argument for no angle or a non-finite one.
Eigen::VectorXd direction_from_angles(const std::vector<double>& angles);
// The angles of a non-zero direction (N >= 2 entries): a_1 ... a_(N-2) in [0, pi],
// a_(N-1) in (-pi, pi]. Throws std::invalid_argument for fewer than 2 entries, a non-finite
// or a zero vector.
std::vector<double> angles_of(const Eigen::VectorXd& direction);

// Throws std::invalid_argument for invalid options, the scan from rest included where q0 is
// at or above the saddle's energy (ThresholdOptions::IsValid). An exception inside the
// search (a kick that starts beyond the far section, a model's error) ends it as kFailed
// with its message.
MinimumEscapeSpeed minimum_escape_speed(const KickProblem& problem,
                                        const MinimumEscapeOptions& options = {});

}  // namespace escape
