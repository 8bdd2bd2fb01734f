#include "escape/core/flow.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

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
  const auto system = make_system(Oscillators{});
  FlowOptions options;
  options.method = GetParam();
  options.output_times = {0.5, 1.0, 3.0, 7.5};
  const FlowResult forward = integrate(*system, kStart, 0.0, 10.0, {}, options);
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
  const FlowResult backward = integrate(*system, kStart, 0.0, -5.0, {}, options);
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
  const auto system = make_system(Oscillators{});
  for (FlowMethod method : {FlowMethod::kAdams, FlowMethod::kFehlberg8, FlowMethod::kDop853}) {
    SCOPED_TRACE(to_string(method));
    FlowOptions options;
    options.method = method;
    // q1 = cos t crosses zero at pi/2 (decreasing), 3 pi/2 (increasing), 5 pi/2, ...
    FlowEvent down{"q1 = 0 decreasing", [](double, const State& z) { return z[0]; },
                   EventDirection::kDecreasing, false};
    FlowEvent up{"q1 = 0 increasing", [](double, const State& z) { return z[0]; },
                 EventDirection::kIncreasing, false};
    const FlowResult r = integrate(*system, kStart, 0.0, 4 * std::numbers::pi, {down, up}, options);
    ASSERT_EQ(r.stop, FlowStop::kReachedEnd);
    ASSERT_EQ(r.events.size(), 4u);
    for (std::size_t k = 0; k < 4; ++k) {
      EXPECT_NEAR(r.events[k].t, std::numbers::pi / 2 + k * std::numbers::pi, 1e-10);
      EXPECT_EQ(r.events[k].index, k % 2 == 0 ? 0 : 1);
      EXPECT_NEAR(r.events[k].z[0], 0.0, 1e-10);
    }
    up.terminal = true;
    const FlowResult stopped =
        integrate(*system, kStart, 0.0, 4 * std::numbers::pi, {down, up}, options);
    EXPECT_EQ(stopped.stop, FlowStop::kTerminalEvent);
    EXPECT_NEAR(stopped.t_final, 1.5 * std::numbers::pi, 1e-10);
    EXPECT_EQ(stopped.events.size(), 2u);
  }
}

