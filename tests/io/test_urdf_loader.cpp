// Reading the robot from a URDF (urdf_loader.hpp): every Table 1 value link by link against the
// numbers typed out here, legs that differ, the pitch inertia of a rotated inertial frame, every
// malformed file of the shared bad-input table rejected with a message naming the file, the link
// or joint and the value, a file on disk named by its path, and the bundled robot's path.
#include <cmath>
#include <string>

#include <Eigen/Geometry>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "biped7/core/error.hpp"
#include "biped7/io/urdf_loader.hpp"
#include "biped7/model/model.hpp"
#include "support/bad_inputs.hpp"
#include "support/cli_run.hpp"
#include "support/urdf_text.hpp"

namespace biped7 {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

using testing::mutated;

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

TEST(UrdfLoader, LoadsEveryTable1ValueLinkByLink) {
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

TEST(UrdfLoader, LegsMayDiffer) {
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

TEST(UrdfLoader, PitchInertiaOfARotatedInertialFrameIsTakenInTheLinkFrame) {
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

// Any rotation of the inertial frame, the full tensor: the pitch inertia is the yy entry of
// R I Rᵀ, with R = Rz(yaw) Ry(pitch) Rx(roll) (URDF's rpy) built here by Eigen's angle-axis.
TEST(UrdfLoader, PitchInertiaIsTheYyEntryOfTheRotatedTensor) {
  const double roll = 0.4, pitch = -0.7, yaw = 0.3;
  Eigen::Matrix3d inertia;
  inertia << 1.4, 0.05, -0.02, 0.05, 0.5, 0.03, -0.02, 0.03, 2.0;
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX())).toRotationMatrix();
  const double expected = (R * inertia * R.transpose())(1, 1);
  const Model model = parse_model(
      mutated(R"(<origin xyz="0 0 0.15" rpy="0 0 0"/>
      <mass value="43"/>
      <inertia ixx="1.4" ixy="0" ixz="0" iyy="1.4" iyz="0" izz="1.4"/>)",
              R"(<origin xyz="0 0 0.15" rpy="0.4 -0.7 0.3"/>
      <mass value="43"/>
      <inertia ixx="1.4" ixy="0.05" ixz="-0.02" iyy="0.5" iyz="0.03" izz="2.0"/>)"),
      "rotated.urdf");
  EXPECT_NEAR(model.torso.inertia, expected, 1e-12);
  EXPECT_GT(std::abs(expected - 0.5), 0.1);  // the rotation matters
}

class UrdfLoaderErrors : public ::testing::TestWithParam<testing::BadUrdf> {};

TEST_P(UrdfLoaderErrors, NamesTheFileTheLinkOrJointAndTheValue) {
  bool found = false;
  const std::string text = testing::apply(GetParam(), found);
  ASSERT_TRUE(found) << "mutation target not found";
  const std::string message = load_error(text);
  EXPECT_THAT(message, HasSubstr("bad.urdf: "));
  EXPECT_THAT(message, HasSubstr(GetParam().message));
  EXPECT_EQ(message.find('\n'), std::string::npos) << "one line";
}

INSTANTIATE_TEST_SUITE_P(BadUrdfs, UrdfLoaderErrors, ::testing::ValuesIn(testing::bad_urdfs()),
                         [](const auto& test_case) { return std::string(test_case.param.name); });

TEST(UrdfLoader, UnreadableFile) {
  try {
    load_model("/nonexistent/biped7.urdf");
    FAIL() << "a missing file was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.parameter(), "--urdf");
    EXPECT_EQ(e.value(), "/nonexistent/biped7.urdf");
    EXPECT_THAT(e.what(), HasSubstr("cannot open"));
  }
}

TEST(UrdfLoader, MessageCarriesParameterAndValue) {
  try {
    parse_model(mutated(R"(<mass value="43"/>)", R"(<mass value="-1"/>)"), "bad.urdf");
    FAIL() << "a negative mass was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.parameter(), "link torso mass");
    EXPECT_EQ(e.value(), "-1");
  }
}

// load_model names the file by the path it was given: in the model and in every message.
TEST(UrdfLoader, AFileIsNamedByItsPath) {
  const std::filesystem::path dir = testing::scratch_dir("biped7_urdf_loader_");
  const std::string good = (dir / "good.urdf").string(), bad = (dir / "bad.urdf").string();
  testing::write_file(good, testing::bundled_urdf_text());
  testing::write_file(bad, mutated(R"(<mass value="5.7"/>)", R"(<mass value="0"/>)"));
  EXPECT_EQ(load_model(good).source, good);
  try {
    load_model(bad);
    FAIL() << "a zero mass was accepted";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), StartsWith(bad + ": "));
    EXPECT_THAT(e.what(), HasSubstr("link 'left_shank': mass = 0 kg, must be positive"));
  }
  EXPECT_EQ(parse_model(testing::bundled_urdf_text(), "text").source, "text");
}

// In a build tree the bundled robot is the source tree's urdf/biped7.urdf.
TEST(UrdfLoader, DefaultPathIsTheSourceTreesRobotInABuildTree) {
  EXPECT_EQ(default_urdf_path(), std::string(BIPED7_SOURCE_DIR) + "/urdf/biped7.urdf");
  EXPECT_EQ(load_model(default_urdf_path()).name, "biped7");
}

}  // namespace
}  // namespace biped7
