#include "escape/manifolds/transit_problem.hpp"

#include <cmath>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>

#include "escape/core/format.hpp"
#include "escape/core/linear_geometry_inputs.hpp"
#include "escape/core/model_system.hpp"
#include "fixed_size_forms.hpp"
#include "planar_transit.hpp"

namespace escape {
namespace {

// Samples of the planar reference trace: enough to measure how far the section reaches along
// the neck (the ellipse itself does not depend on them).
constexpr int kReferenceSamples = 360;

template <class System>
std::shared_ptr<const System> checked(std::shared_ptr<const System> system) {
  if (!system) throw std::invalid_argument("TransitProblem: no system");
  return system;
}

// The fixed-size 2-DOF system behind a system given for a section plane.
std::shared_ptr<const TwoDofSystem> planar_system(
    const std::shared_ptr<const DynamicalSystem>& system) {
  const TwoDofSystem& two_dof = detail::fixed_size_system(
      *checked(system), "TransitProblem", "a section plane needs the fixed-size evaluations",
      " (give the section as a coordinate and a displacement)");
  return std::shared_ptr<const TwoDofSystem>(system, &two_dof);  // shares the ownership
}

SectionTrace general_trace(const Saddle& saddle, int fixed, double displacement, double energy) {
  return linear_section_trace(saddle.linearization.hessian, saddle.linearization.A,
                              transit_functional(saddle.normal_form), fixed, displacement, energy);
}

// Throws std::invalid_argument naming the section spec when the transit does not involve the
// momentum that the section's energy closes.
void require_section_cuts_transit(const Eigen::VectorXd& functional, int coordinate,
                                  std::string_view section, const std::vector<std::string>& names) {
  if (!section_cuts_transit(functional, coordinate)) {
    throw std::invalid_argument("section '" + std::string(section) +
                                "': " + section_not_cutting_transit(coordinate, names));
  }
}

}  // namespace

// The N-DOF saddle and trace: both given for a problem made from a coordinate and a
// displacement; for a planar one the saddle is given and the trace computed on first use
// (once, by whichever thread asks first).
struct TransitProblem::GeneralForm {
  std::once_flag trace_once;
  std::optional<Saddle> saddle;
  std::optional<SectionTrace> trace;
};

// A problem of any N has its N-DOF form from the start (its trace checks the inputs first).
std::shared_ptr<TransitProblem::GeneralForm> TransitProblem::given_form(const Saddle& saddle,
                                                                        int fixed,
                                                                        double displacement,
                                                                        double energy) {
  auto form = std::make_shared<GeneralForm>();
  form->trace = general_trace(saddle, fixed, displacement, energy);
  form->saddle = saddle;
  return form;
}

PlanarTransit::PlanarTransit(std::shared_ptr<const TwoDofSystem> system, const TwoDofSaddle& saddle,
                             const SectionPlane& section, double energy)
    : system_(std::move(system)),
      saddle_(saddle),
      section_(section),
      linear_(saddle.linearization, saddle.normal_form, energy),
      reference_trace_(linear_.trace(section, kReferenceSamples)) {}

const Ellipse2& PlanarTransit::reference() const {
  if (reference_trace_.empty) {
    throw std::invalid_argument("the linear trace on section '" + section_.spec + "' is empty (" +
                                reference_trace_.reason + ")");
  }
  return reference_trace_.ellipse;
}

TransitProblem::TransitProblem(std::shared_ptr<const DynamicalSystem> system, const Saddle& saddle,
                               int fixed, double displacement, double energy, EnergyMode mode)
    : system_(checked(std::move(system))),
      fixed_(fixed),
      displacement_(displacement),
      energy_(energy),
      mode_(mode),
      general_(given_form(saddle, fixed, displacement, energy)),
      energy_section_(*system_, saddle, fixed, displacement, energy, mode),
      neck_coordinate_(saddle) {}

TransitProblem::TransitProblem(std::shared_ptr<const DynamicalSystem> system, const Saddle& saddle,
                               const SectionPlane& section, double energy, EnergyMode mode)
    : system_(checked(system)),
      planar_(new PlanarTransit(planar_system(system_), two_dof_saddle(saddle), section, energy)),
      fixed_(section.coordinate),
      displacement_(section.displacement),
      energy_(energy),
      mode_(mode),
      general_(std::make_shared<GeneralForm>()),
      energy_section_(*system_, saddle, section, energy, mode),
      neck_coordinate_(saddle) {
  general_->saddle = saddle;
}

const Saddle& TransitProblem::saddle() const {
  return *general_->saddle;
}

const SectionTrace& TransitProblem::linear_trace() const {
  if (planar_) {
    std::call_once(general_->trace_once, [&] {
      general_->trace = general_trace(saddle(), fixed_, displacement_, energy_);
    });
  }
  return *general_->trace;
}

BoundaryKind TransitProblem::kind() const {
  if (planar_) return planar_->linear().kind();
  return saddle().normal_form.damped.damped ? BoundaryKind::kEllipsoid : BoundaryKind::kTube;
}

bool TransitProblem::reaches_section() const {
  return planar_ ? planar_->reaches_section() : !linear_trace().empty;
}

namespace detail {

const PlanarTransit* planar_form(const TransitProblem& problem) {
  return problem.planar_.get();
}

const PlanarTransit& require_planar_form(const TransitProblem& problem, std::string_view what) {
  if (const PlanarTransit* planar = planar_form(problem)) return *planar;
  throw std::invalid_argument(
      std::string(what) + " needs a 2-DOF problem made from a section plane; this one has " +
      format_number(problem.degrees_of_freedom()) + " degrees of freedom and the section {q" +
      format_number(problem.fixed() + 1) + " = q" + format_number(problem.fixed() + 1) + "* + " +
      format_number(problem.displacement()) + "}");
}

}  // namespace detail

NeckReach TransitProblem::neck_reach() const {
  if (planar_) {
    const Ellipse2& ellipse = planar_->reference();
    std::vector<State> states;
    for (const State& dz : planar_->reference_trace_.states) {
      states.push_back(planar_->saddle().state() + dz);
    }
    if (const std::optional<State> z =
            energy_section_.state(ellipse.center[0], ellipse.center[1])) {
      states.push_back(*z);
    }
    return escape::neck_reach(neck_coordinate_, states);
  }
  const SectionTrace& trace = linear_trace();
  if (trace.empty) {
    throw std::invalid_argument("TransitProblem::neck_reach: empty linear trace: " + trace.reason);
  }
  std::vector<Eigen::VectorXd> states;
  std::vector<Eigen::VectorXd> xs = trace.ellipsoid.sample(256);
  xs.push_back(trace.ellipsoid.center);
  for (const Eigen::VectorXd& x : xs) states.push_back(saddle().state() + trace.displacement(x));
  return escape::neck_reach(neck_coordinate_, states);
}

NeckWidth TransitProblem::neck_width(double factor) const {
  if (!(factor > 1.0) || !std::isfinite(factor)) {
    throw std::invalid_argument("the neck factor must be a finite number > 1, got " +
                                format_number(factor));
  }
  const double reach = neck_reach().extent();
  if (!(reach > 0.0)) {
    throw std::invalid_argument(
        planar_ ? "the section '" + planar_->section().spec +
                      "' lies on the saddle's dividing surface xi = 0"
                : std::string("the section does not leave the saddle's neck coordinate xi = 0"));
  }
  return default_neck_width(*system_, saddle(), neck_coordinate_, reach, factor);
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
  const NamedEquilibrium named = find_equilibrium(model, values, equilibrium);
  if (model.degrees_of_freedom == kDegreesOfFreedom) {
    // The entry's fixed-size system (its make_system is the same one, except for a plugin
    // built before make_system gave 2-DOF models their fixed-size system).
    return make_transit_problem(model.make_two_dof_system(values), model, named.guess, section,
                                energy, mode);
  }
  std::shared_ptr<const DynamicalSystem> system = model.make_system(values);
  const Saddle saddle = analyze_saddle(*system, named.guess);
  const SectionChoice choice =
      parse_section_choice(section, model.coordinate_names, saddle.state());
  require_section_cuts_transit(transit_functional(saddle.normal_form), choice.coordinate, section,
                               model.coordinate_names);
  return TransitProblem(std::move(system), saddle, choice.coordinate, choice.displacement, energy,
                        mode);
}

TransitProblem make_transit_problem(std::shared_ptr<const DynamicalSystem> system,
                                    const ModelEntry& model, const Eigen::VectorXd& guess,
                                    std::string_view section, double energy, EnergyMode mode) {
  if (!system) throw std::invalid_argument("make_transit_problem: no system");
  require_energy_above_saddle(energy);  // before the solve: a bad energy fails at once
  const Saddle saddle = analyze_saddle(*system, guess);
  const SectionPlane plane = parse_section(section, model.coordinate_names, saddle.state());
  // The refusal of every N for a section that does not cut the transit, naming it.
  require_section_cuts_transit(transit_functional(saddle.normal_form), plane.coordinate, section,
                               model.coordinate_names);
  return TransitProblem(std::move(system), saddle, plane, energy, mode);
}

TransitProblem make_transit_problem(const ModelEntry& model, const ParameterValues& values,
                                    std::string_view equilibrium, int fixed, double displacement,
                                    double energy, EnergyMode mode) {
  const NamedEquilibrium named = find_equilibrium(model, values, equilibrium);
  std::shared_ptr<const DynamicalSystem> system = model.make_system(values);
  const Saddle saddle = analyze_saddle(*system, named.guess);
  return TransitProblem(std::move(system), saddle, fixed, displacement, energy, mode);
}

}  // namespace escape
