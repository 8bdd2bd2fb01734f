// escape lyapunov: the family of Lyapunov periodic orbits of a conservative saddle over a
// range of energies (orthogonal collocation + pseudo-arclength continuation,
// escape/manifolds/lyapunov_orbit.hpp), printed as CSV or, with --json, as an `orbits` array
// with the run's summary. On models of 3 or more degrees of freedom, --family planar|vertical
// follows the family of one centre mode (escape/manifolds/centre_mode_family.hpp) with its
// special points (branch points, period doublings, folds), and --switch-at BPk the branch
// that crosses it at its k-th branch point (the halo orbits of the CR3BP's planar family).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <ostream>
#include <string>
#include <vector>

#include "escape/cli/command.hpp"
#include "escape/cli/json.hpp"
#include "escape/cli/options.hpp"
#include "escape/cli/progress_reporter.hpp"
#include "escape/core/format.hpp"
#include "escape/core/saddle.hpp"
#include "escape/manifolds/centre_mode_family.hpp"
#include "escape/manifolds/lyapunov_orbit.hpp"

namespace escape::cli {
namespace {

struct EnergyRange {
  double start = 0.0;
  double end = 0.0;
};

// "a:b" with a, b > 0 and a != b.
EnergyRange parse_energy_range(const std::string& text) {
  const std::size_t colon = text.find(':');
  auto bad = [&text](const std::string& why) {
    return UsageError("--energy-range '" + text + "': " + why +
                      " (expected a:b with energies a, b > 0 above the saddle, a != b)");
  };
  if (colon == std::string::npos) throw bad("no ':'");
  EnergyRange range;
  try {
    std::size_t used = 0;
    const std::string a = text.substr(0, colon), b = text.substr(colon + 1);
    range.start = std::stod(a, &used);
    if (used != a.size()) throw bad("'" + a + "' is not a number");
    range.end = std::stod(b, &used);
    if (used != b.size()) throw bad("'" + b + "' is not a number");
  } catch (const std::logic_error&) {
    throw bad("not two numbers");
  }
  if (!(range.start > 0.0) || !(range.end > 0.0) || !std::isfinite(range.start) ||
      !std::isfinite(range.end)) {
    throw bad("energies must be positive and finite");
  }
  if (range.start == range.end) throw bad("the two energies are equal");
  return range;
}

Json json_orbit(const LyapunovOrbit& orbit) {
  Json multipliers = Json::array();
  for (const auto& m : orbit.multipliers) multipliers.push_back(json_complex(m));
  return Json{
      // The JSON contract: `energy` is the value of H on the orbit; `h` = H - H(saddle) is
      // the energy above the saddle, the unit of --energy-range and of the other commands.
      {"energy", orbit.hamiltonian},
      {"h", orbit.energy},
      {"period", orbit.period},
      {"multipliers", multipliers},
      {"stability_index", orbit.stability_index},
      {"state", json_matrix(orbit.initial_state)},
      {"periodicity_residual", orbit.periodicity_residual},
      {"summary",
       {{"stop", to_string(orbit.summary.stop)},
        {"iterations", orbit.summary.iterations},
        {"residual", orbit.summary.residual},
        {"tolerance", orbit.summary.tolerance},
        {"energy_error", orbit.summary.energy_error},
        {"energy_tolerance", orbit.summary.energy_tolerance},
        {"multiplier_error", orbit.summary.multiplier_error},
        {"multiplier_tolerance", orbit.summary.multiplier_tolerance}}},
  };
}

// The run's model, parameters and equilibrium (the first keys of both JSON forms).
template <class StateVector>
Json json_run_header(const ModelSetup& setup, const StateVector& state, double hamiltonian) {
  Json out = Json::object();
  out["model"] = setup.entry->name;
  out["parameters"] = json_parameters(setup.values);
  out["equilibrium"] = Json{{"name", setup.equilibrium.name},
                            {"coordinates", setup.entry->coordinate_names},
                            {"state", json_matrix(state)},
                            {"hamiltonian", hamiltonian}};
  return out;
}

Json json_run_summary(bool complete, const std::string& message, std::size_t orbits,
                      Json continuation, double wall_time) {
  return Json{{"complete", complete},
              {"message", message},
              {"orbits", orbits},
              {"continuation", std::move(continuation)},
              {"wall_time", wall_time}};
}

void write_multiplier_columns(std::ostream& out, int count) {
  for (int k = 0; k < count; ++k) out << ",multiplier" << k << "_re,multiplier" << k << "_im";
}

// --family and --switch-at on a model of N >= 3 degrees of freedom.
struct SpatialArguments {
  std::string family;       // planar | vertical
  std::string switch_at;    // "" or BPk
  std::string branch;       // north | south
  double branch_end = 0.0;  // the switched branch's last h (0: the range's end)
  double amplitude = 1e-3;
};

// BPk -> k (1-based).
int branch_point_number(const std::string& label) {
  const auto bad = [&label]() {
    return UsageError("--switch-at '" + label +
                      "': expected BP1, BP2, ... (a branch point of "
                      "the family, in the order found)");
  };
  if (label.size() < 3 || label.compare(0, 2, "BP") != 0) throw bad();
  std::size_t used = 0;
  int k = 0;
  try {
    k = std::stoi(label.substr(2), &used);
  } catch (const std::logic_error&) {
    throw bad();
  }
  if (used != label.size() - 2 || k < 1) throw bad();
  return k;
}

// Labels BP1.., PD1.., LP1.. in the order of the family.
std::vector<std::string> special_point_labels(const std::vector<FloquetSpecialPoint>& points) {
  int bp = 0, pd = 0, lp = 0;
  std::vector<std::string> labels;
  for (const FloquetSpecialPoint& p : points) {
    switch (p.type) {
      case FloquetPointType::kBranchPoint:
        labels.push_back("BP" + std::to_string(++bp));
        break;
      case FloquetPointType::kPeriodDoubling:
        labels.push_back("PD" + std::to_string(++pd));
        break;
      case FloquetPointType::kFold:
        labels.push_back("LP" + std::to_string(++lp));
        break;
    }
  }
  return labels;
}

// What the output needs of one orbit of a centre-mode family: the state z* + R x(0) (R the
// mirror for the south branch, else the identity), energies and multipliers (the family's,
// from the flow's variational equations).
struct SpatialOrbitRow {
  double energy = 0.0;
  double h = 0.0;
  double period = 0.0;
  Eigen::VectorXd state;
  FloquetMultipliers multipliers;
  bool multipliers_accurate = true;
  double residual = 0.0;
  double unfolding = 0.0;
};

SpatialOrbitRow spatial_row(const PeriodicOrbitSolution& o, const FloquetMultipliers& multipliers,
                            double multiplier_tolerance, const Eigen::VectorXd& z_star,
                            double h_star, const Eigen::VectorXd& mirror) {
  SpatialOrbitRow r;
  r.h = o.parameter;
  r.energy = h_star + o.parameter;
  r.period = o.period;
  r.state = z_star + mirror.asDiagonal() * o.initial_state();
  r.multipliers = multipliers;
  r.multipliers_accurate = multipliers.error <= multiplier_tolerance;
  r.residual = o.residual;
  r.unfolding = o.unfolding;
  return r;
}

Json json_multipliers(const FloquetMultipliers& m) {
  Json out = Json::array();
  for (const auto& z : m.all) out.push_back(json_complex(z));
  return out;
}

Json json_spatial_orbit(const SpatialOrbitRow& r) {
  Json traces = Json::array();
  for (const double t : r.multipliers.traces) traces.push_back(t);
  return Json{{"energy", r.energy},
              {"h", r.h},
              {"period", r.period},
              {"multipliers", json_multipliers(r.multipliers)},
              {"trivial_multipliers",
               Json::array({r.multipliers.trivial.first, r.multipliers.trivial.second})},
              {"pair_traces", traces},
              {"multiplier_error", r.multipliers.error},
              {"stop", r.multipliers_accurate ? "converged" : "multipliers inaccurate"},
              {"state", json_matrix(r.state)},
              {"residual", r.residual},
              {"unfolding", r.unfolding}};
}

Json json_special_point(const FloquetSpecialPoint& p, const std::string& label,
                        const SpatialOrbitRow& r) {
  return Json{{"label", label},
              {"type", to_string(p.type)},
              {"energy", r.energy},
              {"h", r.h},
              {"period", r.period},
              {"state", json_matrix(r.state)},
              {"multipliers", json_multipliers(p.multipliers)},
              {"multiplier_error", p.multipliers.error},
              {"pair", p.pair},
              {"test_value", p.test_value},
              {"located", p.located()},
              {"message", p.message}};
}

int run_centre_mode_family(const CommandContext& context, const ModelSetup& setup,
                           const SpatialArguments& spatial, const EnergyRange& range, int orbits,
                           int max_steps, int intervals, bool json, bool quiet,
                           const OutputArguments& output) {
  const int n = setup.degrees_of_freedom();
  const DynamicalSystemN& system = *setup.system_n;
  if (!system.is_conservative()) {
    throw std::invalid_argument(
        "escape lyapunov: the model with these parameters is not conservative (periodic-orbit "
        "families need zero damping / drag)");
  }
  const SaddleN saddle = analyze_saddle(system, setup.equilibrium.guess);
  // The plane of the last position coordinate (the CR3BP's z = p_z = 0).
  const int plane_coordinate = n - 1;
  const int mode = spatial.family == "planar" ? centre_mode_in_plane(saddle, plane_coordinate)
                                              : centre_mode_out_of_plane(saddle, plane_coordinate);
  const double h_star = system.hamiltonian(saddle.state());
  CentreModeFamilyOptions options;
  options.continuation.max_steps = max_steps;
  options.continuation.collocation.intervals = intervals;
  auto report_at = [orbits](double a, double b) {
    std::vector<double> at;
    for (int k = 0; k < orbits; ++k)
      at.push_back(k + 1 == orbits ? b : a + (b - a) * k / (orbits - 1));
    return at;
  };
  CentreModeFamilyOptions family_options = options;
  if (orbits >= 2 && spatial.switch_at.empty()) {
    family_options.continuation.report_parameters = report_at(range.start, range.end);
  }
  ProgressReporter progress(context.err, progress_mode(context, quiet), "lyapunov orbits");
  family_options.continuation.progress = progress.callback();
  const CentreModeFamily family =
      centre_mode_family(system, saddle, mode, range.start, range.end, family_options);
  progress.finish();
  if (family.family.orbits.empty()) throw std::runtime_error("escape lyapunov: " + family.message);
  const Eigen::VectorXd identity = Eigen::VectorXd::Ones(2 * n);

  const CentreModeFamily* shown = &family;
  CentreModeFamily branch;
  Json switched;
  Eigen::VectorXd mirror = identity;
  if (!spatial.switch_at.empty()) {
    const std::vector<std::string> labels = special_point_labels(family.special_points);
    const auto it = std::find(labels.begin(), labels.end(), spatial.switch_at);
    if (it == labels.end()) {
      throw std::runtime_error(
          "escape lyapunov: --switch-at " + spatial.switch_at + ": the " + spatial.family +
          " family over h in [" + format_number(range.start) + ", " + format_number(range.end) +
          "] has " +
          format_number(static_cast<int>(std::count_if(
              labels.begin(), labels.end(), [](const std::string& l) { return l[0] == 'B'; }))) +
          " branch points (extend --energy-range)");
    }
    const FloquetSpecialPoint& bp =
        family.special_points[static_cast<std::size_t>(it - labels.begin())];
    if (!bp.located()) {
      throw std::runtime_error("escape lyapunov: " + spatial.switch_at +
                               " was not located: " + bp.message);
    }
    const double h_end = spatial.branch_end != 0.0 ? spatial.branch_end : range.end;
    if (h_end == bp.orbit.parameter) {
      throw UsageError("--branch-end " + format_number(h_end) + ": equals the branch point's h");
    }
    CentreModeFamilyOptions branch_options = options;
    // N orbits at h_bp + (h_end - h_bp) k / N, k = 1 .. N: the branch point itself is the
    // family's orbit, not the branch's.
    if (orbits >= 2) {
      branch_options.continuation.report_parameters =
          report_at(bp.orbit.parameter + (h_end - bp.orbit.parameter) / orbits, h_end);
    }
    const Eigen::VectorXd reflection = coordinate_reflection(n, plane_coordinate);
    ProgressReporter branch_progress(context.err, progress_mode(context, quiet), "branch orbits");
    branch_options.continuation.progress = branch_progress.callback();
    branch = switched_centre_mode_family(system, saddle, mode, bp, reflection, spatial.amplitude,
                                         h_end, branch_options);
    branch_progress.finish();
    if (branch.family.orbits.empty())
      throw std::runtime_error("escape lyapunov: " + branch.message);
    // North: the branch whose last orbit reaches farther to q_c > 0 than to q_c < 0; the
    // other one is its mirror image (the reflection is a symmetry of the family).
    const auto& last = branch.family.orbits.back().values.row(plane_coordinate);
    const bool computed_north = last.maxCoeff() > -last.minCoeff();
    if (computed_north != (spatial.branch == "north")) mirror = reflection;
    shown = &branch;
    const SpatialOrbitRow at = spatial_row(bp.orbit, bp.multipliers, options.multiplier_tolerance,
                                           saddle.state(), h_star, identity);
    switched = Json{{"at", spatial.switch_at},
                    {"branch", spatial.branch},
                    {"from_family", spatial.family},
                    {"amplitude", spatial.amplitude},
                    {"point", json_special_point(bp, spatial.switch_at, at)}};
  }

  const bool reported = orbits >= 2;
  const std::vector<PeriodicOrbitSolution>& list =
      reported ? shown->family.reported : shown->family.orbits;
  const std::vector<FloquetMultipliers>& list_multipliers =
      reported ? shown->reported_multipliers : shown->multipliers;
  std::vector<SpatialOrbitRow> rows;
  for (std::size_t i = 0; i < list.size(); ++i) {
    rows.push_back(spatial_row(list[i], list_multipliers[i], options.multiplier_tolerance,
                               saddle.state(), h_star, mirror));
  }
  const std::vector<std::string> labels = special_point_labels(shown->special_points);
  const bool complete = shown->complete && (orbits < 2 || static_cast<int>(rows.size()) == orbits);
  const PeriodicFamilySummary& cs = shown->family.summary;
  const auto& names = setup.entry->coordinate_names;
  if (json) {
    Json out = json_run_header(setup, saddle.state(), h_star);
    out["family"] = spatial.switch_at.empty() ? spatial.family : "switched";
    out["lambda"] = saddle.normal_form.lambda;
    out["omega"] = saddle.normal_form.omegas[static_cast<std::size_t>(mode - 1)];
    out["linear_period"] =
        2.0 * std::numbers::pi / saddle.normal_form.omegas[static_cast<std::size_t>(mode - 1)];
    out["energy_range"] = Json::array({range.start, range.end});
    if (!switched.is_null()) out["switch"] = switched;
    Json list_json = Json::array();
    for (const auto& r : rows) list_json.push_back(json_spatial_orbit(r));
    out["orbits"] = list_json;
    Json special = Json::array();
    for (std::size_t i = 0; i < shown->special_points.size(); ++i) {
      const FloquetSpecialPoint& p = shown->special_points[i];
      special.push_back(
          json_special_point(p, labels[i],
                             spatial_row(p.orbit, p.multipliers, options.multiplier_tolerance,
                                         saddle.state(), h_star, mirror)));
    }
    out["special_points"] = special;
    out["summary"] = json_run_summary(complete, shown->message, rows.size(),
                                      Json{{"stop", to_string(cs.stop)},
                                           {"steps", cs.steps},
                                           {"rejected_steps", cs.rejected_steps},
                                           {"newton_iterations", cs.newton_iterations},
                                           {"max_residual", cs.max_residual},
                                           {"max_multiplier_error", shown->max_multiplier_error},
                                           {"multiplier_tolerance", options.multiplier_tolerance}},
                                      cs.wall_seconds);
    write_json(context.out, out, output.style());
  } else {
    context.out << "index,energy,h,period";
    write_multiplier_columns(context.out, 2 * n);
    for (const auto& name : names) context.out << "," << name;
    context.out << ",residual,multiplier_error,stop\n";
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const SpatialOrbitRow& r = rows[i];
      context.out << i << "," << format_number(r.energy) << "," << format_number(r.h) << ","
                  << format_number(r.period);
      for (const auto& m : r.multipliers.all) {
        context.out << "," << format_number(m.real()) << "," << format_number(m.imag());
      }
      for (Eigen::Index k = 0; k < r.state.size(); ++k) {
        context.out << "," << format_number(r.state[k]);
      }
      context.out << "," << format_number(r.residual) << "," << format_number(r.multipliers.error)
                  << "," << (r.multipliers_accurate ? "converged" : "multipliers inaccurate")
                  << "\n";
    }
  }
  context.err << "lyapunov: " << rows.size() << " orbits, " << shown->special_points.size()
              << " special points";
  for (std::size_t i = 0; i < labels.size(); ++i) {
    context.err << (i == 0 ? " (" : ", ") << labels[i]
                << " at h = " << format_number(shown->special_points[i].orbit.parameter);
  }
  context.err << (labels.empty() ? "" : ")") << ", " << (complete ? "complete" : "INCOMPLETE")
              << "; " << shown->message << "\n";
  return complete ? kExitSuccess : kExitFailure;
}

}  // namespace

