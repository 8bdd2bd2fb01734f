// Models that cannot be evaluated everywhere (tests/plugins/misbehaving_models.hpp) through
// the equilibrium solver and the linearization: the messages name the model, what was not
// finite and where, an exception of the model keeps its own text, and Ceres prints nothing.

#include "escape/core/model_evaluation.hpp"

#include <glog/logging.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>

#include "escape/core/ceres_logging.hpp"
#include "escape/core/equilibrium.hpp"
#include "escape/core/errors.hpp"
#include "escape/core/linearization.hpp"
#include "escape/core/model_system.hpp"
#include "misbehaving_models.hpp"

namespace escape {
namespace {

using test_models::Cone;
using test_models::NanAtSaddle;
using test_models::NanAway;
using test_models::Throwing;

void expect_contains(const std::string& text, const std::string& part) {
  EXPECT_NE(text.find(part), std::string::npos) << text;
}

template <class Error>
std::string message_of(const std::function<void()>& run) {
  try {
    run();
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an exception";
  return {};
}

// What the process writes to its standard error (file descriptor 2) while `run` runs (an
// exception ends the run).
std::string standard_error_of(const std::function<void()>& run) {
  std::fflush(stderr);
  const std::string path = ::testing::TempDir() + "/model_evaluation_stderr.txt";
  FILE* capture = std::fopen(path.c_str(), "w");
  const int saved = dup(2);
  dup2(fileno(capture), 2);
  try {
    run();
  } catch (...) {
  }
  std::fflush(stderr);
  dup2(saved, 2);
  close(saved);
  std::fclose(capture);
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// A well whose force along x is -atan(x): from x = 1.5 the solver's first (Gauss-Newton)
// step overshoots to x = -1.69. Beyond |x| = 1.6 the model is NaN or throws.
struct Overshoot {
  struct Parameters {
    bool throws = false;
  };
  static constexpr int degrees_of_freedom = 2;
  Parameters parameters;
  template <class T>
  T hamiltonian(const Vector2T<T>& q, const Vector2T<T>& p) const {
    using std::atan, std::log, std::sqrt;
    const T x = q[0];
    const T h = 0.5 * p.dot(p) + x * atan(x) - 0.5 * log(1.0 + x * x) + 0.5 * q[1] * q[1];
    if (parameters.throws && !(x * x < T(1.6 * 1.6))) throw std::domain_error("overshoot: too far");
    return h + 0.0 * sqrt(1.6 * 1.6 - x * x);
  }
  static ModelDescription<Overshoot> describe() {
    ModelDescription<Overshoot> d("overshoot", "a well the solver overshoots");
    d.coordinates = {"x", "y", "px", "py"};
    d.equilibrium("well", "the origin", State::Zero());
    return d;
  }
};

TEST(ModelEvaluation, StatesOfTheSolverWhereTheModelIsNotFiniteAreReported) {
  const auto system = make_two_dof_system(Overshoot{});
  const State guess(1.5, 0.0, 0.0, 0.0);
  // Ceres backs off from the NaN and converges; the summary counts the failed evaluations.
  const TwoDofEquilibrium eq = solve_equilibrium(*system, guess);
  EXPECT_LT(eq.state.norm(), 1e-12);
  EXPECT_GE(eq.summary.failed_evaluations, 1);
  // Stopped after one iteration, the message says where the model was not finite.
  EquilibriumOptions one;
  one.max_iterations = 1;
  const std::string m =
      message_of<EquilibriumError>([&] { solve_equilibrium(*system, guess, one); });
  expect_contains(m, "solve_equilibrium failed");
  expect_contains(m,
                  "model 'overshoot' was not finite at 1 of the states the solver tried, "
                  "first at z = (-1.6");
  expect_contains(m, "H = nan");
}

TEST(ModelEvaluation, NanAtTheSaddleIsNamedNotUnconverged) {
  const auto system = make_two_dof_system(NanAtSaddle{});
  const std::string m =
      message_of<EquilibriumError>([&] { solve_equilibrium(*system, State::Zero()); });
  expect_contains(m, "model 'nan_at_saddle' cannot be evaluated at the guess z = (0, 0, 0, 0)");
  expect_contains(m, "H = nan");
  EXPECT_EQ(m.find("NOT converged"), std::string::npos) << m;
  EXPECT_EQ(m.find("-1 iterations"), std::string::npos) << m;

  ModelSystem<NanAtSaddle> general(NanAtSaddle{});
  const std::string n =
      message_of<EquilibriumError>([&] { solve_equilibrium(general, Eigen::VectorXd::Zero(4)); });
  expect_contains(n, "model 'nan_at_saddle' cannot be evaluated at the guess z = (0, 0, 0, 0)");

  const std::string l =
      message_of<std::invalid_argument>([&] { linearize(*system, State::Zero()); });
  expect_contains(
      l, "linearize: model 'nan_at_saddle': the Jacobian is not finite at z = (0, 0, 0, 0)");
  expect_contains(l, "H = nan");
}

TEST(ModelEvaluation, NotDifferentiableAtTheSaddleSaysSo) {
  const auto system = make_two_dof_system(Cone{});
  const std::string m =
      message_of<EquilibriumError>([&] { solve_equilibrium(*system, State::Zero()); });
  expect_contains(m, "model 'cone' cannot be evaluated at the guess z = (0, 0, 0, 0)");
  expect_contains(m,
                  "grad H = (nan, nan, nan, nan) is not finite though H = 0 is: H is not "
                  "differentiable there");
  const std::string l =
      message_of<std::invalid_argument>([&] { linearize(*system, State::Zero()); });
  expect_contains(l, "H is not differentiable there");
}

TEST(ModelEvaluation, NanAwayFromTheSaddleIsReportedWithTheFirstState) {
  // The guess is off the disc where H is finite, the solve fails: the message says where the
  // model was not finite.
  const auto system = make_two_dof_system(NanAway{});
  const State outside(0.2, 0.0, 0.0, 0.0);
  const std::string m = message_of<EquilibriumError>([&] { solve_equilibrium(*system, outside); });
  expect_contains(m,
                  "model 'nan_away' cannot be evaluated at the guess z = (0.2, 0, 0, 0): H = nan");
  // From inside the disc the solver converges.
  EXPECT_LT(solve_equilibrium(*system, State(0.01, 0.01, 0.0, 0.0)).state.norm(), 1e-12);
}

TEST(ModelEvaluation, AnExceptionOfTheModelKeepsItsText) {
  Throwing model;
  model.parameters.radius = 0.0;  // throws everywhere
  const auto system = make_two_dof_system(model);
  const std::string m =
      message_of<std::domain_error>([&] { solve_equilibrium(*system, State::Zero()); });
  EXPECT_EQ(m, "throwing: H is undefined this far from the saddle");
  const std::string l = message_of<std::domain_error>([&] { linearize(*system, State::Zero()); });
  EXPECT_EQ(l, "throwing: H is undefined this far from the saddle");

  // Thrown during Ceres' steps: rethrown after Ceres, not turned into a failed solve.
  Overshoot overshoot;
  overshoot.parameters.throws = true;
  const std::string s = message_of<std::domain_error>(
      [&] { solve_equilibrium(*make_two_dof_system(overshoot), State(1.5, 0.0, 0.0, 0.0)); });
  EXPECT_EQ(s, "overshoot: too far");
}

TEST(ModelEvaluation, NonFiniteEvaluationListsEveryPart) {
  EXPECT_EQ(non_finite_evaluation(*make_two_dof_system(NanAway{}), State::Zero(),
                                  ModelDerivatives::kJacobian),
            "");
  const std::string all = non_finite_evaluation(
      *make_two_dof_system(NanAway{}), State(1.0, 0.0, 0.0, 0.0), ModelDerivatives::kJacobian);
  expect_contains(all, "H = nan");
  expect_contains(all, "grad H = (nan, nan, nan, nan) is not finite");
  expect_contains(all, "Hess H is not finite (nan at row 0, column 0)");
  EXPECT_EQ(model_label(*make_two_dof_system(Cone{})), "model 'cone'");
}

// glog would print Ceres' warnings on standard error: nothing of a failing solve reaches it.
TEST(ModelEvaluation, CeresPrintsNothingOnStandardError) {
  const auto system = make_two_dof_system(Overshoot{});
  EquilibriumOptions one;
  one.max_iterations = 1;
  const std::string err = standard_error_of([&] {
    solve_equilibrium(*system, State(1.5, 0.0, 0.0, 0.0));
    EXPECT_THROW(solve_equilibrium(*system, State(1.5, 0.0, 0.0, 0.0), one), EquilibriumError);
    // What Ceres wrote on a failed solve ("Terminating: Residual and Jacobian evaluation
    // failed.") and on a residual block that evaluated to NaN.
    LOG(ERROR) << "an error of glog, as Ceres writes them";
    LOG(WARNING) << "a warning of glog, as Ceres writes them";
  });
  EXPECT_EQ(err, "");
}

}  // namespace
}  // namespace escape
