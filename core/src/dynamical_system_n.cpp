#include "escape/core/dynamical_system_n.hpp"

namespace escape {

void DynamicalSystemN::check_size(const Eigen::VectorXd& z, const char* what) const {
  if (z.size() != state_dimension()) {
    throw std::invalid_argument(std::string(what) + ": a state of " +
                                format_number(degrees_of_freedom()) + " degrees of freedom has " +
                                format_number(state_dimension()) + " components, got " +
                                format_number(static_cast<double>(z.size())));
  }
}

Eigen::VectorXd DynamicalSystemN::vector_field(const Eigen::VectorXd& z) const {
  const int n = degrees_of_freedom();
  const Eigen::VectorXd grad = hamiltonian_gradient(z);
  Eigen::VectorXd f(2 * n);
  f.head(n) = grad.tail(n);
  f.tail(n) = -grad.head(n) + generalized_force(z);
  return f;
}

Eigen::MatrixXd DynamicalSystemN::vector_field_jacobian(const Eigen::VectorXd& z) const {
  return symplectic_matrix(degrees_of_freedom()) * hamiltonian_hessian(z) + force_jacobian(z);
}

FieldAndJacobianN DynamicalSystemN::vector_field_with_jacobian(const Eigen::VectorXd& z) const {
  return {vector_field(z), vector_field_jacobian(z)};
}

void DynamicalSystemN::vector_field_into(const double* z, double* f) const {
  const int d = state_dimension();
  Eigen::Map<Eigen::VectorXd>(f, d) = vector_field(Eigen::Map<const Eigen::VectorXd>(z, d));
}

void DynamicalSystemN::vector_field_with_jacobian_into(const double* z, double* f,
                                                       double* jacobian) const {
  const int d = state_dimension();
  const FieldAndJacobianN r = vector_field_with_jacobian(Eigen::Map<const Eigen::VectorXd>(z, d));
  Eigen::Map<Eigen::VectorXd>(f, d) = r.f;
  Eigen::Map<Eigen::MatrixXd>(jacobian, d, d) = r.jacobian;
}

}  // namespace escape
