#include "escape/core/dynamical_system.hpp"

#include <stdexcept>

#include "escape/core/format.hpp"
#include "escape/core/symplectic_normal_form.hpp"

namespace escape {
void DynamicalSystem::check_size(const Eigen::VectorXd& z, const char* what) const {
  if (z.size() != state_dimension()) {
    throw std::invalid_argument(std::string(what) + ": a state of " +
                                format_number(degrees_of_freedom()) + " degrees of freedom has " +
                                format_number(state_dimension()) + " components, got " +
                                format_number(static_cast<double>(z.size())));
  }
}

Eigen::VectorXd DynamicalSystem::vector_field(const Eigen::VectorXd& z) const {
  const int n = degrees_of_freedom();
  const Eigen::VectorXd grad = hamiltonian_gradient(z);
  Eigen::VectorXd f(2 * n);
  f.head(n) = grad.tail(n);
  f.tail(n) = -grad.head(n) + generalized_force(z);
  return f;
}

Eigen::MatrixXd DynamicalSystem::vector_field_jacobian(const Eigen::VectorXd& z) const {
  return symplectic_matrix(degrees_of_freedom()) * hamiltonian_hessian(z) + force_jacobian(z);
}

FieldAndJacobian DynamicalSystem::vector_field_with_jacobian(const Eigen::VectorXd& z) const {
  return {vector_field(z), vector_field_jacobian(z)};
}

EnergyRate DynamicalSystem::energy_rate(const Eigen::VectorXd& z) const {
  const Eigen::VectorXd gradient = hamiltonian_gradient(z);
  const auto velocity = gradient.tail(degrees_of_freedom());  // a view: no copy
  const Eigen::VectorXd force = generalized_force(z);
  return {velocity.dot(force), velocity.norm(), force.norm()};
}

void DynamicalSystem::vector_field_into(const double* z, double* f) const {
  const int d = state_dimension();
  Eigen::Map<Eigen::VectorXd>(f, d) = vector_field(Eigen::Map<const Eigen::VectorXd>(z, d));
}

void DynamicalSystem::vector_field_with_jacobian_into(const double* z, double* f,
                                                      double* jacobian) const {
  const int d = state_dimension();
  const FieldAndJacobian r = vector_field_with_jacobian(Eigen::Map<const Eigen::VectorXd>(z, d));
  Eigen::Map<Eigen::VectorXd>(f, d) = r.f;
  Eigen::Map<Eigen::MatrixXd>(jacobian, d, d) = r.jacobian;
}

namespace detail {

using Eigen::MatrixXd;
using Eigen::VectorXd;

double TwoDofAsGeneral::hamiltonian(const VectorXd& z) const {
  check_size(z, "hamiltonian");
  return fixed_hamiltonian(State(z));
}

VectorXd TwoDofAsGeneral::hamiltonian_gradient(const VectorXd& z) const {
  check_size(z, "hamiltonian_gradient");
  return fixed_hamiltonian_gradient(State(z));
}

MatrixXd TwoDofAsGeneral::hamiltonian_hessian(const VectorXd& z) const {
  check_size(z, "hamiltonian_hessian");
  return fixed_hamiltonian_hessian(State(z));
}

VectorXd TwoDofAsGeneral::generalized_force(const VectorXd& z) const {
  check_size(z, "generalized_force");
  return fixed_generalized_force(State(z));
}

EnergyRate TwoDofAsGeneral::energy_rate(const VectorXd& z) const {
  check_size(z, "energy_rate");
  const State state(z);
  const Eigen::Vector2d velocity = fixed_hamiltonian_gradient(state).tail<2>();
  const Eigen::Vector2d force = fixed_generalized_force(state);
  return {velocity.dot(force), velocity.norm(), force.norm()};
}

MatrixXd TwoDofAsGeneral::force_jacobian(const VectorXd& z) const {
  check_size(z, "force_jacobian");
  return fixed_force_jacobian(State(z));
}

VectorXd TwoDofAsGeneral::vector_field(const VectorXd& z) const {
  check_size(z, "vector_field");
  return fixed_vector_field(State(z));
}

FieldAndJacobian TwoDofAsGeneral::vector_field_with_jacobian(const VectorXd& z) const {
  check_size(z, "vector_field_with_jacobian");
  State f;
  Matrix4 jacobian;
  fixed_vector_field_with_jacobian(State(z), &f, &jacobian);
  return {f, jacobian};
}

void TwoDofAsGeneral::vector_field_into(const double* z, double* f) const {
  Eigen::Map<State> out(f);
  out = fixed_vector_field(Eigen::Map<const State>(z));
}

void TwoDofAsGeneral::vector_field_with_jacobian_into(const double* z, double* f,
                                                      double* jacobian) const {
  State field;
  Matrix4 jac;
  fixed_vector_field_with_jacobian(Eigen::Map<const State>(z), &field, &jac);
  Eigen::Map<State> f_out(f);
  Eigen::Map<Matrix4> jacobian_out(jacobian);
  f_out = field;
  jacobian_out = jac;
}

}  // namespace detail

State TwoDofSystem::vector_field(const State& z) const {
  const State grad = hamiltonian_gradient(z);
  State f;
  f.head<2>() = grad.tail<2>();
  f.tail<2>() = -grad.head<2>() + generalized_force(z);
  return f;
}

Matrix4 TwoDofSystem::vector_field_jacobian(const State& z) const {
  return symplectic_matrix() * hamiltonian_hessian(z) + force_jacobian(z);
}

TwoDofFieldAndJacobian TwoDofSystem::vector_field_with_jacobian(const State& z) const {
  return {vector_field(z), vector_field_jacobian(z)};
}

std::optional<autodiff::VectorFieldTape> TwoDofSystem::vector_field_tape(const State&) const {
  return std::nullopt;
}

}  // namespace escape
