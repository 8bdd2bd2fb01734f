#include "escape/core/dynamical_system.hpp"

namespace escape {

State DynamicalSystem::vector_field(const State& z) const {
  const State grad = hamiltonian_gradient(z);
  State f;
  f.head<2>() = grad.tail<2>();
  f.tail<2>() = -grad.head<2>() + generalized_force(z);
  return f;
}

Matrix4 DynamicalSystem::vector_field_jacobian(const State& z) const {
  return symplectic_matrix() * hamiltonian_hessian(z) + force_jacobian(z);
}

FieldAndJacobian DynamicalSystem::vector_field_with_jacobian(const State& z) const {
  return {vector_field(z), vector_field_jacobian(z)};
}

std::optional<autodiff::VectorFieldTape> DynamicalSystem::vector_field_tape(const State&) const {
  return std::nullopt;
}

}  // namespace escape
