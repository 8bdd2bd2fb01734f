#include "escape/manifolds/minimum_escape_speed.hpp"

#include <chrono>
#include <cmath>
#include <exception>
#include <nlopt.hpp>
#include <numbers>
#include <optional>
#include <stdexcept>

#include "escape/core/cancellation.hpp"
#include "escape/core/format.hpp"
#include "escape/manifolds/format_vector.hpp"

namespace escape {

std::string to_string(GlobalSearch search) {
  return search == GlobalSearch::kDirectL ? "GN_DIRECT_L" : "GN_CRS2_LM";
}

std::string to_string(LocalSearch search) {
  switch (search) {
    case LocalSearch::kBobyqa:
      return "LN_BOBYQA";
    case LocalSearch::kCobyla:
      return "LN_COBYLA";
    case LocalSearch::kNelderMead:
      return "LN_NELDERMEAD";
    case LocalSearch::kNone:
      return "none";
  }
  return "unknown";
}

std::string to_string(OptimizerStop stop) {
  switch (stop) {
    case OptimizerStop::kSuccess:
      return "SUCCESS";
    case OptimizerStop::kStopValueReached:
      return "STOPVAL_REACHED";
    case OptimizerStop::kFtolReached:
      return "FTOL_REACHED";
    case OptimizerStop::kXtolReached:
      return "XTOL_REACHED";
    case OptimizerStop::kMaxEvaluationsReached:
      return "MAXEVAL_REACHED";
    case OptimizerStop::kMaxTimeReached:
      return "MAXTIME_REACHED";
    case OptimizerStop::kFailure:
      return "FAILURE";
    case OptimizerStop::kInvalidArguments:
      return "INVALID_ARGS";
    case OptimizerStop::kOutOfMemory:
      return "OUT_OF_MEMORY";
    case OptimizerStop::kRoundoffLimited:
      return "ROUNDOFF_LIMITED";
    case OptimizerStop::kForcedStop:
      return "FORCED_STOP";
  }
  return "unknown";
}

std::string to_string(MinimumStop stop) {
  switch (stop) {
    case MinimumStop::kConverged:
      return "converged";
    case MinimumStop::kEscapesAtRest:
      return "escapes at rest";
    case MinimumStop::kNoEscapeUpToBound:
      return "no escape up to the bound";
    case MinimumStop::kUndecided:
      return "undecided";
    case MinimumStop::kFailed:
      return "failed";
  }
  return "unknown";
}

bool MinimumEscapeOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (!threshold.IsValid(error)) return false;
  if (global_evaluations < 3) {
    return fail("global_evaluations must be >= 3, got " + format_number(global_evaluations));
  }
  if (global_evaluations > kMaxEvaluationsLimit) {
    return fail("global_evaluations must be at most " + format_number(kMaxEvaluationsLimit) +
                ", got " + format_number(global_evaluations));
  }
  if (!(global_tolerance >= threshold.tolerance) || !(global_tolerance < threshold.relative_step)) {
    return fail(
        "global_tolerance must lie in [threshold.tolerance, threshold.relative_step), got " +
        format_number(global_tolerance));
  }
  if (local != LocalSearch::kNone && local_evaluations < 2) {
    return fail("local_evaluations must be >= 2, got " + format_number(local_evaluations));
  }
  if (local != LocalSearch::kNone && local_evaluations > kMaxEvaluationsLimit) {
    return fail("local_evaluations must be at most " + format_number(kMaxEvaluationsLimit) +
                ", got " + format_number(local_evaluations));
  }
  if (!(local_radius >= 0.0) || !(local_radius <= std::numbers::pi)) {
    return fail("local_radius must lie in [0, pi] (0: automatic), got " +
                format_number(local_radius));
  }
  if (!(angle_tolerance > 0.0) || !std::isfinite(angle_tolerance)) {
    return fail("angle_tolerance must be a finite number > 0, got " +
                format_number(angle_tolerance));
  }
  if (!(speed_tolerance >= 0.0) || !std::isfinite(speed_tolerance)) {
    return fail("speed_tolerance must be >= 0, got " + format_number(speed_tolerance));
  }
  return true;
}

