// escape impulse: the smallest kick that escapes. At a configuration q0 (--at, all position
// coordinates), the smallest speed |qdot| whose orbit from (q0, p(qdot)) crosses the saddle's
// neck in the full flow with the model's damping, the velocity achieving it and the initial
// state (manifolds/minimum_escape_speed.hpp), as text or JSON; any number N >= 2 of degrees of
// freedom, on the N-DOF layer (vectors of N entries, states of 2N, the same keys for every N).

#include <cmath>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "escape/cli/command.hpp"
#include "escape/cli/json.hpp"
#include "escape/cli/options.hpp"
#include "escape/cli/progress_reporter.hpp"
#include "escape/core/format.hpp"
#include "escape/core/root_finding.hpp"
#include "escape/core/saddle.hpp"
#include "escape/manifolds/format_vector.hpp"
#include "escape/manifolds/minimum_escape_speed.hpp"

namespace escape::cli {
namespace {

// "COORD=V[,COORD=V...]" naming every position coordinate (the first N of the model's 2N
// canonical coordinates) exactly once.
Eigen::VectorXd parse_configuration(const std::string& text,
                                    const std::vector<std::string>& names) {
  const std::size_t n = names.size() / 2;
  std::string positions;
  for (std::size_t i = 0; i < n; ++i) positions += (i == 0 ? "" : ", ") + names[i];
  auto bad = [&](const std::string& why) {
    return UsageError("--at '" + text + "': " + why +
                      " (expected COORD=V for every position "
                      "coordinate: " +
                      positions + ")");
  };
  Eigen::VectorXd q = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
  std::set<std::size_t> given;
  std::stringstream items(text);
  std::string item;
  while (std::getline(items, item, ',')) {
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0) throw bad("'" + item + "' is not COORD=V");
    const std::string name = item.substr(0, eq);
    const std::string value = item.substr(eq + 1);
    std::size_t index = 0;
    while (index < names.size() && names[index] != name) ++index;
    if (index == names.size()) throw bad("unknown coordinate '" + name + "'");
    if (index >= n) throw bad("'" + name + "' is a momentum, not a position coordinate");
    if (!given.insert(index).second) throw bad("'" + name + "' is given twice");
    double v = 0.0;
    try {
      std::size_t used = 0;
      v = std::stod(value, &used);
      if (used != value.size()) throw bad("'" + value + "' is not a number");
    } catch (const std::logic_error&) {
      throw bad("'" + value + "' is not a number");
    }
    if (!std::isfinite(v)) throw bad(name + " = " + value + " is not finite");
    q[static_cast<Eigen::Index>(index)] = v;
  }
  std::string missing;
  std::size_t missing_count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (given.count(i) != 0) continue;
    missing += (missing.empty() ? "'" : ", '") + names[i] + "'";
    ++missing_count;
  }
  if (missing_count > 0) {
    throw bad((missing_count == 1 ? "the position coordinate " : "the position coordinates ") +
              missing + (missing_count == 1 ? " is missing" : " are missing"));
  }
  return q;
}

int parse_side(const std::string& text) {
  if (text == "auto") return 0;
  if (text == "right") return 1;
  if (text == "left") return -1;
  throw UsageError("--side '" + text + "': expected auto, right or left");
}

EscapeCriterion parse_criterion(const std::string& text) {
  if (text == "before-capture") return EscapeCriterion::kBeforeCapture;
  if (text == "first-passage") return EscapeCriterion::kFirstPassage;
  throw UsageError("--criterion '" + text + "': expected before-capture or first-passage");
}

// x rounded up to 3 significant digits, as text: a smallest valid value that stays valid.
std::string rounded_up(double x) {
  const double unit = std::pow(10.0, std::floor(std::log10(x)) - 2.0);
  std::ostringstream text;
  text.precision(3);
  text << std::ceil(x / unit) * unit;
  return text.str();
}

