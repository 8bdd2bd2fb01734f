#include "escape/core/linearization.hpp"

#include <stdexcept>

#include "escape/core/format.hpp"
#include "escape/core/model_evaluation.hpp"

namespace escape {

namespace {

// Fills lin from the Hessian and the force Jacobian of the system at z; J is the symplectic
// matrix of the system's size.
template <class System, class Vector, class Result, class Matrix>
void fill(const System& system, const Vector& z, const Matrix& J, Result& lin) {
  if (!z.allFinite()) {
    throw std::invalid_argument("linearize: the state has a non-finite component");
  }
  lin.equilibrium = z;
  lin.hessian = system.hamiltonian_hessian(z);
  lin.M = J * lin.hessian;
  lin.D = system.force_jacobian(z);
  lin.A = lin.M + lin.D;
  if (!lin.A.allFinite()) {
    throw std::invalid_argument("linearize: " + model_label(system) +
                                ": the Jacobian is not finite at z = " + format_state(z) + ": " +
                                non_finite_evaluation(system, z, ModelDerivatives::kJacobian));
  }
  const Matrix jm = J * lin.M;
  lin.hamiltonian_defect = (jm - jm.transpose()).cwiseAbs().maxCoeff();
}

}  // namespace

TwoDofLinearization linearize(const TwoDofSystem& system, const State& z) {
  TwoDofLinearization lin;
  fill(system, z, symplectic_matrix(), lin);
  return lin;
}

Linearization linearize(const DynamicalSystem& system, const Eigen::VectorXd& z) {
  if (z.size() != system.state_dimension()) {
    throw std::invalid_argument(
        "linearize: the state has " + format_number(static_cast<double>(z.size())) +
        " components, the system's state " + format_number(system.state_dimension()));
  }
  Linearization lin;
  fill(system, z, symplectic_matrix(system.degrees_of_freedom()), lin);
  return lin;
}

}  // namespace escape