Eigen::VectorXd direction_from_angles(const std::vector<double>& angles) {
  if (angles.empty()) {
    throw std::invalid_argument(
        "direction_from_angles: no angle (N - 1 >= 1 angles for N "
        "degrees of freedom)");
  }
  const auto n = static_cast<Eigen::Index>(angles.size()) + 1;
  Eigen::VectorXd d(n);
  double sines = 1.0;  // sin a_1 ... sin a_(k-1)
  for (Eigen::Index k = 0; k + 1 < n; ++k) {
    const double a = angles[static_cast<std::size_t>(k)];
    if (!std::isfinite(a)) {
      throw std::invalid_argument("direction_from_angles: angle " + format_number(k + 1) + " is " +
                                  format_number(a) + ", expected a finite number");
    }
    d[k] = sines * std::cos(a);
    sines *= std::sin(a);
  }
  d[n - 1] = sines;
  return d;
}

std::vector<double> angles_of(const Eigen::VectorXd& direction) {
  if (direction.size() < 2 || !direction.allFinite() || !(direction.norm() > 0.0)) {
    throw std::invalid_argument("angles_of: the direction " + format_vector(direction) +
                                " is not a finite non-zero vector of >= 2 entries");
  }
  const Eigen::Index n = direction.size();
  std::vector<double> angles(static_cast<std::size_t>(n - 1));
  // a_k = atan2(|d_(k+1..N)|, d_k): in [0, pi]; the last one keeps the sign of d_N.
  for (Eigen::Index k = 0; k + 2 < n; ++k) {
    angles[static_cast<std::size_t>(k)] =
        std::atan2(direction.tail(n - k - 1).norm(), direction[k]);
  }
  angles.back() = std::atan2(direction[n - 1], direction[n - 2]);
  return angles;
}

namespace {

nlopt::algorithm to_nlopt(GlobalSearch search) {
  return search == GlobalSearch::kDirectL ? nlopt::GN_DIRECT_L : nlopt::GN_CRS2_LM;
}

nlopt::algorithm to_nlopt(LocalSearch search) {
  switch (search) {
    case LocalSearch::kCobyla:
      return nlopt::LN_COBYLA;
    case LocalSearch::kNelderMead:
      return nlopt::LN_NELDERMEAD;
    default:
      return nlopt::LN_BOBYQA;
  }
}

OptimizerStop stop_of(nlopt::result result) {
  switch (result) {
    case nlopt::SUCCESS:
      return OptimizerStop::kSuccess;
    case nlopt::STOPVAL_REACHED:
      return OptimizerStop::kStopValueReached;
    case nlopt::FTOL_REACHED:
      return OptimizerStop::kFtolReached;
    case nlopt::XTOL_REACHED:
      return OptimizerStop::kXtolReached;
    case nlopt::MAXEVAL_REACHED:
      return OptimizerStop::kMaxEvaluationsReached;
    case nlopt::MAXTIME_REACHED:
      return OptimizerStop::kMaxTimeReached;
    case nlopt::INVALID_ARGS:
      return OptimizerStop::kInvalidArguments;
    case nlopt::OUT_OF_MEMORY:
      return OptimizerStop::kOutOfMemory;
    case nlopt::ROUNDOFF_LIMITED:
      return OptimizerStop::kRoundoffLimited;
    case nlopt::FORCED_STOP:
      return OptimizerStop::kForcedStop;
    default:
      return OptimizerStop::kFailure;
  }
}

// The frame of a stage: an orthogonal map taking e_(N-1), the direction of the angles' box
// centre (pi/2, ..., pi/2, 0), to `centre` (a Householder reflection; the identity if they
// coincide), so that a stage's box never has a pole of the chart at its centre.
Eigen::MatrixXd frame_towards(const Eigen::VectorXd& centre) {
  const Eigen::Index n = centre.size();
  Eigen::VectorXd u = Eigen::VectorXd::Unit(n, n - 2) - centre.normalized();
  const double norm = u.norm();
  Eigen::MatrixXd frame = Eigen::MatrixXd::Identity(n, n);
  if (norm > 1e-14) {
    u /= norm;
    frame -= 2.0 * u * u.transpose();
  }
  return frame;
}

// The angles of the box centre, and the box of half width `radius` around it (the first
// N - 2 angles within [0, pi], the last within [-pi, pi]).
std::vector<double> box_centre(int angles) {
  std::vector<double> centre(static_cast<std::size_t>(angles), std::numbers::pi / 2.0);
  centre.back() = 0.0;
  return centre;
}

void set_box(nlopt::opt& opt, int angles, double radius) {
  const double pi = std::numbers::pi;
  std::vector<double> lower(static_cast<std::size_t>(angles));
  std::vector<double> upper(lower.size());
  for (std::size_t k = 0; k < lower.size(); ++k) {
    const bool last = k + 1 == lower.size();
    const double half = last ? std::min(radius, pi) : std::min(radius, pi / 2.0);
    const double middle = last ? 0.0 : pi / 2.0;
    lower[k] = middle - half;
    upper[k] = middle + half;
  }
  opt.set_lower_bounds(lower);
  opt.set_upper_bounds(upper);
}

// Twice the spacing of global_evaluations points spread evenly over the box of `angles` angles
// (volume 2 pi^angles): the global stage's resolution, so that the local box reaches beyond
// the cell DIRECT's best lies in. One angle: 4 pi / global_evaluations.
double automatic_local_radius(int angles, int global_evaluations) {
  const double pi = std::numbers::pi;
  if (angles == 1) return 4.0 * pi / global_evaluations;
  const double volume = 2.0 * std::pow(pi, angles);
  return std::min(pi, 2.0 * std::pow(volume / global_evaluations, 1.0 / angles));
}

// The objective of one stage: the threshold speed along the direction of the angles (in the
// stage's frame), the scan's bound where nothing escapes up to it. The first failure is kept
// and stops NLopt.
struct Objective {
  const KickProblem* problem = nullptr;
  ThresholdOptions options;
  Eigen::MatrixXd frame;
  // Shared by the stages: the threshold speeds computed before this stage, and the reports.
  int evaluations_before = 0;
  int evaluations_total = 0;
  const ProgressCallback* progress = nullptr;
  int evaluations = 0;
  long integrations = 0;
  std::optional<ThresholdSpeed> best;  // the lowest converged threshold
  std::optional<ThresholdSpeed> failure;
  std::exception_ptr exception;

