#include "escape/core/flow_n.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

#include "escape/core/flow.hpp"
#include "escape/core/model_registry.hpp"

namespace escape {
namespace {

using Eigen::VectorXd;

VectorXd l1_of(const ModelEntry& entry, const ParameterValues& values) {
  return find_equilibrium(entry, values, "L1").guess;
}

// The spatial CR3BP conserves its Jacobi integral: an out-of-plane orbit near L1 keeps H to
// the integration tolerance over many steps.
TEST(FlowN, Cr3bpConservesTheEnergyOutOfThePlane) {
  const ModelEntry& entry = find_model("cr3bp");
  const ParameterValues values = entry.resolve();
  const auto system = entry.make_system_n(values);
  VectorXd z0 = l1_of(entry, values);
  z0[0] += 1e-3;
  z0[2] = 2e-3;
  z0[5] = 1e-3;
  FlowOptions options = dop853_flow_options();
  options.output_times = {0.5, 1.0, 2.0, 3.0};
  const FlowResultN r = integrate(*system, z0, 0.0, 3.0, {}, options);
  ASSERT_EQ(r.stop, FlowStop::kReachedEnd) << r.message;
  ASSERT_EQ(r.samples.size(), 4u);
  const double h0 = system->hamiltonian(z0);
  for (const FlowSampleN& s : r.samples) {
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
TEST(FlowN, AgreesWithThe2DofFlowOnThePlanarProblem) {
  const ModelEntry& planar = find_model("pcr3bp");
  const ModelEntry& spatial = find_model("cr3bp");
  const std::map<std::string, std::string> drag{{"drag", "internal"}, {"c_h", "0.001"}};
  const ParameterValues pv = planar.resolve(drag), sv = spatial.resolve(drag);
  const auto system2 = planar.make_system(pv);
  const auto system2n = planar.make_system_n(pv);
  const auto system3 = spatial.make_system_n(sv);
  const State l1 = State(l1_of(planar, pv));
  const State z0 = l1 + State(-0.01, 0.002, 0.003, -0.004);
  FlowOptions options = dop853_flow_options();
  options.output_times = {1.0, 4.0};
  const std::vector<FlowEvent> events2{{"y = 0.05",
                                        [](double, const State& z) { return z[1] - 0.05; },
                                        EventDirection::kAny, false}};
  const std::vector<FlowEventN> eventsn{{"y = 0.05",
                                         [](double, const VectorXd& z) { return z[1] - 0.05; },
                                         EventDirection::kAny, false}};
  const FlowResult r2 = integrate(*system2, z0, 0.0, 4.0, events2, options);
  const FlowResultN r2n = integrate(*system2n, VectorXd(z0), 0.0, 4.0, eventsn, options);
  VectorXd z3 = VectorXd::Zero(6);
  z3 << z0[0], z0[1], 0.0, z0[2], z0[3], 0.0;
  const FlowResultN r3 = integrate(*system3, z3, 0.0, 4.0, eventsn, options);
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

// The N-DOF flow on a 2-DOF model (fixed-size 4-vectors through ModelSystemN) takes the 2-DOF
// flow's steps bit for bit: the same events, samples, final state, step and evaluation counts,
// also with tangents (the 2-DOF variational flow carries 1 to 4 columns in fixed-size vectors).
void expect_same_flow(const FlowResult& r2, const FlowResultN& rn) {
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

TEST(FlowN, TakesThe2DofFlowsStepsBitForBitOn2DofModels) {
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
    const auto system2 = entry.make_system(values);
    const auto systemn = entry.make_system_n(values);
    const State z0 = State(find_equilibrium(entry, values, c.saddle).guess) + c.offset;
    const double y_event = z0[1] + 0.5 * c.offset[1];
    // Off the start: CVODES refuses a root at the initial time.
    const double x_event = z0[0] + 0.25 * c.offset[0];
    const std::vector<FlowEvent> events2{
        {"y", [=](double, const State& z) { return z[1] - y_event; }, EventDirection::kAny, false},
        {"x", [=](double, const State& z) { return z[0] - x_event; }, EventDirection::kAny, false}};
    const std::vector<FlowEventN> eventsn{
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
      const FlowResult r2 = integrate(*system2, z0, 0.0, c.t_end, events2, options);
      const FlowResultN rn = integrate(*systemn, VectorXd(z0), 0.0, c.t_end, eventsn, options);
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
        const VariationalResult v2 =
            integrate_variational(*system2, z0, v, 0.0, c.t_end, events2, options);
        const VariationalResultN vn = integrate_variational(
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
TEST(FlowN, EverySundialsMethodRunsInThreeDof) {
  const ModelEntry& entry = find_model("cr3bp");
  const ParameterValues values = entry.resolve();
  const auto system = entry.make_system_n(values);
  VectorXd z0 = l1_of(entry, values);
  z0[2] += 1e-3;
  z0[3] += 2e-4;
  const FlowEventN plane{"z = 0", [](double, const VectorXd& z) { return z[2]; },
                         EventDirection::kDecreasing, false};
  FlowOptions tight = dop853_flow_options();
  tight.relative_tolerance = tight.absolute_tolerance = 1e-12;
  const FlowResultN reference = integrate(*system, z0, 0.0, 3.0, {plane}, tight);
  ASSERT_TRUE(reference.ok()) << reference.message;
  ASSERT_GE(reference.events.size(), 1u);
  for (const FlowMethod method : {FlowMethod::kAdams, FlowMethod::kBdf, FlowMethod::kFehlberg8,
                                  FlowMethod::kVerner6, FlowMethod::kDormandPrince5}) {
    SCOPED_TRACE(to_string(method));
    FlowOptions options = tight;
    options.method = method;
    const FlowResultN r = integrate(*system, z0, 0.0, 3.0, {plane}, options);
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
    const VariationalResultN v =
        integrate_variational(*system, z0, Eigen::MatrixXd::Identity(6, 2), 0.0, 3.0, {}, options);
    const VariationalResultN vr =
        integrate_variational(*system, z0, Eigen::MatrixXd::Identity(6, 2), 0.0, 3.0, {}, tight);
    ASSERT_TRUE(v.flow.ok()) << v.flow.message;
    EXPECT_LT((v.tangents_final - vr.tangents_final).norm(), 1e-6 * vr.tangents_final.norm());
  }
}

// Events keep the 2-DOF semantics: direction filters, a terminal event stops at the located
// time, non-terminal ones are recorded on the way; the stop reasons as in 2 DOF.
TEST(FlowN, EventsAndStopReasons) {
  const ModelEntry& entry = find_model("rotating_saddle");
  const auto system = entry.make_system_n(entry.resolve({{"a", "0"}}));
  VectorXd z0 = VectorXd::Zero(6);
  z0[0] = -0.1;
  z0[3] = 0.5;  // p_x: moving towards +x
  const FlowEventN cross{"x = 0", [](double, const VectorXd& z) { return z[0]; },
                         EventDirection::kIncreasing, true};
  const FlowEventN down{"x = 0 decreasing", [](double, const VectorXd& z) { return z[0]; },
                        EventDirection::kDecreasing, true};
  const FlowEventN mark{"x = -0.05", [](double, const VectorXd& z) { return z[0] + 0.05; },
                        EventDirection::kAny, false};
  const FlowResultN r = integrate(*system, z0, 0.0, 50.0, {down, mark, cross});
  ASSERT_EQ(r.stop, FlowStop::kTerminalEvent) << r.message;
  ASSERT_EQ(r.events.size(), 2u);
  EXPECT_EQ(r.events[0].index, 1);
  EXPECT_EQ(r.events[1].index, 2);
  EXPECT_LT(r.events[0].t, r.events[1].t);
  EXPECT_NEAR(r.events[0].z[0], -0.05, 1e-12);
  EXPECT_NEAR(r.z_final[0], 0.0, 1e-12);
  EXPECT_EQ(r.t_final, r.events[1].t);
  EXPECT_GE(r.z_final[0], 0.0);  // the event has happened at the state reported

  const FlowResultN end = integrate(*system, z0, 0.0, 0.1, {cross});
  EXPECT_EQ(end.stop, FlowStop::kReachedEnd);
  EXPECT_EQ(end.t_final, 0.1);
  FlowOptions few = dop853_flow_options();
  few.max_steps = 2;
  EXPECT_EQ(integrate(*system, z0, 0.0, 50.0, {}, few).stop, FlowStop::kMaxSteps);
}

TEST(FlowN, RejectsBadInput) {
  const ModelEntry& entry = find_model("cr3bp");
  const auto system = entry.make_system_n(entry.resolve());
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
  EXPECT_THROW(integrate(*system, z0, 0.0, 1.0, {FlowEventN{"empty", {}}}), std::invalid_argument);
}

// A collision with a primary (the model throws) is reported, not hidden.
TEST(FlowN, ReportsANonFiniteVectorField) {
  const ModelEntry& entry = find_model("cr3bp");
  const ParameterValues values = entry.resolve();
  const auto system = entry.make_system_n(values);
  const double mu = values.real("mu");
  VectorXd z0 = VectorXd::Zero(6);
  z0[0] = 1.0 - mu;  // on the smaller primary
  const FlowResultN r = integrate(*system, z0, 0.0, 1.0);
  EXPECT_EQ(r.stop, FlowStop::kNonFiniteState);
  EXPECT_NE(r.message.find("collision"), std::string::npos) << r.message;
}

// The N-DOF variational equations: on the planar problem they give the 2-DOF tangents (also
// at an event), and on the spatial one they agree with central differences of the flow.
TEST(FlowN, VariationalTangentsAgreeWithThe2DofOnesAndWithDifferences) {
  const ModelEntry& planar = find_model("pcr3bp");
  const ParameterValues pv = planar.resolve({{"drag", "external"}, {"c_h", "0.01"}});
  const auto system2 = planar.make_system(pv);
  const auto system2n = planar.make_system_n(pv);
  const State z0 = State(l1_of(planar, pv)) + State(-0.01, 0.002, 0.003, -0.004);
  TangentMatrix v2(4, 2);
  v2 << 1.0, 0.0, 0.0, 1.0, 0.5, 0.0, 0.0, -0.25;
  const std::vector<FlowEvent> events2{
      {"y = 0.01", [](double, const State& z) { return z[1] - 0.01; }, EventDirection::kAny, true}};
  const std::vector<FlowEventN> eventsn{{"y = 0.01",
                                         [](double, const VectorXd& z) { return z[1] - 0.01; },
                                         EventDirection::kAny, true}};
  const FlowOptions options = dop853_flow_options();
  const VariationalResult r2 = integrate_variational(*system2, z0, v2, 0.0, 5.0, events2, options);
  const VariationalResultN rn = integrate_variational(*system2n, VectorXd(z0), Eigen::MatrixXd(v2),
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
  const auto system3 = spatial.make_system_n(sv);
  VectorXd z3 = l1_of(spatial, sv);
  z3 += VectorXd{{-0.01, 0.002, 0.004, 0.003, -0.004, 0.002}};
  FlowOptions tight = dop853_flow_options();
  tight.relative_tolerance = 1e-13;
  tight.absolute_tolerance = 1e-15;
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(6, 6);
  const VariationalResultN r3 = integrate_variational(*system3, z3, identity, 0.0, 2.0, {}, tight);
  ASSERT_EQ(r3.flow.stop, FlowStop::kReachedEnd) << r3.flow.message;
  const double step = 1e-6;
  for (int j = 0; j < 6; ++j) {
    const FlowResultN plus =
        integrate(*system3, VectorXd(z3 + step * identity.col(j)), 0.0, 2.0, {}, tight);
    const FlowResultN minus =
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
