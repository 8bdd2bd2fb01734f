#pragma once
// The linearization of a system (a DynamicalSystem of any N, or a TwoDofSystem) at an
// equilibrium: zdot = A z with A = M + D, M = J Hess H (the Hamiltonian part) and D = d(0, Q)/dz
// (the damping part).

#include <Eigen/Core>

#include "escape/core/dynamical_system.hpp"
#include "escape/core/model_system.hpp"
#include "escape/core/types.hpp"

namespace escape {

struct TwoDofLinearization {
  State equilibrium = State::Zero();
  Matrix4 hessian = Matrix4::Zero();  // Hess H at the equilibrium
  Matrix4 M = Matrix4::Zero();        // J Hess H
  Matrix4 D = Matrix4::Zero();        // dQ/dz
  Matrix4 A = Matrix4::Zero();        // M + D
  // max |J M - (J M)^T|: zero up to round-off for a Hamiltonian matrix M.
  double hamiltonian_defect = 0.0;

  // The quadratic energy H2(dz) = dz^T Hess H dz / 2 of a displacement dz.
  double quadratic_energy(const State& dz) const { return 0.5 * dz.dot(hessian * dz); }
};

// Throws std::invalid_argument if z is not finite or a derivative is not finite there.
TwoDofLinearization linearize(const TwoDofSystem& system, const State& z);

// The same in N degrees of freedom (2N x 2N matrices).
struct Linearization {
  Eigen::VectorXd equilibrium;
  Eigen::MatrixXd hessian, M, D, A;
  double hamiltonian_defect = 0.0;

  double quadratic_energy(const Eigen::VectorXd& dz) const { return 0.5 * dz.dot(hessian * dz); }
};
// Also throws std::invalid_argument for a state whose size is not the system's 2N.
Linearization linearize(const DynamicalSystem& system, const Eigen::VectorXd& z);

}  // namespace escape
