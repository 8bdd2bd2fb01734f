#include "escape/manifolds/transit_problem_n.hpp"

#include <stdexcept>
#include <utility>

#include "escape/core/format.hpp"

namespace escape {
namespace {

const DynamicalSystemN& checked(const std::shared_ptr<const DynamicalSystemN>& system) {
  if (!system) throw std::invalid_argument("TransitProblemN: no system");
  return *system;
}

}  // namespace

TransitProblemN::TransitProblemN(std::shared_ptr<const DynamicalSystemN> system,
                                 const SaddleN& saddle, int fixed, double displacement,
                                 double energy, EnergyMode mode)
    : system_(std::move(system)),
      saddle_(saddle),
      fixed_(fixed),
      displacement_(displacement),
      energy_(energy),
      mode_(mode),
      trace_(linear_section_trace(saddle.linearization.hessian, saddle.linearization.A,
                                  transit_functional(saddle.normal_form), fixed, displacement,
                                  energy)),
      energy_section_(checked(system_), saddle, fixed, displacement, energy, mode),
      neck_coordinate_(saddle) {}

NeckReach TransitProblemN::neck_reach() const {
  if (trace_.empty) {
    throw std::invalid_argument("TransitProblemN::neck_reach: empty linear trace: " +
                                trace_.reason);
  }
  std::vector<Eigen::VectorXd> states;
  std::vector<Eigen::VectorXd> xs = trace_.ellipsoid.sample(256);
  xs.push_back(trace_.ellipsoid.center);
  for (const Eigen::VectorXd& x : xs) states.push_back(saddle_.state() + trace_.displacement(x));
  return escape::neck_reach(neck_coordinate_, states);
}

NeckWidth TransitProblemN::neck_width(double factor) const {
  if (!(factor > 1.0) || !std::isfinite(factor)) {
    throw std::invalid_argument("TransitProblemN::neck: factor must be a finite number > 1, got " +
                                format_number(factor));
  }
  const double reach = neck_reach().extent();
  if (!(reach > 0.0)) {
    throw std::invalid_argument(
        "TransitProblemN::neck: the section does not leave the saddle's neck coordinate xi = 0");
  }
  return default_neck_width(*system_, saddle_, neck_coordinate_, reach, factor);
}

NeckOptions TransitProblemN::neck(double factor) const {
  NeckOptions options;
  options.half_width = neck_width(factor).half_width;
  return options;
}

TransitProblemN make_transit_problem_n(const ModelEntry& model, const ParameterValues& values,
                                       std::string_view equilibrium, int fixed, double displacement,
                                       double energy, EnergyMode mode) {
  const NamedEquilibrium named = find_equilibrium(model, values, equilibrium);
  std::shared_ptr<const DynamicalSystemN> system = model.make_system_n(values);
  const SaddleN saddle = analyze_saddle(*system, named.guess);
  return TransitProblemN(std::move(system), saddle, fixed, displacement, energy, mode);
}

}  // namespace escape
