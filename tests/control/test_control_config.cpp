// The control: section of the gait YAML (control_config.hpp): every key read, the defaults, the
// gait parser accepting the section (so that walk reads the same files), and every bad case of
// the shared table rejected with its one-line message by both parsers.
#include <array>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/bad_inputs.hpp"
#include "biped7/control/control_config.hpp"
#include "biped7/core/error.hpp"
#include "biped7/io/gait_config.hpp"

namespace biped7 {
namespace {

using ::testing::HasSubstr;

TEST(ControlConfig, DefaultsWithoutTheSection) {
  const SimulationOptions o = parse_control_config("step_length: 0.5\n", "gait.yaml");
  const SimulationOptions d;
  EXPECT_EQ(o.controller, ControllerKind::adaptive);
  EXPECT_EQ(o.plant, PlantKind::contact);  // real feet unless the file asks for held ones
  EXPECT_EQ(o.control_period, d.control_period);
  EXPECT_EQ(o.substeps, 1);
  EXPECT_EQ(o.gains.kd, d.gains.kd);
  EXPECT_TRUE(o.state_errors.empty());
  EXPECT_EQ(parse_control_config("", "gait.yaml").controller, ControllerKind::adaptive);
}

TEST(ControlConfig, ReadsEveryKey) {
  const std::string yaml =
      "step_length: 0.55\n"
      "control:\n"
      "  controller: computed-torque\n"
      "  plant: held\n"
      "  friction: 0.6\n"
      "  fall_pitch: 0.8\n"
      "  control_period: 0.0005\n"
      "  substeps: 4\n"
      "  kp: 900\n"
      "  kv: 60\n"
      "  lambda: 15\n"
      "  kd: 80\n"
      "  gamma: 0.5\n"
      "  projection: false\n"
      "  pd_kp: [1, 2, 3, 4, 5, 6]\n"
      "  pd_kd: 7\n"
      "  mass_error: {torso: 0.3, right_foot: -0.2}\n"
      "  initial_error: {q: [0.01, 0.02, 0.03, 0.04, 0.05, 0.06], qd: [1, 0, 0, 0, 0, -1]}\n";
  const SimulationOptions o = parse_control_config(yaml, "gait.yaml");
  EXPECT_EQ(o.controller, ControllerKind::computed_torque);
  EXPECT_EQ(o.control_period, 0.0005);
  EXPECT_EQ(o.substeps, 4);
  EXPECT_EQ(o.gains.kp, 900);
  EXPECT_EQ(o.gains.kv, 60);
  EXPECT_EQ(o.gains.lambda, 15);
  EXPECT_EQ(o.gains.kd, 80);
  EXPECT_EQ(o.gains.gamma, 0.5);
  EXPECT_FALSE(o.gains.projection);
  EXPECT_EQ(o.plant, PlantKind::held);
  EXPECT_EQ(o.friction, 0.6);
  EXPECT_EQ(o.fall_pitch, 0.8);
  EXPECT_EQ(o.gains.pd_kp, (std::array<double, joint_count>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(o.gains.pd_kd, (std::array<double, joint_count>{7, 7, 7, 7, 7, 7}));
  EXPECT_EQ(o.mass_error[0], 0.3);
  EXPECT_EQ(o.mass_error[6], -0.2);
  EXPECT_EQ(o.mass_error[1], 0);
  ASSERT_EQ(o.state_errors.size(), 1u);
  EXPECT_EQ(o.state_errors[0].time, 0);
  EXPECT_EQ(o.state_errors[0].q[5], 0.06);
  EXPECT_EQ(o.state_errors[0].qd[5], -1);
  // The gait parser reads the same file (the section is not a gait key, and not an error).
  EXPECT_EQ(parse_gait_config(yaml, "gait.yaml").step_length, 0.55);
  // A scalar mass error applies to every link.
  const SimulationOptions all = parse_control_config("control: {mass_error: 0.3}", "gait.yaml");
  for (double e : all.mass_error) EXPECT_EQ(e, 0.3);
}

std::vector<testing::BadYaml> control_cases() {
  std::vector<testing::BadYaml> c;
  for (const testing::BadYaml& b : testing::bad_yamls())
    if (std::string(b.yaml).rfind("control:", 0) == 0) c.push_back(b);
  return c;
}

class ControlConfigErrors : public ::testing::TestWithParam<testing::BadYaml> {};

TEST_P(ControlConfigErrors, NamesKeyValueAndValidRange) {
  for (int parser = 0; parser < 2; ++parser) {
    std::string message = "no error";
    try {
      if (parser == 0)
        parse_control_config(GetParam().yaml, "gait.yaml");
      else
        parse_gait_config(GetParam().yaml, "gait.yaml");
    } catch (const Error& e) {
      message = e.what();
    }
    EXPECT_THAT(message, HasSubstr("gait.yaml: ")) << parser;
    EXPECT_THAT(message, HasSubstr(GetParam().message)) << parser;
    EXPECT_EQ(message.find('\n'), std::string::npos) << "one line";
  }
}

INSTANTIATE_TEST_SUITE_P(BadInputs, ControlConfigErrors, ::testing::ValuesIn(control_cases()));

void expect_same(const SimulationOptions& a, const SimulationOptions& b) {
  EXPECT_EQ(a.controller, b.controller);
  EXPECT_EQ(a.plant, b.plant);
  EXPECT_EQ(a.friction, b.friction);
  EXPECT_EQ(a.fall_pitch, b.fall_pitch);
  EXPECT_EQ(a.gains.pd_kp, b.gains.pd_kp);
  EXPECT_EQ(a.gains.pd_kd, b.gains.pd_kd);
  EXPECT_EQ(a.control_period, b.control_period);
  EXPECT_EQ(a.substeps, b.substeps);
  EXPECT_EQ(a.gains.kp, b.gains.kp);
  EXPECT_EQ(a.gains.kv, b.gains.kv);
  EXPECT_EQ(a.gains.lambda, b.gains.lambda);
  EXPECT_EQ(a.gains.kd, b.gains.kd);
  EXPECT_EQ(a.gains.gamma, b.gains.gamma);
  EXPECT_EQ(a.gains.projection, b.gains.projection);
  EXPECT_EQ(a.mass_error, b.mass_error);
  ASSERT_EQ(a.state_errors.size(), b.state_errors.size());
  for (std::size_t i = 0; i < a.state_errors.size(); ++i) {
    EXPECT_EQ(a.state_errors[i].time, b.state_errors[i].time);
    EXPECT_EQ(a.state_errors[i].q, b.state_errors[i].q);
    EXPECT_EQ(a.state_errors[i].qd, b.state_errors[i].qd);
  }
}

// to_yaml's section, after a gait, reads back to the same options, and writes the same text
// again: the defaults, and every key set away from its default (values that need all 17 digits
// too).
TEST(ControlConfig, ToYamlReadsBackToTheSameOptions) {
  SimulationOptions changed;
  changed.controller = ControllerKind::computed_torque;
  changed.control_period = 0.0005;
  changed.substeps = 3;
  changed.plant = PlantKind::held;
  changed.friction = 0.7;
  changed.fall_pitch = 0.1 + 0.2;
  changed.gains.kp = 123.5;
  changed.gains.kv = 7.25;
  changed.gains.lambda = 0.1 + 0.2;
  changed.gains.kd = 55;
  changed.gains.gamma = 1.0 / 3.0;
  changed.gains.projection = false;
  changed.gains.pd_kp = {1.0 / 3.0, 2, 3, 4, 5, 6};
  changed.gains.pd_kd = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6};
  for (std::size_t i = 0; i < link_count; ++i) changed.mass_error[i] = -0.1 * static_cast<double>(i) + 0.05;
  StateError initial;
  initial.q = {0.02, 0, -0.01, 0, 0, 1e-3};
  initial.qd = {0, 0.5, 0, 0, -0.25, 0};
  changed.state_errors.push_back(initial);
  for (const SimulationOptions& options : {SimulationOptions{}, changed}) {
    const std::string text = to_yaml(GaitParams{}) + to_yaml(options);
    const SimulationOptions back = parse_control_config(text, "test.yaml");
    expect_same(back, options);
    EXPECT_EQ(to_yaml(back), to_yaml(options));
    EXPECT_NO_THROW(parse_gait_config(text, "test.yaml"));  // the gait parser accepts the section
  }
  EXPECT_THAT(to_yaml(changed), HasSubstr("  controller: computed-torque\n"));
}

TEST(ControlConfig, TheTableHasControlCases) { EXPECT_GE(control_cases().size(), 15u); }

}  // namespace
}  // namespace biped7
