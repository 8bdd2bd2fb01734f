// escape lyapunov: the family of periodic orbits of one centre mode of a conservative saddle
// over a range of energies (orthogonal collocation + pseudo-arclength continuation,
// escape/manifolds/centre_mode_family.hpp), for a model of any number N of degrees of freedom,
// with its Floquet multipliers and special points (branch points, period doublings, folds),
// printed as CSV or, with --json, as an `orbits` array with the run's summary. N = 2: the
// saddle's one Lyapunov family; N >= 3: --family planar (the default) | vertical, the centre
// mode in (out of) the plane of the last coordinate; --switch-at BPk the branch that crosses
// the family at its k-th branch point (the halo orbits of the CR3BP's planar family).

#include <algorithm>
#include <cmath>
#include <complex>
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

namespace escape::cli {
namespace {

// --orbits above this would not fit in memory (each orbit keeps its mesh); none is ever needed.
constexpr int kMaxReportedOrbits = 100000;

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

// The run's model, parameters and equilibrium (the first keys of both JSON forms).
Json json_run_header(const ModelSetup& setup, const Eigen::VectorXd& state, double hamiltonian) {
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

// --family and --switch-at.
struct SpatialArguments {
  std::string family;       // "" (the default: planar) | planar | vertical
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

// The multipliers as printed: the non-trivial pairs (eigenvalues of the reduced return map)
// and the trivial pair, largest modulus first. (The two eigenvalues of the monodromy nearest 1
// are a Jordan block's, split by the square root of its error: the trivial pair replaces them.)
std::vector<std::complex<double>> printed_multipliers(const FloquetMultipliers& m) {
  std::vector<std::complex<double>> out = {m.trivial.first, m.trivial.second};
  for (const auto& [a, b] : m.pairs) {
    out.push_back(a);
    out.push_back(b);
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const auto& a, const auto& b) { return std::abs(a) > std::abs(b); });
  return out;
}

// What the output needs of one orbit of a centre-mode family: the state z* + R x(0) (R the
// mirror for the south branch, else the identity), energies, multipliers (the family's, from
// the flow's variational equations) and the check on the flow.
struct OrbitRow {
  double energy = 0.0;
  double h = 0.0;
  double period = 0.0;
  Eigen::VectorXd state;
  FloquetMultipliers multipliers;
  std::vector<std::complex<double>> printed;  // printed_multipliers
  double stability_index = 0.0;               // half the largest pair trace
  double periodicity_residual = 0.0;
  std::string stop;
  double residual = 0.0;
  double unfolding = 0.0;
  int iterations = 0;
};

OrbitRow orbit_row(const PeriodicOrbitSolution& o, const FloquetMultipliers& multipliers,
                   const PeriodicityCheck* periodicity, double multiplier_tolerance,
                   const Eigen::VectorXd& z_star, double h_star, const Eigen::VectorXd& mirror) {
  OrbitRow r;
  r.h = o.parameter;
  r.energy = h_star + o.parameter;
  r.period = o.period;
  r.state = z_star + mirror.asDiagonal() * o.initial_state();
  r.multipliers = multipliers;
  r.printed = printed_multipliers(multipliers);
  r.stability_index = multipliers.traces.empty() ? 1.0 : 0.5 * multipliers.traces.front();
  r.periodicity_residual = periodicity != nullptr ? periodicity->residual : 0.0;
  if (periodicity != nullptr && !periodicity->periodic) {
    r.stop = "not periodic on the flow";
  } else if (!(multipliers.error <= multiplier_tolerance)) {
    r.stop = "multipliers inaccurate";
  } else {
    r.stop = "converged";
  }
  r.residual = o.residual;
  r.unfolding = o.unfolding;
  r.iterations = o.newton_iterations;
  return r;
}

Json json_multipliers(const std::vector<std::complex<double>>& m) {
  Json out = Json::array();
  for (const auto& z : m) out.push_back(json_complex(z));
  return out;
}

Json json_orbit(const OrbitRow& r) {
  Json traces = Json::array();
  for (const double t : r.multipliers.traces) traces.push_back(t);
  return Json{{"energy", r.energy},
              {"h", r.h},
              {"period", r.period},
              {"multipliers", json_multipliers(r.printed)},
              {"trivial_multipliers",
               Json::array({r.multipliers.trivial.first, r.multipliers.trivial.second})},
              {"pair_traces", traces},
              {"stability_index", r.stability_index},
              {"multiplier_error", r.multipliers.error},
              {"periodicity_residual", r.periodicity_residual},
              {"stop", r.stop},
              {"state", json_matrix(r.state)},
              {"residual", r.residual},
              {"unfolding", r.unfolding},
              {"iterations", r.iterations}};
}

Json json_special_point(const FloquetSpecialPoint& p, const std::string& label, const OrbitRow& r) {
  return Json{{"label", label},
              {"type", to_string(p.type)},
              {"energy", r.energy},
              {"h", r.h},
              {"period", r.period},
              {"state", json_matrix(r.state)},
              {"multipliers", json_multipliers(r.printed)},
              {"multiplier_error", p.multipliers.error},
              {"pair", p.pair},
              {"test_value", p.test_value},
              {"located", p.located()},
              {"message", p.message}};
}

int run_family(const CommandContext& context, const ModelSetup& setup,
               const SpatialArguments& spatial, const EnergyRange& range, int orbits, int max_steps,
               int intervals, bool json, bool quiet, const OutputArguments& output) {
  const int n = setup.degrees_of_freedom();
  const DynamicalSystem& system = *setup.system;
  if (!system.is_conservative()) {
    throw std::invalid_argument(
        "escape lyapunov: the model with these parameters is not conservative (periodic-orbit "
        "families need zero damping / drag)");
  }
  const Saddle saddle = analyze_saddle(system, setup.equilibrium.guess);
  // The plane of the last position coordinate (the CR3BP's z = p_z = 0). With N = 2 the one
  // centre mode is both the in-plane and the out-of-plane one.
  const int plane_coordinate = n - 1;
  const std::string family_name = spatial.family.empty() ? "planar" : spatial.family;
  const int mode = family_name == "planar" ? centre_mode_in_plane(saddle, plane_coordinate)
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
          "escape lyapunov: --switch-at " + spatial.switch_at + ": the " + family_name +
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
    const OrbitRow at = orbit_row(bp.orbit, bp.multipliers, nullptr, options.multiplier_tolerance,
                                  saddle.state(), h_star, identity);
    switched = Json{{"at", spatial.switch_at},
                    {"branch", spatial.branch},
                    {"from_family", family_name},
                    {"amplitude", spatial.amplitude},
                    {"point", json_special_point(bp, spatial.switch_at, at)}};
  }

  const bool reported = orbits >= 2;
  const std::vector<PeriodicOrbitSolution>& list =
      reported ? shown->family.reported : shown->family.orbits;
  const std::vector<FloquetMultipliers>& list_multipliers =
      reported ? shown->reported_multipliers : shown->multipliers;
  const std::vector<PeriodicityCheck>& list_periodicity =
      reported ? shown->reported_periodicity : shown->periodicity;
  std::vector<OrbitRow> rows;
  for (std::size_t i = 0; i < list.size(); ++i) {
    rows.push_back(orbit_row(list[i], list_multipliers[i], &list_periodicity[i],
                             options.multiplier_tolerance, saddle.state(), h_star, mirror));
  }
  const std::vector<std::string> labels = special_point_labels(shown->special_points);
  const bool complete = shown->complete && (orbits < 2 || static_cast<int>(rows.size()) == orbits);
  const PeriodicFamilySummary& cs = shown->family.summary;
  const auto& names = setup.entry->coordinate_names;
  if (json) {
    Json out = json_run_header(setup, saddle.state(), h_star);
    out["family"] = spatial.switch_at.empty() ? family_name : "switched";
    out["mode"] = mode;
    out["lambda"] = saddle.normal_form.lambda;
    out["omega"] = saddle.normal_form.omegas[static_cast<std::size_t>(mode - 1)];
    out["linear_period"] =
        2.0 * std::numbers::pi / saddle.normal_form.omegas[static_cast<std::size_t>(mode - 1)];
    out["energy_range"] = Json::array({range.start, range.end});
    if (!switched.is_null()) out["switch"] = switched;
    Json list_json = Json::array();
    for (const auto& r : rows) list_json.push_back(json_orbit(r));
    out["orbits"] = list_json;
    Json special = Json::array();
    for (std::size_t i = 0; i < shown->special_points.size(); ++i) {
      const FloquetSpecialPoint& p = shown->special_points[i];
      special.push_back(json_special_point(
          p, labels[i],
          orbit_row(p.orbit, p.multipliers, nullptr, options.multiplier_tolerance, saddle.state(),
                    h_star, mirror)));
    }
    out["special_points"] = special;
    out["summary"] = json_run_summary(complete, shown->message, rows.size(),
                                      Json{{"stop", to_string(cs.stop)},
                                           {"steps", cs.steps},
                                           {"rejected_steps", cs.rejected_steps},
                                           {"newton_iterations", cs.newton_iterations},
                                           {"max_residual", cs.max_residual},
                                           {"max_multiplier_error", shown->max_multiplier_error},
                                           {"multiplier_tolerance", options.multiplier_tolerance},
                                           {"periodicity_tolerance", options.periodicity_tolerance},
                                           {"mesh_intervals", shown->mesh_intervals}},
                                      cs.wall_seconds);
    write_json(context.out, out, output.style());
  } else {
    context.out << "index,energy,h,period,stability_index";
    write_multiplier_columns(context.out, 2 * n);
    for (const auto& name : names) context.out << "," << name;
    context.out << ",periodicity_residual,iterations,residual,multiplier_error,stop\n";
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const OrbitRow& r = rows[i];
      context.out << i << "," << format_number(r.energy) << "," << format_number(r.h) << ","
                  << format_number(r.period) << "," << format_number(r.stability_index);
      for (const auto& m : r.printed) {
        context.out << "," << format_number(m.real()) << "," << format_number(m.imag());
      }
      for (Eigen::Index k = 0; k < r.state.size(); ++k) {
        context.out << "," << format_number(r.state[k]);
      }
      context.out << "," << format_number(r.periodicity_residual) << "," << r.iterations << ","
                  << format_number(r.residual) << "," << format_number(r.multipliers.error) << ","
                  << r.stop << "\n";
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
  int max_steps = CentreModeFamilyOptions::default_continuation().max_steps;
  int intervals = CentreModeFamilyOptions::default_continuation().collocation.intervals;
  bool json = false;
  bool quiet = false;
  SpatialArguments spatial;
  po::options_description family("Family options");
  family.add_options()("from", po::value<std::string>(&from),
                       "named saddle to start from (same as --equilibrium)")(
      "energy-range", po::value<std::string>(&range_text)->required(),
      "a:b, energies above the saddle (H - H(saddle)); the family starts at a")(
      "orbits", po::value<int>(&orbits)->default_value(0),
      ("N in [2, " + std::to_string(kMaxReportedOrbits) +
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
      "planar | vertical: the family of the centre mode in (out of) the plane of the last "
      "coordinate, z = p_z = 0 for cr3bp; default planar (on a model of 2 degrees of freedom: "
      "its one Lyapunov family, vertical refused)")(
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
  if (orbits > kMaxReportedOrbits) {
    throw above("--orbits", orbits, kMaxReportedOrbits);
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
    branch_point_number(spatial.switch_at);
  }
  if (spatial.branch != "north" && spatial.branch != "south") {
    throw UsageError("--branch '" + spatial.branch + "': expected north or south");
  }
  if (!std::isfinite(spatial.branch_end) || spatial.branch_end < 0.0) {
    throw UsageError("--branch-end " + format_number(spatial.branch_end) +
                     ": expected an energy h > 0 above the saddle (or 0)");
  }
  if (!spatial.family.empty() && spatial.family != "planar" && spatial.family != "vertical") {
    throw UsageError("--family '" + spatial.family + "': expected planar or vertical");
  }
  const ModelSetup setup = setup_model(model);
  if (spatial.family == "vertical" && setup.degrees_of_freedom() < 3) {
    throw UsageError("--family vertical: model '" + setup.entry->name + "' has " +
                     format_number(setup.degrees_of_freedom()) +
                     " degrees of freedom and one centre mode; its one Lyapunov family is the "
                     "default (planar)");
  }
  return run_family(context, setup, spatial, range, orbits, max_steps, intervals, json, quiet,
                    output);
}

}  // namespace escape::cli
