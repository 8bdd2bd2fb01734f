#pragma once
// The model interface: what a researcher writes to describe a system.
//
// A TwoDofHamiltonianModel is any class with
//   - `template <class T> T hamiltonian(const Vector2T<T>& q, const Vector2T<T>& p) const`,
//   - optionally `template <class T> Vector2T<T> generalized_force(const Vector2T<T>& q,
//                                                                  const Vector2T<T>& p) const`,
//     the non-conservative generalized force Q(q, p) (none declared: a conservative model).
// A model with N degrees of freedom declares `static constexpr int degrees_of_freedom = N`
// and takes `CoordinatesT<T, N>` in place of Vector2T<T> (a HamiltonianModel): the N-DOF
// layer (model_system.hpp) runs it, and 2-DOF models run there as well.
// The equations of motion are then qdot = dH/dp, pdot = -dH/dq + Q. Every derivative the
// library needs (vector field, Jacobians, Hessian of H) is obtained by automatic
// differentiation of these templates: nothing about a model is differentiated by hand.
// H is evaluated with double, autodiff::Dual, Dual2, Jet and the tape's TapeDual
// (vector_field_tape.hpp); Q with double, Dual, TapeVar and autodiff::Structural
// (structural.hpp), which proves whether Q vanishes identically for the model's parameters:
// whether the model is conservative is derived, never declared.
// Call the elementary functions unqualified after `using std::sqrt;` (etc.): every scalar has
// those of elementary_functions.hpp.
//
// A DescribedModel adds what the catalogue, the command-line tool and the studies need, in
// the same class (model_description.hpp): a plain `Parameters` struct whose members carry
// the defaults, `static constexpr int degrees_of_freedom`, a constructor from Parameters
// (or aggregate initialization `M{parameters}`), and `static ModelDescription<M>
// describe()` with the name, coordinates, parameter table and named equilibria.

#include <concepts>
#include <string>

#include "escape/core/autodiff.hpp"
#include "escape/core/structural.hpp"
#include "escape/core/types.hpp"

namespace escape {

// The model's number of degrees of freedom: its `degrees_of_freedom`, 2 when it declares none.
template <class M>
consteval int model_degrees_of_freedom() {
  if constexpr (requires { M::degrees_of_freedom; }) {
    return M::degrees_of_freedom;
  } else {
    return kDegreesOfFreedom;
  }
}
template <class M>
inline constexpr int kModelDof = model_degrees_of_freedom<M>();
// The positions (or momenta) of model M in the scalar T.
template <class M, class T>
using ModelCoordinatesT = CoordinatesT<T, kModelDof<M>>;

namespace detail {
// The name M's description gives it (model_description.hpp), for messages; empty for a model
// without one.
template <class M>
std::string model_name_of() {
  if constexpr (requires { M::describe().name; }) {
    try {
      return M::describe().name;
    } catch (...) {
      return {};
    }
  } else {
    return {};
  }
}
}  // namespace detail

// A 2-DOF model, as the fast fixed-size kernels (flows, boundaries, continuation) take it.
template <class M>
concept TwoDofHamiltonianModel = kModelDof<M>
== kDegreesOfFreedom&& requires(const M& model, const Vector2T<double>& q,
                                const Vector2T<autodiff::Dual>& qd,
                                const Vector2T<autodiff::Dual2>& qd2,
                                const Vector2T<autodiff::Jet>& qj) {
  { model.hamiltonian(q, q) } -> std::convertible_to<double>;
  { model.hamiltonian(qd, qd) } -> std::convertible_to<autodiff::Dual>;
  { model.hamiltonian(qd2, qd2) } -> std::convertible_to<autodiff::Dual2>;
  { model.hamiltonian(qj, qj) } -> std::convertible_to<autodiff::Jet>;
};

// A model with any number N >= 2 of degrees of freedom (N = 2 included), as the N-DOF layer
// (model_system.hpp) takes it: H in double and in the dual numbers of its 2N-state.
template <class M>
concept HamiltonianModel = kModelDof<M>
>= 2 && requires(const M& model, const ModelCoordinatesT<M, double>& q,
                 const ModelCoordinatesT<M, autodiff::DualOf<2 * kModelDof<M>>>& qd,
                 const ModelCoordinatesT<M, autodiff::Dual2Of<2 * kModelDof<M>>>& qd2) {
  { model.hamiltonian(q, q) } -> std::convertible_to<double>;
  { model.hamiltonian(qd, qd) } -> std::convertible_to<autodiff::DualOf<2 * kModelDof<M>>>;
  { model.hamiltonian(qd2, qd2) } -> std::convertible_to<autodiff::Dual2Of<2 * kModelDof<M>>>;
};

// The model declares a generalized force Q (for doubles, at least).
template <class M>
concept DeclaresGeneralizedForce = requires(const M& model, const ModelCoordinatesT<M, double>& q) {
  { model.generalized_force(q, q) } -> std::convertible_to<ModelCoordinatesT<M, double>>;
};

// ... and writes it generically, for every scalar the library evaluates it with.
template <class M>
concept GenericGeneralizedForce =
    requires(const M& model, const ModelCoordinatesT<M, double>& q,
             const ModelCoordinatesT<M, autodiff::DualOf<2 * kModelDof<M>>>& qd,
             const ModelCoordinatesT<M, autodiff::Structural>& qs) {
  { model.generalized_force(q, q) } -> std::convertible_to<ModelCoordinatesT<M, double>>;
  {
    model.generalized_force(qd, qd)
    } -> std::convertible_to<ModelCoordinatesT<M, autodiff::DualOf<2 * kModelDof<M>>>>;
  {
    model.generalized_force(qs, qs)
    } -> std::convertible_to<ModelCoordinatesT<M, autodiff::Structural>>;
};

}  // namespace escape
