// escape linearize: output keys, closed-form checks for the ball, coupling, errors.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "escape/cli/cli.hpp"
#include "escape/core/model_registry.hpp"
#include "escape/core/saddle.hpp"
#include "escape/core/symplectic_normal_form.hpp"
#include "run_escape.hpp"

namespace escape::cli {
namespace {

using testing::linearize_ball;
using testing::ProcessResult;
using testing::run_escape;

void expect_matrix4(const Json& m, const std::string& key) {
  ASSERT_TRUE(m.is_array()) << key;
  ASSERT_EQ(m.size(), 4u) << key;
  for (const Json& row : m) {
    ASSERT_TRUE(row.is_array()) << key;
    ASSERT_EQ(row.size(), 4u) << key;
    for (const Json& x : row) EXPECT_TRUE(x.is_number()) << key;
  }
}

void expect_complex4(const Json& values, const std::string& key) {
  ASSERT_TRUE(values.is_array()) << key;
  ASSERT_EQ(values.size(), 4u) << key;
  for (const Json& z : values) {
    ASSERT_TRUE(z.is_array()) << key;
    ASSERT_EQ(z.size(), 2u) << key;
    EXPECT_TRUE(z[0].is_number() && z[1].is_number()) << key;
  }
}

TEST(cliLinearize, PrintsEveryRequiredKey) {
  const Json j = linearize_ball({"omega=1.5", "c_d=0.1"});
  for (const char* key :
       {"model", "parameters", "equilibrium", "eigenvalues_M", "eigenvalues_A", "lambda", "omega_p",
        "M", "D", "A", "C", "Lambda", "Delta", "coupled", "coupling_size", "symplectic_error",
        "hamiltonian_defect", "normal_form_error", "damped"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["model"], "ball");
  for (const char* key : {"M", "D", "A", "C", "Lambda", "Delta"}) {
    expect_matrix4(j[key], key);
  }
  expect_complex4(j["eigenvalues_M"], "eigenvalues_M");
  expect_complex4(j["eigenvalues_A"], "eigenvalues_A");
  EXPECT_TRUE(j["coupled"].is_boolean());
  for (const char* key : {"lambda", "omega_p", "coupling_size", "symplectic_error",
                          "hamiltonian_defect", "normal_form_error"}) {
    EXPECT_TRUE(j[key].is_number()) << key;
  }

  const Json& eq = j["equilibrium"];
  EXPECT_EQ(eq["name"], "saddle");  // the model's first named equilibrium
  EXPECT_EQ(eq["coordinates"], Json::array({"x", "y", "px", "py"}));
  ASSERT_EQ(eq["state"].size(), 4u);
  for (const char* key :
       {"converged", "iterations", "initial_residual", "final_residual", "termination"}) {
    EXPECT_TRUE(eq["summary"].contains(key)) << key;
  }
  EXPECT_EQ(eq["summary"]["converged"], true);

  const Json& damped = j["damped"];
  for (const char* key : {"type", "saddle", "damped", "beta1", "beta2", "stable_real", "foci",
                          "description", "unstable_left", "stable_left", "unstable", "stable"}) {
    EXPECT_TRUE(damped.contains(key)) << key;
  }
  EXPECT_EQ(damped.size(), 12u);
  EXPECT_EQ(damped["type"], "saddle x focus");
  EXPECT_EQ(damped["saddle"], true);
  EXPECT_EQ(damped["damped"], true);
  // The focus -delta +- i omega_d, and the fastest stable rate -beta2.
  ASSERT_EQ(damped["foci"].size(), 1u);
  EXPECT_LT(damped["foci"][0][0].get<double>(), 0.0);
  EXPECT_GT(damped["foci"][0][1].get<double>(), 0.0);
  ASSERT_EQ(damped["stable_real"].size(), 1u);
  EXPECT_NEAR(damped["stable_real"][0].get<double>(), -damped["beta2"].get<double>(),
              1e-12 * damped["beta2"].get<double>());
  EXPECT_EQ(damped["unstable_left"].size(), 4u);
  EXPECT_EQ(damped["stable_left"].size(), 4u);
}

TEST(cliLinearize, ParametersListsAllBallParametersWithDefaults) {
  const Json j = linearize_ball({"omega=1.5"});
  const Json& p = j["parameters"];
  ASSERT_TRUE(p.is_object());
  EXPECT_EQ(p.size(), 7u);
  for (const char* name : {"k1", "k2", "g", "I", "omega", "c_d", "damping"}) {
    EXPECT_TRUE(p.contains(name)) << name;
  }
  EXPECT_EQ(p["omega"], 1.5);
  EXPECT_EQ(p["k1"], -5.91);
  EXPECT_EQ(p["k2"], 3.94);
  EXPECT_EQ(p["g"], 9.81);
  EXPECT_EQ(p["I"], 7.0 / 5.0);
  EXPECT_EQ(p["c_d"], 0.0);
  EXPECT_EQ(p["damping"], "internal");  // a choice is a string
}

TEST(cliLinearize, StationaryBallMatchesTheClosedForm) {
  const Json j = linearize_ball({});
  const Json& p = j["parameters"];
  const double g = p["g"];
  const double k1 = p["k1"];
  const double k2 = p["k2"];
  const double inertia = p["I"];
  ASSERT_EQ(p["omega"], 0.0);
  ASSERT_EQ(p["c_d"], 0.0);
  const double lambda = std::sqrt(-g * k1 / inertia);
  const double omega_p = std::sqrt(g * k2 / inertia);
  EXPECT_NEAR(j["lambda"].get<double>(), lambda, 1e-12 * lambda);
  EXPECT_NEAR(j["omega_p"].get<double>(), omega_p, 1e-12 * omega_p);
  EXPECT_LT(j["symplectic_error"].get<double>(), 1e-12);
  EXPECT_EQ(j["coupled"], false);
  EXPECT_EQ(j["damped"]["type"], "saddle x center");

  // eigenvalues_M = lambda, -lambda, i omega_p, -i omega_p.
  const Json& eig = j["eigenvalues_M"];
  EXPECT_NEAR(eig[0][0].get<double>(), lambda, 1e-12 * lambda);
  EXPECT_NEAR(eig[1][0].get<double>(), -lambda, 1e-12 * lambda);
  EXPECT_NEAR(eig[2][1].get<double>(), omega_p, 1e-12 * omega_p);
  EXPECT_NEAR(eig[3][1].get<double>(), -omega_p, 1e-12 * omega_p);

  // Matrices are row-major: with H = |p|^2 / (2 I) + g (k1 x^2 + k2 y^2) / 2 at the
  // origin, M = J Hess H has M[0][2] = dxdot/dpx = 1/I and M[2][0] = dpxdot/dx = -g k1.
  EXPECT_NEAR(j["M"][0][2].get<double>(), 1.0 / inertia, 1e-14);
  EXPECT_NEAR(j["M"][2][0].get<double>(), -g * k1, 1e-12);
  EXPECT_EQ(j["M"][2][0].get<double>(), j["A"][2][0].get<double>());
  EXPECT_EQ(j["M"][0][2].get<double>(), j["A"][0][2].get<double>());
}

TEST(cliLinearize, CouplingDependsOnTheRotation) {
  EXPECT_EQ(linearize_ball({"omega=0", "c_d=0.1"})["coupled"], false);
  const Json rotating = linearize_ball({"omega=1", "c_d=0.1"});
  EXPECT_EQ(rotating["coupled"], true);
  EXPECT_GT(rotating["coupling_size"].get<double>(), 0.0);
  EXPECT_LT(rotating["symplectic_error"].get<double>(), 1e-12);
}

TEST(cliLinearize, TheKeysOfAnyNumberOfDegreesOfFreedomAgreeWithTheTwoDofOnes) {
  for (const bool rotating : {false, true}) {
    const Json j = linearize_ball({rotating ? "omega=1" : "omega=0", "c_d=0.1"});
    ASSERT_EQ(j["omegas"].size(), 1u);
    EXPECT_NEAR(j["omegas"][0].get<double>(), j["omega_p"].get<double>(),
                1e-12 * j["omega_p"].get<double>());
    EXPECT_EQ(j["krein_signs"], Json::array({1}));
    ASSERT_EQ(j["coupling_blocks"].size(), 1u);
    const Json& block = j["coupling_blocks"][0];
    EXPECT_EQ(block["center"], 2);
    EXPECT_EQ(block["coupled"], j["coupled"]);
    EXPECT_NEAR(block["size"].get<double>(), j["coupling_size"].get<double>(),
                1e-9 * std::max(1.0, j["coupling_size"].get<double>()));
    EXPECT_EQ(block["coupled"].get<bool>(), rotating);
  }
}

TEST(cliLinearize, NumbersRoundTripExactly) {
  // The JSON must carry the library's doubles bit for bit.
  const Json j = linearize_ball({"omega=1", "c_d=0.1", "damping=external"});
  std::map<std::string, std::string> overrides = {
      {"omega", "1"}, {"c_d", "0.1"}, {"damping", "external"}};
  const ModelEntry& entry = find_model("ball");
  const ParameterValues values = resolve_parameters("ball", entry.parameters, overrides);
  const auto system = entry.make_system(values);
  const Saddle saddle = analyze_saddle(*system, Eigen::VectorXd::Zero(4));
  const SymplecticNormalForm& nf = saddle.normal_form;
  EXPECT_EQ(j["lambda"].get<double>(), nf.lambda);
  EXPECT_EQ(j["omega_p"].get<double>(), nf.omegas.front());
  EXPECT_EQ(j["coupling_size"].get<double>(), nf.coupling_size);
  EXPECT_EQ(j["damped"]["beta1"].get<double>(), nf.damped.beta1);
  EXPECT_EQ(j["damped"]["beta2"].get<double>(), nf.damped.beta2);
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      EXPECT_EQ(j["C"][r][c].get<double>(), nf.C(r, c));
      EXPECT_EQ(j["Delta"][r][c].get<double>(), nf.Delta(r, c));
      EXPECT_EQ(j["A"][r][c].get<double>(), saddle.linearization.A(r, c));
    }
    EXPECT_EQ(j["damped"]["unstable_left"][r].get<double>(), nf.damped.unstable_left[r]);
    EXPECT_EQ(j["damped"]["stable_left"][r].get<double>(), nf.damped.stable_left[r]);
  }
  // eigenvalues_A: the spectrum of A, beta1 first.
  EXPECT_EQ(j["eigenvalues_A"][0][0].get<double>(), nf.damped.beta1);
}

TEST(cliLinearize, LeftEigenvectorsAreDualToTheBasis) {
  // n (unstable_left) and m (stable_left) are left eigenvectors of A for beta1 and -beta2,
  // scaled so that n . u1 = 1 and m . u2 = 1, with u1 (unstable) and u2 (stable).
  for (const char* damping : {"c_d=0.1", "c_d=2"}) {
    const Json j = linearize_ball({"omega=1", damping});
    const Json& damped = j["damped"];
    double n_u1 = 0, n_u2 = 0, m_u1 = 0, m_u2 = 0;
    for (int i = 0; i < 4; ++i) {
      const double u1 = damped["unstable"][i], u2 = damped["stable"][i];
      const double n = damped["unstable_left"][i], m = damped["stable_left"][i];
      n_u1 += n * u1;
      n_u2 += n * u2;
      m_u1 += m * u1;
      m_u2 += m * u2;
    }
    EXPECT_NEAR(n_u1, 1.0, 1e-10) << damping;
    EXPECT_NEAR(m_u2, 1.0, 1e-10) << damping;
    EXPECT_NEAR(n_u2, 0.0, 1e-10) << damping;
    EXPECT_NEAR(m_u1, 0.0, 1e-10) << damping;
    // m A = -beta2 m.
    const double beta2 = damped["beta2"];
    for (int c = 0; c < 4; ++c) {
      double mA = 0;
      for (int r = 0; r < 4; ++r) {
        mA += damped["stable_left"][r].get<double>() * j["A"][r][c].get<double>();
      }
      EXPECT_NEAR(mA, -beta2 * damped["stable_left"][c].get<double>(), 1e-9) << damping;
    }
  }
}

TEST(cliLinearize, CompactOutputIsOneLineWithTheSameContent) {
  const ProcessResult compact =
      run_escape({"linearize", "--model", "ball", "--set", "omega=1", "--compact"});
  ASSERT_EQ(compact.exit_code, 0) << compact.err;
  ASSERT_FALSE(compact.out.empty());
  EXPECT_EQ(compact.out.find('\n'), compact.out.size() - 1);
  EXPECT_EQ(Json::parse(compact.out), linearize_ball({"omega=1"}));
}

TEST(cliLinearize, ExplicitEquilibriumAndLastSettingWins) {
  const ProcessResult result = run_escape({"linearize", "--model", "ball", "--equilibrium",
                                           "saddle", "--set", "omega=2", "--set", "omega=1"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const Json j = Json::parse(result.out);
  EXPECT_EQ(j["equilibrium"]["name"], "saddle");
  EXPECT_EQ(j["parameters"]["omega"], 1.0);
}

void expect_failure(const std::vector<std::string>& args, const std::vector<std::string>& words) {
  const ProcessResult result = run_escape(args);
  EXPECT_EQ(result.exit_code, kExitFailure) << result.err;
  EXPECT_EQ(result.out, "");
  EXPECT_EQ(result.err.rfind("escape: error: ", 0), 0u) << result.err;
  for (const auto& word : words) {
    EXPECT_NE(result.err.find(word), std::string::npos) << word << " not in: " << result.err;
  }
}

TEST(cliLinearize, UnknownModelNamesTheValidModels) {
  expect_failure({"linearize", "--model", "nope"}, {"nope", "ball"});
}

TEST(cliLinearize, UnknownParameterNamesTheValidParameters) {
  expect_failure({"linearize", "--model", "ball", "--set", "foo=1"},
                 {"foo", "omega", "c_d", "k1", "damping"});
}

TEST(cliLinearize, UnknownEquilibriumNamesTheValidEquilibria) {
  expect_failure({"linearize", "--model", "ball", "--equilibrium", "nope"}, {"nope", "saddle"});
}

TEST(cliLinearize, BadValuesNameTheParameter) {
  expect_failure({"linearize", "--model", "ball", "--set", "I=-1"}, {"I"});
  expect_failure({"linearize", "--model", "ball", "--set", "omega=abc"}, {"omega", "abc"});
  expect_failure({"linearize", "--model", "ball", "--set", "c_d=nan"}, {"c_d"});
  expect_failure({"linearize", "--model", "ball", "--set", "damping=sideways"},
                 {"damping", "internal", "external"});
}

TEST(cliLinearize, StronglyDampedSaddleIsAnOverdampedSaddle) {
  // c_d = 1e6: the unstable rate of A (about 5.8e-5) is ten orders below |eig| ~ c_h, and the
  // focus pair has become two real negative eigenvalues.
  for (const char* c_d : {"c_d=1e5", "c_d=1e6"}) {
    const Json j = testing::linearize_ball({c_d});
    const Json& damped = j["damped"];
    EXPECT_EQ(damped["type"], "saddle x node") << c_d;
    EXPECT_GT(damped["beta1"].get<double>(), 0.0) << c_d;
    EXPECT_NEAR(damped["beta1"].get<double>(), j["eigenvalues_A"][0][0].get<double>(),
                1e-9 * damped["beta1"].get<double>());
    double norm = 0.0;
    for (const auto& x : damped["unstable_left"]) norm += std::abs(x.get<double>());
    EXPECT_GT(norm, 0.5) << c_d;
  }
}

TEST(cliLinearize, NonSaddleIsAFailureNotACrash) {
  // A fast rotation turns the saddle into a complex saddle (quartet).
  expect_failure({"linearize", "--model", "ball", "--set", "omega=10"}, {"saddle"});
}

// S1 is a known equilibrium of the arch; below the second Euler load it does not exist.
TEST(cliLinearize, AnEquilibriumThatDoesNotExistAtTheseParametersSaysWhy) {
  expect_failure({"linearize", "--model", "arch", "--equilibrium", "S1", "--set", "N_T=100"},
                 {"equilibrium 'S1' of model 'arch' does not exist for these parameters",
                  "second Euler load", "N_T = 100 N"});
  const auto r = run_escape({"linearize", "--model", "arch", "--equilibrium", "S9"});
  EXPECT_NE(r.err.find("unknown equilibrium 'S9'"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace escape::cli
