#include "escape/manifolds/transit_problem.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "escape/core/format.hpp"
#include "escape/core/linear_geometry_inputs.hpp"

namespace escape {
namespace {

// Samples of the reference trace: enough to measure how far the section reaches along the
// neck (the ellipse itself does not depend on them).
constexpr int kReferenceSamples = 360;

const DynamicalSystem& checked(const std::shared_ptr<const DynamicalSystem>& system) {
  if (!system) throw std::invalid_argument("TransitProblem: no system");
  return *system;
}

}  // namespace

TransitProblem::TransitProblem(std::shared_ptr<const DynamicalSystem> system, const Saddle& saddle,
                               const SectionPlane& section, double energy, EnergyMode mode)
    : system_(std::move(system)),
      saddle_(saddle),
      section_(section),
      energy_(energy),
      mode_(mode),
      linear_(saddle.linearization, saddle.normal_form, energy),
      reference_trace_(linear_.trace(section, kReferenceSamples)),
      energy_section_(checked(system_), saddle_, section, energy, mode),
      neck_coordinate_(saddle) {}

const Ellipse2& TransitProblem::reference() const {
  if (reference_trace_.empty) {
    throw std::invalid_argument("the linear trace on section '" + section_.spec + "' is empty (" +
                                reference_trace_.reason + ")");
  }
  return reference_trace_.ellipse;
}

NeckReach TransitProblem::neck_reach() const {
  const Ellipse2& ellipse = reference();
  std::vector<State> states;
  for (const State& dz : reference_trace_.states) states.push_back(saddle_.state() + dz);
  if (const std::optional<State> z = energy_section_.state(ellipse.center[0], ellipse.center[1])) {
    states.push_back(*z);
  }
  return escape::neck_reach(neck_coordinate_, states);
}

NeckWidth TransitProblem::neck_width(double factor) const {
  if (!(factor > 1.0) || !std::isfinite(factor)) {
    throw std::invalid_argument("the neck factor must be a finite number > 1, got " +
                                format_number(factor));
  }
  const double reach = neck_reach().extent();
  if (!(reach > 0.0)) {
    throw std::invalid_argument("the section '" + section_.spec +
                                "' lies on the saddle's dividing surface xi = 0");
  }
  return default_neck_width(*system_, saddle_, neck_coordinate_, reach, factor);
}

NeckOptions TransitProblem::neck(double factor) const {
  NeckOptions options;
  options.half_width = neck_width(factor).half_width;
  return options;
}

TransitProblem make_transit_problem(const ModelEntry& model, const ParameterValues& values,
                                    std::string_view equilibrium, std::string_view section,
                                    double energy, EnergyMode mode) {
  require_energy_above_saddle(energy);
  const State guess = find_equilibrium(model, values, equilibrium).guess;
  return make_transit_problem(model.make_system(values), model, guess, section, energy, mode);
}

TransitProblem make_transit_problem(std::shared_ptr<const DynamicalSystem> system,
                                    const ModelEntry& model, const State& guess,
                                    std::string_view section, double energy, EnergyMode mode) {
  if (!system) throw std::invalid_argument("make_transit_problem: no system");
  require_energy_above_saddle(energy);  // before the solve: a bad energy fails at once
  const Saddle saddle = analyze_saddle(*system, guess);
  const SectionPlane plane = parse_section(section, model.coordinate_names, saddle.state());
  return TransitProblem(std::move(system), saddle, plane, energy, mode);
}

}  // namespace escape
