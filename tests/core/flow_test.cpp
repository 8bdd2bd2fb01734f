#include "escape/core/flow.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "escape/core/model_registry.hpp"
#include "escape/core/model_system.hpp"
#include "escape/core/models/pcr3bp.hpp"
#include "escape/core/transition_boundary.hpp"
#include "flow_backend.hpp"
#include "test_support.hpp"

namespace escape {
namespace {

// Two uncoupled oscillators of frequencies 1 and 2: q1 = cos t, q2 = 0.5 cos 2t.
struct Oscillators {
  template <class T>
  T hamiltonian(const Vector2T<T>& q, const Vector2T<T>& p) const {
    return 0.5 * p.dot(p) + 0.5 * q[0] * q[0] + 2.0 * q[1] * q[1];
  }
};

// Kepler attraction towards the origin: a radial orbit falls into the singularity.
struct Kepler {
  template <class T>
  T hamiltonian(const Vector2T<T>& q, const Vector2T<T>& p) const {
    using std::sqrt;
    return 0.5 * p.dot(p) - 1.0 / sqrt(q.dot(q));
  }
};

const State kStart(1.0, 0.5, 0.0, 0.0);

State exact(double t) {
  return State(std::cos(t), 0.5 * std::cos(2 * t), -std::sin(t), -std::sin(2 * t));
}

class FlowMethods : public ::testing::TestWithParam<FlowMethod> {};

TEST_P(FlowMethods, DenseOutputMatchesTheExactSolutionForwardAndBackward) {
  const auto system = make_two_dof_system(Oscillators{});
  FlowOptions options;
  options.method = GetParam();
  options.output_times = {0.5, 1.0, 3.0, 7.5};
  const TwoDofFlowResult forward = integrate(*system, kStart, 0.0, 10.0, {}, options);
  ASSERT_EQ(forward.stop, FlowStop::kReachedEnd) << forward.message;
  ASSERT_EQ(forward.samples.size(), 4u);
  // Global error over ~1.6 periods at relative tolerance 1e-12 per step.
  const double tol = 1e-8;
  for (const auto& s : forward.samples) {
    EXPECT_LT((s.z - exact(s.t)).norm(), tol) << to_string(GetParam()) << " t " << s.t;
  }
  EXPECT_LT((forward.z_final - exact(10.0)).norm(), tol);
  EXPECT_GT(forward.steps, 0);
  EXPECT_GT(forward.rhs_evaluations, forward.steps);

  options.output_times = {-2.0};
  const TwoDofFlowResult backward = integrate(*system, kStart, 0.0, -5.0, {}, options);
  ASSERT_EQ(backward.stop, FlowStop::kReachedEnd) << backward.message;
  EXPECT_LT((backward.samples[0].z - exact(-2.0)).norm(), tol);
  EXPECT_LT((backward.z_final - exact(-5.0)).norm(), tol);
}

INSTANTIATE_TEST_SUITE_P(AllMethods, FlowMethods,
                         ::testing::Values(FlowMethod::kFehlberg8, FlowMethod::kVerner6,
                                           FlowMethod::kDormandPrince5, FlowMethod::kAdams,
                                           FlowMethod::kBdf, FlowMethod::kDop853),
                         [](const ::testing::TestParamInfo<FlowMethod>& param_info) {
                           std::string name = to_string(param_info.param);
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

TEST(Flow, EventsHonourDirectionAndTerminalFlag) {
  const auto system = make_two_dof_system(Oscillators{});
  for (FlowMethod method : {FlowMethod::kAdams, FlowMethod::kFehlberg8, FlowMethod::kDop853}) {
    SCOPED_TRACE(to_string(method));
    FlowOptions options;
    options.method = method;
    // q1 = cos t crosses zero at pi/2 (decreasing), 3 pi/2 (increasing), 5 pi/2, ...
    TwoDofFlowEvent down{"q1 = 0 decreasing", [](double, const State& z) { return z[0]; },
                         EventDirection::kDecreasing, false};
    TwoDofFlowEvent up{"q1 = 0 increasing", [](double, const State& z) { return z[0]; },
                       EventDirection::kIncreasing, false};
    const TwoDofFlowResult r =
        integrate(*system, kStart, 0.0, 4 * std::numbers::pi, {down, up}, options);
    ASSERT_EQ(r.stop, FlowStop::kReachedEnd);
    ASSERT_EQ(r.events.size(), 4u);
    for (std::size_t k = 0; k < 4; ++k) {
      EXPECT_NEAR(r.events[k].t, std::numbers::pi / 2 + k * std::numbers::pi, 1e-10);
      EXPECT_EQ(r.events[k].index, k % 2 == 0 ? 0 : 1);
      EXPECT_NEAR(r.events[k].z[0], 0.0, 1e-10);
    }
    up.terminal = true;
    const TwoDofFlowResult stopped =
        integrate(*system, kStart, 0.0, 4 * std::numbers::pi, {down, up}, options);
    EXPECT_EQ(stopped.stop, FlowStop::kTerminalEvent);
    EXPECT_NEAR(stopped.t_final, 1.5 * std::numbers::pi, 1e-10);
    EXPECT_EQ(stopped.events.size(), 2u);
  }
}

// Backward in time, "increasing" means increasing along the integration (as in SUNDIALS):
// the native DOP853 finds the same events as CVODES.
TEST(Flow, BackwardEventsAgreeBetweenDop853AndCvodes) {
  const auto system = make_two_dof_system(Oscillators{});
  const TwoDofFlowEvent up{"q1 = 0 increasing", [](double, const State& z) { return z[0]; },
                           EventDirection::kIncreasing, false};
  const TwoDofFlowEvent stop{"q2 = 0.25 decreasing",
                             [](double, const State& z) { return z[1] - 0.25; },
                             EventDirection::kDecreasing, true};
  FlowOptions adams;
  FlowOptions dop853;
  dop853.method = FlowMethod::kDop853;
  const TwoDofFlowResult a = integrate(*system, kStart, 0.0, -10.0, {up, stop}, adams);
  const TwoDofFlowResult d = integrate(*system, kStart, 0.0, -10.0, {up, stop}, dop853);
  ASSERT_EQ(a.stop, d.stop);
  ASSERT_EQ(a.events.size(), d.events.size());
  ASSERT_FALSE(a.events.empty());
  for (std::size_t k = 0; k < a.events.size(); ++k) {
    EXPECT_EQ(a.events[k].index, d.events[k].index);
    EXPECT_NEAR(a.events[k].t, d.events[k].t, 1e-9);
    EXPECT_LT((a.events[k].z - exact(a.events[k].t)).norm(), 1e-8);
    EXPECT_LT((d.events[k].z - exact(d.events[k].t)).norm(), 1e-8);
  }
  EXPECT_NEAR(a.t_final, d.t_final, 1e-9);
}

// DOP853 locates an event on the step's interpolant to a few ulps of t, and reports the end
// of the final bracket on which the event function has left its old sign: the state given
// for the event is past the crossing, forward and backward in time.
TEST(Flow, Dop853EventsAreLocatedToAFewUlpsOnTheirFarSide) {
  const auto system = make_two_dof_system(Oscillators{});
  FlowOptions options;
  options.method = FlowMethod::kDop853;
  const TwoDofFlowEvent down{"q1 = 0 decreasing", [](double, const State& z) { return z[0]; },
                             EventDirection::kDecreasing, false};
  const TwoDofFlowEvent up{"q1 = 0 increasing", [](double, const State& z) { return z[0]; },
                           EventDirection::kIncreasing, false};
  for (const double t_end : {4 * std::numbers::pi, -4 * std::numbers::pi}) {
    SCOPED_TRACE("t_end " + std::to_string(t_end));
    const TwoDofFlowResult r = integrate(*system, kStart, 0.0, t_end, {down, up}, options);
    ASSERT_EQ(r.stop, FlowStop::kReachedEnd) << r.message;
    ASSERT_EQ(r.events.size(), 4u);
    for (const TwoDofEventHit& e : r.events) {
      // q1 on the interpolant at the time reported; its slope is 1 there, so this is the
      // resolution in t (4 ulps of t ~ 1e-14).
      EXPECT_LT(std::abs(e.z[0]), 1e-13) << e.t;
      // Increasing and decreasing are along the integration (backward too): past the
      // crossing q1 >= 0 for the first, <= 0 for the second.
      const double sign = e.index == 1 ? 1.0 : -1.0;
      EXPECT_GE(sign * e.z[0], 0.0) << e.name << " at " << e.t;
    }
  }
}

// integrate() re-initializes one SUNDIALS integrator per thread instead of creating one
// per call: the results must be those of a fresh integrator, bit for bit, whatever ran on
// it before (other methods, other event counts, variational runs, failures).
TEST(Flow, ReusedIntegratorGivesTheResultsOfAFreshOne) {
  const auto system = make_two_dof_system(BallOnSurface(testing::ball(1.0, 0.3)));
  const State z0(-0.02, 0.004, 0.25, 0.01);
  const TwoDofFlowEvent cross{"x = 0.01", [](double, const State& z) { return z[0] - 0.01; },
                              EventDirection::kIncreasing, false};
  const TwoDofFlowEvent back{"x = -0.03", [](double, const State& z) { return z[0] + 0.03; },
                             EventDirection::kDecreasing, true};
  for (FlowMethod method : {FlowMethod::kFehlberg8, FlowMethod::kVerner6,
                            FlowMethod::kDormandPrince5, FlowMethod::kAdams, FlowMethod::kBdf}) {
    FlowOptions options;
    options.method = method;
    options.output_times = {0.05, 0.2};
    detail::FlowSwitches fresh;
    fresh.reuse_integrator = false;
    const TwoDofFlowResult reference =
        detail::integrate(*system, z0, 0.0, 3.0, {cross, back}, options, fresh);
    detail::FlowSwitches reused;
    reused.reuse_integrator = true;
    for (int round = 0; round < 3; ++round) {
      // Leave the thread's integrators in other states in between.
      FlowOptions other;
      other.method = round == 1 ? FlowMethod::kAdams : FlowMethod::kDormandPrince5;
      other.max_step_size = 0.01;
      other.relative_tolerance = 1e-6;
      integrate(*system, -z0, 0.0, -1.0, {back}, other);
      integrate_variational(*system, z0, TangentMatrix::Identity(4, 2), 0.0, 0.3, {}, other);
      other.max_steps = 3;
      integrate(*system, z0, 0.0, 1.0, {}, other);

      const TwoDofFlowResult r =
          detail::integrate(*system, z0, 0.0, 3.0, {cross, back}, options, reused);
      SCOPED_TRACE(to_string(method) + " round " + std::to_string(round));
      EXPECT_EQ(r.stop, reference.stop);
      EXPECT_EQ(r.t_final, reference.t_final);
      EXPECT_EQ(r.z_final, reference.z_final);
      EXPECT_EQ(r.steps, reference.steps);
      EXPECT_EQ(r.rhs_evaluations, reference.rhs_evaluations);
      ASSERT_EQ(r.events.size(), reference.events.size());
      for (std::size_t k = 0; k < r.events.size(); ++k) {
        EXPECT_EQ(r.events[k].index, reference.events[k].index);
        EXPECT_EQ(r.events[k].t, reference.events[k].t);
        EXPECT_EQ(r.events[k].z, reference.events[k].z);
      }
      ASSERT_EQ(r.samples.size(), reference.samples.size());
      for (std::size_t k = 0; k < r.samples.size(); ++k) {
        EXPECT_EQ(r.samples[k].z, reference.samples[k].z);
      }
    }
    EXPECT_FALSE(reference.events.empty()) << reference.message;
  }
}

// A long transit orbit of the undamped ball on the rotating surface keeps its energy.
TEST(Flow, ConservativeEnergyDriftIsBelowTheStatedBound) {
  const auto system = make_two_dof_system(BallOnSurface(testing::ball(1.0, 0.0)));
  // Start at the centre of the linear transition tube's trace on dx = -0.02 (energy 0.01):
  // a right-going transit.
  const TwoDofLinearization lin = linearize(*system, State::Zero());
  const SaddleNormalForm nf = compute_normal_form(lin);
  const LinearTransitionBoundary tube(lin, nf, 0.01);
  const SectionPlane section = make_section(0, -0.02, {"x", "y", "px", "py"});
  const Eigen::Vector2d centre = tube.trace(section).ellipse.center;
  const State z0 = *close_linear_energy(lin, section, centre[0], centre[1], 0.01);
  const double h0 = system->hamiltonian(z0);
  TwoDofFlowEvent right{"x = +0.5", [](double, const State& z) { return z[0] - 0.5; },
                        EventDirection::kIncreasing, true};
  for (FlowMethod method : {FlowMethod::kAdams, FlowMethod::kDop853}) {
    FlowOptions options;
    options.method = method;
    const TwoDofFlowResult r = integrate(*system, z0, 0.0, 50.0, {right}, options);
    ASSERT_EQ(r.stop, FlowStop::kTerminalEvent) << r.message;  // it transits
    EXPECT_GT(r.steps, 20);
    // Drift relative to the energy above the saddle (0.01), after passing through states
    // whose kinetic and potential energies are ~700 times larger.
    const double drift = std::abs(system->hamiltonian(r.z_final) - h0) / std::abs(h0);
    EXPECT_LT(drift, 1e-9) << to_string(method) << ": relative energy drift " << drift;
    RecordProperty("relative_energy_drift_" + to_string(method), std::to_string(drift));
  }
}

TEST(Flow, CollisionIsReportedNotHidden) {
  const auto system = make_two_dof_system(Kepler{});
  for (FlowMethod method : {FlowMethod::kAdams, FlowMethod::kDop853}) {
    FlowOptions options;
    options.method = method;
    const TwoDofFlowResult r =
        integrate(*system, State(1.0, 0.0, 0.0, 0.0), 0.0, 10.0, {}, options);
    EXPECT_FALSE(r.ok());
    EXPECT_TRUE(r.stop == FlowStop::kNonFiniteState || r.stop == FlowStop::kIntegratorFailure ||
                r.stop == FlowStop::kMaxSteps)
        << to_string(r.stop);
    EXPECT_LT(r.t_final, 1.2);  // the fall time is pi / (2 sqrt 2) = 1.11
    EXPECT_FALSE(r.message.empty());
    std::cout << to_string(method) << ": collision reported as: " << to_string(r.stop) << ": "
              << r.message << "\n";
  }
}

TEST(Flow, MaxStepsAndBadInput) {
  const auto system = make_two_dof_system(Oscillators{});
  FlowOptions options;
  options.max_steps = 5;
  for (FlowMethod method : {FlowMethod::kAdams, FlowMethod::kDop853}) {
    options.method = method;
    const TwoDofFlowResult r = integrate(*system, kStart, 0.0, 100.0, {}, options);
    EXPECT_EQ(r.stop, FlowStop::kMaxSteps) << to_string(method);
    EXPECT_LE(r.steps, 5);
  }
  EXPECT_THROW(integrate(*system, kStart, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(integrate(*system, State::Constant(NAN), 0.0, 1.0), std::invalid_argument);
  options = FlowOptions();
  options.relative_tolerance = -1;
  EXPECT_THROW(integrate(*system, kStart, 0.0, 1.0, {}, options), std::invalid_argument);
  options = FlowOptions();
  options.output_times = {2.0};
  EXPECT_THROW(integrate(*system, kStart, 0.0, 1.0, {}, options), std::invalid_argument);
  EXPECT_THROW(integrate(*system, kStart, 0.0, 1.0, {TwoDofFlowEvent{"none", nullptr}}),
               std::invalid_argument);
}

}  // namespace
}  // namespace escape

namespace escape {
namespace {

TEST(FlowVariational, TangentsMatchCentralDifferences) {
  const auto system = make_two_dof_system(BallOnSurface(testing::ball(1.0, 0.4)));
  const State z0(-0.02, 0.004, 0.25, 0.01);
  TangentMatrix v0 = TangentMatrix::Identity(4, 4);
  for (FlowMethod method : {FlowMethod::kFehlberg8, FlowMethod::kAdams, FlowMethod::kDop853}) {
    FlowOptions options;
    options.method = method;
    const TwoDofVariationalResult r = integrate_variational(*system, z0, v0, 0.0, 0.4, {}, options);
    ASSERT_EQ(r.flow.stop, FlowStop::kReachedEnd) << r.flow.message;
    const TwoDofFlowResult plain = integrate(*system, z0, 0.0, 0.4, {}, options);
    EXPECT_LT((r.flow.z_final - plain.z_final).norm(), 1e-10);
    for (int j = 0; j < 4; ++j) {
      const double eps = 1e-6;
      const State zp = integrate(*system, z0 + eps * v0.col(j), 0.0, 0.4, {}, options).z_final;
      const State zm = integrate(*system, z0 - eps * v0.col(j), 0.0, 0.4, {}, options).z_final;
      const State fd = (zp - zm) / (2 * eps);
      EXPECT_LT((r.tangents_final.col(j) - fd).norm(), 1e-6 * (1 + fd.norm()))
          << to_string(method) << " column " << j;
    }
  }
  FlowOptions bdf;
  bdf.method = FlowMethod::kBdf;
  EXPECT_THROW(integrate_variational(*system, z0, v0, 0.0, 1.0, {}, bdf), std::invalid_argument);
}

TEST(FlowVariational, TangentsAreRecordedAtEvents) {
  const auto system = make_two_dof_system(BallOnSurface(testing::ball(0.0, 0.0)));
  const State z0(-0.02, 0.0, 0.3, 0.0);
  TwoDofFlowEvent cross{"x = 0", [](double, const State& z) { return z[0]; },
                        EventDirection::kIncreasing, true};
  const TwoDofVariationalResult r =
      integrate_variational(*system, z0, TangentMatrix::Identity(4, 2), 0.0, 5.0, {cross});
  ASSERT_EQ(r.flow.stop, FlowStop::kTerminalEvent);
  ASSERT_EQ(r.tangents_at_events.size(), 1u);
  EXPECT_EQ(r.tangents_at_events[0].cols(), 2);
  EXPECT_LT((r.tangents_at_events[0] - r.tangents_final).norm(), 1e-14);
}

}  // namespace
}  // namespace escape

namespace escape {
namespace {

double relative(const TangentMatrix& a, const TangentMatrix& b) {
  return (a - b).norm() / b.norm();
}

// The stack-allocated stepper (1 to 4 tangent columns) against the dynamic one, and the
// default Jet right-hand side against the dual and nested-dual passes (NestedDualSystem):
// the same trajectories, events and tangents to round-off. (Short orbits: the ball escapes
// and the PCR3BP orbit passes close to Jupiter soon after, and from then on any change of
// round-off grows far beyond 1e-12.)
TEST(FlowVariational, FixedSizeDynamicAndNestedDualPathsAgree) {
  Pcr3bpParameters drag;
  drag.drag = Pcr3bpDrag::kExternal;
  drag.c_h = 0.05;
  struct Orbit {
    std::string name;
    std::unique_ptr<TwoDofSystem> system;
    State z0;
    double t_end;
    TwoDofFlowEvent event;
  };
  std::vector<Orbit> orbits;
  orbits.push_back({"ball", make_two_dof_system(BallOnSurface(testing::ball(1.0, 0.4))),
                    State(-0.02, 0.004, 0.25, 0.01), 1.0,
                    TwoDofFlowEvent{"x = 0", [](double, const State& z) { return z[0]; },
                                    EventDirection::kIncreasing, false}});
  const State l1 = Pcr3bp::lagrange_point(kSunJupiterMu, 1);
  orbits.push_back(
      {"pcr3bp", make_two_dof_system(Pcr3bp(drag)), l1 + State(1e-3, 0.0, 0.0, 1e-3), -1.0,
       TwoDofFlowEvent{"y = -0.005", [](double, const State& z) { return z[1] + 0.005; },
                       EventDirection::kAny, false}});
  for (const Orbit& o : orbits) {
    const testing::NestedDualSystem nested(*o.system);
    for (int k = 1; k <= 5; ++k) {
      TangentMatrix v0 = TangentMatrix::Identity(4, k);
      if (k == 5) v0.col(4) = State(0.3, -0.2, 0.5, 1.0);
      FlowOptions options;
      options.method = FlowMethod::kDop853;
      options.output_times = {0.5 * o.t_end};
      const TwoDofVariationalResult fixed =
          integrate_variational(*o.system, o.z0, v0, 0.0, o.t_end, {o.event}, options);
      detail::FlowSwitches dynamic_size;
      dynamic_size.fixed_size_tangents = false;
      const TwoDofVariationalResult dynamic = detail::integrate_variational(
          *o.system, o.z0, v0, 0.0, o.t_end, {o.event}, options, dynamic_size);
      const TwoDofVariationalResult reference = detail::integrate_variational(
          nested, o.z0, v0, 0.0, o.t_end, {o.event}, options, dynamic_size);
      ASSERT_EQ(fixed.flow.stop, FlowStop::kReachedEnd) << fixed.flow.message;
      ASSERT_FALSE(fixed.flow.events.empty()) << o.name;
      for (const TwoDofVariationalResult* r : {&dynamic, &reference}) {
        const double tolerance = r == &dynamic ? 1e-13 : 1e-12;
        const std::string what = o.name + (r == &dynamic ? " dynamic" : " nested duals") +
                                 ", tangents " + std::to_string(k);
        ASSERT_EQ(r->flow.stop, FlowStop::kReachedEnd) << what;
        // Round-off may move an accept / reject decision near t_end by a step.
        EXPECT_LE(std::abs(r->flow.steps - fixed.flow.steps), r == &dynamic ? 0 : 1) << what;
        EXPECT_LT((r->flow.z_final - fixed.flow.z_final).norm(),
                  tolerance * fixed.flow.z_final.norm())
            << what;
        EXPECT_LT(relative(fixed.tangents_final, r->tangents_final), tolerance) << what;
        ASSERT_EQ(r->flow.samples.size(), 1u) << what;
        EXPECT_LT((r->flow.samples[0].z - fixed.flow.samples[0].z).norm(),
                  tolerance * fixed.flow.samples[0].z.norm())
            << what;
        ASSERT_EQ(r->flow.events.size(), fixed.flow.events.size()) << what;
        ASSERT_EQ(r->tangents_at_events.size(), fixed.tangents_at_events.size()) << what;
        for (std::size_t e = 0; e < fixed.flow.events.size(); ++e) {
          EXPECT_NEAR(r->flow.events[e].t, fixed.flow.events[e].t, tolerance) << what;
          EXPECT_LT(relative(fixed.tangents_at_events[e], r->tangents_at_events[e]), tolerance)
              << what << " event " << e;
        }
      }
    }
  }
}

// ---- Any number of degrees of freedom ----

using Eigen::VectorXd;

VectorXd l1_of(const ModelEntry& entry, const ParameterValues& values) {
  return find_equilibrium(entry, values, "L1").guess;
}

// The spatial CR3BP conserves its Jacobi integral: an out-of-plane orbit near L1 keeps H to
// the integration tolerance over many steps.
TEST(Flow, Cr3bpConservesTheEnergyOutOfThePlane) {
  const ModelEntry& entry = find_model("cr3bp");
  const ParameterValues values = entry.resolve();
  const auto system = entry.make_system(values);
  VectorXd z0 = l1_of(entry, values);
  z0[0] += 1e-3;
  z0[2] = 2e-3;
  z0[5] = 1e-3;
  FlowOptions options = dop853_flow_options();
  options.output_times = {0.5, 1.0, 2.0, 3.0};
  const FlowResult r = integrate(*system, z0, 0.0, 3.0, {}, options);
  ASSERT_EQ(r.stop, FlowStop::kReachedEnd) << r.message;
  ASSERT_EQ(r.samples.size(), 4u);
  const double h0 = system->hamiltonian(z0);
  for (const FlowSample& s : r.samples) {
    EXPECT_NEAR(system->hamiltonian(s.z), h0, 1e-12) << "t = " << s.t;
  }
  EXPECT_NEAR(system->hamiltonian(r.z_final), h0, 1e-12);
  EXPECT_GT(r.steps, 5);
  EXPECT_GT(std::abs(r.z_final[2] - z0[2]), 1e-5);  // the orbit moves out of the plane
}

// A 2-DOF model through the N-DOF layer runs the same stepper on the same vector field: the
// 2-DOF flow's trajectory to round-off; the spatial CR3BP at z = p_z = 0 is the planar one to
// the integration tolerance (its error norm averages over 6 components instead of 4, so the
// steps differ).
TEST(Flow, AgreesWithThe2DofFlowOnThePlanarProblem) {
  const ModelEntry& planar = find_model("pcr3bp");
  const ModelEntry& spatial = find_model("cr3bp");
  const std::map<std::string, std::string> drag{{"drag", "internal"}, {"c_h", "0.001"}};
  const ParameterValues pv = planar.resolve(drag), sv = spatial.resolve(drag);
  const auto system2 = planar.make_two_dof_system(pv);
  const auto system2n = planar.make_system(pv);
  const auto system3 = spatial.make_system(sv);
  const State l1 = State(l1_of(planar, pv));
  const State z0 = l1 + State(-0.01, 0.002, 0.003, -0.004);
  FlowOptions options = dop853_flow_options();
  options.output_times = {1.0, 4.0};
  const std::vector<TwoDofFlowEvent> events2{{"y = 0.05",
                                              [](double, const State& z) { return z[1] - 0.05; },
                                              EventDirection::kAny, false}};
  const std::vector<FlowEvent> eventsn{{"y = 0.05",
                                        [](double, const VectorXd& z) { return z[1] - 0.05; },
                                        EventDirection::kAny, false}};
  const TwoDofFlowResult r2 = integrate(*system2, z0, 0.0, 4.0, events2, options);
  const FlowResult r2n = integrate(*system2n, VectorXd(z0), 0.0, 4.0, eventsn, options);
  VectorXd z3 = VectorXd::Zero(6);
  z3 << z0[0], z0[1], 0.0, z0[2], z0[3], 0.0;
  const FlowResult r3 = integrate(*system3, z3, 0.0, 4.0, eventsn, options);
  ASSERT_EQ(r2.stop, FlowStop::kReachedEnd);
  ASSERT_EQ(r2n.stop, FlowStop::kReachedEnd);
  ASSERT_EQ(r3.stop, FlowStop::kReachedEnd);
  EXPECT_EQ(r2n.steps, r2.steps);
  EXPECT_LT((r2n.z_final - VectorXd(r2.z_final)).norm(), 1e-13);
  ASSERT_EQ(r2.events.size(), r2n.events.size());
  ASSERT_GE(r2.events.size(), 1u);
  ASSERT_EQ(r2.events.size(), r3.events.size());
  for (std::size_t k = 0; k < r2.events.size(); ++k) {
    EXPECT_NEAR(r2n.events[k].t, r2.events[k].t, 1e-12);
    EXPECT_NEAR(r3.events[k].t, r2.events[k].t, 1e-9);
  }
  const VectorXd planar3{{r3.z_final[0], r3.z_final[1], r3.z_final[3], r3.z_final[4]}};
  EXPECT_LT((planar3 - VectorXd(r2.z_final)).norm(), 1e-9);
  EXPECT_EQ(r3.z_final[2], 0.0);  // the plane is invariant, exactly
  EXPECT_EQ(r3.z_final[5], 0.0);
  ASSERT_EQ(r3.samples.size(), 2u);
  EXPECT_LT(
      (VectorXd{{r3.samples[0].z[0], r3.samples[0].z[1], r3.samples[0].z[3], r3.samples[0].z[4]}} -
       VectorXd(r2.samples[0].z))
          .norm(),
      1e-9);
}

// The N-DOF flow on a 2-DOF model (through its DynamicalSystem interface) takes the 2-DOF
// flow's steps bit for bit: the same events, samples, final state, step and evaluation counts,
// also with tangents (the 2-DOF variational flow carries 1 to 4 columns in fixed-size vectors).
void expect_same_flow(const TwoDofFlowResult& r2, const FlowResult& rn) {
  EXPECT_EQ(rn.stop, r2.stop);
  EXPECT_EQ(rn.steps, r2.steps);
  EXPECT_EQ(rn.rhs_evaluations, r2.rhs_evaluations);
  EXPECT_EQ(rn.t_final, r2.t_final);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(rn.z_final[i], r2.z_final[i]) << "entry " << i;
  ASSERT_EQ(rn.events.size(), r2.events.size());
  for (std::size_t k = 0; k < r2.events.size(); ++k) {
    EXPECT_EQ(rn.events[k].t, r2.events[k].t) << "event " << k;
    for (int i = 0; i < 4; ++i) EXPECT_EQ(rn.events[k].z[i], r2.events[k].z[i]);
  }
  ASSERT_EQ(rn.samples.size(), r2.samples.size());
  for (std::size_t k = 0; k < r2.samples.size(); ++k) {
    for (int i = 0; i < 4; ++i) EXPECT_EQ(rn.samples[k].z[i], r2.samples[k].z[i]);
  }
}

struct TwoDofCase {
  const char* model;
  std::map<std::string, std::string> parameters;
  const char* saddle;
  State offset;
  double t_end;
};

TEST(Flow, TakesThe2DofFlowsStepsBitForBitOn2DofModels) {
  const std::vector<TwoDofCase> cases{
      {"ball", {{"c_d", "0.05"}, {"omega", "0.5"}}, "saddle", State(0.03, -0.01, 0.02, 0.04), 6.0},
      {"pcr3bp",
       {{"drag", "external"}, {"c_h", "0.01"}},
       "L1",
       State(-0.01, 0.002, 0.003, -0.004),
       4.0}};
  for (const TwoDofCase& c : cases) {
    SCOPED_TRACE(c.model);
    const ModelEntry& entry = find_model(c.model);
    const ParameterValues values = entry.resolve(c.parameters);
    const auto system2 = entry.make_two_dof_system(values);
    const auto systemn = entry.make_system(values);
    const State z0 = State(find_equilibrium(entry, values, c.saddle).guess) + c.offset;
    const double y_event = z0[1] + 0.5 * c.offset[1];
    // Off the start: CVODES refuses a root at the initial time.
    const double x_event = z0[0] + 0.25 * c.offset[0];
    const std::vector<TwoDofFlowEvent> events2{
        {"y", [=](double, const State& z) { return z[1] - y_event; }, EventDirection::kAny, false},
        {"x", [=](double, const State& z) { return z[0] - x_event; }, EventDirection::kAny, false}};
    const std::vector<FlowEvent> eventsn{
        {"y", [=](double, const VectorXd& z) { return z[1] - y_event; }, EventDirection::kAny,
         false},
        {"x", [=](double, const VectorXd& z) { return z[0] - x_event; }, EventDirection::kAny,
         false}};
    for (const FlowMethod method :
         {FlowMethod::kDop853, FlowMethod::kAdams, FlowMethod::kBdf, FlowMethod::kFehlberg8,
          FlowMethod::kVerner6, FlowMethod::kDormandPrince5}) {
      SCOPED_TRACE(to_string(method));
      FlowOptions options = dop853_flow_options();
      options.method = method;
      options.output_times = {0.5 * c.t_end, c.t_end};
      const TwoDofFlowResult r2 = integrate(*system2, z0, 0.0, c.t_end, events2, options);
      const FlowResult rn = integrate(*systemn, VectorXd(z0), 0.0, c.t_end, eventsn, options);
      // SUNDIALS' root finding can stop right after a non-terminal root ("root found at and
      // very near t"): the N-DOF flow must then stop in the same way.
      if (method == FlowMethod::kDop853) {
        ASSERT_TRUE(r2.ok()) << r2.message;
      }
      EXPECT_GE(r2.events.size(), 1u);
      expect_same_flow(r2, rn);
      EXPECT_EQ(rn.message, r2.message);
      if (method == FlowMethod::kBdf) continue;  // no variational flow with BDF

      for (int columns = 1; columns <= 5; ++columns) {
        SCOPED_TRACE("tangent columns " + std::to_string(columns));
        TangentMatrix v(4, columns);
        for (int j = 0; j < columns; ++j) {
          for (int i = 0; i < 4; ++i) v(i, j) = (i == j % 4 ? 1.0 : 0.0) + 0.1 * (i + 2 * j);
        }
        const TwoDofVariationalResult v2 =
            integrate_variational(*system2, z0, v, 0.0, c.t_end, events2, options);
        const VariationalResult vn = integrate_variational(
            *systemn, VectorXd(z0), Eigen::MatrixXd(v), 0.0, c.t_end, eventsn, options);
        expect_same_flow(v2.flow, vn.flow);
        ASSERT_EQ(vn.tangents_at_events.size(), v2.tangents_at_events.size());
        for (std::size_t k = 0; k < v2.tangents_at_events.size(); ++k) {
          EXPECT_EQ(vn.tangents_at_events[k], Eigen::MatrixXd(v2.tangents_at_events[k]));
        }
        EXPECT_EQ(vn.tangents_final, Eigen::MatrixXd(v2.tangents_final));
      }
    }
  }
}

// Every SUNDIALS method runs in 3 DOF: an out-of-plane orbit of the spatial CR3BP near L1
// ends where the DOP853 one does (all at tight tolerances), crossing the same section.
TEST(Flow, EverySundialsMethodRunsInThreeDof) {
  const ModelEntry& entry = find_model("cr3bp");
  const ParameterValues values = entry.resolve();
  const auto system = entry.make_system(values);
  VectorXd z0 = l1_of(entry, values);
  z0[2] += 1e-3;
  z0[3] += 2e-4;
  const FlowEvent plane{"z = 0", [](double, const VectorXd& z) { return z[2]; },
                        EventDirection::kDecreasing, false};
  FlowOptions tight = dop853_flow_options();
  tight.relative_tolerance = tight.absolute_tolerance = 1e-12;
  const FlowResult reference = integrate(*system, z0, 0.0, 3.0, {plane}, tight);
  ASSERT_TRUE(reference.ok()) << reference.message;
  ASSERT_GE(reference.events.size(), 1u);
  for (const FlowMethod method : {FlowMethod::kAdams, FlowMethod::kBdf, FlowMethod::kFehlberg8,
                                  FlowMethod::kVerner6, FlowMethod::kDormandPrince5}) {
    SCOPED_TRACE(to_string(method));
    FlowOptions options = tight;
    options.method = method;
    const FlowResult r = integrate(*system, z0, 0.0, 3.0, {plane}, options);
    ASSERT_EQ(r.stop, FlowStop::kReachedEnd) << r.message;
    EXPECT_EQ(r.t_final, 3.0);
    // The orbit near L1 amplifies the step errors by ~e^(lambda t), ~2e3 here.
    EXPECT_LT((r.z_final - reference.z_final).norm(), 1e-6);
    ASSERT_EQ(r.events.size(), reference.events.size());
    for (std::size_t k = 0; k < r.events.size(); ++k) {
      EXPECT_NEAR(r.events[k].t, reference.events[k].t, 1e-6);
    }
    EXPECT_GT(r.steps, 0);
    if (method == FlowMethod::kBdf) continue;
    const VariationalResult v =
        integrate_variational(*system, z0, Eigen::MatrixXd::Identity(6, 2), 0.0, 3.0, {}, options);
    const VariationalResult vr =
        integrate_variational(*system, z0, Eigen::MatrixXd::Identity(6, 2), 0.0, 3.0, {}, tight);
    ASSERT_TRUE(v.flow.ok()) << v.flow.message;
    EXPECT_LT((v.tangents_final - vr.tangents_final).norm(), 1e-6 * vr.tangents_final.norm());
  }
}

// Events keep the 2-DOF semantics: direction filters, a terminal event stops at the located
// time, non-terminal ones are recorded on the way; the stop reasons as in 2 DOF.
TEST(Flow, EventsAndStopReasons) {
  const ModelEntry& entry = find_model("rotating_saddle");
  const auto system = entry.make_system(entry.resolve({{"a", "0"}}));
  VectorXd z0 = VectorXd::Zero(6);
  z0[0] = -0.1;
  z0[3] = 0.5;  // p_x: moving towards +x
  const FlowEvent cross{"x = 0", [](double, const VectorXd& z) { return z[0]; },
                        EventDirection::kIncreasing, true};
  const FlowEvent down{"x = 0 decreasing", [](double, const VectorXd& z) { return z[0]; },
                       EventDirection::kDecreasing, true};
  const FlowEvent mark{"x = -0.05", [](double, const VectorXd& z) { return z[0] + 0.05; },
                       EventDirection::kAny, false};
  const FlowResult r = integrate(*system, z0, 0.0, 50.0, {down, mark, cross});
  ASSERT_EQ(r.stop, FlowStop::kTerminalEvent) << r.message;
  ASSERT_EQ(r.events.size(), 2u);
  EXPECT_EQ(r.events[0].index, 1);
  EXPECT_EQ(r.events[1].index, 2);
  EXPECT_LT(r.events[0].t, r.events[1].t);
  EXPECT_NEAR(r.events[0].z[0], -0.05, 1e-12);
  EXPECT_NEAR(r.z_final[0], 0.0, 1e-12);
  EXPECT_EQ(r.t_final, r.events[1].t);
  EXPECT_GE(r.z_final[0], 0.0);  // the event has happened at the state reported

  const FlowResult end = integrate(*system, z0, 0.0, 0.1, {cross});
  EXPECT_EQ(end.stop, FlowStop::kReachedEnd);
  EXPECT_EQ(end.t_final, 0.1);
  FlowOptions few = dop853_flow_options();
  few.max_steps = 2;
  EXPECT_EQ(integrate(*system, z0, 0.0, 50.0, {}, few).stop, FlowStop::kMaxSteps);
}

TEST(Flow, RejectsBadInput) {
  const ModelEntry& entry = find_model("cr3bp");
  const auto system = entry.make_system(entry.resolve());
  const VectorXd z0 = l1_of(entry, entry.resolve());
  FlowOptions bdf;
  bdf.method = FlowMethod::kBdf;
  try {
    integrate_variational(*system, z0, Eigen::MatrixXd::Identity(6, 1), 0.0, 1.0, {}, bdf);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("BDF"), std::string::npos) << e.what();
  }
  EXPECT_THROW(integrate(*system, VectorXd::Zero(4), 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(integrate(*system, z0, 1.0, 1.0), std::invalid_argument);
  VectorXd bad = z0;
  bad[1] = std::nan("");
  EXPECT_THROW(integrate(*system, bad, 0.0, 1.0), std::invalid_argument);
  FlowOptions outside = dop853_flow_options();
  outside.output_times = {2.0};
  EXPECT_THROW(integrate(*system, z0, 0.0, 1.0, {}, outside), std::invalid_argument);
  EXPECT_THROW(integrate(*system, z0, 0.0, 1.0, {FlowEvent{"empty", {}}}), std::invalid_argument);
}

// A collision with a primary (the model throws) is reported, not hidden.
TEST(Flow, ReportsANonFiniteVectorField) {
  const ModelEntry& entry = find_model("cr3bp");
  const ParameterValues values = entry.resolve();
  const auto system = entry.make_system(values);
  const double mu = values.real("mu");
  VectorXd z0 = VectorXd::Zero(6);
  z0[0] = 1.0 - mu;  // on the smaller primary
  const FlowResult r = integrate(*system, z0, 0.0, 1.0);
  EXPECT_EQ(r.stop, FlowStop::kNonFiniteState);
  EXPECT_NE(r.message.find("collision"), std::string::npos) << r.message;
}

// The N-DOF variational equations: on the planar problem they give the 2-DOF tangents (also
// at an event), and on the spatial one they agree with central differences of the flow.
TEST(Flow, VariationalTangentsAgreeWithThe2DofOnesAndWithDifferences) {
  const ModelEntry& planar = find_model("pcr3bp");
  const ParameterValues pv = planar.resolve({{"drag", "external"}, {"c_h", "0.01"}});
  const auto system2 = planar.make_two_dof_system(pv);
  const auto system2n = planar.make_system(pv);
  const State z0 = State(l1_of(planar, pv)) + State(-0.01, 0.002, 0.003, -0.004);
  TangentMatrix v2(4, 2);
  v2 << 1.0, 0.0, 0.0, 1.0, 0.5, 0.0, 0.0, -0.25;
  const std::vector<TwoDofFlowEvent> events2{
      {"y = 0.01", [](double, const State& z) { return z[1] - 0.01; }, EventDirection::kAny, true}};
  const std::vector<FlowEvent> eventsn{{"y = 0.01",
                                        [](double, const VectorXd& z) { return z[1] - 0.01; },
                                        EventDirection::kAny, true}};
  const FlowOptions options = dop853_flow_options();
  const TwoDofVariationalResult r2 =
      integrate_variational(*system2, z0, v2, 0.0, 5.0, events2, options);
  const VariationalResult rn = integrate_variational(*system2n, VectorXd(z0), Eigen::MatrixXd(v2),
                                                     0.0, 5.0, eventsn, options);
  ASSERT_EQ(r2.flow.stop, FlowStop::kTerminalEvent) << r2.flow.message;
  ASSERT_EQ(rn.flow.stop, FlowStop::kTerminalEvent) << rn.flow.message;
  EXPECT_EQ(rn.flow.steps, r2.flow.steps);
  EXPECT_NEAR(rn.flow.events.back().t, r2.flow.events.back().t, 1e-13);
  ASSERT_EQ(rn.tangents_at_events.size(), 1u);
  EXPECT_LT((rn.tangents_at_events[0] - Eigen::MatrixXd(r2.tangents_at_events[0])).norm(),
            1e-10 * Eigen::MatrixXd(r2.tangents_at_events[0]).norm());
  EXPECT_LT((rn.tangents_final - Eigen::MatrixXd(r2.tangents_final)).norm(),
            1e-10 * Eigen::MatrixXd(r2.tangents_final).norm());

  const ModelEntry& spatial = find_model("cr3bp");
  const ParameterValues sv = spatial.resolve({{"drag", "internal"}, {"c_h", "0.01"}});
  const auto system3 = spatial.make_system(sv);
  VectorXd z3 = l1_of(spatial, sv);
  z3 += VectorXd{{-0.01, 0.002, 0.004, 0.003, -0.004, 0.002}};
  FlowOptions tight = dop853_flow_options();
  tight.relative_tolerance = 1e-13;
  tight.absolute_tolerance = 1e-15;
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(6, 6);
  const VariationalResult r3 = integrate_variational(*system3, z3, identity, 0.0, 2.0, {}, tight);
  ASSERT_EQ(r3.flow.stop, FlowStop::kReachedEnd) << r3.flow.message;
  const double step = 1e-6;
  for (int j = 0; j < 6; ++j) {
    const FlowResult plus =
        integrate(*system3, VectorXd(z3 + step * identity.col(j)), 0.0, 2.0, {}, tight);
    const FlowResult minus =
        integrate(*system3, VectorXd(z3 - step * identity.col(j)), 0.0, 2.0, {}, tight);
    const VectorXd difference = (plus.z_final - minus.z_final) / (2.0 * step);
    EXPECT_LT((difference - r3.tangents_final.col(j)).norm(), 1e-6 * difference.norm())
        << "column " << j;
  }
  EXPECT_THROW(integrate_variational(*system3, z3, Eigen::MatrixXd::Identity(4, 4), 0.0, 1.0),
               std::invalid_argument);
}

}  // namespace
}  // namespace escape
