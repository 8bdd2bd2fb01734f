#pragma once
// TransitProblemN: one transit question in N degrees of freedom (transit_problem.hpp in
// 2 DOF): a system, its index-1 saddle, the section {q_f = q_f* + d} and an initial energy
// h above the saddle. From it follow the linear reference (the trace of the transition tube
// or ellipsoid at H2 = h, a (2N-3)-ellipsoid in the 2N-2 free coordinates), the states of
// energy h on the section and the neck whose bounding sections contain the section.

#include <memory>
#include <string_view>

#include "escape/core/dynamical_system_n.hpp"
#include "escape/core/linear_section_trace.hpp"
#include "escape/core/model_registry.hpp"
#include "escape/core/saddle.hpp"
#include "escape/manifolds/energy_section.hpp"
#include "escape/manifolds/neck_classifier.hpp"
#include "escape/manifolds/neck_width.hpp"

namespace escape {

class TransitProblemN {
 public:
  static constexpr double kNeckWidthFactor = 5.0;

  // Throws std::invalid_argument for no system, an energy that is not > 0, a fixed
  // coordinate outside [0, N) or a saddle without linear transition geometry.
  TransitProblemN(std::shared_ptr<const DynamicalSystemN> system, const SaddleN& saddle, int fixed,
                  double displacement, double energy, EnergyMode mode = EnergyMode::kFull);

  const DynamicalSystemN& system() const { return *system_; }
  const SaddleN& saddle() const { return saddle_; }
  int fixed() const { return fixed_; }
  double displacement() const { return displacement_; }
  double energy() const { return energy_; }
  EnergyMode energy_mode() const { return mode_; }

  // The linear trace (the reference of the rays); empty, with the reason, where the section
  // is not reached.
  const SectionTraceN& linear_trace() const { return trace_; }
  bool reaches_section() const { return !trace_.empty; }
  const EnergySection& energy_section() const { return energy_section_; }
  const NeckCoordinate& neck_coordinate() const { return neck_coordinate_; }
  // xi over the trace's sampled states and its centre; throws for an empty trace.
  NeckReach neck_reach() const;
  // Neck options whose bounding sections contain the section: half width = factor x the
  // largest |xi| on the trace and its centre, but not past half the way to the nearest well
  // or singularity along the reaction line (neck_width.hpp). Throws std::invalid_argument
  // when the section lies on the dividing surface xi = 0 or factor <= 1.
  NeckOptions neck(double factor = kNeckWidthFactor) const;
  // The same half width with what set it.
  NeckWidth neck_width(double factor = kNeckWidthFactor) const;

 private:
  std::shared_ptr<const DynamicalSystemN> system_;
  SaddleN saddle_;
  int fixed_;
  double displacement_;
  double energy_;
  EnergyMode mode_;
  SectionTraceN trace_;
  EnergySection energy_section_;
  NeckCoordinate neck_coordinate_;
};

// The problem of a catalogue model: the N-DOF system built from `values`, the named
// equilibrium solved from its guess and analyzed. Throws as those steps do.
TransitProblemN make_transit_problem_n(const ModelEntry& model, const ParameterValues& values,
                                       std::string_view equilibrium, int fixed, double displacement,
                                       double energy, EnergyMode mode = EnergyMode::kFull);

}  // namespace escape
