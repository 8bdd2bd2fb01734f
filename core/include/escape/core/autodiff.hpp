#pragma once
// Forward-mode automatic differentiation of functions of the state z, with Eigen's
// AutoDiffScalar. First derivatives use a 4-component dual number; second derivatives
// nest it (Dual2), or use the second-order Jet (jet.hpp), which gives value, gradient and
// Hessian in one cheaper pass. Model code is written once as a template in the scalar type
// and never differentiated by hand.

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "escape/core/jet.hpp"
#include "escape/core/types.hpp"

namespace escape::autodiff {

using Dual = Eigen::AutoDiffScalar<Eigen::Matrix<double, kStateDimension, 1>>;
using Dual2 = Eigen::AutoDiffScalar<Eigen::Matrix<Dual, kStateDimension, 1>>;

inline StateT<Dual> seed(const State& z) {
  StateT<Dual> x;
  for (int i = 0; i < kStateDimension; ++i) {
    x[i] = Dual(z[i], kStateDimension, i);
  }
  return x;
}

inline StateT<Dual2> seed2(const State& z) {
  StateT<Dual2> x;
  for (int i = 0; i < kStateDimension; ++i) {
    x[i].value() = Dual(z[i], kStateDimension, i);
    x[i].derivatives().resize(kStateDimension);
    for (int j = 0; j < kStateDimension; ++j) {
      x[i].derivatives()[j] = Dual(i == j ? 1.0 : 0.0);
      x[i].derivatives()[j].derivatives().setZero();
    }
  }
  return x;
}

// Gradient of a scalar function f(StateT<T>) -> T at z.
template <class F>
State gradient(F&& f, const State& z) {
  const Dual y = f(seed(z));
  return y.derivatives();
}

// Hessian of a scalar function f(StateT<T>) -> T at z.
template <class F>
Matrix4 hessian(F&& f, const State& z) {
  const Dual2 y = f(seed2(z));
  Matrix4 h;
  for (int i = 0; i < kStateDimension; ++i) {
    for (int j = 0; j < kStateDimension; ++j) {
      h(i, j) = y.derivatives()[i].derivatives()[j];
    }
  }
  return 0.5 * (h + h.transpose());  // exact up to round-off; symmetrize the last bit
}

// Jacobian of a vector function f(StateT<T>) -> Eigen::Matrix<T, R, 1> at z.
template <int R, class F>
Eigen::Matrix<double, R, kStateDimension> jacobian(F&& f, const State& z) {
  const Eigen::Matrix<Dual, R, 1> y = f(seed(z));
  Eigen::Matrix<double, R, kStateDimension> jac;
  for (int i = 0; i < R; ++i) {
    jac.row(i) = y[i].derivatives().transpose();
  }
  return jac;
}

}  // namespace escape::autodiff
