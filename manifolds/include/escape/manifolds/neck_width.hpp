#pragma once
// The default half width w of the neck |xi| < w that the bisection's classifier bounds.
//
// An orbit is classified when it leaves the neck through xi = +-w; one that is still inside
// at the time limit is undecided. A neck that reaches into a well keeps the orbits that fall
// into it inside forever, so w must end before the wells. The default is factor x reach (the
// largest |xi| on the section's linear trace), but not past half the way, in xi, to where
// the energy landscape along the reaction line turns up again: along the line from the
// saddle in the position direction of its unstable eigenvector, the energy at rest (H
// minimized over the momenta) falls into the well on each side and rises again past its
// bottom, or ends at a singularity (a primary of the three-body problems). The section must
// stay inside the neck: a limit that would cut it is moved out to halfway between the
// section and the turn.

#include <Eigen/Core>
#include <optional>
#include <string>

#include "escape/core/dynamical_system.hpp"
#include "escape/core/model_system.hpp"
#include "escape/core/saddle.hpp"
#include "escape/manifolds/neck_coordinate.hpp"

namespace escape {

struct NeckWidth {
  double half_width = 0.0;  // the default w
  double reach = 0.0;       // the section's largest |xi|
  double factor = 0.0;      // w = factor x reach unless a turn limits it
  // |xi| where the landscape turns on the side of increasing / decreasing xi (nothing when it
  // does not turn within factor x reach, or the energy at rest is not defined there).
  std::optional<double> turn_plus, turn_minus;
  // What set w, in words ("5 x the section's reach", "half way to the turn of the energy
  // landscape at xi = -0.98").
  std::string reason;
};

// Throws std::invalid_argument unless reach > 0 and factor > 1 (finite).
NeckWidth default_neck_width(const DynamicalSystem& system, const Saddle& saddle,
                             const NeckCoordinate& xi, double reach, double factor);

}  // namespace escape
