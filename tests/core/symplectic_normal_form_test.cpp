// The N-DOF symplectic normal form: recovered from a saddle x center^(N-1) hidden by a random
// symplectic change of coordinates (N = 2 .. 5), with equal, nearly equal and negative-Krein
// frequencies; the damping's coupling blocks; agreement with the 2-DOF compute_normal_form on
// the catalogue's saddles; and the spectra and inputs it refuses.

#include "escape/core/symplectic_normal_form.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <map>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "escape/core/errors.hpp"
#include "escape/core/model_registry.hpp"
#include "escape/core/model_system.hpp"
#include "escape/core/normal_form.hpp"
#include "escape/core/saddle.hpp"

namespace escape {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// A random symplectic matrix of moderate condition: a block-diagonal [[A, 0], [0, A^-T]]
// times the shears [[I, B], [0, I]] and [[I, 0], [S, I]] with B, S symmetric.
MatrixXd random_symplectic(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  const auto random = [&](int rows, int cols) {
    MatrixXd m(rows, cols);
    for (int i = 0; i < rows; ++i) {
      for (int j = 0; j < cols; ++j) m(i, j) = u(rng);
    }
    return m;
  };
  const MatrixXd A = MatrixXd::Identity(n, n) + random(n, n);
  const MatrixXd b = random(n, n), s = random(n, n);
  const MatrixXd I = MatrixXd::Identity(n, n);
  MatrixXd diagonal = MatrixXd::Zero(2 * n, 2 * n), upper = MatrixXd::Identity(2 * n, 2 * n),
           lower = MatrixXd::Identity(2 * n, 2 * n);
  diagonal.topLeftCorner(n, n) = A;
  diagonal.bottomRightCorner(n, n) = A.inverse().transpose();
  upper.topRightCorner(n, n) = b + b.transpose();
  lower.bottomLeftCorner(n, n) = s + s.transpose();
  return diagonal * upper * lower;
}

struct Hidden {
  MatrixXd M;
  MatrixXd S;  // M = S Lambda S^-1
};

Hidden hide(double lambda, const std::vector<double>& omegas, const std::vector<int>& signs,
            unsigned seed) {
  const int n = static_cast<int>(omegas.size()) + 1;
  Hidden h;
  h.S = random_symplectic(n, seed);
  h.M = h.S * standard_normal_form_matrix(lambda, omegas, signs) * h.S.inverse();
  return h;
}

void expect_normal_form(const SymplecticNormalForm& nf, const Hidden& h, double lambda,
                        const std::vector<double>& omegas, const std::vector<int>& signs,
                        double tolerance) {
  const double scale = h.M.cwiseAbs().maxCoeff();
  EXPECT_NEAR(nf.lambda, lambda, tolerance * scale);
  ASSERT_EQ(nf.omegas.size(), omegas.size());
  for (std::size_t k = 0; k < omegas.size(); ++k) {
    EXPECT_NEAR(nf.omegas[k], omegas[k], tolerance * scale) << "omega " << k + 2;
    EXPECT_EQ(nf.krein_signs[k], signs[k]) << "omega " << k + 2;
  }
  EXPECT_LT(nf.symplectic_error, tolerance * 10.0);
  EXPECT_LT(nf.normal_form_error, tolerance * scale);
  const MatrixXd J = symplectic_matrix(nf.degrees_of_freedom);
  EXPECT_LT((nf.C.transpose() * J * nf.C - J).cwiseAbs().maxCoeff(), tolerance * 10.0);
  EXPECT_LT((nf.C * nf.C_inverse - MatrixXd::Identity(J.rows(), J.cols())).cwiseAbs().maxCoeff(),
            tolerance * 10.0);
}

TEST(SymplecticNormalForm, RecoversAHiddenSaddleCenterInEveryDimension) {
  for (int n = 2; n <= 5; ++n) {
    std::vector<double> omegas;
    for (int k = 2; k <= n; ++k) omegas.push_back(0.7 + 0.45 * (k - 2));
    const std::vector<int> signs(omegas.size(), 1);
    const Hidden h = hide(1.3, omegas, signs, 10u + static_cast<unsigned>(n));
    const SymplecticNormalForm nf = symplectic_normal_form(h.M, MatrixXd::Zero(2 * n, 2 * n));
    SCOPED_TRACE("N = " + std::to_string(n));
    EXPECT_EQ(nf.degrees_of_freedom, n);
    expect_normal_form(nf, h, 1.3, omegas, signs, 1e-12);
    EXPECT_FALSE(nf.coupled);
    // The unstable column points along +q1 of the neck coordinate (0).
    EXPECT_GT(nf.C(0, 0), 0.0);
  }
}

TEST(SymplecticNormalForm, EqualFrequenciesShareOneSymplecticEigenspace) {
  // omega_2 = omega_3 (the spatial problem's planar and vertical frequencies can be close),
  // and a triple in 4 DOF: single eigenvectors are not defined, the eigenspace is.
  for (const std::vector<double>& omegas :
       {std::vector<double>{1.1, 1.1}, std::vector<double>{0.9, 0.9, 0.9},
        std::vector<double>{0.6, 1.4, 1.4}}) {
    const std::vector<int> signs(omegas.size(), 1);
    const Hidden h = hide(0.8, omegas, signs, 7u + static_cast<unsigned>(omegas.size()));
    const int n = static_cast<int>(omegas.size()) + 1;
    const SymplecticNormalForm nf = symplectic_normal_form(h.M, MatrixXd::Zero(2 * n, 2 * n));
    expect_normal_form(nf, h, 0.8, omegas, signs, 1e-12);
    EXPECT_EQ(nf.clusters[nf.clusters.size() - 1], nf.clusters[nf.clusters.size() - 2]);
  }
}

TEST(SymplecticNormalForm, NearlyEqualFrequenciesKeepTheirSmallCoupling) {
  const double spread = 1e-9;
  const std::vector<double> omegas = {1.2, 1.2 * (1.0 + spread)};
  const std::vector<int> signs = {1, 1};
  const Hidden h = hide(1.0, omegas, signs, 21u);
  const SymplecticNormalForm nf = symplectic_normal_form(h.M, MatrixXd::Zero(6, 6));
  EXPECT_EQ(nf.clusters[0], nf.clusters[1]);
  // Symplectic to round-off; the normal form off the standard one by about the spread.
  EXPECT_LT(nf.symplectic_error, 1e-10);
  EXPECT_LT(nf.normal_form_error, 10.0 * spread * 1.2);
  EXPECT_NEAR(nf.omegas[0], 1.2, 1e-8);
  EXPECT_NEAR(nf.omegas[1], 1.2, 1e-8);
  // Apart by more than the cluster tolerance: two clusters, each exact.
  const std::vector<double> apart = {1.2, 1.2 * (1.0 + 1e-4)};
  const Hidden g = hide(1.0, apart, signs, 22u);
  const SymplecticNormalForm separate = symplectic_normal_form(g.M, MatrixXd::Zero(6, 6));
  EXPECT_NE(separate.clusters[0], separate.clusters[1]);
  expect_normal_form(separate, g, 1.0, apart, signs, 1e-9);
}

TEST(SymplecticNormalForm, NegativeKreinSignatureIsReportedNotRemoved) {
  const std::vector<double> omegas = {0.5, 1.7};
  const std::vector<int> signs = {1, -1};
  const Hidden h = hide(2.0, omegas, signs, 31u);
  const SymplecticNormalForm nf = symplectic_normal_form(h.M, MatrixXd::Zero(6, 6));
  expect_normal_form(nf, h, 2.0, omegas, signs, 1e-12);
  // Equal frequencies of opposite signatures in one cluster.
  const std::vector<double> equal = {1.0, 1.0};
  const Hidden g = hide(2.0, equal, signs, 32u);
  const SymplecticNormalForm mixed = symplectic_normal_form(g.M, MatrixXd::Zero(6, 6));
  EXPECT_LT(mixed.symplectic_error, 1e-9);
  EXPECT_LT(mixed.normal_form_error, 1e-9);
  EXPECT_EQ(mixed.krein_signs[0] + mixed.krein_signs[1], 0);
}

TEST(SymplecticNormalForm, CouplingBlocksNameTheCentreModesTheDampingCouples) {
  const std::vector<double> omegas = {0.8, 1.5, 2.1};
  const std::vector<int> signs(3, 1);
  const Hidden h = hide(1.0, omegas, signs, 41u);
  // Damping that couples the saddle plane (0, 4) to the plane of omega_3 (2, 6) only,
  // beside damping inside every plane.
  MatrixXd delta = MatrixXd::Zero(8, 8);
  for (int k = 0; k < 4; ++k) delta(4 + k, 4 + k) = -0.1 * (k + 1);
  delta(4, 6) = -0.03;
  delta(6, 0) = 0.02;
  const MatrixXd D = h.S * delta * h.S.inverse();
  const SymplecticNormalForm nf = symplectic_normal_form(h.M, D);
  ASSERT_EQ(nf.coupled_centers.size(), 1u);
  EXPECT_EQ(nf.coupled_centers[0], 2);
  EXPECT_TRUE(nf.coupled);
  EXPECT_LT(nf.coupling[1], 1e-12);
  EXPECT_LT(nf.coupling[3], 1e-12);
  EXPECT_GT(nf.coupling[2], 1e-3);
}

SaddleNormalForm two_dof(const char* model, const std::map<std::string, std::string>& settings,
                         const char* saddle, TwoDofLinearization* lin) {
  const ModelEntry& entry = find_model(model);
  const ParameterValues values = entry.resolve(settings);
  const auto system = entry.make_two_dof_system(values);
  const TwoDofSaddle s =
      analyze_saddle(*system, State(find_equilibrium(entry, values, saddle).guess));
  *lin = s.linearization;
  return s.normal_form;
}

// A 2-DOF model, its parameters and the saddle to compare the two normal forms at.
struct TwoDofCase {
  const char* model;
  std::map<std::string, std::string> settings;
  const char* saddle;
};

TEST(SymplecticNormalForm, AgreesWithTheTwoDegreeOfFreedomNormalForm) {
  const std::vector<TwoDofCase> cases = {
      {"ball", {{"omega", "1"}, {"c_d", "0.5"}}, "saddle"},
      {"ship", {{"c_1", "0.5"}, {"c_2", "0.1"}}, "saddle+"},
      {"pcr3bp", {{"preset", "sun-jupiter"}, {"drag", "external"}, {"c_h", "0.05"}}, "L1"},
      {"arch", {{"c_d", "0.5"}}, "S1"},
  };
  for (const TwoDofCase& c : cases) {
    SCOPED_TRACE(c.model);
    TwoDofLinearization lin;
    const SaddleNormalForm two = two_dof(c.model, c.settings, c.saddle, &lin);
    const SymplecticNormalForm n = symplectic_normal_form(lin.M, lin.D);
    const double scale = lin.M.cwiseAbs().maxCoeff();
    EXPECT_NEAR(n.lambda, two.lambda, 1e-12 * scale);
    ASSERT_EQ(n.omegas.size(), 1u);
    EXPECT_NEAR(n.omegas[0], two.omega_p, 1e-12 * scale);
    EXPECT_EQ(n.krein_signs[0], 1);
    const double c_scale = two.C.cwiseAbs().maxCoeff();
    EXPECT_LT((n.C - MatrixXd(two.C)).cwiseAbs().maxCoeff(), 1e-10 * c_scale);
    EXPECT_LT((n.Delta - MatrixXd(two.Delta)).cwiseAbs().maxCoeff(),
              1e-10 * std::max(1.0, two.Delta.cwiseAbs().maxCoeff()) * c_scale * c_scale);
    EXPECT_EQ(n.coupled, two.coupled);
    EXPECT_TRUE(n.damped.saddle);
    EXPECT_EQ(n.damped.description, "saddle x focus");
    EXPECT_NEAR(n.damped.beta1, two.damped.beta1, 1e-12 * scale);
    EXPECT_LT((n.damped.unstable_left - VectorXd(two.damped.unstable_left)).cwiseAbs().maxCoeff(),
              1e-10 * two.damped.unstable_left.cwiseAbs().maxCoeff());
    EXPECT_NEAR(n.coupling_size, two.coupling_size, 1e-9 * std::max(1.0, two.coupling_size));
  }
}

// For N = 2 the N-DOF normal form is the 2-DOF construction's, bit for bit, so a 2-DOF model
// gets the same numbers from either layer: focus, node, conservative and lightly damped saddles.
TEST(SymplecticNormalForm, IsTheTwoDegreeOfFreedomNormalFormBitForBit) {
  const std::vector<TwoDofCase> cases = {
      {"ball", {{"omega", "1"}, {"c_d", "0.5"}}, "saddle"},
      {"ball", {{"c_d", "1e6"}}, "saddle"},
      {"ball", {{"c_d", "1e-12"}}, "saddle"},
      {"ball", {}, "saddle"},
      {"ship", {{"c_1", "0.5"}, {"c_2", "0.1"}}, "saddle+"},
      {"pcr3bp", {{"preset", "sun-jupiter"}, {"drag", "external"}, {"c_h", "0.05"}}, "L1"},
      {"arch", {{"c_d", "0.5"}}, "S1"},
  };
  for (const TwoDofCase& c : cases) {
    SCOPED_TRACE(std::string(c.model) +
                 (c.settings.empty()
                      ? ""
                      : " " + c.settings.begin()->first + "=" + c.settings.begin()->second));
    TwoDofLinearization lin;
    const SaddleNormalForm two = two_dof(c.model, c.settings, c.saddle, &lin);
    const SymplecticNormalForm n = symplectic_normal_form(lin.M, lin.D);
    EXPECT_EQ(n.lambda, two.lambda);
    ASSERT_EQ(n.omegas.size(), 1u);
    EXPECT_EQ(n.omegas[0], two.omega_p);
    EXPECT_EQ(n.C, MatrixXd(two.C));
    EXPECT_EQ(n.C_inverse, MatrixXd(two.C_inverse));
    EXPECT_EQ(n.Delta, MatrixXd(two.Delta));
    EXPECT_EQ(n.coupling_size, two.coupling_size);
    EXPECT_EQ(n.coupled, two.coupled);
    EXPECT_TRUE(n.damped.saddle);
    if (n.damped.damped) {
      EXPECT_EQ(n.damped.beta1, two.damped.beta1);
      EXPECT_EQ(n.damped.beta2, two.damped.beta2);
      EXPECT_EQ(n.damped.unstable_left, VectorXd(two.damped.unstable_left));
      EXPECT_EQ(n.damped.stable_left, VectorXd(two.damped.stable_left));
      EXPECT_EQ(n.damped.unstable, VectorXd(two.damped.basis.col(0)));
      EXPECT_EQ(n.damped.stable, VectorXd(two.damped.basis.col(1)));
      EXPECT_EQ(n.damped.stable_real.front(), -two.damped.beta2);
      if (two.damped.type == DampedSaddleType::kOverdamped) {
        EXPECT_EQ(n.damped.description, "saddle x node");
        EXPECT_TRUE(n.damped.foci.empty());
        EXPECT_EQ(n.damped.stable_real.size(), 3u);
      } else {
        EXPECT_EQ(n.damped.description, "saddle x focus");
        ASSERT_EQ(n.damped.foci.size(), 1u);
        EXPECT_EQ(n.damped.foci[0], two.damped.eigenvalues[2]);
      }
    } else {
      EXPECT_EQ(n.damped.description, "saddle x center");
      EXPECT_EQ(n.damped.beta1, two.lambda);
    }
  }
  // A centre of negative Krein signature, which the 2-DOF construction refuses: the general
  // construction takes it.
  const Hidden h = hide(2.0, {0.7}, {-1}, 33u);
  const SymplecticNormalForm negative = symplectic_normal_form(h.M, MatrixXd::Zero(4, 4));
  expect_normal_form(negative, h, 2.0, {0.7}, {-1}, 1e-12);
}

TEST(SymplecticNormalForm, ClassifiesTheDampedSpectrumInNDegreesOfFreedom) {
  const std::vector<double> omegas = {0.8, 1.5};
  const std::vector<int> signs = {1, 1};
  const Hidden h = hide(1.0, omegas, signs, 51u);
  const SymplecticNormalForm undamped = symplectic_normal_form(h.M, MatrixXd::Zero(6, 6));
  EXPECT_EQ(undamped.damped.description, "saddle x center^2");
  EXPECT_NEAR(undamped.damped.unstable_left.dot(undamped.damped.unstable), 1.0, 1e-12);
  // Light damping in both centre planes: two foci; heavy damping in one: a node and a focus.
  for (const auto& [damping, expected] : std::vector<std::pair<double, std::string>>{
           {0.1, "saddle x focus^2"}, {5.0, "saddle x node x focus"}}) {
    MatrixXd delta = MatrixXd::Zero(6, 6);
    delta(3, 3) = -0.05;  // the saddle's stable partner
    delta(4, 4) = -damping;
    delta(5, 5) = -0.1;
    const MatrixXd D = h.S * delta * h.S.inverse();
    const SymplecticNormalForm nf = symplectic_normal_form(h.M, D);
    EXPECT_TRUE(nf.damped.saddle);
    EXPECT_EQ(nf.damped.description, expected);
    EXPECT_GT(nf.damped.beta1, 0.0);
    const MatrixXd A = h.M + D;
    // n is a left eigenvector of A for beta1, u1 a right one, n . u1 = 1.
    EXPECT_LT((A.transpose() * nf.damped.unstable_left - nf.damped.beta1 * nf.damped.unstable_left)
                  .norm(),
              1e-10);
    EXPECT_LT((A * nf.damped.unstable - nf.damped.beta1 * nf.damped.unstable).norm(), 1e-10);
    EXPECT_NEAR(nf.damped.unstable_left.dot(nf.damped.unstable), 1.0, 1e-12);
  }
  // Anti-damping of a centre plane: not a saddle.
  MatrixXd delta = MatrixXd::Zero(6, 6);
  delta(4, 4) = 0.2;
  const SymplecticNormalForm bad = symplectic_normal_form(h.M, h.S * delta * h.S.inverse());
  EXPECT_FALSE(bad.damped.saddle);
  EXPECT_NE(bad.damped.description.find("not a saddle"), std::string::npos);
}

TEST(SymplecticNormalForm, LightDampingIsADampedSaddleContinuousInTheDamping) {
  const std::vector<double> omegas = {0.8, 1.5};
  const std::vector<int> signs = {1, 1};
  const Hidden h = hide(1.0, omegas, signs, 51u);
  const auto damping = [&h](double c) {
    MatrixXd delta = MatrixXd::Zero(6, 6);
    delta(3, 3) = -c;
    delta(4, 4) = -2.0 * c;
    delta(5, 5) = -3.0 * c;
    return MatrixXd(h.S * delta * h.S.inverse());
  };
  const SymplecticNormalForm reference = symplectic_normal_form(h.M, damping(1e-6));
  ASSERT_EQ(reference.damped.foci.size(), 2u);
  for (double c : {1e-10, 1e-12, 1e-50, 1e-300}) {
    const SymplecticNormalForm nf = symplectic_normal_form(h.M, damping(c));
    ASSERT_TRUE(nf.damped.saddle) << c << ": " << nf.damped.description;
    EXPECT_EQ(nf.damped.description, "saddle x focus^2") << c;
    ASSERT_EQ(nf.damped.foci.size(), 2u);
    for (std::size_t k = 0; k < 2; ++k) {
      const double rate = nf.damped.foci[k].real() / c;
      const double expected = reference.damped.foci[k].real() / 1e-6;
      EXPECT_NEAR(rate, expected, 1e-5 * std::abs(expected)) << c;
      EXPECT_NEAR(nf.damped.foci[k].imag(), reference.damped.foci[k].imag(), 1e-6);
    }
  }
}

TEST(SymplecticNormalForm, RefusesOtherSpectraAndBadInput) {
  const MatrixXd zero6 = MatrixXd::Zero(6, 6);
  // Centre x centre x centre: no real pair.
  const MatrixXd centres = standard_normal_form_matrix(0.0, {1.0, 2.0}, {1, 1});
  MatrixXd M = centres;
  M(0, 0) = 0.0;
  M(3, 3) = 0.0;
  M(0, 3) = 0.7;
  M(3, 0) = -0.7;
  EXPECT_THROW(symplectic_normal_form(M, zero6), SpectrumError);
  // Saddle x saddle x centre.
  MatrixXd index2 = standard_normal_form_matrix(1.0, {1.0, 2.0}, {1, 1});
  index2(1, 4) = 0.0;
  index2(4, 1) = 0.0;
  index2(1, 1) = 0.5;
  index2(4, 4) = -0.5;
  try {
    symplectic_normal_form(index2, zero6);
    ADD_FAILURE() << "saddle x saddle accepted";
  } catch (const SpectrumError& e) {
    EXPECT_NE(std::string(e.what()).find("4 real eigenvalues"), std::string::npos) << e.what();
  }
  // A complex quartet.
  MatrixXd quartet = MatrixXd::Zero(4, 4);
  quartet.topLeftCorner(2, 2) << 0.3, 1.0, -1.0, 0.3;
  quartet.bottomRightCorner(2, 2) << -0.3, 1.0, -1.0, -0.3;
  EXPECT_THROW(symplectic_normal_form(quartet, MatrixXd::Zero(4, 4)), SpectrumError);
  // Sizes, non-finite entries, options.
  EXPECT_THROW(symplectic_normal_form(MatrixXd::Zero(3, 3), MatrixXd::Zero(3, 3)),
               std::invalid_argument);
  EXPECT_THROW(symplectic_normal_form(MatrixXd::Zero(2, 2), MatrixXd::Zero(2, 2)),
               std::invalid_argument);
  const MatrixXd good = standard_normal_form_matrix(1.0, {1.0, 2.0}, {1, 1});
  EXPECT_THROW(symplectic_normal_form(good, MatrixXd::Zero(4, 4)), std::invalid_argument);
  MatrixXd nan = good;
  nan(0, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(symplectic_normal_form(nan, zero6), std::invalid_argument);
  SymplecticNormalFormOptions options;
  options.neck_coordinate = 3;
  EXPECT_THROW(symplectic_normal_form(good, zero6, options), std::invalid_argument);
  options.neck_coordinate = 0;
  options.spectrum_tolerance = 0.0;
  EXPECT_THROW(symplectic_normal_form(good, zero6, options), std::invalid_argument);
  EXPECT_THROW(standard_normal_form_matrix(1.0, {1.0}, {1, 1}), std::invalid_argument);
}

}  // namespace
}  // namespace escape
