#include "escape/core/saddle.hpp"

namespace escape {

TwoDofSaddle analyze_saddle(const TwoDofSystem& system, const State& guess,
                            const EquilibriumOptions& equilibrium_options,
                            const NormalFormOptions& normal_form_options) {
  TwoDofSaddle saddle;
  saddle.equilibrium = solve_equilibrium(system, guess, equilibrium_options);
  saddle.linearization = linearize(system, saddle.equilibrium.state);
  saddle.normal_form = compute_normal_form(saddle.linearization, normal_form_options);
  return saddle;
}

Saddle analyze_saddle(const DynamicalSystem& system, const Eigen::VectorXd& guess,
                      const EquilibriumOptions& equilibrium_options,
                      const SymplecticNormalFormOptions& normal_form_options) {
  Saddle saddle;
  saddle.equilibrium = solve_equilibrium(system, guess, equilibrium_options);
  saddle.linearization = linearize(system, saddle.equilibrium.state);
  saddle.normal_form =
      symplectic_normal_form(saddle.linearization.M, saddle.linearization.D, normal_form_options);
  return saddle;
}

}  // namespace escape
