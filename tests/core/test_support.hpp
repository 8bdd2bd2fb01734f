#pragma once
// Helpers shared by the core tests.

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

#include "escape/core/dynamical_system.hpp"
#include "escape/core/linearization.hpp"
#include "escape/core/model_system.hpp"
#include "escape/core/models/ball_on_surface.hpp"
#include "escape/core/normal_form.hpp"

namespace escape::testing {

// The message of the std::invalid_argument that f throws ("" if it throws none).
inline std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

inline BallParameters ball(double omega, double c_d, double inertia = 7.0 / 5.0,
                           BallDamping damping = BallDamping::kInternal) {
  BallParameters p;
  p.omega = omega;
  p.c_d = c_d;
  p.I = inertia;
  p.damping = damping;
  return p;
}

inline TwoDofLinearization linearize_ball(const BallParameters& p) {
  const auto system = make_two_dof_system(BallOnSurface(p));
  return linearize(*system, State::Zero());
}

inline SaddleNormalForm ball_normal_form(const BallParameters& p) {
  return compute_normal_form(linearize_ball(p));
}

// The paper works in re-scaled variables (qbar, pbar) = (q, p / I), in which H2 and the
// symplectic form are divided by I. Its C relates to ours by C_paper = sqrt(I) R C with
// R = diag(1, 1, 1/I, 1/I); Lambda and Delta are the same in both.
inline Matrix4 paper_rescaled(const Matrix4& C, double inertia) {
  Eigen::Vector4d r(1.0, 1.0, 1.0 / inertia, 1.0 / inertia);
  return std::sqrt(inertia) * r.asDiagonal() * C;
}

inline double max_abs(const Matrix4& m) {
  return m.cwiseAbs().maxCoeff();
}

// A system that forwards everything to `inner` except vector_field_with_jacobian, which
// keeps TwoDofSystem's default (vector_field and vector_field_jacobian, i.e. the dual and
// nested-dual passes): the reference for the one-pass Jet of TwoDofModelSystem.
class NestedDualSystem final : public TwoDofSystem {
 public:
  explicit NestedDualSystem(const TwoDofSystem& inner) : inner_(inner) {}
  double hamiltonian(const State& z) const override { return inner_.hamiltonian(z); }
  State hamiltonian_gradient(const State& z) const override {
    return inner_.hamiltonian_gradient(z);
  }
  Matrix4 hamiltonian_hessian(const State& z) const override {
    return inner_.hamiltonian_hessian(z);
  }
  Eigen::Vector2d generalized_force(const State& z) const override {
    return inner_.generalized_force(z);
  }
  Matrix4 force_jacobian(const State& z) const override { return inner_.force_jacobian(z); }
  bool is_conservative() const override { return inner_.is_conservative(); }

 private:
  const TwoDofSystem& inner_;
};

}  // namespace escape::testing
