#include "escape/continuation/equilibrium_family.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <stdexcept>
#include <string>

#include "escape/core/equilibrium.hpp"

namespace escape {
namespace {

// A tilted double well: H = |p|^2 / 2 + V(q), V = -q1^2 / 2 + q1^4 / 4 + s q1 + q2^2 / 2.
// Equilibria have p = 0, q2 = 0 and q1^3 - q1 + s = 0: an S-shaped family in (s, q1) with
// folds at s = +-2 / (3 sqrt 3) (q1 = +-1 / sqrt 3). The middle part (|q1| < 1 / sqrt 3) is
// an index-1 saddle with lambda = sqrt(1 - 3 q1^2), omega_p = 1; the outer parts are
// centers (minima of V).
struct TiltedWell {
  struct Parameters {
    double tilt = 0.0;
  };
  explicit TiltedWell(double tilt) : parameters_{tilt} {}
  Parameters parameters() const { return parameters_; }
  template <class T>
  T hamiltonian(const Vector2T<T>& q, const Vector2T<T>& p) const {
    return 0.5 * p.dot(p) - 0.5 * q[0] * q[0] + 0.25 * q[0] * q[0] * q[0] * q[0] +
           parameters_.tilt * q[0] + 0.5 * q[1] * q[1];
  }

 private:
  Parameters parameters_;
};

std::unique_ptr<DynamicalSystem> tilted_well(double s) {
  return make_system(TiltedWell(s));
}

double fold_tilt() {
  return 2.0 / (3.0 * std::sqrt(3.0));
}

EquilibriumBranch tilted_family(EquilibriumCorrector corrector) {
  // The minimum of V at s = -1/2, found as a user would: Ceres from a guess.
  const Equilibrium start =
      solve_equilibrium(*tilted_well(-0.5), Eigen::Vector4d(1.2, 0.1, 0.0, 0.0));
  EquilibriumContinuationOptions options;
  options.corrector = corrector;
  options.parameter_name = "tilt";
  return continue_equilibrium(tilted_well, start.state, -0.5, 0.5, options);
}

TEST(continuationEquilibriumFamily, FollowsTheWellThroughBothFolds) {
  const auto started = std::chrono::steady_clock::now();
  const EquilibriumBranch family = tilted_family(EquilibriumCorrector::kCeres);
  const Branch& branch = family.branch;
  ASSERT_EQ(branch.summary.stop_reason, ContinuationStopReason::kTargetReached)
      << branch.summary.BriefReport();
  EXPECT_EQ(branch.summary.corrector, "ceres");
  EXPECT_EQ(branch.parameter_name, "tilt");
  EXPECT_EQ(branch.state_names, (std::vector<std::string>{"q1", "q2", "p1", "p2"}));

  // Up to the upper fold, back through the saddle, down to the lower fold, up to s = 1/2
  // on the other well.
  const Eigen::VectorXd& last = family.state(branch.points.size() - 1);
  EXPECT_EQ(branch.points.back().parameter, 0.5);
  EXPECT_LT(last[0], -1.0);
  EXPECT_NEAR(last[0] * last[0] * last[0] - last[0] + 0.5, 0.0, 1e-12);

  // Every point is an equilibrium of its own system, checked independently.
  for (std::size_t i = 0; i < branch.points.size(); ++i) {
    const Eigen::VectorXd& z = family.state(i);
    const double f = tilted_well(branch.points[i].parameter)->vector_field(z).cwiseAbs().maxCoeff();
    EXPECT_LE(f, 1e-12) << "tilt = " << branch.points[i].parameter;
    EXPECT_LE(branch.points[i].residual, 1e-12);
    EXPECT_NEAR(z[1], 0.0, 1e-12);
    EXPECT_NEAR(z[2], 0.0, 1e-12);
    EXPECT_NEAR(z[3], 0.0, 1e-12);
  }

  std::vector<const SpecialPoint*> folds, saddle_nodes;
  for (const SpecialPoint& p : branch.special_points) {
    if (p.type == SpecialPointType::kFold) folds.push_back(&p);
    if (p.type == SpecialPointType::kBranchSaddleNode) saddle_nodes.push_back(&p);
  }
  ASSERT_EQ(folds.size(), 2u);
  ASSERT_EQ(saddle_nodes.size(), 2u);
  EXPECT_EQ(branch.special_points.size(), 4u);
  EXPECT_NEAR(folds[0]->parameter, fold_tilt(), 1e-8);
  EXPECT_NEAR(folds[0]->state[0], 1.0 / std::sqrt(3.0), 1e-8);
  EXPECT_NEAR(folds[1]->parameter, -fold_tilt(), 1e-8);
  EXPECT_NEAR(folds[1]->state[0], -1.0 / std::sqrt(3.0), 1e-8);
  // The stability changes where the family folds: center -> saddle -> center.
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR(saddle_nodes[k]->parameter, folds[k]->parameter, 1e-8);
    EXPECT_NEAR(saddle_nodes[k]->state[0], folds[k]->state[0], 1e-4);
    EXPECT_TRUE(saddle_nodes[k]->located);
  }
  EXPECT_EQ(saddle_nodes[0]->unstable_before, 0);
  EXPECT_EQ(saddle_nodes[0]->unstable_after, 1);
  EXPECT_EQ(saddle_nodes[1]->unstable_before, 1);
  EXPECT_EQ(saddle_nodes[1]->unstable_after, 0);

