#include "escape/core/equilibrium.hpp"

#include <gtest/gtest.h>

#include "escape/core/errors.hpp"
#include "escape/core/model_system.hpp"
#include "test_support.hpp"

namespace escape {
namespace {

// A particle pushed by a constant force: H = |p|^2 / 2 + x. It has no equilibrium.
struct ConstantForce {
  template <class T>
  T hamiltonian(const Vector2T<T>& q, const Vector2T<T>& p) const {
    return 0.5 * p.dot(p) + q[0];
  }
};

TEST(TwoDofEquilibrium, FindsTheSaddleFromADistantGuessAndReports) {
  const auto system = make_two_dof_system(BallOnSurface(testing::ball(1.0, 0.2)));
  const TwoDofEquilibrium eq = solve_equilibrium(*system, State(0.05, -0.03, 0.2, -0.1));
  EXPECT_TRUE(eq.summary.converged);
  EXPECT_LT(eq.state.norm(), 1e-12);
  EXPECT_LE(eq.summary.final_residual, 1e-11);
  EXPECT_GT(eq.summary.initial_residual, 0.1);
  EXPECT_GE(eq.summary.iterations, 1);
  EXPECT_FALSE(eq.summary.termination.empty());
  EXPECT_NE(eq.summary.BriefReport().find("converged"), std::string::npos);
}

TEST(TwoDofEquilibrium, NoEquilibriumIsAnExceptionWithTheSummary) {
  const auto system = make_two_dof_system(ConstantForce{});
  try {
    solve_equilibrium(*system, State(0.1, 0.2, 0.3, 0.4));
    FAIL() << "expected EquilibriumError";
  } catch (const EquilibriumError& e) {
    EXPECT_NE(std::string(e.what()).find("NOT converged"), std::string::npos) << e.what();
  }
}

TEST(TwoDofEquilibrium, BadInputIsRejected) {
  const auto system = make_two_dof_system(BallOnSurface());
  EquilibriumOptions options;
  options.max_iterations = 0;
  EXPECT_THROW(solve_equilibrium(*system, State::Zero(), options), std::invalid_argument);
  EXPECT_THROW(solve_equilibrium(*system, State::Constant(std::nan(""))), std::invalid_argument);
}

}  // namespace
}  // namespace escape
