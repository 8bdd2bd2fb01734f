// escape transition: the linear transition tube / ellipsoid at energy h, its trace on a
// section and its projection onto positions, as JSON (default) or the trace as CSV.

#include "escape/cli/command.hpp"
#include "escape/cli/json.hpp"
#include "escape/cli/options.hpp"
#include "escape/cli/transition.hpp"

namespace escape::cli {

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
  const SectionTrace trace = setup.boundary->trace(setup.section, section.points);

  if (format == TraceFormat::kCsv) {
    if (trace.empty) {
      context.err << "escape: note: empty trace: " << trace.reason << "\n";
    }
    require_finite_output(json_points(trace.points), setup.energy);
    write_trace_csv(context.out, setup.section, trace);
    return kExitSuccess;
  }
  Json out = transition_header_json(setup);
  out["trace"] = json_trace(trace);
  out["configuration"] = json_configuration(setup, section.points);
  out["lambda"] = setup.saddle.normal_form.lambda;
  out["omega_p"] = setup.saddle.normal_form.omega_p;
  out["coupled"] = setup.saddle.normal_form.coupled;
  require_finite_output(out, setup.energy);
  write_json(context.out, out, output.style());
  return kExitSuccess;
}

}  // namespace escape::cli
