#pragma once
// The shared part of the minimum-kick studies (minimum_kick_arch, minimum_kick_ship,
// minimum_kick_ball): the smallest velocity kick at a configuration q0 that escapes across a
// saddle's neck in the full nonlinear damped flow, swept over a parameter.
//
// A case is a model with parameter overrides, a start q0 (an equilibrium's configuration or
// a given point) and the saddles whose necks count: for each saddle the minimum by NLopt
// (minimum_escape_speed), the smallest over the saddles wins. The winning saddle's minimum
// is checked against a dense scan of threshold speeds on `scan_directions` directions (the
// root finder along each, scan_threshold_speeds) and for its sharpness (the minimizing kick
// x (1 + 1e-5) escapes, x (1 - 1e-5) does not); the minimizing orbit is kept for the figure.
//
//   const std::vector<KickCaseResult> results = run_kick_cases(cases, settings);
//   write_kick_study(out, cases, results, settings);   // cases.csv, scan.csv, orbits.csv,
//                                                      // grid.csv and meta.json's entries
//   int main(int argc, char** argv) { return run_kick_driver(argc, argv, study); }
//
// Output files (out/<study>/):
//   cases.csv   one row per case: case, sweep, parameter, the winning saddle's index, speed,
//               direction and velocity (q1, q2), the minimizing state, transit time, the
//               excess energy H - H(z*) of the kick (what the damping takes on the way), the
//               energetic bound along the optimal direction, every saddle's speed, the scan's
//               minimum and its direction, the relative gap speed / scan - 1, the sharpness
//               checks, NLopt's evaluations, the orbits classified and the case's CPU seconds
//   scan.csv    case, direction (index), angle, threshold speed (NaN: none converged), stop
//   orbits.csv  case, t, q1, q2: the minimizing orbit up to 1.25 x its transit time
//   grid.csv    grid (index into meta.json "grids"), q1, q2, the energy H(q, p(q, 0)) of rest
//               at q: the zero-velocity curves are its levels at the saddles' energies

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "escape/core/flow.hpp"
#include "escape/core/parameters.hpp"
#include "escape/manifolds/minimum_escape_speed.hpp"
#include "escape/manifolds/threshold_speed.hpp"
#include "study_output.hpp"

namespace escape::studies {

struct KickCase {
  int sweep = 0;           // which curve of the figure the case belongs to
  double parameter = 0.0;  // the swept value
  std::string model;
  std::map<std::string, std::string> overrides;
  std::vector<std::string> saddles;  // escape across any of them: the smallest kick wins
  std::string start_equilibrium;     // q0: this equilibrium's configuration, or
  Eigen::VectorXd start;             //     this configuration (start_equilibrium empty)
  // The far section of the escape decision at xi = factor x |xi(q0, p(0))| (1: the mirror
  // image of q0 across the saddle, KickProblem's default). Where the neck coordinate xi
  // depends on the momentum (gyroscopic terms) a fast kick can start beyond the mirror
  // image's section: a factor > 1 moves the section out of the scan's reach.
  double far_section_factor = 1.0;
  bool grid = false;  // write this case's rest-energy grid (grid.csv)
};

struct SaddleKick {
  std::string name;
  Eigen::VectorXd state;  // the saddle z*
  double energy = 0.0;    // H(z*)
  MinimumEscapeSpeed minimum;
};

struct KickCaseResult {
  ParameterValues values;  // resolved by the model's catalogue entry
  Eigen::VectorXd start;   // q0
  std::vector<SaddleKick> saddles;
  int best = 0;                   // the saddle with the smallest kick
  ThresholdScan scan;             // along scan directions, for the best saddle
  double scan_gap = 0.0;          // speed / (the scan's smallest threshold) - 1
  bool escapes_above = false;     // the minimizing kick x (1 + sharpness) escapes
  bool captured_below = false;    // x (1 - sharpness) is captured
  double excess_energy = 0.0;     // H(kick state) - H(z*) of the best saddle
  std::vector<FlowSample> orbit;  // the minimizing orbit
  double cpu_seconds = 0.0;       // of the case's thread

  const SaddleKick& winner() const { return saddles[best]; }
};

struct KickStudySettings {
  int scan_directions = 720;
  double tolerance = 1e-10;  // of every threshold speed, relative
  double sharpness = 1e-5;   // the relative change of the kick that must decide its outcome
  int threads = 0;           // cases in parallel (0: all hardware threads)
  int grid_points = 121;     // per axis of a rest-energy grid
  int orbit_samples = 240;

  // Throws std::invalid_argument naming a setting out of range.
  void validate() const;
};

// Runs every case (on settings.threads threads, one case per thread). Throws
// std::runtime_error naming the case when a minimum does not converge, the scan has failed
// directions or no direction of the scan escapes.
std::vector<KickCaseResult> run_kick_cases(const std::vector<KickCase>& cases,
                                           const KickStudySettings& settings);

// Writes the four tables and, into meta.json: the settings, every case (model, overrides,
// resolved parameters, start, saddles with their minima and NLopt's stages), the grids'
// boxes and, for the answers, worst_scan_gap (the largest speed / scan - 1: NLopt above the
// scan), largest_scan_shortfall (the largest 1 - speed / scan: below it), sharp_cases and
// case_count.
void write_kick_study(StudyOutput& out, const std::vector<KickCase>& cases,
                      const std::vector<KickCaseResult>& results,
                      const KickStudySettings& settings);

// What a minimum-kick driver is: its cases and how to describe them.
struct KickStudy {
  std::string name;         // the study (out/<name>/)
  std::string description;  // one line, for --help
  std::vector<KickCase> cases;
  nlohmann::json sweeps;                 // meta.json "sweeps": what each sweep varies
  std::vector<std::string> coordinates;  // the configuration's names, for the plot
};

// main() of a minimum-kick driver: parses the arguments (--threads), runs the cases and
// writes the output; exceptions are reported as run_driver does (linear_ball.hpp).
int run_kick_driver(int argc, char** argv, const KickStudy& study);

}  // namespace escape::studies
