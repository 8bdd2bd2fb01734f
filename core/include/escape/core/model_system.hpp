#pragma once
// The systems of a model (model.hpp), every derivative by automatic differentiation;
// make_system(model) builds the one to use:
//   - TwoDofModelSystem<M> for a 2-DOF model: a TwoDofSystem, i.e. a DynamicalSystem that also
//     evaluates on 4-vectors, which the fixed-size 2-DOF kernels run on (make_two_dof_system
//     returns it as a TwoDofSystem);
//   - ModelSystem<M> for any other: the DynamicalSystem (dynamical_system.hpp) of any
//     HamiltonianModel, with fixed-size dual numbers of the model's own dimension inside, so
//     that only the interface is dynamic. On a 2-DOF model it evaluates to the same numbers
//     as TwoDofModelSystem, bit for bit.

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "escape/core/autodiff.hpp"
#include "escape/core/dynamical_system.hpp"
#include "escape/core/format.hpp"
#include "escape/core/jet.hpp"
#include "escape/core/model.hpp"
#include "escape/core/symplectic_normal_form.hpp"
#include "escape/core/types.hpp"
#include "escape/core/vector_field_tape.hpp"

namespace escape {

// The model's templates accept the recording scalars (vector_field_tape.hpp).
template <class M>
concept RecordableModel = requires(const M& model, const Vector2T<autodiff::TapeDual>& qd,
                                   const Vector2T<autodiff::TapeVar>& qv) {
  { model.hamiltonian(qd, qd) } -> std::convertible_to<autodiff::TapeDual>;
}
&&(!DeclaresGeneralizedForce<M> || requires(const M& model, const Vector2T<autodiff::TapeVar>& qv) {
  { model.generalized_force(qv, qv) } -> std::convertible_to<Vector2T<autodiff::TapeVar>>;
});

// Whether Q(q, p) vanishes identically for the model's parameters: no force declared, or
// the force evaluated with the state as unknowns (autodiff::Structural) is exactly zero.
// A force that branches on the state, or divides by it, counts as present.
template <class M>
requires TwoDofHamiltonianModel<M> || HamiltonianModel<M>
bool force_vanishes(const M& model) {
  if constexpr (!DeclaresGeneralizedForce<M>) {
    return true;
  } else {
    static_assert(GenericGeneralizedForce<M>,
                  "generalized_force must be a template in the scalar type T (it is evaluated "
                  "with double, autodiff::Dual and autodiff::Structural)");
    using S = autodiff::Structural;
    using Coordinates = ModelCoordinatesT<M, S>;
    const Coordinates q = Coordinates::Constant(S::unknown());
    const Coordinates p = Coordinates::Constant(S::unknown());
    try {
      const Coordinates force = model.generalized_force(q, p);
      for (int i = 0; i < force.size(); ++i) {
        if (!force[i].is_zero()) return false;
      }
      return true;
    } catch (const autodiff::UndecidableComparison&) {
      return false;
    }
  }
}

template <class M>
requires HamiltonianModel<M>
class ModelSystem final : public DynamicalSystem {
 public:
  static constexpr int kDof = kModelDof<M>;
  static constexpr int kDim = 2 * kDof;
  using FixedState = StateOf<kDof>;

  explicit ModelSystem(M model) : model_(std::move(model)), conservative_(force_vanishes(model_)) {}

  const M& model() const { return model_; }
  int degrees_of_freedom() const override { return kDof; }

  double hamiltonian(const Eigen::VectorXd& z) const override {
    check_size(z, "hamiltonian");
    return hamiltonian_of_state()(FixedState(z));
  }
  Eigen::VectorXd hamiltonian_gradient(const Eigen::VectorXd& z) const override {
    check_size(z, "hamiltonian_gradient");
    return autodiff::gradient(hamiltonian_of_state(), FixedState(z));
  }
  Eigen::MatrixXd hamiltonian_hessian(const Eigen::VectorXd& z) const override {
    check_size(z, "hamiltonian_hessian");
    return autodiff::hessian(hamiltonian_of_state(), FixedState(z));
  }
  Eigen::VectorXd generalized_force(const Eigen::VectorXd& z) const override {
    check_size(z, "generalized_force");
    if constexpr (DeclaresGeneralizedForce<M>) {
      return generalized_force_of_state()(FixedState(z));
    } else {
      return Eigen::VectorXd::Zero(kDof);
    }
  }
  Eigen::MatrixXd force_jacobian(const Eigen::VectorXd& z) const override {
    check_size(z, "force_jacobian");
    Eigen::MatrixXd jac = Eigen::MatrixXd::Zero(kDim, kDim);
    if constexpr (DeclaresGeneralizedForce<M>) {
      // Skipping it is exact: conservative_ means Q is identically zero.
      if (!conservative_) {
        jac.bottomRows(kDof) =
            autodiff::jacobian<kDof>(generalized_force_of_state(), FixedState(z));
      }
    }
    return jac;
  }
  bool is_conservative() const override { return conservative_; }
  std::string model_name() const override { return detail::model_name_of<M>(); }

