// Every model of the catalogue (the built-in ones, the example plugin and the plugin of every
// elementary function, tests/plugins/elementary_saddle.cpp) against what any
// model must satisfy: defaults in range, its equilibria solve, its automatic derivatives
// agree with finite differences, and the energy balance dH/dt = dH/dp . Q holds (so H is
// conserved exactly where Q vanishes).

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "escape/core/equilibrium.hpp"
#include "escape/core/flow.hpp"
#include "escape/core/model_plugin.hpp"
#include "escape/core/model_registry.hpp"
#include "escape/core/model_system.hpp"
#include "escape/core/models/arch.hpp"
#include "escape/core/models/ball_on_surface.hpp"
#include "escape/core/models/pcr3bp.hpp"
#include "escape/core/models/ship.hpp"

namespace escape {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// The length scale of the configuration near an equilibrium z (the arch's states are
// millimetres, the PCR3BP's of order one).
double length_scale(const VectorXd& z) {
  return std::max(z.head(z.size() / 2).cwiseAbs().maxCoeff(), 1e-3);
}

// A state near z where the model can be evaluated: a small step off the equilibrium.
VectorXd near(const VectorXd& z) {
  const double steps[] = {0.31, -0.17, 0.23, 0.11, -0.29, 0.13, 0.19, -0.07};
  VectorXd dz(z.size());
  for (Eigen::Index i = 0; i < z.size(); ++i) dz[i] = steps[i % 8] * (1.0 + 0.1 * (i / 8));
  return z + 1e-2 * length_scale(z) * dz;
}

// Every model, of any number of degrees of freedom, through the N-DOF layer.
TEST(ModelConformance, EveryModelOfTheCatalogue) {
  load_model_plugin(ESCAPE_QUARTIC_PLUGIN);
  load_model_plugin(ESCAPE_ELEMENTARY_PLUGIN);
  ASSERT_GE(model_registry().size(), 8u);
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
    const int n = entry.degrees_of_freedom;
    ASSERT_EQ(system->degrees_of_freedom(), n);
    const auto equilibria = entry.equilibria(defaults);
    ASSERT_FALSE(equilibria.empty());
    for (const NamedEquilibrium& e : equilibria) {
      SCOPED_TRACE(e.name);
      ASSERT_TRUE(e.exists) << e.absent_reason;
      ASSERT_EQ(e.guess.size(), 2 * n);
      const Equilibrium eq = solve_equilibrium(*system, e.guess);
      EXPECT_LE(eq.summary.final_residual, 1e-11);

      const VectorXd z = near(eq.state);
      const VectorXd grad = system->hamiltonian_gradient(z);
      const MatrixXd jac = system->vector_field_jacobian(z);
      for (int i = 0; i < 2 * n; ++i) {
        const double h = 1e-5 * std::max(std::abs(z[i]), length_scale(eq.state));
        VectorXd plus = z, minus = z;
        plus[i] += h;
        minus[i] -= h;
        const double dh = (system->hamiltonian(plus) - system->hamiltonian(minus)) / (2 * h);
        EXPECT_NEAR(grad[i], dh, 1e-6 * std::max(1.0, grad.cwiseAbs().maxCoeff())) << i;
        const VectorXd df = (system->vector_field(plus) - system->vector_field(minus)) / (2 * h);
        EXPECT_LT((jac.col(i) - df).cwiseAbs().maxCoeff(),
                  1e-5 * std::max(1.0, jac.cwiseAbs().maxCoeff()))
            << i;
      }
      // dH/dt = grad H . f = dH/dp . Q.
      const VectorXd f = system->vector_field(z);
      const double power = grad.tail(n).dot(system->generalized_force(z));
      EXPECT_NEAR(grad.dot(f), power, 1e-12 * std::max(1.0, grad.norm() * f.norm()));
      if (system->is_conservative()) {
        EXPECT_EQ(system->generalized_force(z).cwiseAbs().maxCoeff(), 0.0);
      }
    }
  }
}

// A 2-DOF model evaluates to the same numbers on its fixed-size system (TwoDofModelSystem,
// what make_system builds for it) and on the dynamic ModelSystem: both run the same templates
// with the same dual numbers, so they agree bit for bit.
template <DescribedModel M>
int expect_both_evaluations_agree(const std::map<std::string, std::string>& overrides) {
  const ModelEntry entry = make_model_entry<M>();
  SCOPED_TRACE(entry.name);
  const ParameterValues values = entry.resolve(overrides);
  const M model{description_of<M>().parameters.from(entry.name, values)};
  const TwoDofModelSystem<M> fixed(model);
  const ModelSystem<M> dynamic(model);
  EXPECT_EQ(fixed.is_conservative(), dynamic.is_conservative());
  int checked = 0;
  for (const NamedEquilibrium& e : entry.equilibria(values)) {
    if (!e.exists) continue;
    SCOPED_TRACE(e.name);
    const TwoDofEquilibrium a = solve_equilibrium(fixed, State(e.guess));
    const Equilibrium b = solve_equilibrium(dynamic, e.guess);
    EXPECT_EQ(VectorXd(a.state), b.state);
    const State z = near(VectorXd(a.state));
    const VectorXd zn = z;
    EXPECT_EQ(fixed.hamiltonian(z), dynamic.hamiltonian(zn));
    EXPECT_EQ(VectorXd(fixed.hamiltonian_gradient(z)), dynamic.hamiltonian_gradient(zn));
    EXPECT_EQ(MatrixXd(fixed.hamiltonian_hessian(z)), dynamic.hamiltonian_hessian(zn));
    EXPECT_EQ(VectorXd(fixed.generalized_force(z)), dynamic.generalized_force(zn));
    EXPECT_EQ(MatrixXd(fixed.force_jacobian(z)), dynamic.force_jacobian(zn));
    EXPECT_EQ(VectorXd(fixed.vector_field(z)), dynamic.vector_field(zn));
    const TwoDofFieldAndJacobian fj = fixed.vector_field_with_jacobian(z);
    const FieldAndJacobian fjn = dynamic.vector_field_with_jacobian(zn);
    EXPECT_EQ(VectorXd(fj.f), fjn.f);
    EXPECT_EQ(MatrixXd(fj.jacobian), fjn.jacobian);
    ++checked;
  }
  return checked;
}

