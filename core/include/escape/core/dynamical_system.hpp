#pragma once
// The run-time interface every algorithm works with, so that algorithms never depend on a
// particular model type:
//   - DynamicalSystem: a system of any number N >= 2 of degrees of freedom, on states
//     z = (q1, .., qN, p1, .., pN) of size 2N held in Eigen::VectorXd (make_system,
//     model_system.hpp, builds it from any model);
//   - TwoDofSystem: a system of 2 degrees of freedom with a fixed-size interface on 4-vectors
//     as well, for the fixed-size 2-DOF kernels (make_system builds one for every 2-DOF
//     model). It is a DynamicalSystem: every general method runs on it, the general calls
//     going through its fixed-size ones (the same numbers), and the kernels written once for
//     every N take its fixed-size path where they find it.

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

class TwoDofSystem;

// The rate dH/dt = dH/dp . Q at which the non-conservative force changes the energy, with the
// sizes |dH/dp| and |Q| that scale its round-off.
struct EnergyRate {
  double rate = 0.0;
  double velocity_norm = 0.0;
  double force_norm = 0.0;
};

// f(z) and df/dz together (the variational equations need both at every step).
struct FieldAndJacobian {
  Eigen::VectorXd f;
  Eigen::MatrixXd jacobian;
};

class DynamicalSystem {
 public:
  virtual ~DynamicalSystem() = default;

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
  // Both at once; ModelSystem evaluates H once in the second-order Jet for it.
  virtual FieldAndJacobian vector_field_with_jacobian(const Eigen::VectorXd& z) const;
  // dH/dt of the force at z (an event function of the escape classifier, evaluated at every
  // step): the default from hamiltonian_gradient and generalized_force; a 2-DOF system's
  // without allocating.
  virtual EnergyRate energy_rate(const Eigen::VectorXd& z) const;

  // The same into caller's storage, for the flows' inner loop: z and f of 2N entries, the
  // Jacobian 2N x 2N column-major. ModelSystem writes them without allocating; the defaults
  // copy the results above. Nothing is checked (the callers own the sizes).
  virtual void vector_field_into(const double* z, double* f) const;
  virtual void vector_field_with_jacobian_into(const double* z, double* f, double* jacobian) const;

 protected:
  // Throws std::invalid_argument naming `what` unless z has 2N components.
  void check_size(const Eigen::VectorXd& z, const char* what) const;
};

namespace detail {

// The N-DOF interface of a 2-DOF system on its fixed-size one. The fixed-size calls are
// reached through these hooks, named apart, so that TwoDofSystem's own overloads on
// 4-vectors hide the dynamic ones (a call with a vector expression stays unambiguous).
class TwoDofAsGeneral : public DynamicalSystem {
 public:
  int degrees_of_freedom() const final { return 2; }
  double hamiltonian(const Eigen::VectorXd& z) const final;
  Eigen::VectorXd hamiltonian_gradient(const Eigen::VectorXd& z) const final;
  Eigen::MatrixXd hamiltonian_hessian(const Eigen::VectorXd& z) const final;
  Eigen::VectorXd generalized_force(const Eigen::VectorXd& z) const final;
  Eigen::MatrixXd force_jacobian(const Eigen::VectorXd& z) const final;
  Eigen::VectorXd vector_field(const Eigen::VectorXd& z) const final;
  FieldAndJacobian vector_field_with_jacobian(const Eigen::VectorXd& z) const final;
  EnergyRate energy_rate(const Eigen::VectorXd& z) const final;
  // TwoDofModelSystem overrides these two with its own fixed-size calls (the flows' inner loop).
  void vector_field_into(const double* z, double* f) const override;
  void vector_field_with_jacobian_into(const double* z, double* f, double* jacobian) const override;

 private:
  friend class escape::TwoDofSystem;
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
struct TwoDofFieldAndJacobian {
  State f = State::Zero();
  Matrix4 jacobian = Matrix4::Zero();
};

class TwoDofSystem : public detail::TwoDofAsGeneral {
 public:
  virtual double hamiltonian(const State& z) const = 0;
  virtual State hamiltonian_gradient(const State& z) const = 0;
  virtual Matrix4 hamiltonian_hessian(const State& z) const = 0;
  virtual Eigen::Vector2d generalized_force(const State& z) const = 0;
  // d(0, Q)/dz: the 4x4 Jacobian of the non-conservative part of the vector field.
  virtual Matrix4 force_jacobian(const State& z) const = 0;
  // is_conservative() and model_name() as in DynamicalSystem (TwoDofModelSystem derives the first
  // from the model's Q, so the flow conserves H).

  // f(z) = J grad H(z) + (0, Q(z)).
  State vector_field(const State& z) const;
  // df/dz = J Hess H(z) + dQ/dz.
  Matrix4 vector_field_jacobian(const State& z) const;
  // Both at once, for the right-hand side of the variational equations: f as vector_field(z)
  // (the same operations; bit for bit on the library's models), the Jacobian as
  // vector_field_jacobian(z) to round-off (a TwoDofModelSystem gets grad H and Hess H from one
  // second-order Jet pass instead of a dual and a nested-dual pass).
  virtual TwoDofFieldAndJacobian vector_field_with_jacobian(const State& z) const;
  // The vector field recorded at z as a tape of elementary operations, for Taylor arithmetic
  // (vector_field_tape.hpp); std::nullopt where the system cannot be recorded.
  virtual std::optional<autodiff::VectorFieldTape> vector_field_tape(const State& z) const;

 private:
  // A final system class overrides these with its own calls (TwoDofModelSystem), so that a
  // general call costs one virtual dispatch less.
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
  State fixed_vector_field(const State& z) const override { return vector_field(z); }
  void fixed_vector_field_with_jacobian(const State& z, State* f,
                                        Matrix4* jacobian) const override {
    const TwoDofFieldAndJacobian r = vector_field_with_jacobian(z);
    *f = r.f;
    *jacobian = r.jacobian;
  }
};

}  // namespace escape
