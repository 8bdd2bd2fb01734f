#pragma once
// TransitProblem: one transit question, as every transit computation needs it, for a model of
// any number N >= 2 of degrees of freedom: a system, its index-1 saddle, the section
// {q_f = q_f* + d} through the neck and an initial energy h above the saddle (measured with
// the full H or with H2, the energy mode). From it follow the linear reference (the trace of
// the transition tube or ellipsoid at H2 = h: a (2N-3)-ellipsoid in the 2N-2 free coordinates
// of the section), the states of energy h on the section and the neck: its coordinate xi and
// the bounding sections that contain the section.
//
// A 2-DOF problem made from a section plane (the paper's problem) also has its planar form
// (has_planar_form(): the fixed-size system and saddle, the plane, the linear tube /
// ellipsoid and its trace's ellipse, internal to the kernels), and the methods take the
// paper's 2-DOF path on it: rays at angles in the
// reference ellipse's symmetric frame, the stable manifold from its parameterization. A problem
// made from a coordinate index and a displacement has no planar form and takes the N-DOF path
// (directions in the trace's principal frame), whatever its N.
//
//   const TransitProblem problem = make_transit_problem(find_model("ball"), values, "saddle",
//                                                       "dx=-0.02", 0.01);
//   const TransitBoundary bisection = bisection_boundary(problem);       // bisection_boundary.hpp
//   const TransitBoundary manifold = stable_manifold_boundary(problem);  //
//   stable_manifold_boundary.hpp

#include <memory>
#include <optional>
#include <string_view>

#include "escape/core/dynamical_system.hpp"
#include "escape/core/ellipse.hpp"
#include "escape/core/linear_section_trace.hpp"
#include "escape/core/model_registry.hpp"
#include "escape/core/saddle.hpp"
#include "escape/core/section.hpp"
#include "escape/core/transition_boundary.hpp"
#include "escape/manifolds/energy_section.hpp"
#include "escape/manifolds/neck_classifier.hpp"
#include "escape/manifolds/neck_coordinate.hpp"
#include "escape/manifolds/neck_width.hpp"

namespace escape {

class TransitProblem;
// The planar form of a 2-DOF problem made from a section plane: the fixed-size system and
// saddle, the plane, the linear tube / ellipsoid and its trace's ellipse. Internal to the
// 2-DOF kernels (manifolds/src/planar_transit.hpp); reference_trace (boundary_method.hpp)
// gives its trace to everyone else.
class PlanarTransit;
namespace detail {
const PlanarTransit* planar_form(const TransitProblem& problem);
}  // namespace detail

class TransitProblem {
 public:
  // The default half width of the neck, in multiples of the largest |xi| on the linear trace.
  static constexpr double kNeckWidthFactor = 5.0;

  // Any N: the section {q_fixed = q_fixed* + displacement}. Throws std::invalid_argument for
  // no system, an energy that is not a finite number > 0, a fixed coordinate outside [0, N)
  // or a saddle without linear transition geometry (linear_section_trace.hpp).
  TransitProblem(std::shared_ptr<const DynamicalSystem> system, const Saddle& saddle, int fixed,
                 double displacement, double energy, EnergyMode mode = EnergyMode::kFull);
  // 2 DOF on a section plane, with the planar form (the saddle's fixed-size form,
  // two_dof_saddle). Throws std::invalid_argument for no system, a system without the
  // fixed-size 2-DOF evaluations (what make_system builds for a 2-DOF model), an energy that
  // is not a finite number > 0, an energy whose linear trace is not finite (too large or too
  // small for the model's scale: linear_geometry_inputs.hpp), or a saddle that has no linear
  // transition geometry (see LinearTransitionBoundary); the messages name the energy.
  TransitProblem(std::shared_ptr<const DynamicalSystem> system, const Saddle& saddle,
                 const SectionPlane& section, double energy, EnergyMode mode = EnergyMode::kFull);

  int degrees_of_freedom() const { return system_->degrees_of_freedom(); }
  const DynamicalSystem& system() const { return *system_; }
  const std::shared_ptr<const DynamicalSystem>& shared_system() const { return system_; }
  // The saddle, with the N-DOF normal form.
  const Saddle& saddle() const;
  Eigen::VectorXd saddle_state() const { return saddle().state(); }
  int fixed() const { return fixed_; }
  double displacement() const { return displacement_; }
  double energy() const { return energy_; }
  EnergyMode energy_mode() const { return mode_; }

  // The kind of the linear reference: the tube where the damping matrix D vanishes at the
  // saddle, the ellipsoid otherwise.
  BoundaryKind kind() const;

  // Whether the problem has the planar form (a 2-DOF problem made from a section plane): the
  // methods then take the paper's 2-DOF kernels.
  bool has_planar_form() const { return planar_ != nullptr; }

  // The linear trace (the reference of the rays): a (2N-3)-ellipsoid in the free
  // coordinates; empty, with the reason, where the section is not reached. For a planar
  // problem computed on first use (the methods refer to the planar trace: reference_trace).
  const SectionTrace& linear_trace() const;
  bool reaches_section() const;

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
  struct GeneralForm;  // the N-DOF saddle and trace, computed once (shared by copies)
  static std::shared_ptr<GeneralForm> given_form(const Saddle& saddle, int fixed,
                                                 double displacement, double energy);

  std::shared_ptr<const DynamicalSystem> system_;
  friend const PlanarTransit* detail::planar_form(const TransitProblem& problem);
  std::shared_ptr<const PlanarTransit> planar_;
  int fixed_;
  double displacement_;
  double energy_;
  EnergyMode mode_;
  std::shared_ptr<GeneralForm> general_;
  EnergySection energy_section_;
  NeckCoordinate neck_coordinate_;
};

// The transit problem of a catalogue model of any N on the section `section` ("x=-0.02":
// absolute, "dx=-0.02": displacement from the saddle, in any position coordinate): the system
// built from `values`, the named equilibrium solved from its guess and analyzed. A 2-DOF model
// gets its planar form (the fixed-size system and saddle, the section plane), any other the
// general form. Throws as those steps do (std::invalid_argument naming the bad name or value,
// or the section that does not cut the transit; EquilibriumError, SpectrumError); the energy
// is checked first, before any solve.
TransitProblem make_transit_problem(const ModelEntry& model, const ParameterValues& values,
                                    std::string_view equilibrium, std::string_view section,
                                    double energy, EnergyMode mode = EnergyMode::kFull);
// The planar form with the model's 2-DOF system already built (make_system), and the guess of
// its equilibrium.
TransitProblem make_transit_problem(std::shared_ptr<const DynamicalSystem> system,
                                    const ModelEntry& model, const Eigen::VectorXd& guess,
                                    std::string_view section, double energy,
                                    EnergyMode mode = EnergyMode::kFull);
// The problem of a catalogue model of any N on the section {q_fixed = q_fixed* +
// displacement}: the system built from `values`, the named equilibrium solved from its guess
// and analyzed with the N-DOF normal form. Throws as those steps do.
TransitProblem make_transit_problem(const ModelEntry& model, const ParameterValues& values,
                                    std::string_view equilibrium, int fixed, double displacement,
                                    double energy, EnergyMode mode = EnergyMode::kFull);

}  // namespace escape
