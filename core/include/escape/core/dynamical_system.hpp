#pragma once
// The run-time interface every algorithm works with, so that algorithms never depend on a
// particular model type:
//   - DynamicalSystemN: a system of any number N >= 2 of degrees of freedom, on states
//     z = (q1, .., qN, p1, .., pN) of size 2N held in Eigen::VectorXd (ModelSystemN<M>,
//     dynamical_system_n.hpp, builds it from any model);
//   - DynamicalSystem: a system of 2 degrees of freedom with a fixed-size interface on
//     4-vectors as well (ModelSystem<M> builds it from a HamiltonianModel, all derivatives by
//     automatic differentiation). It is a DynamicalSystemN: every N-DOF method runs on it, the
//     N-DOF calls going through its fixed-size ones (the same numbers).

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "escape/core/autodiff.hpp"
#include "escape/core/model.hpp"
#include "escape/core/types.hpp"
#include "escape/core/vector_field_tape.hpp"

namespace escape {

class DynamicalSystem;

// The rate dH/dt = dH/dp . Q at which the non-conservative force changes the energy, with the
// sizes |dH/dp| and |Q| that scale its round-off.
struct EnergyRate {
  double rate = 0.0;
  double velocity_norm = 0.0;
  double force_norm = 0.0;
};

// f(z) and df/dz together (the variational equations need both at every step).
struct FieldAndJacobianN {
  Eigen::VectorXd f;
  Eigen::MatrixXd jacobian;
};

class DynamicalSystemN {
 public:
  virtual ~DynamicalSystemN() = default;

  virtual int degrees_of_freedom() const = 0;
  int state_dimension() const { return 2 * degrees_of_freedom(); }

  // Each throws std::invalid_argument for a state whose size is not 2N.
  virtual double hamiltonian(const Eigen::VectorXd& z) const = 0;
  virtual Eigen::VectorXd hamiltonian_gradient(const Eigen::VectorXd& z) const = 0;
  virtual Eigen::MatrixXd hamiltonian_hessian(const Eigen::VectorXd& z) const = 0;
  virtual Eigen::VectorXd generalized_force(const Eigen::VectorXd& z) const = 0;
  // d(0, Q)/dz, 2N x 2N.
  virtual Eigen::MatrixXd force_jacobian(const Eigen::VectorXd& z) const = 0;
  // Q vanishes identically for this system's parameters (force_vanishes).
  virtual bool is_conservative() const = 0;
  // The name of the model the system runs, for messages; empty when it runs none.
  virtual std::string model_name() const { return {}; }

  // f(z) = J grad H(z) + (0, Q(z)).
  virtual Eigen::VectorXd vector_field(const Eigen::VectorXd& z) const;
  // df/dz = J Hess H(z) + dQ/dz.
  Eigen::MatrixXd vector_field_jacobian(const Eigen::VectorXd& z) const;
  // Both at once; ModelSystemN evaluates H once in the second-order Jet for it.
  virtual FieldAndJacobianN vector_field_with_jacobian(const Eigen::VectorXd& z) const;
  // dH/dt of the force at z (an event function of the escape classifier, evaluated at every
  // step): the default from hamiltonian_gradient and generalized_force; a 2-DOF system's
  // without allocating.
  virtual EnergyRate energy_rate(const Eigen::VectorXd& z) const;

  // The same into caller's storage, for the flows' inner loop: z and f of 2N entries, the
  // Jacobian 2N x 2N column-major. ModelSystemN writes them without allocating; the defaults
  // copy the results above. Nothing is checked (the callers own the sizes).
  virtual void vector_field_into(const double* z, double* f) const;
  virtual void vector_field_with_jacobian_into(const double* z, double* f, double* jacobian) const;

 protected:
  // Throws std::invalid_argument naming `what` unless z has 2N components.
  void check_size(const Eigen::VectorXd& z, const char* what) const;
};

namespace detail {

// The N-DOF interface of a 2-DOF system on its fixed-size one. The fixed-size calls are
// reached through these hooks, named apart, so that DynamicalSystem's own overloads on
// 4-vectors hide the dynamic ones (a call with a vector expression stays unambiguous).
class TwoDofAsNDof : public DynamicalSystemN {
 public:
  int degrees_of_freedom() const final { return 2; }
  double hamiltonian(const Eigen::VectorXd& z) const final;
  Eigen::VectorXd hamiltonian_gradient(const Eigen::VectorXd& z) const final;
  Eigen::MatrixXd hamiltonian_hessian(const Eigen::VectorXd& z) const final;
  Eigen::VectorXd generalized_force(const Eigen::VectorXd& z) const final;
  Eigen::MatrixXd force_jacobian(const Eigen::VectorXd& z) const final;
  Eigen::VectorXd vector_field(const Eigen::VectorXd& z) const final;
  FieldAndJacobianN vector_field_with_jacobian(const Eigen::VectorXd& z) const final;
  EnergyRate energy_rate(const Eigen::VectorXd& z) const final;
  // ModelSystem overrides these two with its own fixed-size calls (the flows' inner loop).
  void vector_field_into(const double* z, double* f) const override;
  void vector_field_with_jacobian_into(const double* z, double* f, double* jacobian) const override;

