// The robot as loaded from the URDF (model.hpp, urdf_loader.hpp): every Table 1 value link by
// link, legs that differ, and every malformed file rejected with a message naming the file, the
// link or joint and the value.
#include <fstream>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "biped7/core/error.hpp"
#include "biped7/model/model.hpp"
#include "biped7/io/urdf_loader.hpp"
#include "support/bad_inputs.hpp"

namespace biped7 {
namespace {

using ::testing::HasSubstr;

using testing::bundled_urdf_text;

// The bundled URDF with `from` replaced by `to` (first occurrence); fails the test if `from`
// is absent, so that a mutation can never silently leave the file valid.
std::string mutated(const std::string& from, const std::string& to) {
  std::string text = bundled_urdf_text();
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "mutation target not found: " << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// The message of the Error that parsing `text` throws ("" if none).
std::string load_error(const std::string& text) {
  try {
    parse_model(text, "bad.urdf");
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::invalid_input);
    return e.what();
  }
  ADD_FAILURE() << "the malformed URDF was accepted";
  return "";
}

TEST(Model, LoadsEveryTable1ValueLinkByLink) {
  const Model model = load_model(BIPED7_TEST_URDF);
  EXPECT_EQ(model.name, "biped7");
  EXPECT_DOUBLE_EQ(model.torso.mass, 43.0);
  EXPECT_DOUBLE_EQ(model.torso.inertia, 1.4);
  EXPECT_DOUBLE_EQ(model.torso_length, 0.3);
  for (Side side : {Side::left, Side::right}) {
    SCOPED_TRACE(side_name(side));
    const Leg& leg = model.leg(side);
    EXPECT_DOUBLE_EQ(leg.thigh_length(), 0.3);
    EXPECT_DOUBLE_EQ(leg.shank_length(), 0.3);
    EXPECT_DOUBLE_EQ(leg.thigh.mass, 10.0);
    EXPECT_DOUBLE_EQ(leg.shank.mass, 5.7);
    EXPECT_DOUBLE_EQ(leg.foot.mass, 3.3);
    EXPECT_DOUBLE_EQ(leg.thigh.inertia, 0.08);
    EXPECT_DOUBLE_EQ(leg.shank.inertia, 0.02);
    EXPECT_DOUBLE_EQ(leg.foot.inertia, 0.01);
    EXPECT_DOUBLE_EQ(leg.ankle_height(), 0.1);   // l_an
    EXPECT_DOUBLE_EQ(leg.ankle_to_heel(), 0.1);  // l_ab
    EXPECT_DOUBLE_EQ(leg.ankle_to_toe(), 0.13);  // l_af
    EXPECT_DOUBLE_EQ(leg.foot_length(), 0.23);
    EXPECT_DOUBLE_EQ(leg.sole.x(), 0.0);
    EXPECT_DOUBLE_EQ(leg.heel.y(), -0.1);
    EXPECT_DOUBLE_EQ(leg.toe.y(), -0.1);
    // The assumed values of the README's model section.
    EXPECT_DOUBLE_EQ(leg.thigh.com.y(), -0.15);
    EXPECT_DOUBLE_EQ(leg.shank.com.y(), -0.15);
    EXPECT_DOUBLE_EQ(leg.foot.com.x(), 0.015);
    EXPECT_DOUBLE_EQ(leg.foot.com.y(), -0.05);
    EXPECT_DOUBLE_EQ(leg.limits[1].lower, 0.0);
    EXPECT_DOUBLE_EQ(leg.limits[1].upper, 2.6);
  }
  EXPECT_DOUBLE_EQ(model.torso.com.y(), 0.15);
  EXPECT_NEAR(model.total_mass(), 81.0, 1e-12);
}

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

TEST(Model, LegsMayDiffer) {
  std::string text = mutated(R"(<child link="right_shank"/>
    <origin xyz="0 0 -0.3")", R"(<child link="right_shank"/>
    <origin xyz="0 0 -0.34")");
  const std::string right_thigh_mass = R"(<link name="right_thigh">
    <inertial>
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <mass value="10"/>)";
  ASSERT_NE(text.find(right_thigh_mass), std::string::npos);
  text.replace(text.find(right_thigh_mass), right_thigh_mass.size(), R"(<link name="right_thigh">
    <inertial>
      <origin xyz="0 0 -0.17" rpy="0 0 0"/>
      <mass value="11.5"/>)");
  const Model model = parse_model(text, "asymmetric.urdf");
  EXPECT_DOUBLE_EQ(model.leg(Side::left).thigh_length(), 0.3);
  EXPECT_DOUBLE_EQ(model.leg(Side::right).thigh_length(), 0.34);
  EXPECT_DOUBLE_EQ(model.leg(Side::left).thigh.mass, 10.0);
  EXPECT_DOUBLE_EQ(model.leg(Side::right).thigh.mass, 11.5);
  EXPECT_DOUBLE_EQ(model.leg(Side::right).thigh.com.y(), -0.17);
  EXPECT_NEAR(model.total_mass(), 82.5, 1e-12);
}

TEST(Model, PitchInertiaOfARotatedInertialFrameIsTakenInTheLinkFrame) {
  // Rotating the inertial frame by 90° about x swaps iyy and izz: the link-frame pitch inertia
  // is then the file's izz.
  const Model model = parse_model(
      mutated(R"(<origin xyz="0 0 0.15" rpy="0 0 0"/>
      <mass value="43"/>
      <inertia ixx="1.4" ixy="0" ixz="0" iyy="1.4" iyz="0" izz="1.4"/>)",
              R"(<origin xyz="0 0 0.15" rpy="1.5707963267948966 0 0"/>
      <mass value="43"/>
      <inertia ixx="1.4" ixy="0" ixz="0" iyy="0.5" iyz="0" izz="2.0"/>)"),
      "rotated.urdf");
  EXPECT_NEAR(model.torso.inertia, 2.0, 1e-12);
}

class ModelErrors : public ::testing::TestWithParam<testing::BadUrdf> {};

TEST_P(ModelErrors, NamesTheFileTheLinkOrJointAndTheValue) {
  bool found = false;
  const std::string text = testing::apply(GetParam(), found);
  ASSERT_TRUE(found) << "mutation target not found";
  const std::string message = load_error(text);
  EXPECT_THAT(message, HasSubstr("bad.urdf: "));
  EXPECT_THAT(message, HasSubstr(GetParam().message));
  EXPECT_EQ(message.find('\n'), std::string::npos) << "one line";
}

INSTANTIATE_TEST_SUITE_P(BadUrdfs, ModelErrors, ::testing::ValuesIn(testing::bad_urdfs()),
                         [](const auto& test_case) { return std::string(test_case.param.name); });

TEST(ModelLoad, UnreadableFile) {
  try {
    load_model("/nonexistent/biped7.urdf");
    FAIL() << "a missing file was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.parameter(), "--urdf");
    EXPECT_EQ(e.value(), "/nonexistent/biped7.urdf");
    EXPECT_THAT(e.what(), HasSubstr("cannot open"));
  }
}

TEST(ModelLoad, MessageCarriesParameterAndValue) {
  try {
    parse_model(mutated(R"(<mass value="43"/>)", R"(<mass value="-1"/>)"), "bad.urdf");
    FAIL() << "a negative mass was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.parameter(), "link torso mass");
    EXPECT_EQ(e.value(), "-1");
  }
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
