// The robot's description (model.hpp): where each link's centre of mass lies along and across
// the link, on the bundled robot and on one whose thigh's centre of mass sits off its axis.
// Reading and validating the URDF is urdf_loader.hpp's (tests/io/test_urdf_loader.cpp). Also
// format_value (core/error.hpp), which writes the values in the loader's messages.
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include "biped7/core/error.hpp"
#include "biped7/io/urdf_loader.hpp"
#include "biped7/model/model.hpp"
#include "support/urdf_text.hpp"

namespace biped7 {
namespace {

using testing::mutated;

TEST(Model, CentreOfMassAlongAndAcrossEachLink) {
  const Model model = load_model(BIPED7_TEST_URDF);
  for (std::size_t i = 0; i < link_count; ++i) {
    const auto link = static_cast<LinkId>(i);
    SCOPED_TRACE(link_names[i]);
    const AlongAcross c = com_along_across(model, link);
    if (i % 3 == 0 && i != 0) {  // feet
      EXPECT_DOUBLE_EQ(c.along, 0.015);
      EXPECT_DOUBLE_EQ(c.across, -0.05);
    } else {
      EXPECT_DOUBLE_EQ(c.along, 0.15);
      EXPECT_DOUBLE_EQ(c.across, 0.0);
    }
  }
}

TEST(Model, CentreOfMassAcrossALinkIsMeasuredForwardOfItsAxis) {
  // A thigh whose centre of mass sits 2 cm forward (+x) of the hip-knee line: across = +0.02.
  const Model model = parse_model(mutated(R"(<origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <mass value="10"/>)", R"(<origin xyz="0.02 0 -0.1" rpy="0 0 0"/>
      <mass value="10"/>)"), "offset.urdf");
  const AlongAcross c = com_along_across(model, LinkId::left_thigh);
  EXPECT_DOUBLE_EQ(c.along, 0.1);
  EXPECT_DOUBLE_EQ(c.across, 0.02);
}

TEST(FormatValue, ShortestRoundTripInPlainNotation) {
  EXPECT_EQ(format_value(0.3), "0.3");
  EXPECT_EQ(format_value(10), "10");
  EXPECT_EQ(format_value(81), "81");
  EXPECT_EQ(format_value(-8), "-8");
  EXPECT_EQ(format_value(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(format_value(1e-9), "1e-09");
  EXPECT_EQ(format_value(0), "0");
  for (double v : {0.1, 1.0 / 3.0, 9.81, 1e300, -2.5e-7, 123456.789})
    EXPECT_EQ(std::strtod(format_value(v).c_str(), nullptr), v);
}

}  // namespace
}  // namespace biped7