  // The saddle rates exist exactly on the unstable part and match the closed form.
  ASSERT_EQ(family.saddle.size(), branch.points.size());
  int saddles = 0;
  for (std::size_t i = 0; i < branch.points.size(); ++i) {
    const BranchPoint& point = branch.points[i];
    ASSERT_TRUE(point.unstable_count.has_value());
    EXPECT_EQ(family.saddle[i].has_value(), *point.unstable_count == 1)
        << "tilt = " << point.parameter << ", q1 = " << point.state[0];
    if (family.saddle[i]) {
      ++saddles;
      const double q1 = point.state[0];
      EXPECT_NEAR(family.saddle[i]->lambda, std::sqrt(1.0 - 3.0 * q1 * q1), 1e-8);
      ASSERT_EQ(family.saddle[i]->omegas.size(), 1u);
      EXPECT_NEAR(family.saddle[i]->omega_p(), 1.0, 1e-10);
    }
  }
  EXPECT_GT(saddles, 5);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::cout << std::setprecision(17) << "tilted well folds: tilt = " << folds[0]->parameter
            << " (error " << folds[0]->parameter - fold_tilt() << ", q1 error "
            << folds[0]->state[0] - 1.0 / std::sqrt(3.0) << "), " << folds[1]->parameter
            << " (error " << folds[1]->parameter + fold_tilt() << ", q1 error "
            << folds[1]->state[0] + 1.0 / std::sqrt(3.0)
            << ")\nsaddle-nodes at tilt = " << saddle_nodes[0]->parameter
            << " (q1 - fold q1 = " << saddle_nodes[0]->state[0] - folds[0]->state[0] << "), "
            << saddle_nodes[1]->parameter
            << " (q1 - fold q1 = " << saddle_nodes[1]->state[0] - folds[1]->state[0] << ")\n"
            << std::setprecision(6) << saddles << " saddle points of " << branch.points.size()
            << "; " << branch.summary.BriefReport() << "; with the saddle rates " << seconds
            << " s\n";
  for (const BranchPoint& point : branch.points) {
    std::cout << point.newton_iterations << (&point == &branch.points.back() ? "\n" : " ");
  }
}

// The tilted well in three degrees of freedom: a third coordinate of frequency 2, and a
// coupling that moves both centre frequencies along the family,
//   V = -q1^2 / 2 + q1^4 / 4 + s q1 + q2^2 / 2 + 2 q3^2 + epsilon q1^2 (q2^2 + q3^2) / 2.
// Equilibria: p = 0, q2 = q3 = 0 and q1^3 - q1 + s = 0, as in 2 DOF; on the middle part the
// saddle has lambda = sqrt(1 - 3 q1^2) and the centre frequencies sqrt(1 + epsilon q1^2),
// sqrt(4 + epsilon q1^2).
struct TiltedWell3 {
  static constexpr int degrees_of_freedom = 3;
  static constexpr double kEpsilon = 0.5;
  double tilt = 0.0;