  double operator()(const std::vector<double>& angles) {
    ++evaluations;
    ThresholdSpeed t;
    try {
      throw_if_cancelled();
      t = threshold_speed(*problem, frame * direction_from_angles(angles), options);
    } catch (...) {
      exception = std::current_exception();
      throw nlopt::forced_stop();
    }
    integrations += t.integrations;
    if (progress != nullptr && *progress) {
      (*progress)(evaluations_before + evaluations, evaluations_total);
    }
    if (t.stop == ThresholdStop::kConverged) {
      if (!best || t.speed < best->speed) best = t;
      return t.speed;
    }
    if (t.stop == ThresholdStop::kNoEscapeUpToBound) return t.bound;
    failure = t;
    throw nlopt::forced_stop();
  }

  static double call(const std::vector<double>& x, std::vector<double>& /*grad*/, void* data) {
    return (*static_cast<Objective*>(data))(x);
  }
};

OptimizerStage run_stage(nlopt::opt& opt, Objective& objective, std::vector<double> x) {
  opt.set_min_objective(&Objective::call, &objective);
  OptimizerStage stage;
  stage.algorithm = nlopt_algorithm_to_string(static_cast<::nlopt_algorithm>(opt.get_algorithm()));
  double f = 0.0;
  nlopt::result result = nlopt::FAILURE;
  try {
    result = opt.optimize(x, f);
  } catch (const nlopt::roundoff_limited&) {
    result = nlopt::ROUNDOFF_LIMITED;
  } catch (const nlopt::forced_stop&) {
    result = nlopt::FORCED_STOP;
  } catch (const std::exception&) {
    result = opt.last_optimize_result();
  }
  stage.stop = stop_of(result);
  stage.evaluations = objective.evaluations;
  if (objective.best) {
    stage.best_speed = objective.best->speed;
    stage.best_direction = objective.best->direction;
  }
  return stage;
}

}  // namespace