// The scan of --step to --bound must stay within the library's limit of speeds per direction
// (from rest, where q0 is at or above the saddle's energy, it is longer).
void check_scan_length(const ThresholdOptions& threshold, bool from_rest) {
  const double points = threshold.max_scan_points(from_rest);
  if (points <= ThresholdOptions::kMaxScanPointsLimit) return;
  throw UsageError(
      "--step " + format_number(threshold.relative_step) + " with --bound " +
      format_number(threshold.bound_factor) + " makes up to " + format_number(points) +
      " scan speeds per direction" +
      (from_rest ? " (q0 is at or above the saddle's energy: the scan starts at 0)" : "") +
      ", more than " + format_number(ThresholdOptions::kMaxScanPointsLimit) +
      "; expected --step >= " +
      rounded_up(smallest_relative_step(threshold.bound_factor, from_rest)));
}

// Why the search failed, in terms of the options that decide it.
std::string failure_hint(const MinimumEscapeSpeed& m, double tol, double time_limit) {
  const ThresholdSpeed& threshold = m.threshold;
  if (m.stop == MinimumStop::kFailed && threshold.stop == ThresholdStop::kRootFailed) {
    return "; the bracket of the speed did not narrow to --tol " + format_number(tol) +
           " within the root finder's " + format_number(threshold.root_iterations) +
           " evaluations: a larger --tol converges sooner";
  }
  if (m.stop == MinimumStop::kUndecided && threshold.escape.reason == EscapeReason::kTimeLimit) {
    return "; --time-limit " +
           (time_limit > 0.0 ? format_number(time_limit) : std::string("0 (automatic)")) +
           " decides it neither way (the classifier retries at 4x it): a longer --time-limit may";
  }
  if (m.stop == MinimumStop::kNoEscapeUpToBound) return "; a larger --bound scans further";
  return "";
}

Json json_stage(const OptimizerStage& s) {
  return Json{{"algorithm", s.algorithm},
              {"evaluations", s.evaluations},
              {"stop", to_string(s.stop)},
              {"best_speed", s.best_speed}};
}

}  // namespace

