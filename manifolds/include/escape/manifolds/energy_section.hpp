#pragma once
// A Poincare section at fixed initial energy, in any number N of degrees of freedom:
// {q_f = q_f* + d} with 2N - 2 free coordinates x (the other positions, then the momenta
// except p_f, as displacements from the saddle: the order of SectionTrace::free) and the
// remaining momentum p_f closed from the energy, on the branch that moves towards the saddle.
// In 2 DOF the free coordinates are the (u, v) of a SectionPlane (the other position and its
// momentum).
//
// Energy modes:
//   full:      H(z) - H(z*) = h with the full Hamiltonian;
//   quadratic: H2(z - z*) = dz^T Hess H(z*) dz / 2 = h, the paper's choice for the PCR3BP
//              with drag (initial conditions = equilibrium + linear state of given H2).

#include <Eigen/Core>
#include <optional>
#include <string>

#include "escape/core/dynamical_system.hpp"
#include "escape/core/saddle.hpp"
#include "escape/core/section.hpp"

namespace escape {

enum class EnergyMode { kFull, kQuadratic };

std::string to_string(EnergyMode mode);
// "full" or "quadratic"; throws std::invalid_argument naming the valid values.
EnergyMode parse_energy_mode(const std::string& text);

class EnergySection {
 public:
  // Throw std::invalid_argument for h <= 0 or not finite, a fixed coordinate outside [0, N)
  // or a displacement that is not finite. The plane form takes the plane of a section spec of
  // a 2-DOF model (std::invalid_argument for a saddle of another N) and closes the energy on
  // the saddle's fixed-size linearization (two_dof_saddle).
  EnergySection(const DynamicalSystem& system, const Saddle& saddle, int fixed, double displacement,
                double energy, EnergyMode mode);
  EnergySection(const DynamicalSystem& system, const Saddle& saddle, const SectionPlane& plane,
                double energy, EnergyMode mode);

  int fixed() const { return fixed_; }
  double displacement() const { return displacement_; }
  double energy() const { return energy_; }
  EnergyMode mode() const { return mode_; }
  // The plane form's plane; throws std::logic_error for the form built from a fixed coordinate.
  const SectionPlane& plane() const;

  // The energy of a state in this section's mode.
  double energy_of(const Eigen::Ref<const Eigen::VectorXd>& z) const;

  // The state z (not a displacement) with free coordinates x, or nothing where the energy
  // cannot be reached ("energetically forbidden here") or both roots move away from the
  // saddle. Throws std::invalid_argument when x has not 2N - 2 entries or H is not convex in
  // the closed momentum.
  std::optional<Eigen::VectorXd> state(const Eigen::VectorXd& x) const;
  // The plane form: the free coordinates (u, v) of its plane (std::logic_error otherwise).
  std::optional<State> state(double u, double v) const;

 private:
  const DynamicalSystem& system_;
  // One of the two is set: the form for any N has the dynamic linearization, the plane form
  // the fixed-size one, so that its closures keep the 2-DOF arithmetic.
  Linearization linearization_;
  std::optional<TwoDofLinearization> linearization_2dof_;
  std::optional<SectionPlane> plane_;
  int fixed_;
  double displacement_;
  double energy_;
  EnergyMode mode_;
  double saddle_energy_;
};

}  // namespace escape
