#pragma once
// The linearization of a system run as a model of its own: H = dz^T Hess H dz / 2 and
// Q = (D dz) restricted to the momentum rows, with dz = z - z_equilibrium. Every nonlinear
// algorithm applied to it must reproduce the linear geometry exactly, which makes it the
// reference case for validating them.

#include "escape/core/linearization.hpp"
#include "escape/core/types.hpp"

namespace escape {

class LinearizedModel {
 public:
  struct Parameters {
    TwoDofLinearization linearization;
  };

  explicit LinearizedModel(const TwoDofLinearization& linearization) : parameters_{linearization} {}

  const Parameters& parameters() const { return parameters_; }

  template <class T>
  T hamiltonian(const Vector2T<T>& q, const Vector2T<T>& p) const {
    const StateT<T> dz = displacement(q, p);
    const Matrix4& S = parameters_.linearization.hessian;
    T h = T(0.0);
    for (int i = 0; i < kStateDimension; ++i) {
      for (int j = 0; j < kStateDimension; ++j) h += 0.5 * S(i, j) * dz[i] * dz[j];
    }
    return h;
  }

  template <class T>
  Vector2T<T> generalized_force(const Vector2T<T>& q, const Vector2T<T>& p) const {
    const StateT<T> dz = displacement(q, p);
    const Matrix4& D = parameters_.linearization.D;
    Vector2T<T> force(T(0.0), T(0.0));
    for (int i = 0; i < 2; ++i) {
      for (int j = 0; j < kStateDimension; ++j) force[i] += D(2 + i, j) * dz[j];
    }
    return force;
  }

 private:
  template <class T>
  StateT<T> displacement(const Vector2T<T>& q, const Vector2T<T>& p) const {
    const State& z0 = parameters_.linearization.equilibrium;
    StateT<T> dz;
    dz << q[0] - z0[0], q[1] - z0[1], p[0] - z0[2], p[1] - z0[3];
    return dz;
  }

  Parameters parameters_;
};

}  // namespace escape
