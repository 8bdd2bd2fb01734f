#pragma once
// ModelSystemN<M>: the DynamicalSystemN (dynamical_system.hpp) of any HamiltonianModelN,
// 2-DOF models included, with fixed-size dual numbers of the model's own dimension inside, so
// only the interface is dynamic.

#include <Eigen/Core>
#include <memory>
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

namespace escape {

template <class M>
requires HamiltonianModelN<M>
class ModelSystemN final : public DynamicalSystemN {
 public:
  static constexpr int kDof = kModelDof<M>;
  static constexpr int kDim = 2 * kDof;
  using FixedState = StateOf<kDof>;

  explicit ModelSystemN(M model)
      : model_(std::move(model)), conservative_(force_vanishes(model_)) {}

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

  void vector_field_into(const double* z, double* f_out) const override {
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

  FieldAndJacobianN vector_field_with_jacobian(const Eigen::VectorXd& z) const override {
    check_size(z, "vector_field_with_jacobian");
    FieldAndJacobianN r{Eigen::VectorXd(kDim), Eigen::MatrixXd(kDim, kDim)};
    vector_field_with_jacobian_into(z.data(), r.f.data(), r.jacobian.data());
    return r;
  }

  void vector_field_with_jacobian_into(const double* z, double* f_out,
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
      const FieldAndJacobianN r = DynamicalSystemN::vector_field_with_jacobian(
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

template <class M>
requires HamiltonianModelN<M> std::unique_ptr<DynamicalSystemN> make_system_n(M model) {
  return std::make_unique<ModelSystemN<M>>(std::move(model));
}

}  // namespace escape