// Backward in time, "increasing" means increasing along the integration (as in SUNDIALS):
// the native DOP853 finds the same events as CVODES.
TEST(Flow, BackwardEventsAgreeBetweenDop853AndCvodes) {
  const auto system = make_system(Oscillators{});
  const FlowEvent up{"q1 = 0 increasing", [](double, const State& z) { return z[0]; },
                     EventDirection::kIncreasing, false};
  const FlowEvent stop{"q2 = 0.25 decreasing", [](double, const State& z) { return z[1] - 0.25; },
                       EventDirection::kDecreasing, true};
  FlowOptions adams;
  FlowOptions dop853;
  dop853.method = FlowMethod::kDop853;
  const FlowResult a = integrate(*system, kStart, 0.0, -10.0, {up, stop}, adams);
  const FlowResult d = integrate(*system, kStart, 0.0, -10.0, {up, stop}, dop853);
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
  const auto system = make_system(Oscillators{});
  FlowOptions options;
  options.method = FlowMethod::kDop853;
  const FlowEvent down{"q1 = 0 decreasing", [](double, const State& z) { return z[0]; },
                       EventDirection::kDecreasing, false};
  const FlowEvent up{"q1 = 0 increasing", [](double, const State& z) { return z[0]; },
                     EventDirection::kIncreasing, false};
  for (const double t_end : {4 * std::numbers::pi, -4 * std::numbers::pi}) {
    SCOPED_TRACE("t_end " + std::to_string(t_end));
    const FlowResult r = integrate(*system, kStart, 0.0, t_end, {down, up}, options);
    ASSERT_EQ(r.stop, FlowStop::kReachedEnd) << r.message;
    ASSERT_EQ(r.events.size(), 4u);
    for (const EventHit& e : r.events) {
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
  const auto system = make_system(BallOnSurface(testing::ball(1.0, 0.3)));
  const State z0(-0.02, 0.004, 0.25, 0.01);
  const FlowEvent cross{"x = 0.01", [](double, const State& z) { return z[0] - 0.01; },
                        EventDirection::kIncreasing, false};
  const FlowEvent back{"x = -0.03", [](double, const State& z) { return z[0] + 0.03; },
                       EventDirection::kDecreasing, true};
  for (FlowMethod method : {FlowMethod::kFehlberg8, FlowMethod::kVerner6,
                            FlowMethod::kDormandPrince5, FlowMethod::kAdams, FlowMethod::kBdf}) {
    FlowOptions options;
    options.method = method;
    options.output_times = {0.05, 0.2};
    detail::FlowSwitches fresh;
    fresh.reuse_integrator = false;
    const FlowResult reference =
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

      const FlowResult r = detail::integrate(*system, z0, 0.0, 3.0, {cross, back}, options, reused);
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
  const auto system = make_system(BallOnSurface(testing::ball(1.0, 0.0)));
  // Start at the centre of the linear transition tube's trace on dx = -0.02 (energy 0.01):
  // a right-going transit.
  const Linearization lin = linearize(*system, State::Zero());
  const SaddleNormalForm nf = compute_normal_form(lin);
  const LinearTransitionBoundary tube(lin, nf, 0.01);
  const SectionPlane section = make_section(0, -0.02, {"x", "y", "px", "py"});
  const Eigen::Vector2d centre = tube.trace(section).ellipse.center;
  const State z0 = *close_linear_energy(lin, section, centre[0], centre[1], 0.01);
  const double h0 = system->hamiltonian(z0);
  FlowEvent right{"x = +0.5", [](double, const State& z) { return z[0] - 0.5; },
                  EventDirection::kIncreasing, true};
  for (FlowMethod method : {FlowMethod::kAdams, FlowMethod::kDop853}) {
    FlowOptions options;
    options.method = method;
    const FlowResult r = integrate(*system, z0, 0.0, 50.0, {right}, options);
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
  const auto system = make_system(Kepler{});
  for (FlowMethod method : {FlowMethod::kAdams, FlowMethod::kDop853}) {
    FlowOptions options;
    options.method = method;
    const FlowResult r = integrate(*system, State(1.0, 0.0, 0.0, 0.0), 0.0, 10.0, {}, options);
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
  const auto system = make_system(Oscillators{});
  FlowOptions options;
  options.max_steps = 5;
  for (FlowMethod method : {FlowMethod::kAdams, FlowMethod::kDop853}) {
    options.method = method;
    const FlowResult r = integrate(*system, kStart, 0.0, 100.0, {}, options);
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
  EXPECT_THROW(integrate(*system, kStart, 0.0, 1.0, {FlowEvent{"none", nullptr}}),
               std::invalid_argument);
}

}  // namespace
}  // namespace escape

namespace escape {
namespace {

TEST(FlowVariational, TangentsMatchCentralDifferences) {
  const auto system = make_system(BallOnSurface(testing::ball(1.0, 0.4)));
  const State z0(-0.02, 0.004, 0.25, 0.01);
  TangentMatrix v0 = TangentMatrix::Identity(4, 4);
  for (FlowMethod method : {FlowMethod::kFehlberg8, FlowMethod::kAdams, FlowMethod::kDop853}) {
    FlowOptions options;
    options.method = method;
    const VariationalResult r = integrate_variational(*system, z0, v0, 0.0, 0.4, {}, options);
    ASSERT_EQ(r.flow.stop, FlowStop::kReachedEnd) << r.flow.message;
    const FlowResult plain = integrate(*system, z0, 0.0, 0.4, {}, options);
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
  const auto system = make_system(BallOnSurface(testing::ball(0.0, 0.0)));
  const State z0(-0.02, 0.0, 0.3, 0.0);
  FlowEvent cross{"x = 0", [](double, const State& z) { return z[0]; }, EventDirection::kIncreasing,
                  true};
  const VariationalResult r =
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
    std::unique_ptr<DynamicalSystem> system;
    State z0;
    double t_end;
    FlowEvent event;
  };
  std::vector<Orbit> orbits;
  orbits.push_back({"ball", make_system(BallOnSurface(testing::ball(1.0, 0.4))),
                    State(-0.02, 0.004, 0.25, 0.01), 1.0,
                    FlowEvent{"x = 0", [](double, const State& z) { return z[0]; },
                              EventDirection::kIncreasing, false}});
  const State l1 = Pcr3bp::lagrange_point(kSunJupiterMu, 1);
  orbits.push_back({"pcr3bp", make_system(Pcr3bp(drag)), l1 + State(1e-3, 0.0, 0.0, 1e-3), -1.0,
                    FlowEvent{"y = -0.005", [](double, const State& z) { return z[1] + 0.005; },
                              EventDirection::kAny, false}});
  for (const Orbit& o : orbits) {
    const testing::NestedDualSystem nested(*o.system);
    for (int k = 1; k <= 5; ++k) {
      TangentMatrix v0 = TangentMatrix::Identity(4, k);
      if (k == 5) v0.col(4) = State(0.3, -0.2, 0.5, 1.0);
      FlowOptions options;
      options.method = FlowMethod::kDop853;
      options.output_times = {0.5 * o.t_end};
      const VariationalResult fixed =
          integrate_variational(*o.system, o.z0, v0, 0.0, o.t_end, {o.event}, options);
      detail::FlowSwitches dynamic_size;
      dynamic_size.fixed_size_tangents = false;
      const VariationalResult dynamic = detail::integrate_variational(
          *o.system, o.z0, v0, 0.0, o.t_end, {o.event}, options, dynamic_size);
      const VariationalResult reference = detail::integrate_variational(
          nested, o.z0, v0, 0.0, o.t_end, {o.event}, options, dynamic_size);
      ASSERT_EQ(fixed.flow.stop, FlowStop::kReachedEnd) << fixed.flow.message;
      ASSERT_FALSE(fixed.flow.events.empty()) << o.name;
      for (const VariationalResult* r : {&dynamic, &reference}) {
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

}  // namespace
}  // namespace escape
