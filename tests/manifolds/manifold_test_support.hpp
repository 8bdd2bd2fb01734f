#pragma once
// A ball saddle with its section, energy section and neck classifier, for the tests.

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <string>

#include "escape/core/model_registry.hpp"
#include "escape/core/model_system.hpp"
#include "escape/core/models/linearized_model.hpp"
#include "escape/core/section.hpp"
#include "escape/core/transition_boundary.hpp"
#include "escape/manifolds/energy_section.hpp"
#include "escape/manifolds/neck_classifier.hpp"
#include "escape/manifolds/transit_problem.hpp"
#include "test_support.hpp"

namespace escape::testing {

// The saddle of a 2-DOF system in the general types, from the guess of its fixed-size one.
inline Saddle general_of(const TwoDofSystem& system, const State& guess) {
  const DynamicalSystem& general = system;
  return analyze_saddle(general, Eigen::VectorXd(guess));
}

struct SaddleCase {
  std::shared_ptr<TwoDofSystem> system;
  TwoDofSaddle saddle;
  Saddle general;  // the same saddle in the general types
  SectionPlane plane;
  double energy;

  // The ball itself, or (linear = true) its linearization run as a nonlinear model.
  SaddleCase(const BallParameters& p, double h, double section_dx, bool linear) : energy(h) {
    const auto ball_system = make_two_dof_system(BallOnSurface(p));
    if (linear) {
      system = make_two_dof_system(LinearizedModel(linearize(*ball_system, State::Zero())));
    } else {
      system = make_two_dof_system(BallOnSurface(p));
    }
    saddle = analyze_saddle(*system, State::Zero());
    general = general_of(*system, State::Zero());
    plane = make_section(0, section_dx, {"x", "y", "px", "py"});
  }

  TwoDofSectionTrace linear_trace(int points = 256) const {
    return LinearTransitionBoundary(saddle.linearization, saddle.normal_form, energy)
        .trace(plane, points);
  }

  TransitProblem problem(EnergyMode mode = EnergyMode::kFull) const {
    return TransitProblem(system, general, plane, energy, mode);
  }
};

inline NeckOptions neck_options(double half_width) {
  NeckOptions o;
  o.half_width = half_width;
  return o;
}

// A saddle of a registry model, its section and the linear trace at energy h.
struct ModelCase {
  std::shared_ptr<TwoDofSystem> system;
  TwoDofSaddle saddle;
  Saddle general;
  SectionPlane plane;
  double energy = 0.0;
  EnergyMode mode = EnergyMode::kFull;

  TwoDofSectionTrace linear_trace() const {
    return LinearTransitionBoundary(saddle.linearization, saddle.normal_form, energy)
        .trace(plane, 256);
  }

  TransitProblem problem() const { return TransitProblem(system, general, plane, energy, mode); }
};

// A registry model's general system and the saddle of its named equilibrium.
struct GeneralSaddle {
  std::shared_ptr<DynamicalSystem> system;
  Saddle saddle;
};

inline GeneralSaddle general_saddle(const std::string& model,
                                    const std::map<std::string, std::string>& parameters,
                                    const std::string& equilibrium) {
  const ModelEntry& entry = find_model(model);
  const ParameterValues values = entry.resolve(parameters);
  GeneralSaddle s;
  s.system = entry.make_system(values);
  s.saddle = analyze_saddle(*s.system, find_equilibrium(entry, values, equilibrium).guess);
  return s;
}

// A registry model's saddle, section and energy, by name (for tables of cases).
struct Case {
  const char* name;
  const char* model;
  std::map<std::string, std::string> parameters;
  const char* equilibrium;
  int coordinate;
  double displacement;
  double h;
  EnergyMode mode;
  double forward_rates = 0.0;  // tau of the start surface in units of 1 / beta1; 0: default
};

inline ModelCase make_case(const Case& k) {
  const ModelEntry& entry = find_model(k.model);
  const ParameterValues values = resolve_parameters(k.model, entry.parameters, k.parameters);
  ModelCase c;
  c.system = entry.make_two_dof_system(values);
  const State guess(find_equilibrium(entry, values, k.equilibrium).guess);
  c.saddle = analyze_saddle(*c.system, guess);
  c.general = general_of(*c.system, guess);
  c.plane = make_section(k.coordinate, k.displacement, entry.coordinate_names);
  c.energy = k.h;
  c.mode = k.mode;
  return c;
}

// The neck must contain the section: 5 x the largest |xi| on the linear trace.
inline NeckOptions neck_for(const ModelCase& c, const TwoDofSectionTrace& trace) {
  return neck_containing(c.general, trace.states);
}

}  // namespace escape::testing