MinimumEscapeSpeed minimum_escape_speed(const KickProblem& problem,
                                        const MinimumEscapeOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("minimum_escape_speed: " + error);
  // Every direction's scan starts from rest where q0 is at or above the saddle's energy.
  if (problem.rest_energy() >= 0.0 && !options.threshold.IsValid(&error, true)) {
    throw std::invalid_argument("minimum_escape_speed: threshold: " + error);
  }
  const auto start = std::chrono::steady_clock::now();
  const int n = problem.degrees_of_freedom();
  const int angles = n - 1;
  MinimumEscapeSpeed out;
  auto finish = [&]() -> MinimumEscapeSpeed& {
    out.wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return out;
  };

  // A configuration at or above the saddle's energy may escape from rest.
  if (problem.rest_energy() >= 0.0) {
    const EscapeResult rest = problem.classify(Eigen::VectorXd::Zero(n));
    ++out.integrations;
    if (rest.escaped()) {
      out.stop = MinimumStop::kEscapesAtRest;
      out.message = "q0 escapes from rest";
      out.velocity = Eigen::VectorXd::Zero(n);
      out.state = problem.rest_state();
      out.transit_time = rest.transit_time;
      out.threshold.stop = ThresholdStop::kEscapesAtRest;
      out.threshold.escape = rest;
      return finish();
    }
  }

  const int total = options.global_evaluations +
                    (options.local != LocalSearch::kNone ? options.local_evaluations : 1);

  Eigen::VectorXd toward = problem.saddle().state().head(n) - problem.configuration();
  if (!(toward.norm() > 0.0)) toward = Eigen::VectorXd::Unit(n, 0);
  const double pi = std::numbers::pi;

  // 1. Global, over the whole sphere.
  Objective global;
  global.problem = &problem;
  global.options = options.threshold;
  global.options.tolerance = options.global_tolerance;
  global.frame = frame_towards(toward);
  global.evaluations_total = total;
  global.progress = &options.progress;
  nlopt::opt global_opt(to_nlopt(options.global), static_cast<unsigned>(angles));
  set_box(global_opt, angles, pi);
  global_opt.set_maxeval(options.global_evaluations);
  if (options.global == GlobalSearch::kCrs2Lm) nlopt::srand(options.seed);
  out.stages.push_back(run_stage(global_opt, global, box_centre(angles)));
  out.evaluations += global.evaluations;
  out.integrations += global.integrations;

  auto failed = [&](const Objective& objective) {
    if (objective.exception) {
      try {
        std::rethrow_exception(objective.exception);
      } catch (const std::exception& e) {
        out.stop = MinimumStop::kFailed;
        out.message = e.what();
      }
      return true;
    }
    if (objective.failure) {
      const ThresholdSpeed& t = *objective.failure;
      out.stop =
          t.stop == ThresholdStop::kUndecided ? MinimumStop::kUndecided : MinimumStop::kFailed;
      out.message = "along " + format_vector(t.direction) + ": " + t.message;
      out.threshold = t;
      return true;
    }
    return false;
  };
  if (failed(global)) return finish();
  if (!global.best) {
    out.stop = MinimumStop::kNoEscapeUpToBound;
    const std::string reference =
        problem.rest_energy() < 0.0
            ? "the energetic bound of each direction"
            : "the neck's speed scale beta1 w = " + format_number(problem.speed_scale()) +
                  ", q0 at rest being at or above the saddle's energy";
    out.message = "no direction escapes up to the scan's bound (" +
                  format_number(options.threshold.bound_factor) + " x " + reference + ") in " +
                  format_number(global.evaluations) + " directions";
    return finish();
  }

  // 2. Local, around the best direction, at the full tolerance.
  Objective local;
  local.problem = &problem;
  local.options = options.threshold;
  local.frame = frame_towards(global.best->direction);
  local.evaluations_before = global.evaluations;
  local.evaluations_total = total;
  local.progress = &options.progress;
  if (options.local != LocalSearch::kNone) {
    const double radius = options.local_radius > 0.0
                              ? options.local_radius
                              : automatic_local_radius(angles, options.global_evaluations);
    nlopt::opt local_opt(to_nlopt(options.local), static_cast<unsigned>(angles));
    set_box(local_opt, angles, radius);
    local_opt.set_initial_step(0.25 * radius);
    local_opt.set_xtol_abs(options.angle_tolerance);
    local_opt.set_ftol_rel(options.speed_tolerance);
    local_opt.set_maxeval(options.local_evaluations);
    out.stages.push_back(run_stage(local_opt, local, box_centre(angles)));
  } else {
    try {
      (void)local(box_centre(angles));  // the global best at the full tolerance
    } catch (const nlopt::forced_stop&) {
      // the failure is in `local`
    }
  }
  out.evaluations += local.evaluations;
  out.integrations += local.integrations;
  if (failed(local)) return finish();
  if (!local.best) {
    out.stop = MinimumStop::kFailed;
    out.message = "the local stage found no converged threshold speed";
    return finish();
  }

  out.threshold = *local.best;
  out.stop = MinimumStop::kConverged;
  out.speed = out.threshold.speed;
  out.direction = out.threshold.direction;
  out.angles = angles_of(out.direction);
  out.velocity = out.speed * out.direction;
  out.state = problem.state(out.velocity);
  out.transit_time = out.threshold.escape.transit_time;
  return finish();
}

}  // namespace escape
