#include "escape/manifolds/momentum_from_velocity.hpp"

#include <Eigen/LU>
#include <cmath>
#include <stdexcept>

#include "escape/core/format.hpp"
#include "escape/manifolds/format_vector.hpp"

namespace escape {

std::string to_string(MomentumStop stop) {
  switch (stop) {
    case MomentumStop::kConverged:
      return "converged";
    case MomentumStop::kMaxIterations:
      return "max iterations";
    case MomentumStop::kSingularMass:
      return "singular d2H/dp2";
    case MomentumStop::kNonFinite:
      return "non-finite dH/dp";
  }
  return "unknown";
}

bool MomentumOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (!(tolerance > 0.0) || !std::isfinite(tolerance)) {
    return fail("tolerance must be a finite number > 0, got " + format_number(tolerance));
  }
  if (max_iterations < 1) {
    return fail("max_iterations must be >= 1, got " + format_number(max_iterations));
  }
  return true;
}

namespace {

void check_vector(const char* what, const Eigen::VectorXd& v, int n) {
  if (v.size() != n) {
    throw std::invalid_argument("momentum_from_velocity: " + std::string(what) + " has " +
                                format_number(static_cast<long>(v.size())) + " entries, expected " +
                                format_number(n) + " (one per degree of freedom)");
  }
  if (!v.allFinite()) {
    throw std::invalid_argument("momentum_from_velocity: " + std::string(what) + " " +
                                format_vector(v) + " is not finite");
  }
}

}  // namespace

MomentumSummary momentum_from_velocity(const DynamicalSystem& system, const Eigen::VectorXd& q,
                                       const Eigen::VectorXd& velocity,
                                       const MomentumOptions& options,
                                       const Eigen::VectorXd& start) {
  const int n = system.degrees_of_freedom();
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("momentum_from_velocity: " + error);
  check_vector("q", q, n);
  check_vector("the velocity", velocity, n);
  if (start.size() != 0) check_vector("the start", start, n);
  MomentumSummary s;
  s.state.resize(2 * n);
  s.state.head(n) = q;
  s.state.tail(n) = start.size() == 0 ? Eigen::VectorXd::Zero(n) : start;
  auto velocity_error = [&]() -> Eigen::VectorXd {
    return system.hamiltonian_gradient(s.state).tail(n) - velocity;
  };
  Eigen::VectorXd r = velocity_error();
  s.scale = std::max(velocity.norm(), (r + velocity).norm());
  if (s.state.tail(n).norm() > 0.0) {
    // The velocity a start momentum stands for, so that a start already at the answer
    // (r ~ 0, as for the rest state of a gyroscopic model) is judged on its own scale.
    const double mass = system.hamiltonian_hessian(s.state).bottomRightCorner(n, n).norm();
    if (std::isfinite(mass)) s.scale = std::max(s.scale, mass * s.state.tail(n).norm());
  }
  for (;;) {
    if (!r.allFinite()) {
      s.stop = MomentumStop::kNonFinite;
      break;
    }
    s.residual = r.norm();
    if (s.residual <= options.tolerance * s.scale) {
      s.stop = MomentumStop::kConverged;
      break;
    }
    if (s.iterations == options.max_iterations) {
      s.stop = MomentumStop::kMaxIterations;
      break;
    }
    const Eigen::MatrixXd mass = system.hamiltonian_hessian(s.state).bottomRightCorner(n, n);
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(mass);
    if (!mass.allFinite() || !lu.isInvertible() || !(lu.rcond() > 1e-14)) {
      s.stop = MomentumStop::kSingularMass;
      break;
    }
    s.state.tail(n) -= lu.solve(r);
    ++s.iterations;
    r = velocity_error();
  }
  s.momentum = s.state.tail(n);
  return s;
}

}  // namespace escape
