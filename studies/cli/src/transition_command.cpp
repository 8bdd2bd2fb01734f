// escape transition: the linear transition tube / ellipsoid at energy h, its trace on a
// section and its projection onto positions, as JSON (default) or the trace as CSV, from the
// transit problem of any N (the trace a (2N-3)-ellipsoid in the 2N-2 free coordinates); a
// 2-DOF problem's planar form adds the trace's ellipse and the regions of the paper.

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
// 2 DOF the area), from the problem's general trace of the same boundary (null for an empty
// trace).
void add_n_dof_trace_keys(Json& trace, const TransitionSetup& setup) {
  const SectionTrace& n = setup.problem.linear_trace();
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

// The transition of a problem in its general form: the trace of the tube or ellipsoid on the
// section as a (2N-3)-ellipsoid in the 2N-2 free coordinates, and the projection to positions
// (the N-dimensional region of transition).
Json json_general_transition(const TransitionSetup& setup, int points) {
  const ModelEntry& entry = *setup.model.entry;
  const Saddle& saddle = setup.problem.saddle();
  const SymplecticNormalForm& nf = saddle.normal_form;
  const SectionTrace& section_trace = setup.problem.linear_trace();
  Json out = transition_header_json(setup);
  Json trace = Json{{"empty", section_trace.empty}};
  if (section_trace.empty) {
    trace["reason"] = section_trace.reason;
    for (const char* key : {"center", "semi_axes", "axes", "volume", "toward_saddle_fraction"}) {
      trace[key] = nullptr;
    }
  } else {
    trace.update(json_hyper_ellipsoid(section_trace.ellipsoid));
    trace["toward_saddle_fraction"] = section_trace.toward_saddle_fraction;
  }
  Json sampled = Json::array();
  for (const Eigen::VectorXd& x : trace_points(section_trace, points)) {
    sampled.push_back(json_matrix(x));
  }
  trace["points"] = sampled;
  out["trace"] = trace;

  const int n = saddle.degrees_of_freedom();
  Json coordinates = Json::array();
  for (int i = 0; i < n; ++i) coordinates.push_back("d" + entry.coordinate_names.at(i));
  const RegionOfTransition region =
      transit_region(saddle.linearization.hessian, saddle_functionals(nf), setup.energy());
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

int run_general_transition(const CommandContext& context, const TransitionSetup& setup,
                           const SectionArguments& section, const TraceOutputArguments& output) {
  const SectionTrace& trace = setup.problem.linear_trace();
  warn_about_singularities(context.err, setup.model, setup.section_spec,
                           setup.problem.saddle().state(), trace);
  if (output.format() == TraceFormat::kCsv) {
    if (trace.empty) {
      context.err << "escape: note: empty trace: " << trace.reason << "\n";
    }
    const std::vector<Eigen::VectorXd> points = trace_points(trace, section.points);
    require_finite_points(points, setup.energy());
    write_points_csv(context.out, setup.free_names, points);
    return kExitSuccess;
  }
  const Json out = json_general_transition(setup, section.points);
  require_finite_output(out, setup.energy());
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
  const TransitionSetup setup = setup_transition(model, energy, section);
  // The planar form adds the paper's strips, wedges and ellipses to the general trace.
  if (!setup.problem.planar()) return run_general_transition(context, setup, section, output);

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
