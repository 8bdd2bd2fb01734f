#include "escape/core/saddle.hpp"

#include <stdexcept>
#include <string>

#include "escape/core/format.hpp"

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

TwoDofSaddle two_dof_saddle(const Saddle& saddle) {
  if (saddle.degrees_of_freedom() != kDegreesOfFreedom) {
    throw std::invalid_argument("two_dof_saddle: the saddle has " +
                                format_number(saddle.degrees_of_freedom()) +
                                " degrees of freedom; the fixed-size form needs 2");
  }
  TwoDofSaddle two;
  two.equilibrium.state = saddle.equilibrium.state;
  two.equilibrium.summary = saddle.equilibrium.summary;
  const Linearization& lin = saddle.linearization;
  two.linearization.equilibrium = lin.equilibrium;
  two.linearization.hessian = lin.hessian;
  two.linearization.M = lin.M;
  two.linearization.D = lin.D;
  two.linearization.A = lin.A;
  two.linearization.hamiltonian_defect = lin.hamiltonian_defect;
  const SymplecticNormalFormOptions& o = saddle.normal_form.options;
  NormalFormOptions options;
  options.neck_coordinate = o.neck_coordinate;
  options.spectrum_tolerance = o.spectrum_tolerance;
  options.coupling_tolerance = o.coupling_tolerance;
  two.normal_form = compute_normal_form(two.linearization, options);
  return two;
}

}  // namespace escape
