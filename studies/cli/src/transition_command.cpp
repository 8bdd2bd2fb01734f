// escape transition: the linear transition tube / ellipsoid at energy h, its trace on a
// section and its projection onto positions, as JSON (default) or the trace as CSV.

#include "escape/cli/command.hpp"
#include "escape/cli/json.hpp"
#include "escape/cli/options.hpp"
#include "escape/cli/transition.hpp"
#include "escape/core/linear_section_trace.hpp"
#include "escape/core/symplectic_normal_form.hpp"

namespace escape::cli {
namespace {

// The trace's keys of any number of degrees of freedom: its principal axes (unit, in the
// order of semi_axes, in the section's free coordinates) and the volume it encloses (for
// 2 DOF the area), from the N-DOF trace of the same boundary (null for an empty trace).
void add_n_dof_trace_keys(Json& trace, const TransitionSetup& setup) {
  const Linearization& lin = setup.saddle().linearization;
  const SectionPlane& section = setup.section();
  const SectionTraceN n = linear_section_trace(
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
  const SectionTrace trace = setup.problem.linear_trace(section.points);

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
