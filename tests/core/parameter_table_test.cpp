#include "escape/core/parameter_table.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <string>

#include "test_support.hpp"

namespace escape {
namespace {

enum class Drag { kNone, kLinear };

struct Parameters {
  double mu = 0.1;
  double c = 0.0;
  Drag drag = Drag::kNone;
};

ParameterTable<Parameters> table() {
  ParameterTable<Parameters> t;
  t.real("mu", &Parameters::mu, "1", "mass parameter").greater_than(0.0).at_most(0.5);
  t.preset("preset", "named systems", {{"custom", {}}, {"earth-moon", {{"mu", 0.01215}}}});
  t.real("c", &Parameters::c, "1/s", "damping")
      .at_least(0.0)
      .because("a damping cannot feed energy");
  t.choice("drag", &Parameters::drag, {{"none", Drag::kNone}, {"linear", Drag::kLinear}}, "kind");
  return t;
}

using testing::message_of;

TEST(ParameterTable, DefaultsComeFromTheStructAndSpecsKeepTheOrder) {
  const auto t = table();
  ASSERT_EQ(t.specs().size(), 4u);
  EXPECT_EQ(t.specs()[0].name, "mu");
  EXPECT_EQ(std::get<double>(t.specs()[0].default_value), 0.1);
  EXPECT_EQ(t.specs()[0].range.text(), "in (0, 0.5]");
  EXPECT_EQ(t.specs()[2].range.text(), ">= 0");
  EXPECT_EQ(std::get<std::string>(t.specs()[3].default_value), "none");
  EXPECT_EQ(t.specs()[3].choices, (std::vector<std::string>{"none", "linear"}));
  EXPECT_TRUE(t.specs()[1].is_preset());
  EXPECT_EQ(std::get<std::string>(t.specs()[1].default_value), "custom");
}

TEST(ParameterTable, ValuesRoundTripThroughTheTypedStruct) {
  const auto t = table();
  const ParameterValues values =
      resolve_parameters("toy", t.specs(), {{"c", "0.25"}, {"drag", "linear"}});
  const Parameters p = t.from("toy", values);
  EXPECT_EQ(p.c, 0.25);
  EXPECT_EQ(p.drag, Drag::kLinear);
  EXPECT_EQ(p.mu, 0.1);
  const ParameterValues back = t.values(p);
  EXPECT_EQ(back.real("c"), 0.25);
  EXPECT_EQ(back.choice("drag"), "linear");
  EXPECT_EQ(back.choice("preset"), "custom");
}

TEST(ParameterTable, RangesAreCheckedWhenParsedAndWhenBuilt) {
  const auto t = table();
  const std::string parsed = message_of([&] {
    resolve_parameters("toy", t.specs(), {{"mu", "0.7"}});
  });
  EXPECT_NE(parsed.find("toy: parameter mu must be in (0, 0.5], got 0.7"), std::string::npos)
      << parsed;
  Parameters p;
  p.c = -1e-7;
  const std::string built = message_of([&] { t.validate("toy", p); });
  EXPECT_NE(built.find("parameter c must be >= 0, got -1e-07 (a damping cannot feed energy)"),
            std::string::npos)
      << built;
  p = Parameters();
  p.mu = std::nan("");
  EXPECT_NE(message_of([&] { t.validate("toy", p); }).find("mu must be a finite number, got nan"),
            std::string::npos);
}

TEST(ParameterTable, APresetSetsItsValuesAndRejectsAContradiction) {
  const auto t = table();
  const ParameterValues em = resolve_parameters("toy", t.specs(), {{"preset", "earth-moon"}});
  EXPECT_EQ(em.real("mu"), 0.01215);
  EXPECT_EQ(preset_setting(t.specs(), em, "mu"), std::optional<std::string>("preset = earth-moon"));
  EXPECT_EQ(preset_setting(t.specs(), em, "c"), std::nullopt);
  // Giving the preset's own value again is not a contradiction.
  EXPECT_NO_THROW(
      resolve_parameters("toy", t.specs(), {{"preset", "earth-moon"}, {"mu", "0.01215"}}));
  // The default mu is a contradiction when given explicitly with another preset.
  const std::string message = message_of([&] {
    resolve_parameters("toy", t.specs(), {{"preset", "earth-moon"}, {"mu", "0.1"}});
  });
  EXPECT_NE(message.find("preset = earth-moon sets mu = 0.01215, but mu = 0.1 was also given; use "
                         "preset = custom for another mu"),
            std::string::npos)
      << message;
}

TEST(ParameterTable, MistakesInTheTableAreFoundWhenItIsBuilt) {
  ParameterTable<Parameters> t;
  t.real("mu", &Parameters::mu, "1", "mass parameter");
  EXPECT_THROW(t.real("mu", &Parameters::c, "1", "again"), std::logic_error);
  ParameterTable<Parameters> u;
  // The default 0.1 is outside (0.2, inf).
  EXPECT_THROW(u.real("mu", &Parameters::mu, "1", "mass").greater_than(0.2), std::logic_error);
}

}  // namespace
}  // namespace escape