  // The base class's formula on fixed-size vectors: one heap allocation (the result) instead
  // of one per term.
  Eigen::VectorXd vector_field(const Eigen::VectorXd& z) const override {
    check_size(z, "vector_field");
    Eigen::VectorXd f(kDim);
    vector_field_into(z.data(), f.data());
    return f;
  }

  // Flattened, as TwoDofModelSystem's evaluations below: the model's dual and jet arithmetic
  // is the flows' and the collocation's inner loop, and GCC stops inlining it into these
  // functions in large translation units otherwise.
  [[gnu::flatten]] void vector_field_into(const double* z, double* f_out) const override {
    const FixedState x = Eigen::Map<const FixedState>(z);
    const FixedState g = autodiff::gradient(hamiltonian_of_state(), x);
    Eigen::Map<FixedState> f(f_out);
    f.template head<kDof>() = g.template tail<kDof>();
    if constexpr (DeclaresGeneralizedForce<M>) {
      f.template tail<kDof>() = -g.template head<kDof>() +
                                Eigen::Matrix<double, kDof, 1>(generalized_force_of_state()(x));
    } else {
      // + Q = 0 as in the base formula: -0 becomes +0, so both agree bit for bit.
      f.template tail<kDof>() = -g.template head<kDof>() + Eigen::Matrix<double, kDof, 1>::Zero();
    }
  }

  FieldAndJacobian vector_field_with_jacobian(const Eigen::VectorXd& z) const override {
    check_size(z, "vector_field_with_jacobian");
    FieldAndJacobian r{Eigen::VectorXd(kDim), Eigen::MatrixXd(kDim, kDim)};
    vector_field_with_jacobian_into(z.data(), r.f.data(), r.jacobian.data());
    return r;
  }

  [[gnu::flatten]] void vector_field_with_jacobian_into(const double* z, double* f_out,
                                                        double* jacobian_out) const override {
    using JetD = autodiff::JetOf<kDim>;
    Eigen::Map<FixedState> f(f_out);
    Eigen::Map<Eigen::Matrix<double, kDim, kDim>> jacobian(jacobian_out);
    if constexpr (requires(const CoordinatesT<JetD, kDof>& qj) {
                    { model_.hamiltonian(qj, qj) } -> std::convertible_to<JetD>;
                  }) {
      const FixedState x = Eigen::Map<const FixedState>(z);
      const JetD h = hamiltonian_of_state()(autodiff::seed_jet<kDim>(x));
      // J grad H and J Hess H: the rows of J select (p-rows, -q-rows), exactly.
      const auto& g = h.gradient();
      for (int i = 0; i < kDof; ++i) {
        f[i] = g[static_cast<std::size_t>(kDof + i)];
        f[kDof + i] = -g[static_cast<std::size_t>(i)];
      }
      for (int j = 0; j < kDim; ++j) {
        for (int i = 0; i < kDof; ++i) {
          jacobian(i, j) = h.hessian(kDof + i, j);
          jacobian(kDof + i, j) = -h.hessian(i, j);
        }
      }
      if constexpr (DeclaresGeneralizedForce<M>) {
        if (!conservative_) {
          // Q and dQ/dz from one dual pass (its values are the double evaluation's).
          const CoordinatesT<autodiff::DualOf<kDim>, kDof> q =
              generalized_force_of_state()(autodiff::seed<kDim>(x));
          for (int i = 0; i < kDof; ++i) {
            f[kDof + i] += q[i].value();
            jacobian.row(kDof + i) += q[i].derivatives().transpose();
          }
        }
      }
    } else {
      // The base formula (vector_field and vector_field_jacobian), called by name: the base's
      // _into would call back into this class.
      const FieldAndJacobian r = DynamicalSystem::vector_field_with_jacobian(
          Eigen::VectorXd(Eigen::Map<const FixedState>(z)));
      f = r.f;
      jacobian = r.jacobian;
    }
  }