int run_lyapunov(const CommandContext& context) {
  ModelArguments model;
  OutputArguments output;
  std::string from;
  std::string range_text;
  int orbits = 0;
  int max_steps = LyapunovFamilyOptions::default_continuation().max_steps;
  int intervals = LyapunovFamilyOptions::default_continuation().collocation.intervals;
  bool json = false;
  bool quiet = false;
  SpatialArguments spatial;
  po::options_description family("Family options");
  family.add_options()("from", po::value<std::string>(&from),
                       "named saddle to start from (same as --equilibrium)")(
      "energy-range", po::value<std::string>(&range_text)->required(),
      "a:b, energies above the saddle (H - H(saddle)); the family starts at a")(
      "orbits", po::value<int>(&orbits)->default_value(0),
      ("N in [2, " + std::to_string(LyapunovFamilyOptions::kMaxOrbits) +
       "]: N orbits at evenly spaced energies (with --switch-at: from the branch point, "
       "excluded, to --branch-end); 0: every point of the continuation")
          .c_str())("max-steps", po::value<int>(&max_steps)->default_value(max_steps),
                    ("step limit of the continuation in h, N in [1, " +
                     std::to_string(PeriodicFamilyOptions::kMaxSteps) + "]")
                        .c_str())(
      "mesh-intervals", po::value<int>(&intervals)->default_value(intervals),
      ("collocation mesh intervals per orbit, N in [3, " +
       std::to_string(CollocationOptions::kMaxIntervals) +
       "] (more for large, strongly unstable orbits)")
          .c_str())("json", po::bool_switch(&json), "JSON instead of CSV")(
      "quiet", po::bool_switch(&quiet),
      "no progress of the --orbits on standard error (by default: a live line on a terminal, "
      "else a one-line summary when they are done)")(
      "family", po::value<std::string>(&spatial.family),
      "planar | vertical: on a model of 3 or more degrees of freedom, the family of the centre "
      "mode in (out of) the plane of the last coordinate, z = p_z = 0 for cr3bp")(
      "switch-at", po::value<std::string>(&spatial.switch_at),
      "BPk: with --family, continue the branch that crosses the family at its k-th branch "
      "point (cr3bp planar family: the halo orbits)")(
      "branch", po::value<std::string>(&spatial.branch)->default_value("north"),
      "north | south: with --switch-at, the mirror image with q > 0 (< 0) farther out in the "
      "plane's coordinate")("branch-end",
                            po::value<double>(&spatial.branch_end)->default_value(0.0),
                            "with --switch-at: the branch's last h (0: the end of --energy-range)");
  if (!parse_command_line(context, {model_options(model), family, output_options(output)})) {
    return kExitSuccess;
  }
  merge_from_option(from, model);
  if (output.compact && !json) {
    throw std::invalid_argument("--compact applies to --json only (the output is CSV without it)");
  }
  const EnergyRange range = parse_energy_range(range_text);
  if (orbits == 1 || orbits < 0) {
    throw UsageError("--orbits " + format_number(orbits) + ": must be 0 or at least 2");
  }
  const auto above = [](const char* option, int value, int maximum) {
    return UsageError(std::string(option) + " " + std::to_string(value) + " is above the maximum " +
                      std::to_string(maximum));
  };
  if (orbits > LyapunovFamilyOptions::kMaxOrbits) {
    throw above("--orbits", orbits, LyapunovFamilyOptions::kMaxOrbits);
  }
  if (max_steps < 1) {
    throw UsageError("--max-steps " + format_number(max_steps) + ": must be at least 1");
  }
  if (max_steps > PeriodicFamilyOptions::kMaxSteps) {
    throw above("--max-steps", max_steps, PeriodicFamilyOptions::kMaxSteps);
  }
  if (intervals < 3) {
    throw UsageError("--mesh-intervals " + format_number(intervals) + ": must be at least 3");
  }
  if (intervals > CollocationOptions::kMaxIntervals) {
    throw above("--mesh-intervals", intervals, CollocationOptions::kMaxIntervals);
  }
  if (!spatial.switch_at.empty()) {
    if (spatial.family.empty()) throw UsageError("--switch-at needs --family");
    branch_point_number(spatial.switch_at);
  }
  if (spatial.branch != "north" && spatial.branch != "south") {
    throw UsageError("--branch '" + spatial.branch + "': expected north or south");
  }
  if (!std::isfinite(spatial.branch_end) || spatial.branch_end < 0.0) {
    throw UsageError("--branch-end " + format_number(spatial.branch_end) +
                     ": expected an energy h > 0 above the saddle (or 0)");
  }
  const ModelSetup setup = setup_model(model);
  if (!spatial.family.empty()) {
    if (spatial.family != "planar" && spatial.family != "vertical") {
      throw UsageError("--family '" + spatial.family + "': expected planar or vertical");
    }
    if (setup.degrees_of_freedom() < 3) {
      throw UsageError("--family applies to models of 3 or more degrees of freedom; model '" +
                       setup.entry->name + "' has " + format_number(setup.degrees_of_freedom()) +
                       " (its one Lyapunov family is the default)");
    }
    return run_centre_mode_family(context, setup, spatial, range, orbits, max_steps, intervals,
                                  json, quiet, output);
  }
  require_two_degrees_of_freedom(setup, "lyapunov");
  const DynamicalSystem& system = *setup.system;
  if (!system.is_conservative()) {
    throw std::invalid_argument(
        "escape lyapunov: the model with these parameters is not conservative (Lyapunov orbits "
        "need zero damping / drag)");
  }
  const Saddle saddle = analyze_saddle(system, setup.equilibrium.guess);
  LyapunovFamilyOptions options;
  options.orbits = orbits;
  options.continuation.max_steps = max_steps;
  options.continuation.collocation.intervals = intervals;
  ProgressReporter progress(context.err, progress_mode(context, quiet), "lyapunov orbits");
  options.continuation.progress = progress.callback();
  const LyapunovFamily result = lyapunov_family(system, saddle, range.start, range.end, options);
  progress.finish();
  if (result.orbits.empty()) {
    throw std::runtime_error("escape lyapunov: " + result.message);
  }
  const auto& names = setup.entry->coordinate_names;
  const ContinuationSummary& cs = result.branch.summary;
  if (json) {
    Json out = json_run_header(setup, saddle.state(), system.hamiltonian(saddle.state()));
    out["lambda"] = saddle.normal_form.lambda;
    out["omega_p"] = saddle.normal_form.omega_p;
    out["linear_period"] = 2.0 * std::numbers::pi / saddle.normal_form.omega_p;
    out["energy_range"] = Json::array({range.start, range.end});
    Json list = Json::array();
    for (const auto& o : result.orbits) list.push_back(json_orbit(o));
    out["orbits"] = list;
    out["summary"] = json_run_summary(result.complete, result.message, result.orbits.size(),
                                      Json{{"stop_reason", to_string(cs.stop_reason)},
                                           {"steps", cs.steps},
                                           {"rejected_steps", cs.rejected_steps},
                                           {"newton_iterations", cs.newton_iterations},
                                           {"max_residual", cs.max_residual}},
                                      result.wall_seconds);
    write_json(context.out, out, output.style());
  } else {
    context.out << "index,energy,h,period,stability_index";
    write_multiplier_columns(context.out, 4);
    for (const auto& n : names) context.out << "," << n;
    context.out << ",periodicity_residual,iterations,residual,stop\n";
    for (std::size_t i = 0; i < result.orbits.size(); ++i) {
      const LyapunovOrbit& o = result.orbits[i];
      context.out << i << "," << format_number(o.hamiltonian) << "," << format_number(o.energy)
                  << "," << format_number(o.period) << "," << format_number(o.stability_index);
      for (const auto& m : o.multipliers) {
        context.out << "," << format_number(m.real()) << "," << format_number(m.imag());
      }
      for (int k = 0; k < 4; ++k) context.out << "," << format_number(o.initial_state[k]);
      context.out << "," << format_number(o.periodicity_residual) << "," << o.summary.iterations
                  << "," << format_number(o.summary.residual) << "," << to_string(o.summary.stop)
                  << "\n";
    }
  }
  context.err << "lyapunov: " << result.orbits.size() << " orbits, "
              << (result.complete ? "complete" : "INCOMPLETE") << "; " << result.message << "\n";
  return result.complete ? kExitSuccess : kExitFailure;
}

}  // namespace escape::cli
