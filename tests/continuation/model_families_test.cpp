// Equilibrium families of the paper's models (continue_equilibrium on real models): the
// ship's capsize saddles as the damping changes (they must not move), and the arch's five
// equilibria as the imperfection grows (types kept, agreement with direct Ceres solves,
// the fold where a saddle meets a well).

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <utility>

#include "escape/continuation/equilibrium_family.hpp"
#include "escape/core/critical_points.hpp"
#include "escape/core/equilibrium.hpp"
#include "escape/core/linearization.hpp"
#include "escape/core/models/arch.hpp"
#include "escape/core/models/ship.hpp"

namespace escape {
namespace {

// ---------------------------------------------------------------------------------------
// Ship: Q = -(c_1 p_X, c_2 p_Y) vanishes at p = 0, so the saddles (+-1, 1/2, 0, 0) are
// equilibria for every damping. Continuing in c_1 or c_2 must leave them exactly in place.

EquilibriumBranch ship_family(const std::string& parameter, double x_saddle, double other) {
  const SystemAtParameter system_at = [parameter, other](double c) {
    ShipParameters p;
    p.c_1 = parameter == "c_1" ? c : other;
    p.c_2 = parameter == "c_2" ? c : other;
    return make_system(ShipRollPitch(p));
  };
  EquilibriumContinuationOptions options;
  options.parameter_name = parameter;
  options.continuation.max_step = 0.05;  // enough points to test "every point"
  return continue_equilibrium(system_at, Eigen::Vector4d(x_saddle, 0.5, 0.0, 0.0), 0.0, 0.5,
                              options);
}

TEST(continuationModelFamilies, ShipSaddlesDoNotMoveWithDamping) {
  for (const std::string parameter : {"c_1", "c_2"}) {
    for (double x_saddle : {1.0, -1.0}) {
      for (double other : {0.0, 0.1}) {
        SCOPED_TRACE(parameter + " at X = " + std::to_string(x_saddle) + ", other damping " +
                     std::to_string(other));
        const EquilibriumBranch family = ship_family(parameter, x_saddle, other);
        const Branch& branch = family.branch;
        ASSERT_EQ(branch.summary.stop_reason, ContinuationStopReason::kTargetReached)
            << branch.summary.BriefReport();
        EXPECT_EQ(branch.points.back().parameter, 0.5);
        ASSERT_GE(branch.points.size(), 10u);
        const Eigen::VectorXd undamped = Eigen::Vector4d(x_saddle, 0.5, 0.0, 0.0);
        for (std::size_t i = 0; i < branch.points.size(); ++i) {
          EXPECT_LE((family.state(i) - undamped).cwiseAbs().maxCoeff(), 1e-12)
              << "at " << parameter << " = " << branch.points[i].parameter;
          // Still an index-1 saddle, with the rates of the undamped one (M does not change).
          ASSERT_TRUE(family.saddle[i].has_value());
          EXPECT_NEAR(family.saddle[i]->lambda, family.saddle[0]->lambda, 1e-10);
          EXPECT_NEAR(family.saddle[i]->omega_p(), family.saddle[0]->omega_p(), 1e-10);
        }
        // Damping changes no stability here: no fold, no special point.
        EXPECT_TRUE(branch.special_points.empty());
      }
    }
  }
}

// ---------------------------------------------------------------------------------------
// Arch: the equilibria of the default clamped arch followed in gamma_1 from the symmetric
// case, at a fixed small gamma_2 (which breaks the Y -> -Y symmetry, so a saddle meets a
// well in a generic fold rather than in a pitchfork). Found here: W2 and S1 meet at
// gamma_1 = 9.449e-4 m; W1, S2 and H go on unchanged in type to kGamma1Max.
//
// The corrector is Ceres, as for every equilibrium family; the same branch with Newton is
// checked against it at the end.

constexpr double kGamma2 = 2e-5;  // [m], as in docs/models/arch.md
constexpr double kGamma1Max = 1.2e-3;
constexpr double kFoldGamma1 = 9.44911e-4;

ArchParameters arch_parameters(double gamma_1, double gamma_2 = kGamma2) {
  ArchParameters p;
  p.gamma_1 = gamma_1;
  p.gamma_2 = gamma_2;
  return p;
}

std::unique_ptr<DynamicalSystem> arch_at(double gamma_1) {
  return make_system(ShallowArch(arch_parameters(gamma_1)));
}

// Type of the equilibrium z of the arch at gamma_1 (conservative, so M decides).
CriticalPointType arch_type(double gamma_1, const Eigen::VectorXd& z) {
  return classify_hamiltonian_spectrum(Matrix4(linearize(*arch_at(gamma_1), z).M));
}

// The named equilibrium of the arch at gamma = (gamma_1, kGamma2), solved directly by Ceres
// from the registry's guess (arch_equilibria: the symmetric closed form continued in ten
// natural-parameter steps).
Eigen::VectorXd direct_solve(const std::string& name, double gamma_1) {
  for (const ArchEquilibrium& e : arch_equilibria(arch_parameters(gamma_1))) {
    if (e.name == name) return solve_equilibrium(*arch_at(gamma_1), Eigen::VectorXd(e.state)).state;
  }
  ADD_FAILURE() << "no equilibrium " << name;
  return Eigen::VectorXd::Zero(4);
}

EquilibriumBranch arch_family(const std::string& name,
                              EquilibriumCorrector corrector = EquilibriumCorrector::kCeres) {
  EquilibriumContinuationOptions options;
  options.parameter_name = "gamma_1";
  options.corrector = corrector;
  // The states are ~1e-3 m: steps on the scale of the imperfection.
  options.continuation.initial_step = 1e-5;
  options.continuation.max_step = 2e-5;
  options.continuation.min_step = 1e-12;
  options.continuation.max_steps = 400;
  options.continuation.parameter_min = 0.0;
  return continue_equilibrium(arch_at, direct_solve(name, 0.0), 0.0, kGamma1Max, options);
}

// The first pair of points bracketing gamma_1, interpolated, corrected by Ceres.
Eigen::VectorXd on_branch(const EquilibriumBranch& family, double gamma_1) {
  const auto& points = family.branch.points;
  for (std::size_t i = 1; i < points.size(); ++i) {
    const double s0 = points[i - 1].parameter, s1 = points[i].parameter;
    if ((s0 - gamma_1) * (s1 - gamma_1) > 0.0) continue;
    const double t = (gamma_1 - s0) / (s1 - s0);
    const Eigen::VectorXd guess = (1 - t) * family.state(i - 1) + t * family.state(i);
    return solve_equilibrium(*arch_at(gamma_1), guess).state;
  }
  ADD_FAILURE() << "gamma_1 = " << gamma_1 << " not on the branch";
  return Eigen::VectorXd::Zero(4);
}

struct ArchCase {
  std::string name;
  CriticalPointType type;
};

// Every point up to `end` is an equilibrium of the expected type; the branch agrees with
// the direct solves at sampled gamma_1 < `sample_max`.
void check_arch_family(const ArchCase& c, const EquilibriumBranch& family, std::size_t end,
                       double sample_max) {
  const Branch& branch = family.branch;
  for (std::size_t i = 0; i < end; ++i) {
    const double g = branch.points[i].parameter;
    const Eigen::VectorXd& z = family.state(i);
    EXPECT_LE(arch_at(g)->vector_field(z).cwiseAbs().maxCoeff(), 1e-12) << "gamma_1 = " << g;
    EXPECT_EQ(arch_type(g, z), c.type) << "gamma_1 = " << g;
    EXPECT_EQ(family.saddle[i].has_value(), c.type == CriticalPointType::kSaddleCenter);
  }
  for (double g : {1e-4, 3e-4, 6e-4, 9e-4, 1.2e-3}) {
    if (g >= sample_max) continue;
    // Positions ~1e-3 m, solved to max |f| <= 1e-11: agreement to 1e-12 m.
    EXPECT_LE((on_branch(family, g) - direct_solve(c.name, g)).head<2>().cwiseAbs().maxCoeff(),
              1e-12)
        << c.name << " at gamma_1 = " << g;
  }
}

TEST(continuationModelFamilies, ArchEquilibriaKeepTheirTypeAsTheImperfectionGrows) {
  for (const ArchCase& c : {ArchCase{"W1", CriticalPointType::kCenterCenter},
                            ArchCase{"S2", CriticalPointType::kSaddleCenter},
                            ArchCase{"H", CriticalPointType::kSaddleSaddle}}) {
    SCOPED_TRACE(c.name);
    const EquilibriumBranch family = arch_family(c.name);
    const Branch& branch = family.branch;
    ASSERT_EQ(branch.summary.stop_reason, ContinuationStopReason::kTargetReached)
        << branch.summary.BriefReport();
    EXPECT_TRUE(branch.special_points.empty());
    ASSERT_GE(branch.points.size(), 20u);
    check_arch_family(c, family, branch.points.size(), kGamma1Max + 1e-9);
    // Newton as the corrector reaches the same end point.
    const EquilibriumBranch newton = arch_family(c.name, EquilibriumCorrector::kNewton);
    ASSERT_EQ(newton.branch.summary.stop_reason, ContinuationStopReason::kTargetReached);
    EXPECT_LE(
        (newton.state(newton.branch.points.size() - 1) - family.state(branch.points.size() - 1))
            .cwiseAbs()
            .maxCoeff(),
        1e-12);
    std::cout << c.name << ": " << branch.summary.BriefReport() << "\n";
  }
}

// W2 and S1 are one branch: from W2 it folds at gamma_1 = 9.449e-4 m (the well meets the
// saddle, a zero eigenvalue of the Hessian of U) and comes back to gamma_1 = 0 as S1; the
// same read from S1.
TEST(continuationModelFamilies, ArchWellAndSaddleMeetInAFold) {
  for (const auto& [from, to] :
       {std::pair<ArchCase, ArchCase>{{"W2", CriticalPointType::kCenterCenter},
                                      {"S1", CriticalPointType::kSaddleCenter}},
        std::pair<ArchCase, ArchCase>{{"S1", CriticalPointType::kSaddleCenter},
                                      {"W2", CriticalPointType::kCenterCenter}}}) {
    SCOPED_TRACE(from.name);
    const EquilibriumBranch family = arch_family(from.name);
    const Branch& branch = family.branch;
    ASSERT_EQ(branch.summary.stop_reason, ContinuationStopReason::kParameterLeftBounds)
        << branch.summary.BriefReport();
    EXPECT_EQ(branch.points.back().parameter, 0.0);
    EXPECT_LE(
        (family.state(branch.points.size() - 1) - direct_solve(to.name, 0.0)).cwiseAbs().maxCoeff(),
        1e-12);
    ASSERT_EQ(branch.special_points.size(), 2u);
    const SpecialPoint* fold = nullptr;
    const SpecialPoint* saddle_node = nullptr;
    for (const SpecialPoint& p : branch.special_points) {
      if (p.type == SpecialPointType::kFold) fold = &p;
      if (p.type == SpecialPointType::kBranchSaddleNode) saddle_node = &p;
    }
    ASSERT_NE(fold, nullptr);
    ASSERT_NE(saddle_node, nullptr);
    EXPECT_TRUE(fold->located);
    EXPECT_NEAR(fold->parameter, kFoldGamma1, 1e-9);
    EXPECT_NEAR(saddle_node->parameter, fold->parameter, 1e-12);
    EXPECT_EQ(*saddle_node->unstable_before, from.type == CriticalPointType::kSaddleCenter ? 1 : 0);
    EXPECT_EQ(*saddle_node->unstable_after, from.type == CriticalPointType::kSaddleCenter ? 0 : 1);
    // At the fold the Hessian of U is singular: the eigenvalue pair of M that passes
    // through zero (its square is the Hessian's eigenvalue over the mass) is tiny next to
    // the centre pair: omega^2 ~ 1.7e-8 of the centre's at the located fold.
    const Eigen::VectorXcd eig = linearize(*arch_at(fold->parameter), fold->state).M.eigenvalues();
    const double small = eig.cwiseAbs().minCoeff(), large = eig.cwiseAbs().maxCoeff();
    EXPECT_LT(small * small, 1e-6 * large * large) << eig.transpose();
    std::cout << from.name << " -> " << to.name << ": fold at gamma_1 = " << fold->parameter
              << " m, (X, Y) = (" << fold->state[0] << ", " << fold->state[1] << ") m; "
              << branch.summary.BriefReport() << "\n";
    // Each side of the fold keeps its type and agrees with the direct solves.
    check_arch_family(from, family, std::size_t(fold->step), kFoldGamma1);
    for (std::size_t i = fold->step + 1; i < branch.points.size(); ++i) {
      EXPECT_EQ(arch_type(branch.points[i].parameter, family.state(i)), to.type);
    }
  }
}

}  // namespace
}  // namespace escape
