#pragma once
// The model interface: what a researcher writes to describe a system.
//
// A HamiltonianModel is any class with
//   - `template <class T> T hamiltonian(const Vector2T<T>& q, const Vector2T<T>& p) const`,
//   - optionally `template <class T> Vector2T<T> generalized_force(const Vector2T<T>& q,
//                                                                  const Vector2T<T>& p) const`,
//     the non-conservative generalized force Q(q, p) (none declared: a conservative model).
// The equations of motion are then qdot = dH/dp, pdot = -dH/dq + Q. Every derivative the
// library needs (vector field, Jacobians, Hessian of H) is obtained by automatic
// differentiation of these templates: nothing about a model is differentiated by hand.
// H is evaluated with double, autodiff::Dual, Dual2 and Jet; Q with double, Dual and
// autodiff::Structural (structural.hpp), which proves whether Q vanishes identically for
// the model's parameters: whether the model is conservative is derived, never declared.
// Call the elementary functions unqualified after `using std::sqrt;` (Jet has sqrt, exp,
// log, sin, cos, pow(x, double) and abs).
//
// A DescribedModel adds what the catalogue, the command-line tool and the studies need, in
// the same class (model_description.hpp): a plain `Parameters` struct whose members carry
// the defaults, `static constexpr int degrees_of_freedom`, a constructor from Parameters
// (or aggregate initialization `M{parameters}`), and `static ModelDescription<M>
// describe()` with the name, coordinates, parameter table and named equilibria.

#include <concepts>

#include "escape/core/autodiff.hpp"
#include "escape/core/structural.hpp"
#include "escape/core/types.hpp"

namespace escape {

template <class M>
concept HamiltonianModel = requires(const M& model, const Vector2T<double>& q,
                                    const Vector2T<autodiff::Dual>& qd,
                                    const Vector2T<autodiff::Dual2>& qd2,
                                    const Vector2T<autodiff::Jet>& qj) {
  { model.hamiltonian(q, q) } -> std::convertible_to<double>;
  { model.hamiltonian(qd, qd) } -> std::convertible_to<autodiff::Dual>;
  { model.hamiltonian(qd2, qd2) } -> std::convertible_to<autodiff::Dual2>;
  { model.hamiltonian(qj, qj) } -> std::convertible_to<autodiff::Jet>;
};

// The model declares a generalized force Q (for doubles, at least).
template <class M>
concept DeclaresGeneralizedForce = requires(const M& model, const Vector2T<double>& q) {
  { model.generalized_force(q, q) } -> std::convertible_to<Vector2T<double>>;
};

// ... and writes it generically, for every scalar the library evaluates it with.
template <class M>
concept GenericGeneralizedForce = requires(const M& model, const Vector2T<double>& q,
                                           const Vector2T<autodiff::Dual>& qd,
                                           const Vector2T<autodiff::Structural>& qs) {
  { model.generalized_force(q, q) } -> std::convertible_to<Vector2T<double>>;
  { model.generalized_force(qd, qd) } -> std::convertible_to<Vector2T<autodiff::Dual>>;
  { model.generalized_force(qs, qs) } -> std::convertible_to<Vector2T<autodiff::Structural>>;
};

}  // namespace escape
