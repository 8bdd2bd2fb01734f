// Every model of the catalogue (the built-in ones and the example plugin) against what any
// model must satisfy: defaults in range, its equilibria solve, its automatic derivatives
// agree with finite differences, and the energy balance dH/dt = dH/dp . Q holds (so H is
// conserved exactly where Q vanishes).

#include <gtest/gtest.h>

#include <cmath>

#include "escape/core/equilibrium.hpp"
#include "escape/core/flow.hpp"
#include "escape/core/model_plugin.hpp"
#include "escape/core/model_registry.hpp"

namespace escape {
namespace {

// The length scale of the configuration near an equilibrium z (the arch's states are
// millimetres, the PCR3BP's of order one).
double length_scale(const State& z) {
  return std::max(z.head<2>().cwiseAbs().maxCoeff(), 1e-3);
}

// A state near z where the model can be evaluated: a small step off the equilibrium.
State near(const State& z) {
  return z + 1e-2 * length_scale(z) * State(0.31, -0.17, 0.23, 0.11);
}

TEST(ModelConformance, EveryModelOfTheCatalogue) {
  load_model_plugin(ESCAPE_QUARTIC_PLUGIN);
  ASSERT_GE(model_registry().size(), 5u);
  for (const ModelEntry& entry : model_registry()) {
    SCOPED_TRACE(entry.name);
    const ParameterValues defaults = entry.resolve();
    ASSERT_EQ(defaults.entries().size(), entry.parameters.size());
    for (const ParameterSpec& spec : entry.parameters) {
      if (!spec.is_choice()) {
        EXPECT_NO_THROW(check_parameter(entry.name, spec, defaults.real(spec.name)));
      }
    }
    const auto system = entry.make_system(defaults);
    const auto equilibria = entry.equilibria(defaults);
    ASSERT_FALSE(equilibria.empty());
    for (const NamedEquilibrium& e : equilibria) {
      SCOPED_TRACE(e.name);
      ASSERT_TRUE(e.exists) << e.absent_reason;
      const Equilibrium eq = solve_equilibrium(*system, e.guess);
      EXPECT_LE(eq.summary.final_residual, 1e-11);

      const State z = near(eq.state);
      const State grad = system->hamiltonian_gradient(z);
      const Matrix4 jac = system->vector_field_jacobian(z);
      for (int i = 0; i < kStateDimension; ++i) {
        const double h = 1e-5 * std::max(std::abs(z[i]), length_scale(eq.state));
        State plus = z, minus = z;
        plus[i] += h;
        minus[i] -= h;
        const double dh = (system->hamiltonian(plus) - system->hamiltonian(minus)) / (2 * h);
        EXPECT_NEAR(grad[i], dh, 1e-6 * std::max(1.0, grad.cwiseAbs().maxCoeff())) << i;
        const State df = (system->vector_field(plus) - system->vector_field(minus)) / (2 * h);
        EXPECT_LT((jac.col(i) - df).cwiseAbs().maxCoeff(),
                  1e-5 * std::max(1.0, jac.cwiseAbs().maxCoeff()))
            << i;
      }
      // dH/dt = grad H . f = dH/dp . Q.
      const State f = system->vector_field(z);
      const double power = grad.tail<2>().dot(system->generalized_force(z));
      EXPECT_NEAR(grad.dot(f), power, 1e-12 * std::max(1.0, grad.norm() * f.norm()));
      if (system->is_conservative()) {
        EXPECT_EQ(system->generalized_force(z).cwiseAbs().maxCoeff(), 0.0);
      }
    }
  }
}

}  // namespace
}  // namespace escape
