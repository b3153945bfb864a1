#pragma once
// The table of bad inputs shared by the library tests (message text) and the CLI tests (exit
// status and the one-line error): each URDF case is a mutation of the bundled robot, each YAML
// case a whole file. Later fuzzing and bad-input work extends these tables.
#include <fstream>
#include <ostream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace biped7::testing {

struct BadUrdf {
  const char* name;
  std::vector<std::pair<std::string, std::string>> replace_all;  // applied in order
  const char* message;  // expected in the error
};

inline void PrintTo(const BadUrdf& bad, std::ostream* os) { *os << bad.name; }

inline std::string bundled_urdf_text() {
  std::ifstream in(BIPED7_TEST_URDF);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Applies the case's replacements to the bundled URDF; `found` reports whether every pattern
// occurred, so that a case can never silently leave the file valid.
inline std::string apply(const BadUrdf& bad, bool& found) {
  std::string text = bundled_urdf_text();
  found = true;
  for (const auto& [from, to] : bad.replace_all) {
    std::size_t at = text.find(from);
    if (at == std::string::npos) found = false;
    for (; at != std::string::npos; at = text.find(from, at + to.size())) text.replace(at, from.size(), to);
  }
  return text;
}

inline const std::vector<BadUrdf>& bad_urdfs() {
  static const std::vector<BadUrdf> cases = {
      {"MissingJoint", {{R"("left_knee")", R"("left_knee_renamed")"}}, "missing joint 'left_knee'"},
      {"ExtraJoint",
       {{R"(<joint name="left_toe_joint" type="fixed">)",
         R"(<joint name="left_toe_joint" type="revolute"><axis xyz="0 1 0"/><limit lower="0" upper="1" effort="1" velocity="1"/>)"}},
       "extra joint 'left_toe_joint'"},
      {"WrongJointType",
       {{R"(<joint name="right_ankle" type="revolute">)", R"(<joint name="right_ankle" type="continuous">)"}},
       "joint 'right_ankle': type = continuous, must be revolute"},
      {"PrismaticJoint",
       {{R"(<joint name="left_hip" type="revolute">)", R"(<joint name="left_hip" type="prismatic">)"}},
       "joint 'left_hip': type = prismatic, must be revolute"},
      {"WrongJointAxis",
       {{R"(<child link="left_shank"/>
    <origin xyz="0 0 -0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>)",
         R"(<child link="left_shank"/>
    <origin xyz="0 0 -0.3" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>)"}},
       "joint 'left_knee': axis = (1 0 0), must be (0 1 0)"},
      {"MissingContactFrame", {{R"("right_toe")", R"("right_tiptoe")"}}, "missing contact frame 'right_toe'"},
      {"ZeroMass", {{R"(<mass value="5.7"/>)", R"(<mass value="0"/>)"}}, "link 'left_shank': mass = 0 kg, must be positive"},
      {"NegativeMass", {{R"(<mass value="3.3"/>)", R"(<mass value="-3.3"/>)"}}, "link 'left_foot': mass = -3.3 kg, must be positive"},
      // What the file says, not the 0 that urdfdom makes of a text it cannot read.
      {"NanMass", {{R"(<mass value="43"/>)", R"(<mass value="nan"/>)"}}, "link 'torso': mass = nan kg, must be positive, finite and at most 1000000 kg"},
      {"InfiniteMass", {{R"(<mass value="5.7"/>)", R"(<mass value="inf"/>)"}}, "link 'left_shank': mass = inf kg, must be positive, finite and at most 1000000 kg"},
      {"WordMass", {{R"(<mass value="3.3"/>)", R"(<mass value="heavy"/>)"}}, "link 'left_foot': mass = heavy kg, must be positive, finite and at most 1000000 kg"},
      // Finite but so large that a gait's torques would overflow to inf.
      {"HugeMass", {{R"(<mass value="43"/>)", R"(<mass value="1e308"/>)"}}, "link 'torso': mass = 1e+308 kg, must be positive, finite and at most 1000000 kg"},
      {"HugePitchInertia", {{R"(iyy="0.08")", R"(iyy="1e300")"}}, "link 'left_thigh': pitch inertia iyy = 1e+300 kg m^2, must be positive, finite and at most 1000000 kg m^2"},
      {"ZeroPitchInertia", {{R"(iyy="0.08")", R"(iyy="0")"}}, "link 'left_thigh': pitch inertia iyy = 0 kg m^2, must be positive"},
      {"MissingInertial",
       {{R"(<link name="right_shank">
    <inertial>
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <mass value="5.7"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/>
    </inertial>)",
         R"(<link name="right_shank">)"}},
       "link 'right_shank' has no <inertial>"},
      {"JointOriginOffPlane",
       {{R"(<child link="left_thigh"/>
    <origin xyz="0 0 0")", R"(<child link="left_thigh"/>
    <origin xyz="0 0.1 0")"}},
       "joint 'left_hip': origin xyz = (0 0.1 0) is off the sagittal plane"},
      {"FarJointOrigin",
       {{R"(<child link="left_shank"/>
    <origin xyz="0 0 -0.3")", R"(<child link="left_shank"/>
    <origin xyz="0 0 -1e200")"}},
       "joint 'left_knee': origin xyz = (0 0 -1e+200) must be finite and within 100 m of its parent's origin"},
      {"NanJointOrigin",
       {{R"(<child link="left_shank"/>
    <origin xyz="0 0 -0.3")", R"(<child link="left_shank"/>
    <origin xyz="nan 0 -0.3")"}},
       "joint 'left_knee': <origin xyz=\"nan 0 -0.3\"> must be 3 finite numbers"},
      // urdfdom drops an inertial whose origin it cannot read, and would report its mass as 0.
      {"NanCentreOfMass",
       {{R"(<origin xyz="0 0 0.15" rpy="0 0 0"/>
      <mass value="43"/>)", R"(<origin xyz="nan 0 0.15" rpy="0 0 0"/>
      <mass value="43"/>)"}},
       "link 'torso': <origin xyz=\"nan 0 0.15\"> must be 3 finite numbers"},
      {"WordPitchInertia", {{R"(iyy="0.08")", R"(iyy="heavy")"}}, "link 'left_thigh': <inertia iyy=\"heavy\"> must be a finite number"},
      {"RotatedJointOrigin",
       {{R"(<child link="right_foot"/>
    <origin xyz="0 0 -0.3" rpy="0 0 0"/>)", R"(<child link="right_foot"/>
    <origin xyz="0 0 -0.3" rpy="0 0.3 0"/>)"}},
       "joint 'right_ankle': origin rpy = (0 0.3 0) must be (0 0 0)"},
      {"CentreOfMassOffPlane",
       {{R"(<origin xyz="0 0 0.15" rpy="0 0 0"/>
      <mass value="43"/>)", R"(<origin xyz="0 0.02 0.15" rpy="0 0 0"/>
      <mass value="43"/>)"}},
       "link 'torso': centre of mass xyz = (0 0.02 0.15) is off the sagittal plane"},
      {"FarCentreOfMass",
       {{R"(<origin xyz="0 0 0.15" rpy="0 0 0"/>
      <mass value="43"/>)", R"(<origin xyz="1e9 0 0.15" rpy="0 0 0"/>
      <mass value="43"/>)"}},
       "link 'torso': centre of mass xyz = (1000000000 0 0.15) must be finite and within 100 m of the link's origin"},
      {"WrongRootLink", {{R"("torso")", R"("pelvis")"}}, "root link = pelvis, must be 'torso'"},
      {"MassOnFixedFrame",
       {{R"(<link name="left_sole"/>)", R"(<link name="left_sole"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>)"}},
       "joint 'left_sole_joint' is fixed to link 'left_sole', which has an <inertial>"},
      // The joints' tree, checked before urdfdom (which leaks a cycle of links, found by fuzz_urdf).
      {"JointToItself",
       {{R"(<parent link="left_thigh"/>
    <child link="left_shank"/>)", R"(<parent link="left_thigh"/>
    <child link="left_thigh"/>)"}},
       "joint 'left_knee' joins link 'left_thigh' to itself: a joint joins two links"},
      // As urdfdom reads the link names: character references decoded, the first <child> taken.
      {"JointToItselfThroughCharacterReferences",
       {{R"(<child link="left_shank"/>)", R"(<child link="left&#95;th&#x69;gh"/><child link="left_shank"/>)"}},
       "joint 'left_knee' joins link 'left_thigh' to itself: a joint joins two links"},
      {"LinkOnTwoJoints",
       {{R"(<parent link="right_shank"/>
    <child link="right_foot"/>)", R"(<parent link="right_shank"/>
    <child link="left_foot"/>)"}},
       "link 'left_foot' hangs from two joints, 'left_ankle' and 'right_ankle': every link but the root hangs from one"},
      {"LoopOfJoints",
       {{R"(<joint name="left_hip" type="revolute">
    <parent link="torso"/>)", R"(<joint name="left_hip" type="revolute">
    <parent link="left_foot"/>)"}},
       "joint 'left_ankle' closes a loop of links through 'left_foot': the joints must make a tree"},
      {"LeftOutJoint",
       {{R"(<joint name="left_knee" type="revolute">
    <parent link="left_thigh"/>
    <child link="left_shank"/>
    <origin xyz="0 0 -0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.6" effort="500" velocity="20"/>
  </joint>)", ""}},
       "links 'torso', 'left_shank' hang from no joint: a joint is missing (every link but the root 'torso' is the child of one)"},
      {"NotUrdfYaml", {{bundled_urdf_text(), "step_length: 0.5\n"}}, "not a valid URDF file"},
      {"NotUrdfHtml", {{bundled_urdf_text(), "<html><body>hello</body></html>"}}, "not a valid URDF file"},
      {"TruncatedUrdf", {{bundled_urdf_text(), bundled_urdf_text().substr(0, 3000)}}, "not a valid URDF file"},
  };
  return cases;
}

struct BadYaml {
  const char* yaml;
  const char* message;
};

inline void PrintTo(const BadYaml& bad, std::ostream* os) { *os << bad.yaml; }

inline const std::vector<BadYaml>& bad_yamls() {
  static const std::vector<BadYaml> cases = {
      {"step_lenght: 0.5", "unknown key 'step_lenght'; valid keys are: "},
      {"terrain: [{type: level, steps: 2, angle_deg: 3}]", "unknown key 'terrain[0].angle_deg'"},
      {"step_length: 0.5\nstep_length: 0.6", "duplicate key 'step_length'"},
      {"step_length: fast", "step_length = 'fast' must be a number"},
      {"step_length: [1, 2]", "step_length = a list must be a number"},
      {"step_length: -0.5", "step_length = -0.5 m must be positive"},
      {"step_length: 0", "step_length = 0 m must be positive"},
      {"cycle_time: .nan", "cycle_time = nan s must be a finite number"},
      {"cycle_time: .inf", "cycle_time = inf s must be a finite number"},
      {"double_support_time: 1", "double_support_time = 1 s must be less than cycle_time = 0.9 s"},
      {"double_support_time: 0", "double_support_time = 0 s must be positive"},
      {"ankle_peak_time: 0.1", "ankle_peak_time = 0.1 s must lie strictly between 0.18 and 0.9 s"},
      {"ankle_peak_time: 0.95", "ankle_peak_time = 0.95 s must lie strictly between 0.18 and 0.9 s"},
      {"ankle_peak_height: -0.1", "ankle_peak_height = -0.1 m must be positive"},
      {"ankle_peak_distance: 1.2", "ankle_peak_distance = 1.2 m must lie strictly between 0 and 1 m"},
      {"x_ed: -0.1", "x_ed = -0.1 m must be zero or positive"},
      {"x_sd: 0.3", "x_sd = 0.3 m with x_ed = 0.23 m must keep x_ed + x_sd below step_length = 0.5 m"},
      {"hip_height_min: 0.7", "hip_height_min = 0.7 m must not exceed hip_height_max = 0.62 m"},
      {"hip_height_max: -1", "hip_height_max = -1 m must be positive"},
      {"lift_off_angle: 2", "lift_off_angle = 2 rad must lie in [0, pi/2)"},
      {"strike_angle: -0.1", "strike_angle = -0.1 rad must lie in [0, pi/2)"},
      {"torso_pitch: 2", "torso_pitch = 2 rad must lie strictly between"},
      {"sample_period: 0", "sample_period = 0 s must be positive"},
      {"sample_period: 0.5", "sample_period = 0.5 s must not exceed double_support_time = 0.18 s"},
      {"gravity: 0", "gravity = 0 m/s^2 must lie strictly between 0 and 1000 m/s^2"},
      {"gravity: 1e308", "m/s^2 must lie strictly between 0 and 1000 m/s^2"},
      {"step_length: 0.5\n---\nstep_length: 0.6",
       "holds 2 YAML documents (separated by ---); a gait configuration is one"},
      {"interpolation: linear", "interpolation = 'linear' must be spline or vandermonde"},
      {"zmp_mode: wandering", "zmp_mode = 'wandering' must be moving or fixed"},
      {"zmp_region: center", "zmp_region = 'center' must be auto or {min: M, max: M}"},
      {"zmp_mode: fixed\nzmp_region: {min: 0.1, max: 0.0}", "zmp_region.min = 0.1 m must be less than zmp_region.max = 0 m"},
      {"zmp_region: {min: 0.1}", "zmp_region = {...} must give both min and max"},
      {"hip_motion: huang\nzmp_region: {min: 0.1, max: 0.0}",
       "zmp_region.min = 0.1 m must be less than zmp_region.max = 0 m"},
      {"terrain: []", "terrain = [] must list at least one segment"},
      {"terrain: level", "terrain = level must be a list of segments"},
      {"terrain: [{type: ice, steps: 2}]", "terrain[0].type = 'ice' must be level or slope or stairs"},
      {"terrain: [{steps: 2}]", "terrain[0].type = missing must be given"},
      {"terrain: [{type: slope, steps: 2}]", "terrain[0].angle_deg = missing must be given for a slope"},
      {"terrain: [{type: slope, angle_deg: 60}]", "terrain[0].angle_deg = 60 deg must lie strictly between -45 and 45 deg"},
      {"terrain: [{type: level, steps: 1000000000}]", "the walk would have 900000000901 samples (1000000000 steps"},
      {"sample_period: 1e-9", "samples (4 steps, 4.5 s every sample_period = 1e-09 s; about 3600 GB of gait CSV), "
                              "more than max_samples = 1000000: walk fewer steps"},
      {"max_samples: 0", "max_samples = 0 must be a finite number of at least 1"},
      {"terrain: [{type: level, steps: 0}]", "terrain[0].steps = 0 must be a whole number of at least 1"},
      {"terrain: [{type: level, steps: 2.5}]", "terrain[0].steps = '2.5' must be a whole number"},
      {"terrain: [{type: stairs, clearance: -0.1}]", "terrain[0].clearance = -0.1 m must be positive"},
      // The closed-loop simulation's control: section (control_config.hpp), checked by every
      // subcommand that reads the file.
      {"control: 3", "control = 3 must be a map of keys such as {controller: adaptive}"},
      {"control: {foo: 1}", "unknown key 'control.foo'; valid keys of control are: "},
      {"control: {controller: pid}", "control.controller = 'pid' must be adaptive or computed-torque or feedforward-pd"},
      {"control: {control_period: 0}", "control.control_period = 0 s must be positive"},
      {"control: {control_period: 0.5}", "control.control_period = 0.5 s must be at most 0.1 s"},
      {"control: {substeps: 0}", "control.substeps = 0 must be a whole number from 1 to 1000"},
      {"control: {substeps: 1.5}", "control.substeps = '1.5' must be a whole number"},
      {"control: {kd: -1}", "control.kd = -1 1/s must be zero or positive"},
      {"control: {kp: -400}", "control.kp = -400 1/s^2 must be zero or positive"},
      {"control: {pd_kp: [2000, 2000, -5, 2000, 2000, 2000]}",
       "control.pd_kp.left_ankle = -5 N*m/rad must be zero or positive"},
      {"control: {pd_kd: [100, 50]}", "control.pd_kd = a list must be a list of 6 numbers, one per joint"},
      {"control: {gamma: fast}", "control.gamma = 'fast' must be a number"},
      {"control: {projection: maybe}", "control.projection = 'maybe' must be true or false"},
      {"control: {mass_error: -1}", "control.mass_error.torso = -1 must be greater than -1"},
      {"control: {mass_error: {torso: 0.1, elbow: 0.2}}", "unknown key 'control.mass_error.elbow'"},
      {"control: {mass_error: [0.1]}", "control.mass_error = a list must be a number (every link) or a map"},
      {"control: {initial_error: {q: [1, 2]}}", "control.initial_error.q = a list must be a list of 6 numbers"},
      {"control: {initial_error: {q: [0.9, 0, 0, 0, 0, 0]}}",
       "control.initial_error.q.left_hip = 0.9 rad must be finite and at most 0.5 rad in size"},
      {"control: {initial_error: {qd: [0, 0, 0, 0, 0, 50]}}",
       "control.initial_error.qd.right_ankle = 50 rad/s must be finite and at most 10 rad/s in size"},
      {"control: {initial_error: {v: [0, 0, 0, 0, 0, 0]}}", "unknown key 'control.initial_error.v'"},
      {"- 1\n- 2", "a gait configuration must be a map"},
      {"? [1, 2]\n: 3", "a key must be a word such as "},
      {"control: {? {a: 1} : 2}", "a key of control must be a word such as "},
      {"step_length: [0.5", "not valid YAML"},
      // yaml-cpp 0.7 loops for ever, allocating, on a token that begins no value (found by
      // fuzz_gait_yaml): refused with where it is.
      {",", "not valid YAML: ',' begins no value at line 1"},
      {"# a comment\n,,: 1", "not valid YAML: ',' begins no value at line 2"},
  };
  return cases;
}

// Bad options of `biped7-cli optimize` (exit status 3): the arguments after the subcommand and
// the text its one-line error must hold.
struct BadOptimizeArgs {
  const char* args;
  const char* message;
};

inline void PrintTo(const BadOptimizeArgs& bad, std::ostream* os) { *os << bad.args; }

inline const std::vector<BadOptimizeArgs>& bad_optimize_args() {
  static const std::vector<BadOptimizeArgs> cases = {
      {"--objective speed", "objective = speed is not one of knee-peak (default), knee-rms, energy, margin"},
      {"--algorithm newton", "algorithm = newton is not one of auto (default), direct-cobyla, multistart, cobyla, isres"},
      {"--bounds x_ed=0.3:0.1", "bounds of x_ed = 0.3..0.1 must be finite with lower < upper"},
      {"--bounds x_ed=0.1", "--bounds = 'x_ed=0.1' must be VARIABLE=LOWER:UPPER"},
      {"--bounds step_length=0.4:0.6", "bounds: unknown variable 'step_length', must be one of x_ed, x_sd"},
      {"--bounds x_sd=a:0.2", "--bounds = 'x_sd=a:0.2': 'a' is not a number"},
      {"--bounds hip_height_min=0:0.6", "bounds of hip_height_min = 0..0.6 m must be positive"},
      {"--bounds x_ed=-0.1:0.2", "bounds of x_ed = -0.1..0.2 m must not be negative"},
      {"--bounds torso_pitch=-2:0.3", "bounds of torso_pitch = -2..0.3 rad must lie strictly between -1.5708 and 1.5708 rad"},
      {"--min-margin nan", "min_margin = nan m must be a finite number"},
      {"--search-period -0.01", "--search-period = -0.01 s must be zero or positive"},
  };
  return cases;
}

}  // namespace biped7::testing
