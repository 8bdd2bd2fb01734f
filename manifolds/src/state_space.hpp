#pragma once
// Internal to the kernels written once for every number of degrees of freedom (the Lyapunov
// orbit, the stable tube): the state types and flows of one state dimension under common
// names, and the dispatch that runs a kernel on the fixed-size 2-DOF types where the system is
// a TwoDofSystem (the 2-DOF speed and its numbers bit for bit) and on the dynamic ones
// otherwise.

#include <Eigen/Core>
#include <utility>

#include "escape/core/dynamical_system.hpp"
#include "escape/core/flow.hpp"

namespace escape::detail {

// Dim = Eigen::Dynamic: any N, on Eigen::VectorXd.
template <int Dim>
struct StateSpace {
  static constexpr int kDimension = Dim;
  // One less than the state dimension (the unknowns of a return map on a section).
  static constexpr int kSectionDimension = Eigen::Dynamic;
  using System = DynamicalSystem;
  using Vector = Eigen::VectorXd;
  using Matrix = Eigen::MatrixXd;
  using Event = FlowEvent;
  using Variational = VariationalResult;
};

// The fixed-size 2-DOF kernel.
template <>
struct StateSpace<kStateDimension> {
  static constexpr int kDimension = kStateDimension;
  static constexpr int kSectionDimension = kStateDimension - 1;
  using System = TwoDofSystem;
  using Vector = State;
  using Matrix = Matrix4;
  using Event = TwoDofFlowEvent;
  using Variational = TwoDofVariationalResult;
};

using DynamicSpace = StateSpace<Eigen::Dynamic>;
using TwoDofSpace = StateSpace<kStateDimension>;

// kernel(space, system) with space a StateSpace and system its System.
template <class Kernel>
decltype(auto) with_state_space(const DynamicalSystem& system, Kernel&& kernel) {
  if (const auto* two_dof = dynamic_cast<const TwoDofSystem*>(&system)) {
    return std::forward<Kernel>(kernel)(TwoDofSpace{}, *two_dof);
  }
  return std::forward<Kernel>(kernel)(DynamicSpace{}, system);
}

}  // namespace escape::detail