 private:
  auto hamiltonian_of_state() const {
    return [this](const auto& x) {
      using T = typename std::decay_t<decltype(x)>::Scalar;
      return model_.hamiltonian(CoordinatesT<T, kDof>(x.template head<kDof>()),
                                CoordinatesT<T, kDof>(x.template tail<kDof>()));
    };
  }
  auto generalized_force_of_state() const {
    return [this](const auto& x) {
      using T = typename std::decay_t<decltype(x)>::Scalar;
      return CoordinatesT<T, kDof>(
          model_.generalized_force(CoordinatesT<T, kDof>(x.template head<kDof>()),
                                   CoordinatesT<T, kDof>(x.template tail<kDof>())));
    };
  }

  M model_;
  bool conservative_;
};

template <TwoDofHamiltonianModel M>
class TwoDofModelSystem final : public TwoDofSystem {
 public:
  explicit TwoDofModelSystem(M model)
      : model_(std::move(model)), conservative_(force_vanishes(model_)) {}

  const M& model() const { return model_; }

  double hamiltonian(const State& z) const override {
    return model_.hamiltonian(Vector2T<double>(z.head<2>()), Vector2T<double>(z.tail<2>()));
  }
  // Flattened, as field_and_jacobian_into below: the model's dual arithmetic is the flows'
  // inner loop, and GCC stops inlining it in large translation units otherwise.
  [[gnu::flatten]] State hamiltonian_gradient(const State& z) const override {
    return autodiff::gradient(hamiltonian_of_state(), z);
  }
  [[gnu::flatten]] Matrix4 hamiltonian_hessian(const State& z) const override {
    return autodiff::hessian(hamiltonian_of_state(), z);
  }
  Eigen::Vector2d generalized_force(const State& z) const override {
    if constexpr (DeclaresGeneralizedForce<M>) {
      return model_.generalized_force(Vector2T<double>(z.head<2>()), Vector2T<double>(z.tail<2>()));
    } else {
      return Eigen::Vector2d::Zero();
    }
  }
  Matrix4 force_jacobian(const State& z) const override {
    Matrix4 jac = Matrix4::Zero();
    if constexpr (DeclaresGeneralizedForce<M>) {
      // Skipping it is exact: conservative_ means Q is identically zero.
      if (!conservative_) {
        jac.bottomRows<2>() = autodiff::jacobian<2>(generalized_force_of_state(), z);
      }
    }
    return jac;
  }
  bool is_conservative() const override { return conservative_; }
  std::string model_name() const override { return detail::model_name_of<M>(); }

  TwoDofFieldAndJacobian vector_field_with_jacobian(const State& z) const override {
    TwoDofFieldAndJacobian r;
    field_and_jacobian_into(z, r.f.data(), r.jacobian.data());
    return r;
  }

  // The N-DOF flows' right-hand sides on this class's own calls (resolved at compile time:
  // the class is final), with the arithmetic of vector_field and vector_field_with_jacobian.
  void vector_field_into(const double* z, double* f_out) const override {
    const State x = Eigen::Map<const State>(z);
    const State grad = hamiltonian_gradient(x);
    Eigen::Map<State> f(f_out);
    f.head<2>() = grad.tail<2>();
    f.tail<2>() = -grad.head<2>() + generalized_force(x);
  }
  void vector_field_with_jacobian_into(const double* z, double* f_out,
                                       double* jacobian_out) const override {
    field_and_jacobian_into(State(Eigen::Map<const State>(z)), f_out, jacobian_out);
  }

  std::optional<autodiff::VectorFieldTape> vector_field_tape(const State& z) const override {
    if constexpr (RecordableModel<M>) {
      const auto force = [this](const StateT<autodiff::TapeVar>& x) {
        if constexpr (DeclaresGeneralizedForce<M>) {
          return model_.generalized_force(Vector2T<autodiff::TapeVar>(x.template head<2>()),
                                          Vector2T<autodiff::TapeVar>(x.template tail<2>()));
        } else {
          return Vector2T<autodiff::TapeVar>(autodiff::TapeVar(0.0), autodiff::TapeVar(0.0));
        }
      };
      return autodiff::record_vector_field(z, hamiltonian_of_state(), force, !conservative_);
    } else {
      return std::nullopt;
    }
  }

