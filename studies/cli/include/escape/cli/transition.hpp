#pragma once
// The contract shared by the commands that work with the linear transition geometry at an
// energy on a section (`escape transition`, and `escape boundary` after it):
//   - the options --energy h, --energy-mode full|quadratic, --section SPEC, --points N
//     (`escape transition` only; `escape boundary` has --rays) and the output choice
//     --json | --csv (with --compact);
//   - the set-up: model -> saddle (equilibrium, linearization, normal form) -> section ->
//     transit problem at H2 = h (transit_problem.hpp), for a model of any N;
//   - the output: the JSON header (model, parameters, equilibrium, energy, energy_mode,
//     kind, section), and the CSV of points on the section.

#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "escape/cli/json.hpp"
#include "escape/cli/options.hpp"
#include "escape/core/linear_section_trace.hpp"
#include "escape/core/saddle.hpp"
#include "escape/core/section.hpp"
#include "escape/core/transition_boundary.hpp"
#include "escape/manifolds/energy_section.hpp"  // EnergyMode, to_string(EnergyMode)
#include "escape/manifolds/transit_problem.hpp"

namespace escape::cli {

// How --energy h is measured is escape::EnergyMode (manifolds/energy_section.hpp):
// kFull, h = H(z) - H(z_saddle) with the model's full Hamiltonian; kQuadratic,
// h = H2(dz) = dz^T Hess H(z_saddle) dz / 2. The linear geometry uses H2 = h in both; the
// mode says what h means for the full system (the nonlinear boundary's energy section)
// and is recorded in the output.

// The --energy-mode value "full" or "quadratic"; throws UsageError otherwise.
EnergyMode parse_energy_mode_option(std::string_view text);

// --energy h (required), --energy-mode M.
struct EnergyArguments {
  double energy = 0.0;
  std::string mode = "full";
};

po::options_description energy_options(EnergyArguments& arguments);

// --energy h: require_energy_above_saddle (linear_geometry_inputs.hpp) naming --energy.
void validate_energy(double energy);

// --section SPEC (required), --points N (only if with_points).
struct SectionArguments {
  std::string section;
  int points = 64;
};

po::options_description section_options(SectionArguments& arguments, bool with_points = true);

// --points N: require_sample_count (3 .. kMaxSamplePoints) naming --points.
void validate_points(int points);

enum class TraceFormat { kJson, kCsv };

// --json, --csv (mutually exclusive; JSON is the default), --compact.
struct TraceOutputArguments {
  bool json = false;
  bool csv = false;
  bool compact = false;

  // Throws UsageError if both --json and --csv were given, std::invalid_argument for
  // --compact with --csv (it does not apply to CSV).
  TraceFormat format() const;
  JsonStyle style() const { return compact ? JsonStyle::kCompact : JsonStyle::kPretty; }
};

po::options_description trace_output_options(TraceOutputArguments& arguments);

// Everything between the command line and a trace: the model as selected (its system moved
// into the problem) and the transit problem, whose linear boundary is the stable one
// (transition tube or ellipsoid) at H2 = energy.
struct TransitionSetup {
  ModelSetup model;
  TransitProblem problem;
  std::string section_spec;             // --section as given
  std::vector<std::string> free_names;  // the section's free coordinates, e.g. {"dy", "dpy"}

  double energy() const { return problem.energy(); }
};

// Validates the energy and its mode first (before any solve), then solves, linearizes,
// parses the section and builds the problem (make_transit_problem, which refuses an energy
// whose trace is not finite and a section that does not cut the transit). The point count is
// the command's to validate (validate_points for --points). Library errors propagate
// (std::invalid_argument, SpectrumError, EquilibriumError, ...).
TransitionSetup setup_transition(const ModelArguments& model, const EnergyArguments& energy,
                                 const SectionArguments& section);

// Full states at 256 points of the problem's linear trace (the (2N-3)-ellipsoid of
// TransitProblem::linear_trace), where the singularity warnings look; none for an empty
// trace.
std::vector<Eigen::VectorXd> linear_trace_states(const TransitProblem& problem);

// "escape: warning: ..." on err for each singular point of the model near the section's
// linear trace (section_singularities.hpp, at linear_trace_states); nothing for an empty
// trace.
void warn_about_singularities(std::ostream& err, const ModelSetup& model, const std::string& spec,
                              const TransitProblem& problem);

// model, parameters, equilibrium {name, coordinates, state}, energy, energy_mode, kind,
// section {spec, coordinate, value, displacement, free_coordinates}, in this order; a
// command appends its own keys.
Json transition_header_json(const TransitionSetup& setup);

// Throws std::invalid_argument naming the first number of `out` that is not finite (JSON
// would print it as null) and the energy, whose scale sets every length, area and
// measure of the geometry: call it on the whole output before anything is written.
void require_finite_output(const Json& out, double energy);

// require_finite_output of points on a section (before their CSV is written).
void require_finite_points(const std::vector<Eigen::VectorXd>& points, double energy);

// Header (the section's free coordinate names, e.g. "dy,dpy"), then one row per point in
// those coordinates, numbers in round-trip precision. No points give the header alone.
void write_points_csv(std::ostream& out, const std::vector<std::string>& names,
                      const std::vector<Eigen::VectorXd>& points);

}  // namespace escape::cli
