// escape continue: follow a named equilibrium of a model in one of its real parameters by
// pseudo-arclength continuation, printing the branch (CSV, or JSON with --json), for a model
// of any number N of degrees of freedom. Every point has the saddle's lambda, omega_p (and
// for N > 2 the other centre frequencies; empty / null where it is no index-1 saddle) and the
// model's named quantities of an equilibrium (for the PCR3BP b1, b2, b3 of the effective
// quadratic Hamiltonian).

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "escape/cli/command.hpp"
#include "escape/cli/json.hpp"
#include "escape/cli/options.hpp"
#include "escape/cli/progress_reporter.hpp"
#include "escape/continuation/branch_csv.hpp"
#include "escape/continuation/branch_json.hpp"
#include "escape/continuation/equilibrium_family.hpp"
#include "escape/core/equilibrium.hpp"
#include "escape/core/format.hpp"

namespace escape::cli {
namespace {

// The branch was followed as far as it goes within the limits asked for: to --to, to --min /
// --max, to the end of the parameter's range (the model is not defined beyond it, so the
// branch goes no further), or around a closed loop. A step limit or a failing corrector
// leaves it short.
bool branch_complete(ContinuationStopReason reason) {
  return reason == ContinuationStopReason::kTargetReached ||
         reason == ContinuationStopReason::kParameterLeftBounds ||
         reason == ContinuationStopReason::kParameterRangeEnd ||
         reason == ContinuationStopReason::kClosedLoop;
}

// The smallest pseudo-arclength step is derived from --initial-step (1e-3 x it, at most the
// library's 1e-8, at least the start's resolution), never typed by the user.
double min_step_of(double initial_step, double resolution) {
  return std::max(resolution, std::min(ContinuationOptions().min_step, 1e-3 * initial_step));
}

// The continuation options as the user typed them, checked before anything is computed, each
// message naming the option(s) at fault: values that are out of range exit 1, options that
// contradict each other (or the start value) are a usage error.
struct StepArguments {
  int max_steps = 500;
  // Not given: the library's default, or --max-step where that is smaller.
  double initial_step = ContinuationOptions().initial_step;
  bool initial_step_given = false;
  double max_step = ContinuationOptions().max_step;
};

struct BoundArguments {
  double target = 0.0;
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  bool lower_given = false;
  bool upper_given = false;
};

void check_values(StepArguments& steps, const BoundArguments& bounds) {
  for (const auto& [option, value] : {std::pair{"--to", bounds.target},
                                      {"--initial-step", steps.initial_step},
                                      {"--max-step", steps.max_step}}) {
    if (!std::isfinite(value)) {
      throw std::invalid_argument(std::string(option) + " must be a finite number, got " +
                                  format_number(value));
    }
  }
  for (const auto& [option, value] : {std::pair{"--min", bounds.lower}, {"--max", bounds.upper}}) {
    if (std::isnan(value)) {
      throw std::invalid_argument(std::string(option) +
                                  " must be a number (or -inf / inf for no bound), got nan");
    }
  }
  if (steps.max_steps < 1) {
    throw std::invalid_argument("--max-steps must be >= 1, got " + format_number(steps.max_steps));
  }
  if (steps.max_steps > ContinuationOptions::kMaxStepsLimit) {
    throw std::invalid_argument(
        "--max-steps must be at most " + format_number(ContinuationOptions::kMaxStepsLimit) +
        " (the points are kept in memory), got " + format_number(steps.max_steps));
  }
  for (const auto& [option, value] :
       {std::pair{"--initial-step", steps.initial_step}, {"--max-step", steps.max_step}}) {
    if (!(value > 0.0)) {
      throw std::invalid_argument(std::string(option) + " must be > 0, got " +
                                  format_number(value));
    }
  }
  if (!steps.initial_step_given) steps.initial_step = std::min(steps.initial_step, steps.max_step);
  if (steps.initial_step > steps.max_step) {
    throw UsageError("--initial-step " + format_number(steps.initial_step) +
                     " must not exceed --max-step " + format_number(steps.max_step));
  }
}

// --min < --max, the start between them and --to within them (a --to beyond --max would
// silently stop on --max).
void check_bounds(const BoundArguments& bounds, const std::string& parameter, double start) {
  const std::string min_text = "--min " + format_number(bounds.lower);
  const std::string max_text = "--max " + format_number(bounds.upper);
  const std::string start_text = "the start value " + parameter + " = " + format_number(start);
  if (bounds.lower_given && bounds.upper_given && !(bounds.lower < bounds.upper)) {
    throw UsageError(min_text + " must be below " + max_text);
  }
  if (bounds.lower_given && bounds.lower > start) {
    throw UsageError(min_text + " lies above " + start_text + ": it must not exceed it");
  }
  if (bounds.upper_given && bounds.upper < start) {
    throw UsageError(max_text + " lies below " + start_text + ": it must not be below it");
  }
  if (bounds.lower_given && bounds.target < bounds.lower) {
    throw UsageError("--to " + format_number(bounds.target) + " lies below " + min_text +
                     ": the branch would stop on --min before reaching it");
  }
  if (bounds.upper_given && bounds.target > bounds.upper) {
    throw UsageError("--to " + format_number(bounds.target) + " lies above " + max_text +
                     ": the branch would stop on --max before reaching it");
  }
}

// The smallest step, 1e-3 x the first one, must be able to move the start point. The first
// step is --initial-step, or --max-step where that is below the default: the option named is
// the one the user typed.
void check_initial_step_resolution(const StepArguments& steps, double resolution) {
  if (1e-3 * steps.initial_step >= resolution) return;
  const std::string option = steps.initial_step_given ? "--initial-step" : "--max-step";
  throw std::invalid_argument(
      option + " " + format_number(steps.initial_step) +
      " is too small for the start point: the smallest step, 1e-3 x " +
      (steps.initial_step_given ? "--initial-step"
                                : "the first step (--max-step, below the default --initial-step)") +
      ", would be below " + format_number(resolution) +
      ", the resolution of doubles there (16 eps |(state, parameter)|); use " + option +
      " >= " + format_number(1e3 * resolution));
}

}  // namespace

namespace {

// The parameter can be varied from `start` towards `target` at all: no preset fixes it, the
// target is in its range, and the model accepts a value just off the start (it does not,
// e.g., for the PCR3BP's c_h with drag = none). Otherwise the model's own reason is the
// error, instead of a branch that stops at its first point.
void check_continuable(const ModelEntry& entry, const ParameterValues& values,
                       const std::string& parameter, double start, double target) {
  if (const auto preset = preset_setting(entry.parameters, values, parameter)) {
    throw std::invalid_argument("--param " + parameter + ": " + parameter + " is set by " +
                                *preset + "; choose a preset that leaves it free to vary it");
  }
  const ParameterSpec& spec =
      *std::find_if(entry.parameters.begin(), entry.parameters.end(),
                    [&](const ParameterSpec& p) { return p.name == parameter; });
  try {
    check_parameter(entry.name, spec, target);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("--to " + format_number(target) + " is outside the range of " +
                                parameter + ": " + e.what());
  }
  const double nearby = start + 1e-6 * (target - start);
  std::vector<std::pair<std::string, ParameterValue>> moved = values.entries();
  for (auto& [name, value] : moved) {
    if (name == parameter) value = nearby;
  }
  try {
    entry.make_system(ParameterValues(std::move(moved)));
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("--param " + parameter + " cannot be varied from " +
                                format_number(start) + ": " + e.what());
  }
}

}  // namespace

int run_continue(const CommandContext& context) {
  ModelArguments model;
  OutputArguments output;
  std::string from;
  std::string parameter;
  StepArguments steps;
  BoundArguments bounds;
  std::string corrector = "ceres";
  bool json = false;
  bool quiet = false;
  const std::string max_steps_help =
      "step limit (at most " + format_number(ContinuationOptions::kMaxStepsLimit) + ")";
  po::options_description branch("Continuation options");
  branch.add_options()("from", po::value<std::string>(&from),
                       "named equilibrium to start from (same as --equilibrium)")(
      "param", po::value<std::string>(&parameter)->required(), "real parameter to continue in")(
      "to", po::value<double>(&bounds.target)->required(),
      "target value of the parameter (within --min, --max and the parameter's range)")(
      "max-steps", po::value<int>(&steps.max_steps)->default_value(steps.max_steps),
      max_steps_help.c_str())(
      "initial-step",
      po::value<double>(&steps.initial_step)
          ->default_value(steps.initial_step, format_number(steps.initial_step)),
      "first pseudo-arclength step in (state, parameter), at most --max-step (by default the "
      "smaller of the two); choose it on the scale of the state (e.g. 1e-5 for the arch, whose "
      "states are in metres); the smallest "
      "step is 1e-3 x it (at most 1e-8)")(
      "max-step",
      po::value<double>(&steps.max_step)
          ->default_value(steps.max_step, format_number(steps.max_step)),
      "largest pseudo-arclength step")(
      "min", po::value<double>(&bounds.lower),
      "stop where the parameter falls to this value (at most the start value)")(
      "max", po::value<double>(&bounds.upper),
      "stop where the parameter rises to this value (at least the start value)")(
      "corrector", po::value<std::string>(&corrector)->default_value(corrector),
      "ceres (Levenberg-Marquardt) or newton (plain Newton on the bordered system)")(
      "json", po::bool_switch(&json), "JSON instead of CSV")(
      "quiet", po::bool_switch(&quiet),
      "no progress on standard error (by default: a live line on a terminal, else a one-line "
      "summary)");
  const std::optional<po::variables_map> given =
      parse_command_line(context, {model_options(model), branch, output_options(output)});
  if (!given) return kExitSuccess;
  steps.initial_step_given = !(*given)["initial-step"].defaulted();
  bounds.lower_given = given->count("min") > 0;
  bounds.upper_given = given->count("max") > 0;
  merge_from_option(from, model);
  if (output.compact && !json) {
    throw std::invalid_argument("--compact applies to --json only (the output is CSV without it)");
  }
  check_values(steps, bounds);
  if (corrector != "ceres" && corrector != "newton") {
    throw std::invalid_argument("--corrector must be ceres or newton, got '" + corrector + "'");
  }
  const ModelSetup setup = setup_model(model);
  double start = 0.0;
  try {
    start = setup.values.real(parameter);
  } catch (const std::invalid_argument&) {
    std::string names;
    for (const auto& spec : setup.entry->parameters) {
      if (!spec.is_choice()) names += (names.empty() ? "" : ", ") + spec.name;
    }
    throw std::invalid_argument("--param '" + parameter + "' is not a real parameter of model '" +
                                setup.entry->name + "'; valid: " + names);
  }
  if (bounds.target == start) {
    throw std::invalid_argument("--to must differ from the start value " + format_number(start));
  }
  check_bounds(bounds, parameter, start);
  auto settings = parse_settings(model.settings);
  const ModelEntry& entry = *setup.entry;
  check_continuable(entry, setup.values, parameter, start, bounds.target);
  const ParameterSpec& spec =
      *std::find_if(entry.parameters.begin(), entry.parameters.end(),
                    [&](const ParameterSpec& p) { return p.name == parameter; });
  const auto parameters_at = [&entry, settings, parameter](double s) {
    auto values = settings;
    std::ostringstream text;
    text.precision(17);
    text << s;
    values[parameter] = text.str();
    return resolve_parameters(entry.name, entry.parameters, values);
  };
  const SystemAtParameter system_at = [&entry, parameters_at](double s) {
    return entry.make_system(parameters_at(s));
  };
  const Equilibrium first = solve_equilibrium(*system_at(start), setup.equilibrium.guess);
  const double resolution = step_resolution(first.state, start);
  check_initial_step_resolution(steps, resolution);
  EquilibriumContinuationOptions options;
  options.parameter_name = parameter;
  options.continuation.corrector.residual_tolerance = 1e-12;
  options.corrector =
      corrector == "newton" ? EquilibriumCorrector::kNewton : EquilibriumCorrector::kCeres;
  options.continuation.max_steps = steps.max_steps;
  options.continuation.initial_step = steps.initial_step;
  options.continuation.max_step = steps.max_step;
  options.continuation.min_step = min_step_of(steps.initial_step, resolution);
  options.continuation.parameter_min = bounds.lower;
  options.continuation.parameter_max = bounds.upper;
  // The model's range: the branch stops on its end rather than failing against it.
  options.continuation.parameter_range = spec.range;
  ProgressReporter progress(context.err, progress_mode(context, quiet), "continuation steps");
  options.continuation.progress = progress.callback();
  EquilibriumBranch family =
      continue_equilibrium(system_at, first.state, start, bounds.target, options);
  progress.finish();
  family.branch.state_names = entry.coordinate_names;
  if (entry.quantities) {
    // The model's named quantities of an equilibrium (the PCR3BP's b1, b2, b3), per point.
    add_point_quantities(
        family, entry.quantity_names, [&entry, &parameters_at](const Eigen::VectorXd& z, double s) {
          return std::optional<std::vector<double>>(entry.quantities(parameters_at(s), z));
        });
  }
  if (json) {
    Json out = Json::object();
    out["model"] = setup.entry->name;
    out["parameters"] = json_parameters(setup.values);
    out["equilibrium"] = setup.equilibrium.name;
    out["parameter"] = parameter;
    out["from"] = start;
    out["to"] = bounds.target;
    const auto branch_json = branch_to_json(family);
    for (auto it = branch_json.begin(); it != branch_json.end(); ++it) out[it.key()] = it.value();
    write_json(context.out, out, output.style());
  } else {
    write_branch_csv(family, context.out);
  }
  const ContinuationSummary& summary = family.branch.summary;
  context.err << summary.BriefReport() << "\n";
  const auto& points = family.branch.points;
  const std::string where =
      points.empty() ? "at its start"
                     : "at " + parameter + " = " + format_number(points.back().parameter);
  if (!branch_complete(summary.stop_reason)) {
    context.err << "continue: INCOMPLETE: the branch stopped " << where << ", short of --to "
                << format_number(bounds.target) << " (" << to_string(summary.stop_reason) << ")\n";
    return kExitFailure;
  }
  if (summary.stop_reason == ContinuationStopReason::kParameterRangeEnd) {
    context.err << "continue: the branch ends " << where << ", on the edge of the range of "
                << parameter << " (" << spec.range.text()
                << "; the model is not defined beyond it), short of --to "
                << format_number(bounds.target) << ": complete\n";
  }
  return kExitSuccess;
}

}  // namespace escape::cli
