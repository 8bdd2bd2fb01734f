#pragma once
// The smallest speed along a direction d at which a kick at q0 escapes (kick_problem.hpp).
//
// 1. The energetic lower bound v_E(d): below it H - H(z*) < 0 at the start and the orbit
//    cannot escape (for a dissipative or conservative force).
// 2. An upward scan v_{k+1} = v_k + relative_step * max(v_k, v_ref) from v_0 = v_E, with
//    v_ref = v_E (relative steps), or the neck's speed scale beta1 w where v_E = 0, up to the
//    bound bound_factor * v_ref; the first escaping speed ends it. None: "no escape up to
//    the bound".
// 3. The root of the escape classifier's indicator between the last non-escaping and the
//    first escaping speed, by find_root (TOMS 748) to `tolerance` relative to the speed.
//
// The set of escaping speeds need not be an interval (an orbit can miss the neck at one speed
// and pass it after a bounce at a lower one); the result is the smallest escaping speed the
// scan resolves: escape windows narrower than the scan step can be missed, and if the
// bracket [v_{k-1}, v_k] holds several thresholds the root finder returns one of them. Every
// scan point below the result was decided as not escaping. An undecided orbit stops the
// search (reported with its speed and reason, never guessed).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "escape/manifolds/escape_classifier.hpp"
#include "escape/manifolds/kick_problem.hpp"

namespace escape {

struct ThresholdOptions {
  // The scan's resolution, relative to the speed (bound_factor - 1 or more: the scan is v_0
  // and the bound), coarse enough for at most kMaxScanPointsLimit speeds (max_scan_points).
  double relative_step = 0.05;
  double bound_factor = 4.0;  // the scan ends at bound_factor x v_ref; > 1
  // Width of the final bracket, relative to the speed: below relative_step and at least
  // RootOptions::kMinRelativeTolerance (4 eps; no bracket of doubles is narrower).
  double tolerance = 1e-10;
  int max_root_iterations = 100;  // 1 .. RootOptions::kMaxIterationsLimit

  static constexpr double kMaxScanPointsLimit = 10000;

  // The most speeds the scan classifies along one direction: v_0, log(bound_factor) /
  // log(1 + relative_step) geometric steps from v_ref and, for a scan from rest (v_E = 0,
  // q0 at or above the saddle's energy), 1 / relative_step linear ones up to v_ref first,
  // each rounded up.
  double max_scan_points(bool from_rest) const;

  // With from_rest, the scan from rest is checked too (threshold_speed and
  // minimum_escape_speed do so where q0 is at or above the saddle's energy).
  bool IsValid(std::string* error, bool from_rest = false) const;
};

// The smallest relative_step whose scan to bound_factor (> 1) stays within
// ThresholdOptions::kMaxScanPointsLimit speeds (to 1e-12 relative). Throws
// std::invalid_argument for a bound_factor that is not a finite number > 1.
double smallest_relative_step(double bound_factor, bool from_rest);

enum class ThresholdStop {
  kConverged,          // a bracket of width <= tolerance: lower does not escape, speed does
  kEscapesAtRest,      // q0 at rest (v_E = 0) escapes: the threshold is 0
  kNoEscapeUpToBound,  // no scan speed up to the bound escapes
  kUndecided,          // an orbit was undecided (message: speed and reason)
  kRootFailed,         // find_root stopped without converging (message)
};

// "converged", "escapes at rest", "no escape up to the bound", "undecided", "root failed".
std::string to_string(ThresholdStop stop);

struct ThresholdSpeed {
  ThresholdStop stop = ThresholdStop::kRootFailed;
  std::string message;
  Eigen::VectorXd direction;  // unit, one entry per degree of freedom
  double speed = 0.0;         // the smallest escaping speed found: the final bracket's upper end
  double lower = 0.0;  // the final bracket's other end (does not escape; below `speed` unless
                       // the bracket narrowed onto a threshold where escape stops)
  double energetic_bound = 0.0;  // v_E(d)
  double reference_speed = 0.0;  // v_ref of the scan
  double bound = 0.0;            // bound_factor x v_ref
  double scan_step = 0.0;        // relative_step
  int scan_points = 0;           // speeds classified by the scan (v_E included)
  int root_iterations = 0;       // evaluations inside the bracket
  int integrations = 0;          // orbits classified in all
  EscapeResult escape;  // the orbit at `speed` (its time: the transit time); kUndecided: that orbit

  bool converged() const {
    return stop == ThresholdStop::kConverged || stop == ThresholdStop::kEscapesAtRest;
  }
};

// Throws std::invalid_argument for invalid options (a scan from rest with more than
// kMaxScanPointsLimit speeds included) or a direction of the wrong size, not finite or
// zero (it is normalized otherwise).
ThresholdSpeed threshold_speed(const KickProblem& problem, const Eigen::VectorXd& direction,
                               const ThresholdOptions& options = {});

// The threshold speeds along many directions, on `threads` threads (0: all hardware threads),
// in the order given. An exception along one direction reaches the caller.
std::vector<ThresholdSpeed> threshold_speeds(const KickProblem& problem,
                                             const std::vector<Eigen::VectorXd>& directions,
                                             const ThresholdOptions& options = {}, int threads = 0);

// `count` unit vectors evenly spaced in angle on the circle, (cos a_k, sin a_k) with
// a_k = 2 pi k / count (2 degrees of freedom). Throws std::invalid_argument for count < 1.
std::vector<Eigen::VectorXd> circle_directions(int count);

// The threshold speeds along a set of directions (a dense scan) and the smallest converged
// one: the reference an optimizer over directions is checked against.
struct ThresholdScan {
  std::vector<ThresholdSpeed> speeds;  // in the order of the directions
  int minimum = -1;                    // index of the smallest converged speed; -1: none
  int converged = 0;                   // directions whose threshold converged (or escapes at rest)
  int no_escape = 0;                   // directions without escape up to the bound
  int failed = 0;                      // undecided or root failure

  // The smallest converged speed; throws std::logic_error if none converged.
  const ThresholdSpeed& best() const;
};

// threshold_speeds and their summary. Throws as threshold_speeds.
ThresholdScan scan_threshold_speeds(const KickProblem& problem,
                                    const std::vector<Eigen::VectorXd>& directions,
                                    const ThresholdOptions& options = {}, int threads = 0);

}  // namespace escape