 private:
  // The general interface's hooks on this final class's own calls (resolved at compile time),
  // the same arithmetic as TwoDofSystem's.
  double fixed_hamiltonian(const State& z) const override { return hamiltonian(z); }
  State fixed_hamiltonian_gradient(const State& z) const override {
    return hamiltonian_gradient(z);
  }
  Matrix4 fixed_hamiltonian_hessian(const State& z) const override {
    return hamiltonian_hessian(z);
  }
  Eigen::Vector2d fixed_generalized_force(const State& z) const override {
    return generalized_force(z);
  }
  Matrix4 fixed_force_jacobian(const State& z) const override { return force_jacobian(z); }
  void fixed_vector_field_with_jacobian(const State& z, State* f,
                                        Matrix4* jacobian) const override {
    field_and_jacobian_into(z, f->data(), jacobian->data());
  }

  // f = J grad H + (0, Q) and its Jacobian from one second-order jet of H (and one dual pass
  // of Q), written into the caller's storage: every entry point above shares this arithmetic.
  // Flattened: the model's jet arithmetic is the collocation's and the classifiers' inner loop
  // (measured in lyapunov_benchmark; docs/architecture.md).
  [[gnu::flatten]] void field_and_jacobian_into(const State& z, double* f_out,
                                                double* jacobian_out) const {
    const autodiff::Jet h = hamiltonian_of_state()(autodiff::seed_jet(z));
    Eigen::Map<State> f(f_out);
    Eigen::Map<Matrix4> jacobian(jacobian_out);
    // J grad H and J Hess H: the rows of J select (p-rows, -q-rows), exactly.
    const auto& g = h.gradient();
    f << g[2], g[3], -g[0], -g[1];
    for (int j = 0; j < kStateDimension; ++j) {
      jacobian(0, j) = h.hessian(2, j);
      jacobian(1, j) = h.hessian(3, j);
      jacobian(2, j) = -h.hessian(0, j);
      jacobian(3, j) = -h.hessian(1, j);
    }
    if constexpr (DeclaresGeneralizedForce<M>) {
      if (conservative_) {
        f.tail<2>() += generalized_force(z);
      } else {
        // Q and dQ/dz from one dual pass (its values are the double evaluation's).
        const Vector2T<autodiff::Dual> q = generalized_force_of_state()(autodiff::seed(z));
        for (int i = 0; i < 2; ++i) {
          f[2 + i] += q[i].value();
          jacobian.row(2 + i) += q[i].derivatives().transpose();
        }
      }
    }
  }

  auto hamiltonian_of_state() const {
    return [this](const auto& x) {
      using T = typename std::decay_t<decltype(x)>::Scalar;
      return model_.hamiltonian(Vector2T<T>(x.template head<2>()),
                                Vector2T<T>(x.template tail<2>()));
    };
  }

  auto generalized_force_of_state() const {
    return [this](const auto& x) {
      using T = typename std::decay_t<decltype(x)>::Scalar;
      return model_.generalized_force(Vector2T<T>(x.template head<2>()),
                                      Vector2T<T>(x.template tail<2>()));
    };
  }

  M model_;
  bool conservative_;
};

template <TwoDofHamiltonianModel M>
std::unique_ptr<TwoDofSystem> make_two_dof_system(M model) {
  return std::make_unique<TwoDofModelSystem<M>>(std::move(model));
}

// The system of any model: a 2-DOF model's on its fixed-size evaluations (TwoDofModelSystem,
// which the kernels written on a state space run on 4-vectors), any other's on dynamic ones.
template <class M>
requires HamiltonianModel<M> std::unique_ptr<DynamicalSystem> make_system(M model) {
  if constexpr (TwoDofHamiltonianModel<M>) {
    return std::make_unique<TwoDofModelSystem<M>>(std::move(model));
  } else {
    return std::make_unique<ModelSystem<M>>(std::move(model));
  }
}

}  // namespace escape