  template <class T>
  T hamiltonian(const CoordinatesT<T, 3>& q, const CoordinatesT<T, 3>& p) const {
    const T transverse = q[1] * q[1] + q[2] * q[2];
    return 0.5 * p.squaredNorm() - 0.5 * q[0] * q[0] + 0.25 * q[0] * q[0] * q[0] * q[0] +
           tilt * q[0] + 0.5 * q[1] * q[1] + 2.0 * q[2] * q[2] +
           0.5 * kEpsilon * q[0] * q[0] * transverse;
  }
};

TEST(continuationEquilibriumFamily, ThreeDegreesOfFreedomThroughBothFolds) {
  const SystemAtParameter well = [](double s) { return make_system(TiltedWell3{s}); };
  Eigen::VectorXd guess = Eigen::VectorXd::Zero(6);
  guess << 1.2, 0.1, -0.1, 0.0, 0.0, 0.0;
  const Equilibrium start = solve_equilibrium(*well(-0.5), guess);
  EquilibriumContinuationOptions options;
  options.parameter_name = "tilt";
  const EquilibriumBranch family = continue_equilibrium(well, start.state, -0.5, 0.5, options);
  const Branch& branch = family.branch;
  ASSERT_EQ(branch.summary.stop_reason, ContinuationStopReason::kTargetReached)
      << branch.summary.BriefReport();
  EXPECT_EQ(branch.state_names, (std::vector<std::string>{"q1", "q2", "q3", "p1", "p2", "p3"}));
  EXPECT_EQ(family.degrees_of_freedom(), 3);
  for (std::size_t i = 0; i < branch.points.size(); ++i) {
    const Eigen::VectorXd& z = family.state(i);
    ASSERT_EQ(z.size(), 6);
    const double s = branch.points[i].parameter;
    EXPECT_NEAR(z[0] * z[0] * z[0] - z[0] + s, 0.0, 1e-12) << "tilt = " << s;
    EXPECT_LE(z.tail(5).cwiseAbs().maxCoeff(), 1e-12) << "tilt = " << s;
  }
  std::vector<double> folds;
  for (const SpecialPoint& p : branch.special_points) {
    if (p.type == SpecialPointType::kFold) folds.push_back(p.parameter);
  }
  ASSERT_EQ(folds.size(), 2u);
  EXPECT_NEAR(folds[0], fold_tilt(), 1e-8);
  EXPECT_NEAR(folds[1], -fold_tilt(), 1e-8);
  int saddles = 0;
  for (std::size_t i = 0; i < branch.points.size(); ++i) {
    ASSERT_TRUE(branch.points[i].unstable_count.has_value());
    EXPECT_EQ(branch.points[i].eigenvalues.size(), 6);
    EXPECT_EQ(family.saddle[i].has_value(), *branch.points[i].unstable_count == 1);
    if (!family.saddle[i]) continue;
    ++saddles;
    const double q1 = family.state(i)[0];
    const SaddleRates& rates = *family.saddle[i];
    EXPECT_NEAR(rates.lambda, std::sqrt(1.0 - 3.0 * q1 * q1), 1e-8);
    ASSERT_EQ(rates.omegas.size(), 2u);
    EXPECT_NEAR(rates.omegas[0], std::sqrt(1.0 + TiltedWell3::kEpsilon * q1 * q1), 1e-10);
    EXPECT_NEAR(rates.omegas[1], std::sqrt(4.0 + TiltedWell3::kEpsilon * q1 * q1), 1e-10);
    EXPECT_EQ(rates.omega_p(), rates.omegas[0]);
  }
  EXPECT_GT(saddles, 5);
}

TEST(continuationEquilibriumFamily, NewtonCorrectorAgrees) {
  const EquilibriumBranch ceres = tilted_family(EquilibriumCorrector::kCeres);
  const EquilibriumBranch newton = tilted_family(EquilibriumCorrector::kNewton);
  ASSERT_EQ(newton.branch.summary.stop_reason, ContinuationStopReason::kTargetReached);
  EXPECT_EQ(newton.branch.summary.corrector, "newton");
  ASSERT_EQ(newton.branch.special_points.size(), ceres.branch.special_points.size());
  for (std::size_t k = 0; k < newton.branch.special_points.size(); ++k) {
    EXPECT_EQ(newton.branch.special_points[k].type, ceres.branch.special_points[k].type);
    EXPECT_NEAR(newton.branch.special_points[k].parameter, ceres.branch.special_points[k].parameter,
                1e-9);
  }
  EXPECT_LT(
      (newton.state(newton.branch.points.size() - 1) - ceres.state(ceres.branch.points.size() - 1))
          .cwiseAbs()
          .maxCoeff(),
      1e-12);
}

TEST(continuationEquilibriumFamily, BadInputThrowsNamingTheValue) {
  const Eigen::VectorXd z0 = Eigen::Vector4d(1.19148788395, 0.0, 0.0, 0.0);
  auto message = [&](const std::function<void()>& run) {
    try {
      run();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  // Named rather than value-initialized temporaries, which GCC 12 warns about here.
  const EquilibriumContinuationOptions defaults;
  EXPECT_NE(message([&] {
              continue_equilibrium(tilted_well, z0, -0.5, -0.5, defaults);
            }).find("s_target (-0.5) equals s0"),
            std::string::npos);
  EXPECT_NE(message([&] {
              continue_equilibrium(tilted_well, Eigen::VectorXd::Constant(4, std::nan("")), -0.5,
                                   0.5, defaults);
            }).find("non-finite"),
            std::string::npos);
  EXPECT_NE(message([&] {
              continue_equilibrium({}, z0, -0.5, 0.5, defaults);
            }).find("system_at is empty"),
            std::string::npos);
  EXPECT_NE(message([&] {
              continue_equilibrium(tilted_well, Eigen::VectorXd::Zero(6), -0.5, 0.5, defaults);
            }).find("z0 has 6 components, the state of the system's 2 degrees of freedom 4"),
            std::string::npos);
  EXPECT_NE(message([&] {
              continue_equilibrium([](double) { return std::unique_ptr<DynamicalSystem>(); }, z0,
                                   -0.5, 0.5, defaults);
            }).find("system_at(s0) returned no system"),
            std::string::npos);
  EquilibriumContinuationOptions options;
  options.parameter_difference_step = -1.0;
  EXPECT_NE(message([&] {
              continue_equilibrium(tilted_well, z0, -0.5, 0.5, options);
            }).find("parameter_difference_step (-1)"),
            std::string::npos);
  options = defaults;
  options.continuation.min_step = 1.0;
  EXPECT_NE(message([&] {
              continue_equilibrium(tilted_well, z0, -0.5, 0.5, options);
            }).find("min_step (1) must not exceed max_step (0.1)"),
            std::string::npos);
}

}  // namespace
}  // namespace escape
