#pragma once
// Internal to the 2-DOF kernels of the boundary methods (bisection_boundary.cpp,
// stable_manifold_boundary.cpp, nonlinear_transition_ellipsoid.cpp, ...): the planar form of
// a 2-DOF transit problem made from a section plane, in fixed-size types. Everything outside
// the kernels sees the problem's general form and reference_trace (boundary_method.hpp).

#include <memory>
#include <string_view>

#include "escape/core/dynamical_system.hpp"
#include "escape/core/ellipse.hpp"
#include "escape/core/saddle.hpp"
#include "escape/core/section.hpp"
#include "escape/core/transition_boundary.hpp"
#include "escape/manifolds/transit_problem.hpp"

namespace escape {

class PlanarTransit {
 public:
  const TwoDofSystem& system() const { return *system_; }
  const std::shared_ptr<const TwoDofSystem>& shared_system() const { return system_; }
  const TwoDofSaddle& saddle() const { return saddle_; }
  const SectionPlane& section() const { return section_; }
  // The linear transition tube (conservative) or ellipsoid (damped) at H2 = h.
  const LinearTransitionBoundary& linear() const { return linear_; }
  // Its trace on the section with `points` samples; empty (with the reason) where the
  // section is not reached.
  TwoDofSectionTrace linear_trace(int points = 256) const {
    return linear_.trace(section_, points);
  }
  bool reaches_section() const { return !reference_trace_.empty; }
  // The trace's ellipse: the reference of the rays. Throws std::invalid_argument with the
  // trace's reason when the trace is empty.
  const Ellipse2& reference() const;

 private:
  friend class TransitProblem;
  PlanarTransit(std::shared_ptr<const TwoDofSystem> system, const TwoDofSaddle& saddle,
                const SectionPlane& section, double energy);

  std::shared_ptr<const TwoDofSystem> system_;
  TwoDofSaddle saddle_;
  SectionPlane section_;
  LinearTransitionBoundary linear_;
  TwoDofSectionTrace reference_trace_;
};

namespace detail {

// The same, throwing std::invalid_argument naming `what` needs it where there is none.
const PlanarTransit& require_planar_form(const TransitProblem& problem, std::string_view what);

}  // namespace detail
}  // namespace escape