int run_impulse(const CommandContext& context) {
  ModelArguments model;
  OutputArguments output;
  std::string at;
  MinimumEscapeOptions options;
  std::string side = "auto";
  std::string criterion = "before-capture";
  double half_width = 0.0;
  double time_limit = 0.0;
  bool json = false;
  bool quiet = false;
  const double min_tol = RootOptions::kMinRelativeTolerance;
  const std::string tol_help = "tolerance of the speed, relative to it: at least " +
                               format_number(min_tol) +
                               " (4 x machine epsilon: no bracket of doubles is narrower) and "
                               "below --step";
  const std::string step_help =
      "relative step of the scan upward from the energetic bound (its resolution); the scan "
      "makes at most " +
      format_number(ThresholdOptions::kMaxScanPointsLimit) + " speeds per direction (--step >= " +
      rounded_up(smallest_relative_step(options.threshold.bound_factor, false)) + " for --bound 4)";
  const std::string evaluations_help =
      "directions tried by the global stage (GN_DIRECT_L over the N - 1 angles of a direction; "
      "the same default for every N, docs/escape.md), 3 .. " +
      format_number(MinimumEscapeOptions::kMaxEvaluationsLimit);
  po::options_description kick("Kick options");
  kick.add_options()("at", po::value<std::string>(&at)->required()->value_name("COORD=V,..."),
                     "the configuration q0, every position coordinate (e.g. X=0,Y=0)")(
      "tol", po::value<double>(&options.threshold.tolerance)->default_value(1e-10, "1e-10"),
      tol_help.c_str())(
      "step", po::value<double>(&options.threshold.relative_step)->default_value(0.05, "0.05"),
      step_help.c_str())(
      "bound", po::value<double>(&options.threshold.bound_factor)->default_value(4.0, "4"),
      "the scan ends at this multiple of the energetic bound")(
      "side", po::value<std::string>(&side)->default_value(side),
      "the side to escape to: auto (opposite to q0's), right or left")(
      "half-width", po::value<double>(&half_width)->default_value(0.0, "0"),
      "half width w of the far section xi = +-w; 0: |xi| of q0 at rest")(
      "criterion", po::value<std::string>(&criterion)->default_value(criterion),
      "before-capture (damped systems) or first-passage")(
      "time-limit", po::value<double>(&time_limit)->default_value(0.0, "0"),
      "time limit of one orbit (retried once at 4x it); 0: 60 / beta1 + 10 / delta")(
      "global-evaluations",
      po::value<int>(&options.global_evaluations)->default_value(options.global_evaluations),
      evaluations_help.c_str())("json", po::bool_switch(&json), "JSON instead of the text report")(
      "quiet", po::bool_switch(&quiet),
      "no progress on standard error (by default: a live line on a terminal, else a one-line "
      "summary)");
  if (!parse_command_line(context, {model_options(model), kick, output_options(output)})) {
    return kExitSuccess;
  }
  if (output.compact && !json) {
    throw std::invalid_argument("--compact applies to --json only");
  }
  const double tol = options.threshold.tolerance;
  const double step = options.threshold.relative_step;
  const double bound = options.threshold.bound_factor;
  auto require = [](bool ok, const std::string& option, double value, const std::string& expected) {
    if (!ok) throw UsageError(option + " " + format_number(value) + ": expected " + expected);
  };
  require(step > 0.0 && std::isfinite(step), "--step", step, "a finite number > 0");
  require(bound > 1.0 && std::isfinite(bound), "--bound", bound, "a finite number > 1");
  check_scan_length(options.threshold, false);
  require(tol > 0.0 && tol < step, "--tol", tol,
          "a number > 0 and below --step " + format_number(step));
  require(tol >= min_tol, "--tol", tol,
          "at least " + format_number(min_tol) +
              ", the smallest relative tolerance double precision can meet (4 x machine "
              "epsilon: no bracket of doubles is narrower)");
  require(half_width >= 0.0 && std::isfinite(half_width), "--half-width", half_width,
          "a finite number >= 0 (0: automatic)");
  require(time_limit >= 0.0 && std::isfinite(time_limit), "--time-limit", time_limit,
          "a finite number >= 0 (0: automatic)");
  if (options.global_evaluations < 3 ||
      options.global_evaluations > MinimumEscapeOptions::kMaxEvaluationsLimit) {
    throw UsageError("--global-evaluations " + format_number(options.global_evaluations) +
                     ": expected an integer in [3, " +
                     format_number(MinimumEscapeOptions::kMaxEvaluationsLimit) + "]");
  }
  // The global stage at 1e-6 (or --tol if looser), below the scan step.
  options.global_tolerance = std::max(tol, std::min(options.global_tolerance, 0.5 * step));
  KickOptions kick_options;
  kick_options.target_side = parse_side(side);
  kick_options.half_width = half_width;
  kick_options.escape.criterion = parse_criterion(criterion);
  kick_options.escape.time_limit = time_limit;

  ModelSetup setup = setup_model(model);
  const auto& names = setup.entry->coordinate_names;
  const Eigen::VectorXd q0 = parse_configuration(at, names);
  const std::shared_ptr<const DynamicalSystem> system = std::move(setup.system);
  if (system->is_conservative() &&
      kick_options.escape.criterion == EscapeCriterion::kBeforeCapture) {
    throw std::invalid_argument(
        "model " + setup.entry->name +
        " is conservative for these parameters (no damping), so its energy never captures an "
        "orbit above the saddle's and --criterion before-capture cannot decide; give "
        "--criterion first-passage (escape on the first visit to the neck) or a damping "
        "parameter");
  }
  Saddle saddle;
  try {
    saddle = analyze_saddle(*system, setup.equilibrium.guess);
  } catch (const std::exception& e) {
    throw std::runtime_error("--equilibrium " + setup.equilibrium.name + " of model " +
                             setup.entry->name + ": " + e.what());
  }
  const KickProblem problem(system, saddle, q0, kick_options);
  if (problem.rest_energy() >= 0.0) check_scan_length(options.threshold, true);
  ProgressReporter progress(context.err, progress_mode(context, quiet), "threshold speeds");
  options.progress = progress.callback();
  const MinimumEscapeSpeed m = minimum_escape_speed(problem, options);
  progress.finish();
  if (!m.converged()) {
    throw std::runtime_error("escape impulse: " + to_string(m.stop) + ": " + m.message +
                             failure_hint(m, tol, time_limit));
  }

  const ThresholdSpeed& t = m.threshold;
  std::string algorithm;
  for (const auto& s : m.stages) algorithm += (algorithm.empty() ? "" : " + ") + s.algorithm;
  if (json) {
    Json out = Json::object();
    out["model"] = setup.entry->name;
    out["parameters"] = json_parameters(setup.values);
    out["equilibrium"] = Json{{"name", setup.equilibrium.name},
                              {"coordinates", names},
                              {"state", json_matrix(saddle.state())},
                              {"hamiltonian", system->hamiltonian(saddle.state())}};
    out["configuration"] = json_matrix(q0);
    out["speed"] = m.speed;
    out["velocity"] = json_matrix(m.velocity);
    out["state"] = json_matrix(m.state);
    out["direction"] = json_matrix(m.direction);
    out["transit_time"] = m.transit_time;
    Json stages = Json::array();
    for (const auto& s : m.stages) stages.push_back(json_stage(s));
    out["optimizer"] = Json{{"algorithm", algorithm},
                            {"evaluations", m.evaluations},
                            {"stop", m.stages.empty() ? "none" : to_string(m.stages.back().stop)},
                            {"stages", stages}};
    out["stop"] = to_string(m.stop);
    out["energetic_bound"] = t.energetic_bound;
    out["bracket"] = Json::array({t.lower, t.speed});
    out["tolerance"] = tol;
    out["scan"] = Json{{"relative_step", options.threshold.relative_step},
                       {"bound_factor", options.threshold.bound_factor},
                       {"bound", t.bound},
                       {"points", t.scan_points}};
    out["neck"] = Json{{"target_side", problem.target_side() > 0 ? "right" : "left"},
                       {"half_width", problem.half_width()},
                       {"rest_xi", problem.rest_xi()},
                       {"criterion", to_string(problem.classifier().options().criterion)},
                       {"time_limit", problem.classifier().time_limit()}};
    out["rest_energy"] = problem.rest_energy();
    out["escape"] = Json{{"reason", to_string(t.escape.reason)}, {"decided_at", t.escape.time}};
    out["summary"] = Json{{"integrations", m.integrations}, {"wall_time", m.wall_seconds}};
    write_json(context.out, out, output.style());
    return kExitSuccess;
  }
  std::ostream& o = context.out;
  o << "escape impulse: model " << setup.entry->name << ", saddle " << setup.equilibrium.name
    << ", from q0 = " << format_vector(q0) << "\n";
  if (m.stop == MinimumStop::kEscapesAtRest) {
    o << "  q0 escapes from rest (speed 0); transit time " << format_number(m.transit_time) << "\n";
    return kExitSuccess;
  }
  o << "  smallest escaping speed " << format_number(m.speed) << " (relative tolerance "
    << format_number(tol) << ")\n"
    << "  velocity " << format_vector(m.velocity) << ", direction " << format_vector(m.direction)
    << "\n"
    << "  initial state " << format_vector(m.state) << " (" << names[0];
  for (std::size_t i = 1; i < names.size(); ++i) o << ", " << names[i];
  o << ")\n"
    << "  transit time " << format_number(m.transit_time) << " (crossing xi = 0; decided at "
    << format_number(t.escape.time) << ": " << to_string(t.escape.reason)
    << "); energetic bound along it " << format_number(t.energetic_bound) << "\n"
    << "  scan: relative step " << format_number(options.threshold.relative_step)
    << " upward from the energetic bound to " << format_number(options.threshold.bound_factor)
    << " x it (escape windows narrower than the step can be missed)\n"
    << "  optimizer: ";
  for (std::size_t i = 0; i < m.stages.size(); ++i) {
    const OptimizerStage& s = m.stages[i];
    o << (i ? ", then " : "") << s.algorithm << " " << s.evaluations << " directions ("
      << to_string(s.stop) << ")";
  }
  o << "; " << m.integrations << " orbits, " << format_number(m.wall_seconds) << " s\n";
  return kExitSuccess;
}

}  // namespace escape::cli
