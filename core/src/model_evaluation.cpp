#include "escape/core/model_evaluation.hpp"

#include <cmath>

#include "escape/core/format.hpp"

namespace escape {
namespace {

// As format_number, with one spelling of NaN whatever its sign bit ("nan", not "-nan").
std::string number(double value) {
  return std::isnan(value) ? "nan" : format_number(value);
}

std::string label(const std::string& name) {
  return name.empty() ? "the system" : "model '" + name + "'";
}

// " (nan at row 2, column 0)": the first non-finite entry of a matrix.
std::string first_non_finite(const Eigen::MatrixXd& m) {
  for (Eigen::Index j = 0; j < m.cols(); ++j) {
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
      if (!std::isfinite(m(i, j))) {
        return number(m(i, j)) + " at row " + format_number(i) + ", column " + format_number(j);
      }
    }
  }
  return {};
}

template <class System, class Vector>
std::string diagnose(const System& system, const Vector& z, ModelDerivatives needs) {
  std::string out;
  const auto add = [&out](const std::string& part) { out += (out.empty() ? "" : "; ") + part; };
  const double h = system.hamiltonian(z);
  const bool h_finite = std::isfinite(h);
  if (!h_finite) add("H = " + number(h));
  const Eigen::VectorXd grad = system.hamiltonian_gradient(z);
  const bool grad_finite = grad.allFinite();
  if (!grad_finite) {
    add("grad H = " + format_state(grad) + " is not finite" +
        (h_finite ? " though H = " + number(h) + " is: H is not differentiable there" : ""));
  }
  const Eigen::VectorXd q = system.generalized_force(z);
  const bool q_finite = q.allFinite();
  if (!q_finite) add("Q = " + format_state(q) + " is not finite");
  if (needs == ModelDerivatives::kJacobian) {
    const Eigen::MatrixXd hess = system.hamiltonian_hessian(z);
    if (!hess.allFinite()) {
      add("Hess H is not finite (" + first_non_finite(hess) + ")" +
          (h_finite && grad_finite ? " though H and grad H are: H is not twice differentiable there"
                                   : ""));
    }
    const Eigen::MatrixXd dq = system.force_jacobian(z);
    if (!dq.allFinite()) {
      add("dQ/dz is not finite (" + first_non_finite(dq) + ")" +
          (q_finite ? " though Q is: Q is not differentiable there" : ""));
    }
  }
  return out;
}

template <class System, class Vector>
std::string detail_of(const System& system, const Vector& z, ModelDerivatives needs) {
  if (!z.allFinite()) return {};
  const std::string what = diagnose(system, z, needs);
  return what.empty() ? what : ": " + label(system.model_name()) + ": " + what;
}

}  // namespace

std::string non_finite_detail(const TwoDofSystem& system, const State& z, ModelDerivatives needs) {
  return detail_of(system, z, needs);
}

std::string non_finite_detail(const DynamicalSystem& system, const Eigen::VectorXd& z,
                              ModelDerivatives needs) {
  return detail_of(system, z, needs);
}

std::string non_finite_evaluation(const TwoDofSystem& system, const State& z,
                                  ModelDerivatives needs) {
  return diagnose(system, z, needs);
}

std::string non_finite_evaluation(const DynamicalSystem& system, const Eigen::VectorXd& z,
                                  ModelDerivatives needs) {
  return diagnose(system, z, needs);
}

std::string model_label(const TwoDofSystem& system) {
  return label(system.model_name());
}

std::string model_label(const DynamicalSystem& system) {
  return label(system.model_name());
}

std::string format_state(const Eigen::VectorXd& z) {
  std::string out = "(";
  for (Eigen::Index i = 0; i < z.size(); ++i) out += (i == 0 ? "" : ", ") + number(z[i]);
  return out + ")";
}

}  // namespace escape
