#pragma once
// The fixed-size forms a 2-DOF kernel runs on, taken from the general system and Saddle its
// public constructor receives; another number of degrees of freedom is refused by name.

#include <stdexcept>
#include <string>

#include "escape/core/dynamical_system.hpp"
#include "escape/core/format.hpp"
#include "escape/core/saddle.hpp"

namespace escape::detail {

// "<who>: <needs> of a 2-DOF model; this <what> has N degrees of freedom<hint>".
inline std::string not_two_dof_message(const std::string& who, const std::string& needs,
                                       const char* what, int degrees_of_freedom,
                                       const std::string& hint) {
  return who + ": " + needs + " of a 2-DOF model; this " + what + " has " +
         format_number(degrees_of_freedom) + " degrees of freedom" + hint;
}

// two_dof_saddle(saddle) for a 2-DOF saddle; std::invalid_argument otherwise.
inline TwoDofSaddle fixed_size_saddle(const Saddle& saddle, const std::string& who,
                                      const std::string& needs, const std::string& hint = "") {
  if (saddle.degrees_of_freedom() != kDegreesOfFreedom) {
    throw std::invalid_argument(
        not_two_dof_message(who, needs, "saddle", saddle.degrees_of_freedom(), hint));
  }
  return two_dof_saddle(saddle);
}

// The system as the fixed-size system of a 2-DOF model (what make_system builds for one);
// std::invalid_argument otherwise.
inline const TwoDofSystem& fixed_size_system(const DynamicalSystem& system, const std::string& who,
                                             const std::string& needs,
                                             const std::string& hint = "") {
  const auto* two_dof = dynamic_cast<const TwoDofSystem*>(&system);
  if (two_dof == nullptr) {
    const int n = system.degrees_of_freedom();
    throw std::invalid_argument(not_two_dof_message(
        who, needs, "system", n,
        (n == kDegreesOfFreedom ? " but evaluates on dynamic vectors (make_system builds the "
                                  "fixed-size one)"
                                : "") +
            hint));
  }
  return *two_dof;
}

}  // namespace escape::detail