 private:
  friend class escape::DynamicalSystem;
  virtual double fixed_hamiltonian(const State& z) const = 0;
  virtual State fixed_hamiltonian_gradient(const State& z) const = 0;
  virtual Matrix4 fixed_hamiltonian_hessian(const State& z) const = 0;
  virtual Eigen::Vector2d fixed_generalized_force(const State& z) const = 0;
  virtual Matrix4 fixed_force_jacobian(const State& z) const = 0;
  virtual State fixed_vector_field(const State& z) const = 0;
  virtual void fixed_vector_field_with_jacobian(const State& z, State* f,
                                                Matrix4* jacobian) const = 0;
};

}  // namespace detail

// The vector field and its Jacobian at one state.
struct FieldAndJacobian {
  State f = State::Zero();
  Matrix4 jacobian = Matrix4::Zero();
};

class DynamicalSystem : public detail::TwoDofAsNDof {
 public:
  virtual double hamiltonian(const State& z) const = 0;
  virtual State hamiltonian_gradient(const State& z) const = 0;
  virtual Matrix4 hamiltonian_hessian(const State& z) const = 0;
  virtual Eigen::Vector2d generalized_force(const State& z) const = 0;
  // d(0, Q)/dz: the 4x4 Jacobian of the non-conservative part of the vector field.
  virtual Matrix4 force_jacobian(const State& z) const = 0;
  // is_conservative() and model_name() as in DynamicalSystemN (ModelSystem derives the first
  // from the model's Q, so the flow conserves H).

  // f(z) = J grad H(z) + (0, Q(z)).
  State vector_field(const State& z) const;
  // df/dz = J Hess H(z) + dQ/dz.
  Matrix4 vector_field_jacobian(const State& z) const;
  // Both at once, for the right-hand side of the variational equations: f as vector_field(z)
  // (the same operations; bit for bit on the library's models), the Jacobian as
  // vector_field_jacobian(z) to round-off (a ModelSystem gets grad H and Hess H from one
  // second-order Jet pass instead of a dual and a nested-dual pass).
  virtual FieldAndJacobian vector_field_with_jacobian(const State& z) const;
  // The vector field recorded at z as a tape of elementary operations, for Taylor arithmetic
  // (vector_field_tape.hpp); std::nullopt where the system cannot be recorded.
  virtual std::optional<autodiff::VectorFieldTape> vector_field_tape(const State& z) const;

 private:
  double fixed_hamiltonian(const State& z) const final { return hamiltonian(z); }
  State fixed_hamiltonian_gradient(const State& z) const final { return hamiltonian_gradient(z); }
  Matrix4 fixed_hamiltonian_hessian(const State& z) const final { return hamiltonian_hessian(z); }
  Eigen::Vector2d fixed_generalized_force(const State& z) const final {
    return generalized_force(z);
  }
  Matrix4 fixed_force_jacobian(const State& z) const final { return force_jacobian(z); }
  State fixed_vector_field(const State& z) const final { return vector_field(z); }
  void fixed_vector_field_with_jacobian(const State& z, State* f, Matrix4* jacobian) const final {
    const FieldAndJacobian r = vector_field_with_jacobian(z);
    *f = r.f;
    *jacobian = r.jacobian;
  }
};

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
requires HamiltonianModel<M> || HamiltonianModelN<M>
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

template <HamiltonianModel M>
class ModelSystem final : public DynamicalSystem {
 public:
  explicit ModelSystem(M model) : model_(std::move(model)), conservative_(force_vanishes(model_)) {}

  const M& model() const { return model_; }

  double hamiltonian(const State& z) const override {
    return model_.hamiltonian(Vector2T<double>(z.head<2>()), Vector2T<double>(z.tail<2>()));
  }
  State hamiltonian_gradient(const State& z) const override {
    return autodiff::gradient(hamiltonian_of_state(), z);
  }
  Matrix4 hamiltonian_hessian(const State& z) const override {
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

  FieldAndJacobian vector_field_with_jacobian(const State& z) const override {
    const autodiff::Jet h = hamiltonian_of_state()(autodiff::seed_jet(z));
    FieldAndJacobian r;
    // J grad H and J Hess H: the rows of J select (p-rows, -q-rows), exactly.
    const auto& g = h.gradient();
    r.f << g[2], g[3], -g[0], -g[1];
    for (int j = 0; j < kStateDimension; ++j) {
      r.jacobian(0, j) = h.hessian(2, j);
      r.jacobian(1, j) = h.hessian(3, j);
      r.jacobian(2, j) = -h.hessian(0, j);
      r.jacobian(3, j) = -h.hessian(1, j);
    }
    if constexpr (DeclaresGeneralizedForce<M>) {
      if (conservative_) {
        r.f.tail<2>() += generalized_force(z);
      } else {
        // Q and dQ/dz from one dual pass (its values are the double evaluation's).
        const Vector2T<autodiff::Dual> q = generalized_force_of_state()(autodiff::seed(z));
        for (int i = 0; i < 2; ++i) {
          r.f[2 + i] += q[i].value();
          r.jacobian.row(2 + i) += q[i].derivatives().transpose();
        }
      }
    }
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
    const FieldAndJacobian r = vector_field_with_jacobian(State(Eigen::Map<const State>(z)));
    Eigen::Map<State> f(f_out);
    Eigen::Map<Matrix4> jacobian(jacobian_out);
    f = r.f;
    jacobian = r.jacobian;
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

template <HamiltonianModel M>
std::unique_ptr<DynamicalSystem> make_system(M model) {
  return std::make_unique<ModelSystem<M>>(std::move(model));
}

}  // namespace escape
