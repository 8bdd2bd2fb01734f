#pragma once
// The model interface: what a researcher writes to describe a 2-DOF system.
//
// A model is any class with
//   - a plain `Parameters` struct (validated in the model's constructor),
//   - `template <class T> T hamiltonian(const Vector2T<T>& q, const Vector2T<T>& p) const`,
//   - `template <class T> Vector2T<T> generalized_force(const Vector2T<T>& q,
//                                                       const Vector2T<T>& p) const`,
//     the non-conservative generalized force Q(q, p) (zero for a conservative model),
//   - `bool is_conservative() const`.
// The equations of motion are then qdot = dH/dp, pdot = -dH/dq + Q. Every derivative the
// library needs (vector field, Jacobians, Hessian of H) is obtained by automatic
// differentiation of these templates: nothing about a model is differentiated by hand.
// The Hamiltonian is evaluated with double, autodiff::Dual, Dual2 and Jet; call the
// elementary functions unqualified after `using std::sqrt;` (Jet has sqrt, exp, log, sin,
// cos, pow(x, double) and abs).

#include <concepts>

#include "escape/core/autodiff.hpp"
#include "escape/core/types.hpp"

namespace escape {

template <class M>
concept HamiltonianModel = requires(const M& model, const Vector2T<double>& q,
                                    const Vector2T<autodiff::Dual>& qd,
                                    const Vector2T<autodiff::Dual2>& qd2,
                                    const Vector2T<autodiff::Jet>& qj) {
  typename M::Parameters;
  { model.parameters() } -> std::convertible_to<typename M::Parameters>;
  { model.hamiltonian(q, q) } -> std::convertible_to<double>;
  { model.hamiltonian(qd, qd) } -> std::convertible_to<autodiff::Dual>;
  { model.hamiltonian(qd2, qd2) } -> std::convertible_to<autodiff::Dual2>;
  { model.hamiltonian(qj, qj) } -> std::convertible_to<autodiff::Jet>;
  { model.generalized_force(q, q) } -> std::convertible_to<Vector2T<double>>;
  { model.generalized_force(qd, qd) } -> std::convertible_to<Vector2T<autodiff::Dual>>;
  { model.is_conservative() } -> std::convertible_to<bool>;
};

}  // namespace escape
