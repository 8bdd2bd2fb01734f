#include "escape/cli/transition.hpp"

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "escape/core/format.hpp"
#include "escape/core/linear_geometry_inputs.hpp"
#include "escape/core/section_singularities.hpp"

namespace escape::cli {

EnergyMode parse_energy_mode_option(std::string_view text) {
  if (text == "full") return EnergyMode::kFull;
  if (text == "quadratic") return EnergyMode::kQuadratic;
  std::string message("--energy-mode must be 'full' or 'quadratic', got '");
  message += text;
  message += "'";
  throw UsageError(message);
}

po::options_description energy_options(EnergyArguments& arguments) {
  po::options_description options("Energy options");
  auto add = options.add_options();
  add("energy", po::value(&arguments.energy)->required()->value_name("h"),
      "energy above the saddle, h > 0 (required)");
  add("energy-mode", po::value(&arguments.mode)->value_name("MODE"),
      "what h measures: 'full' (the default), H(z) - H(z_saddle) with the full Hamiltonian, "
      "or 'quadratic', H2 = dz^T Hess H(z_saddle) dz / 2; the linear geometry uses H2 = h "
      "in both");
  return options;
}

void validate_energy(double energy) {
  require_energy_above_saddle(energy, "--energy");
}

po::options_description section_options(SectionArguments& arguments, bool with_points) {
  po::options_description options("Section options");
  auto add = options.add_options();
  add("section", po::value(&arguments.section)->required()->value_name("SPEC"),
      "Poincare section: COORD=VALUE (a position coordinate at an absolute value) or "
      "dCOORD=VALUE (a displacement from the equilibrium), e.g. dx=-0.02 (required)");
  if (!with_points) return options;
  add("points", po::value(&arguments.points)->value_name("N"),
      "number of points sampled on the trace (and on the periodic orbit), 3 <= N <= 1000000 "
      "(default: 64)");
  return options;
}

void validate_points(int points) {
  require_sample_count(points, "--points");
}

TraceFormat TraceOutputArguments::format() const {
  if (json && csv) throw UsageError("--json and --csv are mutually exclusive");
  if (csv && compact) {
    throw std::invalid_argument("--compact does not apply to --csv (it sets the JSON layout)");
  }
  return csv ? TraceFormat::kCsv : TraceFormat::kJson;
}

po::options_description trace_output_options(TraceOutputArguments& arguments) {
  po::options_description options("Output options");
  auto add = options.add_options();
  add("json", po::bool_switch(&arguments.json), "print the result as JSON (the default)");
  add("csv", po::bool_switch(&arguments.csv),
      "print only the points (the trace or the boundary) as CSV, with a header naming the "
      "section's free coordinates");
  add("compact", po::bool_switch(&arguments.compact), "print the JSON on a single line");
  return options;
}

TransitionSetup setup_transition(const ModelArguments& model, const EnergyArguments& energy,
                                 const SectionArguments& section) {
  const EnergyMode mode = parse_energy_mode_option(energy.mode);
  validate_energy(energy.energy);
  ModelSetup selected = setup_model(model);
  TransitProblem problem =
      make_transit_problem(*selected.entry, selected.values, selected.equilibrium.name,
                           section.section, energy.energy, mode);
  // The free coordinates: every one but the fixed position and its momentum.
  const int n = problem.degrees_of_freedom();
  std::vector<std::string> free_names;
  for (int i = 0; i < 2 * n; ++i) {
    if (i % n != problem.fixed()) {
      free_names.push_back("d" + selected.entry->coordinate_names.at(static_cast<std::size_t>(i)));
    }
  }
  return TransitionSetup{std::move(selected), std::move(problem), section.section,
                         std::move(free_names)};
}

namespace {

void warn_near(std::ostream& err, const ModelSetup& model, const std::string& spec,
               const std::vector<Eigen::VectorXd>& states) {
  for (const SingularityNearSection& near :
       singularities_near_section(*model.entry, model.values, spec, states)) {
    err << "escape: warning: " << near.message << "\n";
  }
}

}  // namespace

std::vector<Eigen::VectorXd> linear_trace_states(const TransitProblem& problem) {
  const SectionTrace& trace = problem.linear_trace();
  std::vector<Eigen::VectorXd> states;
  if (trace.empty) return states;
  for (const Eigen::VectorXd& x : trace.ellipsoid.sample(256)) {
    states.push_back(problem.saddle().state() + trace.displacement(x));
  }
  return states;
}

void warn_about_singularities(std::ostream& err, const ModelSetup& model, const std::string& spec,
                              const TransitProblem& problem) {
  const std::vector<Eigen::VectorXd> states = linear_trace_states(problem);
  if (!states.empty()) warn_near(err, model, spec, states);
}

Json transition_header_json(const TransitionSetup& setup) {
  const ModelEntry& entry = *setup.model.entry;
  const TransitProblem& problem = setup.problem;
  const Eigen::VectorXd state = problem.saddle_state();
  Json out = Json::object();
  out["model"] = entry.name;
  out["parameters"] = json_parameters(setup.model.values);
  out["equilibrium"] = Json{
      {"name", setup.model.equilibrium.name},
      {"coordinates", entry.coordinate_names},
      {"state", json_matrix(state)},
  };
  out["energy"] = setup.energy();
  out["energy_mode"] = to_string(problem.energy_mode());
  out["kind"] = to_string(problem.kind());
  out["section"] = Json{
      {"spec", setup.section_spec},
      {"coordinate", entry.coordinate_names.at(static_cast<std::size_t>(problem.fixed()))},
      {"value", state[problem.fixed()] + problem.displacement()},
      {"displacement", problem.displacement()},
      {"free_coordinates", setup.free_names},
  };
  return out;
}

namespace {

// The path ("trace.area", "points[3][0]") of the first non-finite number in `value`.
std::optional<std::string> first_non_finite(const Json& value, const std::string& path) {
  if (value.is_number_float()) {
    if (std::isfinite(value.get<double>())) return std::nullopt;
    return path;
  }
  if (value.is_object()) {
    for (auto it = value.begin(); it != value.end(); ++it) {
      if (auto found =
              first_non_finite(it.value(), path.empty() ? it.key() : path + "." + it.key())) {
        return found;
      }
    }
  } else if (value.is_array()) {
    for (std::size_t i = 0; i < value.size(); ++i) {
      if (auto found = first_non_finite(value[i], path + "[" + format_number(i) + "]")) {
        return found;
      }
    }
  }
  return std::nullopt;
}

}  // namespace

void require_finite_output(const Json& out, double energy) {
  if (const auto path = first_non_finite(out, "")) {
    throw std::invalid_argument("--energy " + format_number(energy) + ": " + *path +
                                " is not a finite number (the energy is too large or too small "
                                "for the model's scale)");
  }
}

void require_finite_points(const std::vector<Eigen::VectorXd>& points, double energy) {
  Json check = Json::array();
  for (const Eigen::VectorXd& x : points) check.push_back(json_matrix(x));
  require_finite_output(check, energy);
}

void write_points_csv(std::ostream& out, const std::vector<std::string>& names,
                      const std::vector<Eigen::VectorXd>& points) {
  for (std::size_t i = 0; i < names.size(); ++i) out << (i == 0 ? "" : ",") << names[i];
  out << '\n';
  for (const Eigen::VectorXd& x : points) {
    for (Eigen::Index i = 0; i < x.size(); ++i) out << (i == 0 ? "" : ",") << format_number(x[i]);
    out << '\n';
  }
}

}  // namespace escape::cli
