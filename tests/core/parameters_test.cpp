#include "escape/core/parameters.hpp"

#include <gtest/gtest.h>

#include "escape/core/models/ball_on_surface.hpp"
#include "test_support.hpp"

namespace escape {
namespace {

using testing::message_of;

TEST(Parameters, DefaultsAreResolvedInSpecOrder) {
  const auto values = resolve_parameters("ball", parameter_specs<BallOnSurface>(),
                                         std::map<std::string, std::string>{});
  ASSERT_EQ(values.entries().size(), 7u);
  EXPECT_EQ(values.entries()[0].first, "k1");
  EXPECT_DOUBLE_EQ(values.real("k1"), -5.91);
  EXPECT_DOUBLE_EQ(values.real("I"), 1.4);
  EXPECT_EQ(values.choice("damping"), "internal");
}

TEST(Parameters, OverridesAreParsed) {
  const auto values =
      resolve_parameters("ball", parameter_specs<BallOnSurface>(),
                         {{"omega", "1.5"}, {"damping", "external"}, {"c_d", "1e-1"}});
  EXPECT_DOUBLE_EQ(values.real("omega"), 1.5);
  EXPECT_DOUBLE_EQ(values.real("c_d"), 0.1);
  EXPECT_EQ(values.choice("damping"), "external");
  const BallParameters p = parameters_from<BallOnSurface>(values);
  EXPECT_EQ(p.damping, BallDamping::kExternal);
  EXPECT_DOUBLE_EQ(p.omega, 1.5);
}

TEST(Parameters, UnknownNameListsValidOnes) {
  const std::string msg = message_of([] {
    resolve_parameters("ball", parameter_specs<BallOnSurface>(), {{"omgea", "1"}});
  });
  EXPECT_NE(msg.find("omgea"), std::string::npos) << msg;
  EXPECT_NE(msg.find("omega"), std::string::npos) << msg;
  EXPECT_NE(msg.find("c_d"), std::string::npos) << msg;
}

TEST(Parameters, BadNumbersAndChoicesAreRejectedWithTheValue) {
  for (const std::string bad : {"abc", "1.5x", "", "nan", "inf"}) {
    const std::string msg = message_of([&] {
      resolve_parameters("ball", parameter_specs<BallOnSurface>(), {{"omega", bad}});
    });
    EXPECT_NE(msg.find("omega"), std::string::npos) << "value '" << bad << "': " << msg;
  }
  const std::string msg = message_of([] {
    resolve_parameters("ball", parameter_specs<BallOnSurface>(), {{"damping", "viscous"}});
  });
  EXPECT_NE(msg.find("viscous"), std::string::npos) << msg;
  EXPECT_NE(msg.find("internal, external"), std::string::npos) << msg;
}

TEST(Parameters, WrongKindAccessIsAnError) {
  const auto values = resolve_parameters("ball", parameter_specs<BallOnSurface>(),
                                         std::map<std::string, std::string>{});
  EXPECT_THROW(values.real("damping"), std::invalid_argument);
  EXPECT_THROW(values.choice("omega"), std::invalid_argument);
  EXPECT_THROW(values.real("nothing"), std::invalid_argument);
}

}  // namespace
}  // namespace escape
