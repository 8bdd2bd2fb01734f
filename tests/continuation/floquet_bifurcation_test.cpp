#include "escape/continuation/floquet_bifurcation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "pendulum_problem.hpp"

namespace escape {
namespace {

using testing::kPi;
using testing::pendulum;
using testing::small_orbit;

// The pendulum and the oscillator coupled by q2^2 g(q1), g = a (1 - cos q1) + b sin q1: the
// plane q2 = p2 = 0 stays invariant (the reflection R = diag(1, 1, -1, -1) is a symmetry),
// the oscillator's linearization along the pendulum orbit is a Hill equation forced with the
// orbit's period, and its pair leaves the unit circle (with a Jordan block) through +1 or -1
// in an instability tongue near a resonance sqrt(2) T ~ j pi: a pitchfork at +1, whose branch
// has q2 != 0. The even coupling a forces at half the period (tongues at +1 only), the odd
// one b at the period. Uncoupled, the pair would only touch +-1, and the resonant oscillator's
// phase would be free.
PeriodicOrbitProblem coupled_pendulum(double a, double b) {
  PeriodicOrbitProblem p;
  p.dimension = 4;
  p.field = [a, b](const Eigen::VectorXd& x, Eigen::VectorXd* f, Eigen::MatrixXd* jacobian) {
    const double q1 = x[0], q2 = x[2];
    const double g = a * (1.0 - std::cos(q1)) + b * std::sin(q1);
    const double g1 = a * std::sin(q1) + b * std::cos(q1);
    const double g2 = a * std::cos(q1) - b * std::sin(q1);
    f->resize(4);
    (*f)[0] = x[1];
    (*f)[1] = -std::sin(q1) - q2 * q2 * g1;
    (*f)[2] = x[3];
    (*f)[3] = -2.0 * q2 - 2.0 * q2 * g;
    if (jacobian != nullptr) {
      jacobian->setZero(4, 4);
      (*jacobian)(0, 1) = 1.0;
      (*jacobian)(1, 0) = -std::cos(q1) - q2 * q2 * g2;
      (*jacobian)(1, 2) = -2.0 * q2 * g1;
      (*jacobian)(2, 3) = 1.0;
      (*jacobian)(3, 0) = -2.0 * q2 * g1;
      (*jacobian)(3, 2) = -2.0 - 2.0 * g;
    }
    return true;
  };
  p.integral = [a, b](const Eigen::VectorXd& x, Eigen::VectorXd* gradient) {
    const double q1 = x[0], q2 = x[2];
    const double g = a * (1.0 - std::cos(q1)) + b * std::sin(q1);
    if (gradient != nullptr) {
      gradient->resize(4);
      (*gradient)[0] = std::sin(q1) + q2 * q2 * (a * std::sin(q1) + b * std::cos(q1));
      (*gradient)[1] = x[1];
      (*gradient)[2] = 2.0 * q2 + 2.0 * q2 * g;
      (*gradient)[3] = x[3];
    }
    return 0.5 * x[1] * x[1] + 1.0 - std::cos(q1) + 0.5 * x[3] * x[3] + q2 * q2 + q2 * q2 * g;
  };
  p.section_normal = Eigen::VectorXd::Unit(4, 0);
  return p;
}

// The monodromy of x0 over T by RK4 on the orbit and its variational equations.
Eigen::Matrix4d rk4_monodromy(const PeriodicOrbitProblem& p, const Eigen::VectorXd& x0,
                              double period) {
  const int steps = 4000;
  const double h = period / steps;
  Eigen::VectorXd x = x0;
  Eigen::MatrixXd phi = Eigen::MatrixXd::Identity(4, 4);
  auto rhs = [&p](const Eigen::VectorXd& y, const Eigen::MatrixXd& v, Eigen::VectorXd* dy,
                  Eigen::MatrixXd* dv) {
    Eigen::MatrixXd a;
    p.field(y, dy, &a);
    *dv = a * v;
  };
  Eigen::VectorXd k1, k2, k3, k4;
  Eigen::MatrixXd l1, l2, l3, l4;
  for (int i = 0; i < steps; ++i) {
    rhs(x, phi, &k1, &l1);
    rhs(x + 0.5 * h * k1, phi + 0.5 * h * l1, &k2, &l2);
    rhs(x + 0.5 * h * k2, phi + 0.5 * h * l2, &k3, &l3);
    rhs(x + h * k3, phi + h * l3, &k4, &l4);
    x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    phi += h / 6.0 * (l1 + 2.0 * l2 + 2.0 * l3 + l4);
  }
  return phi;
}

// The oscillator's pair along the coupled families, checked on the true flow: at each
// located crossing the monodromy from RK4 on the variational equations (4000 steps) has the
// trace of the oscillator block at +2 (branch point) or -2 (period doubling). The pair enters
// and leaves each tongue through the same multiplier: the crossings come in pairs of one
// type; period doublings need the odd coupling, the even one alone gives branch points only.
TEST(continuationFloquetBifurcations, CrossingsAreLocatedOnTheTrueFlow) {
  for (const auto& [a, b, type] : {std::tuple{0.5, 0.5, FloquetPointType::kPeriodDoubling},
                                   std::tuple{0.5, 0.0, FloquetPointType::kBranchPoint}}) {
    const PeriodicOrbitProblem p = coupled_pendulum(a, b);
    const PeriodicOrbitSolution start = small_orbit(p, 0.05);
    PeriodicFamilyOptions options;
    options.target = 1.9;
    const PeriodicFamily family = continue_periodic_family(p, start, options);
    ASSERT_EQ(family.summary.stop, PeriodicFamilyStop::kTargetReached)
        << family.summary.BriefReport();
    const std::vector<FloquetSpecialPoint> points = floquet_special_points(p, family);
    ASSERT_GE(points.size(), 2u);
    ASSERT_EQ(points.size() % 2, 0u);
    for (std::size_t k = 0; k < points.size(); k += 2) {
      EXPECT_EQ(points[k].type, points[k + 1].type) << k;
    }
    EXPECT_TRUE(std::any_of(points.begin(), points.end(),
                            [type](const auto& sp) { return sp.type == type; }));
    double previous = start.parameter;
    for (const FloquetSpecialPoint& sp : points) {
      if (b == 0.0) {
        EXPECT_EQ(sp.type, FloquetPointType::kBranchPoint);
      }
      EXPECT_TRUE(sp.located()) << sp.message;
      EXPECT_EQ(sp.pair, 0);
      EXPECT_GT(sp.orbit.parameter, previous);
      previous = sp.orbit.parameter;
      EXPECT_LE(std::abs(sp.test_value), 1e-9) << sp.message;
      ASSERT_EQ(sp.multipliers.traces.size(), 1u);
      EXPECT_EQ(sp.multipliers.all.size(), 4u);
      const Eigen::Matrix4d m = rk4_monodromy(p, sp.orbit.initial_state(), sp.orbit.period);
      const double trace = m(2, 2) + m(3, 3);
      EXPECT_NEAR(trace, sp.type == FloquetPointType::kBranchPoint ? 2.0 : -2.0, 1e-7)
          << sp.message;
    }
  }
}

// Switching at the first branch point of the coupled family: both signs of the amplitude
// give a branch with the oscillator excited, continued to s_bp + 0.05; the two are mirror
// images (R x+(tau) = x-(tau) at the same s), and the first orbits' period is the branch
// point's to O(amplitude^2).
TEST(continuationFloquetBifurcations, BranchSwitchAtAPitchforkGivesMirrorBranches) {
  const PeriodicOrbitProblem p = coupled_pendulum(0.5, 0.0);
  const PeriodicOrbitSolution start = small_orbit(p, 0.05);
  PeriodicFamilyOptions options;
  options.target = 1.5;
  const PeriodicFamily family = continue_periodic_family(p, start, options);
  ASSERT_EQ(family.summary.stop, PeriodicFamilyStop::kTargetReached);
  const std::vector<FloquetSpecialPoint> points = floquet_special_points(p, family);
  const auto bp_it = std::find_if(points.begin(), points.end(), [](const auto& sp) {
    return sp.type == FloquetPointType::kBranchPoint;
  });
  ASSERT_NE(bp_it, points.end());
  ASSERT_TRUE(bp_it->located()) << bp_it->message;
  const PeriodicOrbitSolution& bp = bp_it->orbit;

  const Eigen::Vector4d reflection(1.0, 1.0, -1.0, -1.0);
  const BranchDirection d = symmetry_breaking_direction(p, bp, reflection);
  EXPECT_LE(d.commutator, 1e-12);
  EXPECT_LE(d.residual, 1e-7);
  EXPECT_EQ(d.initial.head(2).norm(), 0.0);
  EXPECT_NEAR(d.initial.norm(), 1.0, 1e-14);

  std::vector<PeriodicOrbitSolution> ends;
  for (const double sign : {1.0, -1.0}) {
    BranchSwitchOptions s;
    s.amplitude = sign * 1e-3;
    s.continuation.target = bp.parameter + 0.05;
    const BranchSwitch sw = switch_branch(p, bp, reflection, s);
    ASSERT_TRUE(sw.first.converged()) << sw.first.message;
    ASSERT_TRUE(sw.ok) << sw.message;
    EXPECT_NEAR(sw.first.orbit.period, bp.period, 1e-4 * bp.period);
    // Off the invariant plane, on the side of the amplitude's sign.
    const Eigen::VectorXd first = sw.first.orbit.initial_state() - bp.initial_state();
    EXPECT_GT(sign * first.tail(2).dot(d.initial.tail(2)), 0.0);
    const PeriodicOrbitSolution& last = sw.branch.orbits.back();
    EXPECT_NEAR(last.parameter, bp.parameter + 0.05, 1e-14);
    EXPECT_GT(last.values.bottomRows(2).cwiseAbs().maxCoeff(), 0.05);
    EXPECT_NEAR(p.integral(last.initial_state(), nullptr), last.parameter, 1e-12);
    EXPECT_NEAR(last.unfolding, 0.0, 1e-10);
    ends.push_back(last);
  }
  EXPECT_NEAR(ends[0].period, ends[1].period, 1e-10 * ends[0].period);
  for (double tau = 0.0; tau < 1.0; tau += 0.05) {
    const Eigen::VectorXd mirrored = reflection.asDiagonal() * ends[0].at(tau);
    EXPECT_LE((mirrored - ends[1].at(tau)).cwiseAbs().maxCoeff(), 1e-9) << tau;
  }
}

// With the problem's true flow (here RK4 on the variational equations) orbit_monodromy
// integrates the monodromy from its base point, and the multipliers keep the structure of a
// Hamiltonian orbit: error (pairs' products and the trivial pair) below 1e-6, the pair's trace
// that of the monodromy at x(0). A transition that fails falls back on the collocation's
// transfer matrices and says so.
TEST(continuationFloquetBifurcations, MultipliersFromTheFlowKeepTheStructure) {
  PeriodicOrbitProblem p = coupled_pendulum(0.5, 0.0);
  int calls = 0;
  p.transition = [&p, &calls](const Eigen::VectorXd& x, double duration,
                              Eigen::MatrixXd* transition, std::string*) {
    ++calls;
    *transition = rk4_monodromy(p, x, duration);
    return true;
  };
  const PeriodicOrbitSolution start = small_orbit(p, 0.05);
  PeriodicFamilyOptions options;
  options.target = 1.5;
  const PeriodicFamily family = continue_periodic_family(p, start, options);
  ASSERT_EQ(family.summary.stop, PeriodicFamilyStop::kTargetReached);
  const std::vector<FloquetMultipliers> all = orbit_multipliers(p, family.orbits);
  ASSERT_EQ(all.size(), family.orbits.size());
  EXPECT_EQ(calls, static_cast<int>(family.orbits.size()));
  for (std::size_t i = 0; i < all.size(); ++i) {
    const PeriodicOrbitSolution& o = family.orbits[i];
    const FloquetMultipliers& m = all[i];
    EXPECT_LE(m.error, 1e-6) << o.parameter;
    EXPECT_NEAR(m.trivial.first, 1.0, 1e-6) << o.parameter;
    EXPECT_NEAR(m.trivial.second, 1.0, 1e-6) << o.parameter;
    ASSERT_EQ(m.pairs.size(), 1u);
    EXPECT_LE(std::abs(m.pairs[0].first * m.pairs[0].second - 1.0), m.error);
    const FloquetMultipliers at_start =
        floquet_multipliers(p, o, rk4_monodromy(p, o.initial_state(), o.period));
    EXPECT_NEAR(m.traces[0], at_start.traces[0], 1e-7) << o.parameter;
  }
  // The base point is a mesh value of the orbit.
  const PeriodicOrbitSolution& last = family.orbits.back();
  const OrbitMonodromy om = orbit_monodromy(p, last);
  EXPECT_TRUE(om.from_flow);
  EXPECT_TRUE(om.message.empty()) << om.message;
  EXPECT_EQ(om.state, last.values.col(om.mesh_point * last.degree));
  EXPECT_EQ(om.tau, last.mesh[om.mesh_point]);

  p.transition = [](const Eigen::VectorXd&, double, Eigen::MatrixXd*, std::string* failure) {
    *failure = "integration failed";
    return false;
  };
  const OrbitMonodromy fallback = orbit_monodromy(p, last);
  EXPECT_FALSE(fallback.from_flow);
  EXPECT_NE(fallback.message.find("integration failed"), std::string::npos) << fallback.message;
  EXPECT_TRUE(fallback.matrix.allFinite());
  EXPECT_LE(floquet_multipliers(p, fallback).error, 1e-6);
}

TEST(continuationFloquetBifurcations, BadInputIsRejected) {
  const PeriodicOrbitProblem p = pendulum(1);
  const PeriodicOrbitSolution o = small_orbit(p, 0.05);
  EXPECT_THROW(floquet_multipliers(p, o, Eigen::MatrixXd::Identity(3, 3)), std::invalid_argument);
  EXPECT_THROW(symmetry_breaking_direction(p, o, Eigen::Vector4d(1, 1, 1, 1)),
               std::invalid_argument);
  EXPECT_THROW(symmetry_breaking_direction(p, o, Eigen::Vector4d(1, 1, 0.5, -1)),
               std::invalid_argument);
  EXPECT_THROW(symmetry_breaking_direction(p, o, Eigen::Vector3d(1, 1, -1)), std::invalid_argument);
  BranchSwitchOptions s;
  s.amplitude = 0.0;
  s.continuation.target = 1.0;
  EXPECT_THROW(switch_branch(p, o, Eigen::Vector4d(1, 1, -1, -1), s), std::invalid_argument);
  // A reflection the family does not have: the pendulum's own q1 -> -q1 with p1 kept.
  s.amplitude = 1e-3;
  EXPECT_THROW(switch_branch(p, o, Eigen::Vector4d(-1, 1, 1, 1), s), std::invalid_argument);
  FloquetBifurcationOptions f;
  f.parameter_tolerance = 0.0;
  PeriodicFamily family;
  EXPECT_THROW(floquet_special_points(p, family, f), std::invalid_argument);
  family.orbits.push_back(o);
  EXPECT_THROW(floquet_special_points(p, family, std::vector<FloquetMultipliers>{}),
               std::invalid_argument);
  OrbitMonodromy wrong;
  wrong.state = Eigen::VectorXd::Zero(3);
  wrong.matrix = Eigen::MatrixXd::Identity(3, 3);
  EXPECT_THROW(floquet_multipliers(p, wrong), std::invalid_argument);
}

}  // namespace
}  // namespace escape
