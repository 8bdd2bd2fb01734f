#include "escape/core/section.hpp"

#include <gtest/gtest.h>

namespace escape {
namespace {

const std::vector<std::string> kNames = {"x", "y", "px", "py"};

TEST(Section, ParsesAbsoluteAndRelativeSpecs) {
  const State eq(0.5, 0.0, 0.0, 0.0);
  const SectionPlane a = parse_section("x=0.4", kNames, eq);
  EXPECT_EQ(a.coordinate, 0);
  EXPECT_NEAR(a.displacement, -0.1, 1e-15);
  EXPECT_EQ(a.u, 1);
  EXPECT_EQ(a.v, 3);
  EXPECT_EQ(a.solved, 2);
  EXPECT_EQ(a.free_names, (std::vector<std::string>{"dy", "dpy"}));
  const SectionPlane b = parse_section("dy=-0.002", kNames, eq);
  EXPECT_EQ(b.coordinate, 1);
  EXPECT_DOUBLE_EQ(b.displacement, -0.002);
  EXPECT_EQ(b.free_names, (std::vector<std::string>{"dx", "dpx"}));
  EXPECT_EQ(b.solved, 3);
}

TEST(Section, RejectsBadSpecsNamingTheValidCoordinates) {
  for (const char* bad : {"z=1", "x", "=1", "x=abc", "px=0.1", "dx=nan"}) {
    try {
      parse_section(bad, kNames, State::Zero());
      FAIL() << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
  try {
    parse_section("z=1", kNames, State::Zero());
    FAIL() << "z=1 was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("unknown coordinate 'z'"), std::string::npos) << message;
    EXPECT_NE(message.find("x, y (or dx, dy)"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace escape
