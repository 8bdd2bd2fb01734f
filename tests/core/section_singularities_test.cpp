// Singular points of a model near a section's trace: the three-body problems' primaries.

#include "escape/core/section_singularities.hpp"

#include <gtest/gtest.h>

#include "escape/core/format.hpp"
#include "escape/core/linear_section_trace.hpp"
#include "escape/core/saddle.hpp"
#include "escape/core/section.hpp"

namespace escape {
namespace {

// The trace of L1's tube at energy h on the section `spec`, as full states.
std::vector<Eigen::VectorXd> trace_states(const ModelEntry& model, const ParameterValues& values,
                                          const std::string& spec, double h) {
  const auto system = model.make_system(values);
  const Saddle saddle = analyze_saddle(*system, find_equilibrium(model, values, "L1").guess);
  const SectionChoice choice = parse_section_choice(spec, model.coordinate_names, saddle.state());
  const SectionTrace trace = linear_section_trace(
      saddle.linearization.hessian, saddle.linearization.A, transit_functional(saddle.normal_form),
      choice.coordinate, choice.displacement, h);
  std::vector<Eigen::VectorXd> states;
  if (trace.empty) return states;
  for (const Eigen::VectorXd& x : trace.ellipsoid.sample(128)) {
    states.push_back(saddle.state() + trace.displacement(x));
  }
  return states;
}

TEST(SectionSingularities, ASectionThroughAPrimaryNamesIt) {
  for (const char* name : {"pcr3bp", "cr3bp"}) {
    const ModelEntry& model = find_model(name);
    const ParameterValues values = model.resolve();
    const double mu = values.real("mu");
    const std::string through = "x=" + format_number(1.0 - mu);
    const std::vector<SingularityNearSection> near = singularities_near_section(
        model, values, through, trace_states(model, values, through, 1e-3));
    ASSERT_EQ(near.size(), 1u) << name;
    EXPECT_EQ(near[0].name, "the primary m2");
    EXPECT_LE(near[0].distance, 2.0 * near[0].reach);
    EXPECT_NE(near[0].message.find("the section " + through + " passes"), std::string::npos)
        << near[0].message;
    EXPECT_NE(near[0].message.find("the primary m2 (x = " + format_number(1.0 - mu)),
              std::string::npos)
        << near[0].message;
    // Close to L1, far from both primaries on the trace's scale: nothing.
    EXPECT_TRUE(singularities_near_section(model, values, "dx=-0.01",
                                           trace_states(model, values, "dx=-0.01", 1e-4))
                    .empty())
        << name;
  }
}

TEST(SectionSingularities, ModelsWithoutSingularitiesAndEmptyTracesHaveNone) {
  const ModelEntry& ball = find_model("ball");
  EXPECT_FALSE(static_cast<bool>(ball.singularities));
  EXPECT_TRUE(singularities_near_section(ball, ball.resolve(), "dx=-0.02", {}).empty());
  const ModelEntry& pcr3bp = find_model("pcr3bp");
  EXPECT_TRUE(singularities_near_section(pcr3bp, pcr3bp.resolve(), "x=1", {}).empty());
}

}  // namespace
}  // namespace escape
