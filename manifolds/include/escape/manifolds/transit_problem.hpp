#pragma once
// TransitProblem: one transit question, as every transit computation needs it: a system, its
// index-1 saddle, a Poincare section through the neck and an initial energy h above the
// saddle (measured with the full H or with H2, the energy mode). From it follow the linear
// reference (the transition tube or ellipsoid at H2 = h and its trace on the section, whose
// ellipse is the reference of the rays), the states of energy h on the section, and the
// neck: its coordinate xi and the bounding sections that contain the section.
//
//   const TransitProblem problem = make_transit_problem(find_model("ball"), values, "saddle",
//                                                       "dx=-0.02", 0.01);
//   const TransitBoundary bisection = bisection_boundary(problem);        // bisection_boundary.hpp
//   const TransitBoundary manifold = stable_manifold_boundary(problem);   //
//   stable_manifold_boundary.hpp

#include <memory>
#include <string_view>

#include "escape/core/dynamical_system.hpp"
#include "escape/core/ellipse.hpp"
#include "escape/core/model_registry.hpp"
#include "escape/core/saddle.hpp"
#include "escape/core/section.hpp"
#include "escape/core/transition_boundary.hpp"
#include "escape/manifolds/energy_section.hpp"
#include "escape/manifolds/neck_classifier.hpp"
#include "escape/manifolds/neck_coordinate.hpp"
#include "escape/manifolds/neck_width.hpp"

namespace escape {

class TransitProblem {
 public:
  // The default half width of the neck, in multiples of the largest |xi| on the linear trace.
  static constexpr double kNeckWidthFactor = 5.0;

  // Throws std::invalid_argument for no system, an energy that is not a finite number > 0,
  // an energy whose linear trace is not finite (too large or too small for the model's
  // scale: linear_geometry_inputs.hpp), or a saddle that has no linear transition geometry
  // (see LinearTransitionBoundary); the messages name the energy.
  TransitProblem(std::shared_ptr<const DynamicalSystem> system, const Saddle& saddle,
                 const SectionPlane& section, double energy, EnergyMode mode = EnergyMode::kFull);

  const DynamicalSystem& system() const { return *system_; }
  const std::shared_ptr<const DynamicalSystem>& shared_system() const { return system_; }
  const Saddle& saddle() const { return saddle_; }
  const SectionPlane& section() const { return section_; }
  double energy() const { return energy_; }
  EnergyMode energy_mode() const { return mode_; }

  // The linear transition tube (conservative) or ellipsoid (damped) at H2 = h.
  const LinearTransitionBoundary& linear() const { return linear_; }
  // Its trace on the section with `points` samples; empty (with the reason) where the
  // section is not reached.
  SectionTrace linear_trace(int points = 256) const { return linear_.trace(section_, points); }
  // Whether the linear trace is not empty, and its ellipse: the reference of the rays.
  // reference() throws std::invalid_argument with the trace's reason when it is empty.
  bool reaches_section() const { return !reference_trace_.empty; }
  const Ellipse2& reference() const;

  // States of energy h on the section, on the branch that moves towards the saddle.
  const EnergySection& energy_section() const { return energy_section_; }

  const NeckCoordinate& neck_coordinate() const { return neck_coordinate_; }
  // xi over the part of the section the rays start from: the linear trace and its centre.
  // Throws std::invalid_argument when the trace is empty.
  NeckReach neck_reach() const;
  // Neck options whose bounding sections contain the section: half width = factor x the
  // largest |xi| on the trace and its centre, but not past half the way to the nearest well
  // or singularity along the reaction line (neck_width.hpp). Throws std::invalid_argument
  // when the section lies on the dividing surface xi = 0 or factor <= 1.
  NeckOptions neck(double factor = kNeckWidthFactor) const;
  // The same half width with what set it.
  NeckWidth neck_width(double factor = kNeckWidthFactor) const;

 private:
  std::shared_ptr<const DynamicalSystem> system_;
  Saddle saddle_;
  SectionPlane section_;
  double energy_;
  EnergyMode mode_;
  LinearTransitionBoundary linear_;
  SectionTrace reference_trace_;
  EnergySection energy_section_;
  NeckCoordinate neck_coordinate_;
};

// The transit problem of a catalogue model: the system built from `values`, the named
// equilibrium solved from its guess and analyzed, the section parsed from `section`
// ("x=-0.02": absolute, "dx=-0.02": displacement from the saddle). Throws as those steps
// do (std::invalid_argument naming the bad name or value, EquilibriumError, SpectrumError);
// the energy is checked first, before any solve.
TransitProblem make_transit_problem(const ModelEntry& model, const ParameterValues& values,
                                    std::string_view equilibrium, std::string_view section,
                                    double energy, EnergyMode mode = EnergyMode::kFull);
// The same with the model's system already built, and the guess of its equilibrium.
TransitProblem make_transit_problem(std::shared_ptr<const DynamicalSystem> system,
                                    const ModelEntry& model, const State& guess,
                                    std::string_view section, double energy,
                                    EnergyMode mode = EnergyMode::kFull);

}  // namespace escape
