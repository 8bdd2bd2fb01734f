#pragma once
// Everything the transition algorithms need to know about one saddle: the equilibrium,
// its linearization and its normal form, computed in one call.

#include "escape/core/dynamical_system.hpp"
#include "escape/core/equilibrium.hpp"
#include "escape/core/linearization.hpp"
#include "escape/core/normal_form.hpp"
#include "escape/core/symplectic_normal_form.hpp"

namespace escape {

struct TwoDofSaddle {
  TwoDofEquilibrium equilibrium;
  TwoDofLinearization linearization;
  SaddleNormalForm normal_form;

  const State& state() const { return equilibrium.state; }
};

// Solve for the equilibrium from `guess`, linearize and compute the normal form.
// Throws EquilibriumError or SpectrumError as the steps do.
TwoDofSaddle analyze_saddle(const TwoDofSystem& system, const State& guess,
                            const EquilibriumOptions& equilibrium_options = {},
                            const NormalFormOptions& normal_form_options = {});

// The same in N degrees of freedom, with the N-DOF symplectic normal form.
struct Saddle {
  Equilibrium equilibrium;
  Linearization linearization;
  SymplecticNormalForm normal_form;

  const Eigen::VectorXd& state() const { return equilibrium.state; }
  int degrees_of_freedom() const { return static_cast<int>(equilibrium.state.size()) / 2; }
};
Saddle analyze_saddle(const DynamicalSystem& system, const Eigen::VectorXd& guess,
                      const EquilibriumOptions& equilibrium_options = {},
                      const SymplecticNormalFormOptions& normal_form_options = {});

// The fixed-size form of a 2-DOF saddle, for the 2-DOF kernels: its equilibrium and
// linearization copied, the 2-DOF normal form computed with the options of its normal form
// (what analyze_saddle of a TwoDofSystem gives from the same system and guess, bit for bit).
// Throws std::invalid_argument for N != 2, and SpectrumError as compute_normal_form does.
TwoDofSaddle two_dof_saddle(const Saddle& saddle);

}  // namespace escape