TEST(ModelConformance, TwoDofModelsEvaluateBitForBitOnBothSystems) {
  int checked = expect_both_evaluations_agree<BallOnSurface>({});
  checked += expect_both_evaluations_agree<BallOnSurface>({{"omega", "1"}, {"c_d", "0.5"}});
  checked += expect_both_evaluations_agree<Pcr3bp>({});
  checked += expect_both_evaluations_agree<Pcr3bp>({{"drag", "external"}, {"c_h", "1e-4"}});
  checked += expect_both_evaluations_agree<ShallowArch>({});
  checked += expect_both_evaluations_agree<ShipRollPitch>({});
  EXPECT_GE(checked, 15);
}

// make_system builds a 2-DOF model's fixed-size system (the kernels written on a state space
// run it on 4-vectors), any other model's dynamic one; make_two_dof_system refuses N != 2.
TEST(ModelConformance, MakeSystemGivesATwoDofModelItsFixedSizeSystem) {
  load_model_plugin(ESCAPE_QUARTIC_PLUGIN);
  load_model_plugin(ESCAPE_ELEMENTARY_PLUGIN);
  int two_dof = 0;
  for (const ModelEntry& entry : model_registry()) {
    SCOPED_TRACE(entry.name);
    const auto system = entry.make_system(entry.resolve());
    EXPECT_EQ(system->degrees_of_freedom(), entry.degrees_of_freedom);
    const bool fixed = dynamic_cast<const TwoDofSystem*>(system.get()) != nullptr;
    EXPECT_EQ(fixed, entry.degrees_of_freedom == 2);
    if (entry.degrees_of_freedom != 2) {
      EXPECT_THROW(entry.make_two_dof_system(entry.resolve()), std::invalid_argument);
    } else {
      ++two_dof;
    }
  }
  EXPECT_GE(two_dof, 6);
  EXPECT_NE(dynamic_cast<const TwoDofSystem*>(make_system(BallOnSurface()).get()), nullptr);
}

// The one-pass field and Jacobian (second-order Jet) of the N-DOF layer agree with the
// separate dual-number evaluations, with and without damping.
TEST(ModelConformance, TheNDofFieldAndJacobianAgreeWithTheSeparateEvaluations) {
  const std::vector<std::pair<std::string, std::map<std::string, std::string>>> cases = {
      {"cr3bp", {}},
      {"cr3bp", {{"drag", "internal"}, {"c_h", "0.01"}}},
      {"cr3bp", {{"drag", "external"}, {"c_h", "0.01"}}},
      {"rotating_saddle", {{"c", "0.1"}}},
      {"rotating_saddle", {{"c", "0.1"}, {"damping", "external"}}},
      {"pcr3bp", {{"drag", "external"}, {"c_h", "0.01"}}}};
  for (const auto& [name, overrides] : cases) {
    const ModelEntry& entry = find_model(name);
    const ParameterValues values = entry.resolve(overrides);
    const auto system = entry.make_system(values);
    const NamedEquilibrium e = entry.equilibria(values).front();
    VectorXd z = e.guess;
    for (Eigen::Index i = 0; i < z.size(); ++i) z[i] += 0.01 * static_cast<double>(i + 1);
    const FieldAndJacobian fj = system->vector_field_with_jacobian(z);
    const VectorXd f = system->vector_field(z);
    const MatrixXd jacobian = system->vector_field_jacobian(z);
    EXPECT_LT((fj.f - f).norm(), 1e-14 * f.norm()) << name;
    EXPECT_LT((fj.jacobian - jacobian).norm(), 1e-13 * jacobian.norm()) << name;
  }
}

TEST(ModelConformance, TheNDofLayerRefusesStatesOfAnotherSize) {
  const ModelEntry& entry = find_model("cr3bp");
  const auto system = entry.make_system(entry.resolve());
  try {
    system->hamiltonian(VectorXd::Zero(4));
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("3 degrees of freedom has 6 components, got 4"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(solve_equilibrium(*system, VectorXd::Zero(4)), std::invalid_argument);
  try {
    entry.make_two_dof_system(entry.resolve());
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cr3bp has 3 degrees of freedom"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace escape
