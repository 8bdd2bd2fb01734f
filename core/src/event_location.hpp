#pragma once
// Internal to the DOP853 flows (flow_dop853.cpp for 2 DOF, flow.cpp for N DOF): where an
// event function crosses zero on one step, on the step's dense output.

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "escape/core/root_finding.hpp"

namespace escape::detail {

// Where an event function g crosses zero on a step [t_old, t_new]: g(t_old) = g_old (not 0)
// and g(t_new) = g_new of the other sign (or 0). The root finder on the step's 7th-order
// interpolant, to a few ulps of t; the time returned is the end of the final bracket at
// which g has left the sign of g_old, so that the event has happened at the state reported.
// value(t, &g) evaluates g on the interpolant; false when that fails (then no time).
template <class Value>
inline std::optional<double> locate_event(double t_old, double t_new, double g_old, double g_new,
                                          Value&& value) {
  RootOptions options;
  options.absolute_tolerance =
      4.0 * std::numeric_limits<double>::epsilon() * std::max(std::abs(t_old), std::abs(t_new));
  options.relative_tolerance = 0.0;
  const RootSummary root = find_root(
      [&](double t) {
        double g = 0.0;
        return value(t, &g) ? g : std::numeric_limits<double>::quiet_NaN();
      },
      t_old, t_new, g_old, g_new, options);
  // Converged, or out of iterations on a bracket that still holds the sign change.
  if (root.stop == RootStop::kNonFiniteValue) return std::nullopt;
  const RootBracket& b = root.bracket;
  const bool lower_crossed = b.f_lower == 0.0 || (b.f_lower < 0.0) != (g_old < 0.0);
  return lower_crossed ? b.lower : b.upper;
}

}  // namespace escape::detail
