// escape transition: the linear transition tube / ellipsoid at energy h, its trace on a
// section and its projection onto positions, as JSON (default) or the trace as CSV; in 2
// DOF through the transit problem, in N DOF through the N-DOF layer (the trace a
// (2N-3)-ellipsoid in the 2N-2 free coordinates).

#include "escape/cli/command.hpp"
#include "escape/cli/json.hpp"
#include "escape/cli/options.hpp"
#include "escape/cli/transition.hpp"
#include "escape/core/configuration_region.hpp"
#include "escape/core/format.hpp"
#include "escape/core/hyper_ellipsoid.hpp"
#include "escape/core/linear_classifier.hpp"
#include "escape/core/linear_section_trace.hpp"
#include "escape/core/saddle.hpp"
#include "escape/core/section.hpp"
#include "escape/core/symplectic_normal_form.hpp"

namespace escape::cli {
namespace {

// The trace's keys of any number of degrees of freedom: its principal axes (unit, in the
// order of semi_axes, in the section's free coordinates) and the volume it encloses (for
// 2 DOF the area), from the N-DOF trace of the same boundary (null for an empty trace).
void add_n_dof_trace_keys(Json& trace, const TransitionSetup& setup) {
  const TwoDofLinearization& lin = setup.saddle().linearization;
  const SectionPlane& section = setup.section();
  const SectionTrace n = linear_section_trace(
      lin.hessian, lin.A, transit_functional(symplectic_normal_form(lin.M, lin.D)),
      section.coordinate, section.displacement, setup.energy());
  if (n.empty) {
    trace["axes"] = nullptr;
    trace["volume"] = nullptr;
    return;
  }
  Json axes = Json::array();
  for (Eigen::Index k = 0; k < n.ellipsoid.axes.cols(); ++k) {
    axes.push_back(json_matrix(Eigen::VectorXd(n.ellipsoid.axes.col(k))));
  }
  trace["axes"] = axes;
  trace["volume"] = n.ellipsoid.volume();
}

// The N-DOF transition: the saddle from the N-DOF layer, the trace of the tube or ellipsoid
// on the section as a (2N-3)-ellipsoid in the 2N-2 free coordinates, and the projection to
// positions (the N-dimensional region of transition).
struct GeneralTransition {
  ModelSetup model;
  Saddle saddle;
  SectionChoice section;
  std::string section_spec;
  EnergyMode mode = EnergyMode::kFull;
  double energy = 0.0;
  SectionTrace trace;
  std::vector<std::string> free_names;
};

GeneralTransition setup_general_transition(const ModelArguments& model,
                                           const EnergyArguments& energy,
                                           const SectionArguments& section) {
  GeneralTransition t;
  t.mode = parse_energy_mode_option(energy.mode);
  validate_energy(energy.energy);
  t.energy = energy.energy;
  t.model = setup_model(model);
  t.saddle = analyze_saddle(*t.model.system, t.model.equilibrium.guess);
  const std::vector<std::string>& names = t.model.entry->coordinate_names;
  t.section = parse_section_choice(section.section, names, t.saddle.state());
  if (!section_cuts_transit(transit_functional(t.saddle.normal_form), t.section.coordinate)) {
    throw std::invalid_argument("--section " + section.section + ": " +
                                section_not_cutting_transit(t.section.coordinate, names));
  }
  t.section_spec = section.section;
  const Linearization& lin = t.saddle.linearization;
  t.trace = linear_section_trace(lin.hessian, lin.A, transit_functional(t.saddle.normal_form),
                                 t.section.coordinate, t.section.displacement, t.energy);
  for (const int i : t.trace.free) t.free_names.push_back("d" + names.at(i));
  return t;
}

Json json_hyper_ellipsoid(const HyperEllipsoid& e) {
  Json axes = Json::array();
  for (Eigen::Index k = 0; k < e.axes.cols(); ++k) {
    axes.push_back(json_matrix(Eigen::VectorXd(e.axes.col(k))));
  }
  return Json{{"center", json_matrix(e.center)},
              {"semi_axes", json_matrix(e.semi_axes)},
              {"axes", axes},
              {"volume", e.volume()}};
}

Json json_general_transition(const GeneralTransition& t, int points) {
  const ModelEntry& entry = *t.model.entry;
  const SymplecticNormalForm& nf = t.saddle.normal_form;
  const bool conservative = t.model.system->is_conservative();
  Json out = Json::object();
  out["model"] = entry.name;
  out["parameters"] = json_parameters(t.model.values);
  out["equilibrium"] = Json{{"name", t.model.equilibrium.name},
                            {"coordinates", entry.coordinate_names},
                            {"state", json_matrix(t.saddle.state())}};
  out["energy"] = t.energy;
  out["energy_mode"] = to_string(t.mode);
  out["kind"] = conservative ? "tube" : "ellipsoid";
  const auto coordinate = static_cast<std::size_t>(t.section.coordinate);
  out["section"] = Json{{"spec", t.section_spec},
                        {"coordinate", entry.coordinate_names.at(coordinate)},
                        {"value", t.saddle.state()[t.section.coordinate] + t.section.displacement},
                        {"displacement", t.section.displacement},
                        {"free_coordinates", t.free_names}};
  Json trace = Json{{"empty", t.trace.empty}};
  if (t.trace.empty) {
    trace["reason"] = t.trace.reason;
    for (const char* key : {"center", "semi_axes", "axes", "volume", "toward_saddle_fraction"}) {
      trace[key] = nullptr;
    }
  } else {
    trace.update(json_hyper_ellipsoid(t.trace.ellipsoid));
    trace["toward_saddle_fraction"] = t.trace.toward_saddle_fraction;
  }
  Json sampled = Json::array();
  for (const Eigen::VectorXd& x : trace_points(t.trace, points)) sampled.push_back(json_matrix(x));
  trace["points"] = sampled;
  out["trace"] = trace;

  const int n = t.saddle.degrees_of_freedom();
  Json coordinates = Json::array();
  for (int i = 0; i < n; ++i) coordinates.push_back("d" + entry.coordinate_names.at(i));
  const RegionOfTransition region =
      transit_region(t.saddle.linearization.hessian, saddle_functionals(nf), t.energy);
  Json configuration = Json{{"coordinates", coordinates},
                            {"shape", region.bounded() ? "ellipsoid" : "cylinder"},
                            {"rank", region.rank}};
  configuration.update(json_hyper_ellipsoid(region.ellipsoid));
  if (!region.bounded()) {
    Json unbounded = Json::array();
    for (Eigen::Index k = 0; k < region.null_basis.cols(); ++k) {
      unbounded.push_back(json_matrix(Eigen::VectorXd(region.null_basis.col(k))));
    }
    configuration["cross_section_basis"] = Json::array();
    for (Eigen::Index k = 0; k < region.range_basis.cols(); ++k) {
      configuration["cross_section_basis"].push_back(
          json_matrix(Eigen::VectorXd(region.range_basis.col(k))));
    }
    configuration["unbounded_directions"] = unbounded;
  }
  out["configuration"] = configuration;
  out["lambda"] = nf.lambda;
  out["omega_p"] = nf.omegas.front();
  out["omegas"] = nf.omegas;
  out["coupled"] = nf.coupled;
  return out;
}

int run_general_transition(const CommandContext& context, const ModelArguments& model,
                           const EnergyArguments& energy, const SectionArguments& section,
                           const TraceOutputArguments& output) {
  const GeneralTransition t = setup_general_transition(model, energy, section);
  warn_about_singularities(context.err, t.model, t.section_spec, t.saddle.state(), t.trace);
  if (output.format() == TraceFormat::kCsv) {
    if (t.trace.empty) {
      context.err << "escape: note: empty trace: " << t.trace.reason << "\n";
    }
    const std::vector<Eigen::VectorXd> points = trace_points(t.trace, section.points);
    Json check = Json::array();
    for (const Eigen::VectorXd& x : points) check.push_back(json_matrix(x));
    require_finite_output(check, t.energy);
    for (std::size_t i = 0; i < t.free_names.size(); ++i) {
      context.out << (i == 0 ? "" : ",") << t.free_names[i];
    }
    context.out << '\n';
    for (const Eigen::VectorXd& x : points) {
      for (Eigen::Index i = 0; i < x.size(); ++i) {
        context.out << (i == 0 ? "" : ",") << format_number(x[i]);
      }
      context.out << '\n';
    }
    return kExitSuccess;
  }
  const Json out = json_general_transition(t, section.points);
  require_finite_output(out, t.energy);
  write_json(context.out, out, output.style());
  return kExitSuccess;
}

}  // namespace

int run_transition(const CommandContext& context) {
  ModelArguments model;
  EnergyArguments energy;
  SectionArguments section;
  TraceOutputArguments output;
  if (!parse_command_line(context, {model_options(model), energy_options(energy),
                                    section_options(section), trace_output_options(output)})) {
    return kExitSuccess;  // --help printed
  }
  const TraceFormat format = output.format();
  validate_points(section.points);
  if (find_model(model.model).degrees_of_freedom != kDegreesOfFreedom) {
    return run_general_transition(context, model, energy, section, output);
  }

  const TransitionSetup setup = setup_transition(model, energy, section);
  const TwoDofSectionTrace trace = setup.problem.planar()->linear_trace(section.points);
  warn_about_singularities(context.err, setup.model, section.section, setup.saddle().state(),
                           trace);

  if (format == TraceFormat::kCsv) {
    if (trace.empty) {
      context.err << "escape: note: empty trace: " << trace.reason << "\n";
    }
    require_finite_output(json_points(trace.points), setup.energy());
    write_trace_csv(context.out, setup.section(), trace);
    return kExitSuccess;
  }
  Json out = transition_header_json(setup);
  out["trace"] = json_trace(trace);
  add_n_dof_trace_keys(out["trace"], setup);
  out["configuration"] = json_configuration(setup, section.points);
  out["lambda"] = setup.saddle().normal_form.lambda;
  out["omega_p"] = setup.saddle().normal_form.omega_p;
  out["coupled"] = setup.saddle().normal_form.coupled;
  require_finite_output(out, setup.energy());
  write_json(context.out, out, output.style());
  return kExitSuccess;
}

}  // namespace escape::cli
