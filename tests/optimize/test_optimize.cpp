// The hip optimization (optimize.hpp). Witnesses: evaluate_design against evaluate_objectives
// (the walk's own path) and against joint angles read from the walk's samples; every optimum
// re-evaluated independently from its YAML text by a fresh WalkEvaluator; the margin optimum's
// margin against the knee optimum's; impossible constraints reported with the best margin.
//
// An ankle range of ±0.8 rad (the bundled URDF's former assumption, now ±1.2 rad) is exceeded
// by the Table 1 walk itself (narrow_ankles below), so the optimizations below that keep to the
// chapter's figures lift the joint angle limits (OptimizeSettings::joint_limits = false), as
// `--no-joint-limits` does.
// To keep each test to a few seconds the configurations are sampled every 5 ms (the confirming
// evaluations use the same 5 ms: "the configured sampling").
#include <algorithm>
#include <cmath>
#include <array>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "biped7/core/error.hpp"
#include "biped7/io/gait_config.hpp"
#include "biped7/optimize/optimize.hpp"
#include "biped7/walk/walk.hpp"
#include "support/motion_fixtures.hpp"

namespace biped7 {
namespace {

// The bundled robot with the ankles limited to ±0.8 rad, which Table 1's gait exceeds.
Model narrow_ankles(Model model) {
  for (Side side : {Side::left, Side::right}) {
    model.leg(side).limits[2].lower = -0.8;
    model.leg(side).limits[2].upper = 0.8;
  }
  return model;
}

using ::testing::HasSubstr;

using testing::table1_model;

GaitParams scenario(const std::string& name, double period = 0.005) {
  GaitParams p = testing::scenario(name);
  p.sample_period = period;
  return p;
}

TEST(EvaluateDesign, EqualsTheWalksObjectives) {
  for (const char* name : {"level", "slope-up-10"}) {
    SCOPED_TRACE(name);
    const GaitParams p = scenario(name);
    const DesignEvaluation d = evaluate_design(table1_model(), p);
    const GaitObjectives o = evaluate_objectives(make_walk(table1_model(), p));
    ASSERT_TRUE(d.valid) << d.failure;
    EXPECT_EQ(d.failed_samples, 0u);
    EXPECT_EQ(d.objectives.summary.samples, o.summary.samples);
    EXPECT_NEAR(d.objectives.knee_peak, o.knee_peak, 1e-12 * o.knee_peak);
    EXPECT_NEAR(d.objectives.knee_rms, o.knee_rms, 1e-12 * o.knee_rms);
    EXPECT_NEAR(d.objectives.energy, o.energy, 1e-12 * o.energy);
    EXPECT_EQ(d.objectives.min_margin, o.min_margin);
    EXPECT_LT(d.reach_deficit, 0.0);
    EXPECT_LT(d.velocity_excess, 0.0);
    EXPECT_LT(d.effort_excess, 0.0);
  }
}

// The constraint values against the walk's samples: the smallest hip-ankle slack over both
// legs, and the joint angles against the URDF limits.
TEST(EvaluateDesign, ReachAndJointLimitsFromTheSamples) {
  const Model model = narrow_ankles(table1_model());
  const GaitParams p = scenario("level");
  const DesignEvaluation d = evaluate_design(model, p);
  const WalkEvaluator<double> walk = make_walk(model, p);
  double slack = 1e300, excess = -1e300;
  std::size_t worst = 0;
  run_walk(walk, [&](const WalkSample<double>& s) {
    for (const LegIk<double>& leg : s.joints.legs) slack = std::min(slack, leg.reach - leg.distance);
    for (std::size_t j = 0; j < joint_count; ++j) {
      const JointLimits& lim = model.legs[j / 3].limits[j % 3];
      const double q = s.joints.q(static_cast<Eigen::Index>(j));
      if (std::max(q - lim.upper, lim.lower - q) > excess) {
        excess = std::max(q - lim.upper, lim.lower - q);
        worst = j;
      }
    }
  });
  EXPECT_NEAR(d.reach_deficit, -slack, 1e-15);
  EXPECT_NEAR(d.joint_excess, excess, 1e-15);
  EXPECT_EQ(d.joint_excess_joint, worst);
  // The finding the optimizer works around: Table 1 on level ground turns the right ankle
  // beyond -0.8 rad (to -0.975 rad at the configured 1 ms sampling).
  EXPECT_STREQ(joint_names[d.joint_excess_joint], "right_ankle");
  EXPECT_GT(d.joint_excess, 0.15);
  EXPECT_FALSE(d.feasible(-1.0));
  EXPECT_TRUE(d.feasible(-1.0, false));
}

TEST(EvaluateDesign, OutOfReachIsAMeasuredDeficitNotAnException) {
  GaitParams p = scenario("level", 0.01);
  p.hip_height_min = 0.68;  // the legs are 0.6 m plus the 0.1 m ankle height: no room to walk
  p.hip_height_max = 0.70;
  DesignEvaluation d;
  ASSERT_NO_THROW(d = evaluate_design(table1_model(), p));
  EXPECT_FALSE(d.valid);
  EXPECT_GT(d.failed_samples, 0u);
  EXPECT_GT(d.reach_deficit, 0.0);
  EXPECT_FALSE(d.feasible(-1.0, false));
  // The walk itself refuses the same configuration.
  EXPECT_THROW(evaluate_objectives(make_walk(table1_model(), p)), InfeasibleError);

  GaitParams bad = scenario("level", 0.01);
  bad.x_ed = 0.3;
  bad.x_sd = 0.3;
  const DesignEvaluation invalid = evaluate_design(table1_model(), bad);
  EXPECT_FALSE(invalid.valid);
  EXPECT_THAT(invalid.failure, HasSubstr("must keep x_ed + x_sd below step_length"));
}

// The optimum beats Table 1 in its objective on the chapter's three scenarios, with a margin no
// worse than Table 1's own, and a fresh walk of the written YAML confirms both.
class OptimumBeatsTable1 : public ::testing::TestWithParam<const char*> {};

TEST_P(OptimumBeatsTable1, AndTheWrittenYamlConfirmsIt) {
  const GaitParams start = scenario(GetParam());
  const double table1_margin = evaluate_design(table1_model(), start).objectives.min_margin;
  OptimizeSettings s;
  s.objective = GaitObjective::knee_peak;
  s.min_margin = table1_margin;
  s.joint_limits = false;
  const OptimizeResult r = optimize_gait(table1_model(), start, s);
  ASSERT_TRUE(r.feasible) << r.message;
  // Independently: the YAML text, read back and walked.
  const GaitParams written = parse_gait_config(to_yaml(r.params), "optimized");
  const GaitObjectives confirmed = evaluate_objectives(make_walk(table1_model(), written));
  EXPECT_EQ(written.sample_period, start.sample_period);
  EXPECT_NEAR(confirmed.knee_peak, r.after.knee_peak, 1e-9 * r.after.knee_peak);
  EXPECT_GE(confirmed.min_margin, table1_margin);
  // Better than Table 1 by a clear amount (measured at 5 ms with margin ≥ −0.2967 m: 207.7 → 182.7
  // N m on level, 239.3 → 197.3 on +10°, 188.1 → 158.9 on −8°; 10 % is inside that).
  EXPECT_LT(confirmed.knee_peak, 0.9 * r.before.knee_peak);
  EXPECT_NEAR(r.before.knee_peak, evaluate_objectives(make_walk(table1_model(), start)).knee_peak, 1e-12);
  // Only the decision variables changed.
  GaitParams same = written;
  same.x_ed = start.x_ed;
  same.x_sd = start.x_sd;
  same.hip_height_min = start.hip_height_min;
  same.hip_height_max = start.hip_height_max;
  EXPECT_EQ(to_yaml(same), to_yaml(start));
}

INSTANTIATE_TEST_SUITE_P(Scenarios, OptimumBeatsTable1, ::testing::Values("level", "slope-up-10", "slope-down-8"));

TEST(Optimize, EnergyAndKneeRmsOptimaBeatTable1) {
  const GaitParams start = scenario("level", 0.01);
  for (GaitObjective objective : {GaitObjective::energy, GaitObjective::knee_rms}) {
    SCOPED_TRACE(to_string(objective));
    OptimizeSettings s;
    s.objective = objective;
    s.min_margin = -0.3;
    s.joint_limits = false;
    s.global_evaluations = 300;
    const OptimizeResult r = optimize_gait(table1_model(), start, s);
    ASSERT_TRUE(r.feasible) << r.message;
    EXPECT_LT(r.after.value(objective), r.before.value(objective));
    EXPECT_GE(r.after.min_margin, -0.3);
  }
}

// Starting configurations for the stability tests: Table 1 and two others (both of which are
// themselves out of reach: the search starts from an infeasible point).
std::vector<GaitParams> starts() {
  std::vector<GaitParams> all;
  for (const auto& [xed, xsd, hmin, hmax] : {std::array<double, 4>{0.23, 0.23, 0.60, 0.62},
                                             std::array<double, 4>{0.15, 0.20, 0.58, 0.60},
                                             std::array<double, 4>{0.10, 0.15, 0.50, 0.55}}) {
    GaitParams p = scenario("level", 0.01);
    p.x_ed = xed;
    p.x_sd = xsd;
    p.hip_height_min = hmin;
    p.hip_height_max = hmax;
    all.push_back(p);
  }
  return all;
}

OptimizeSettings stability_settings(GaitObjective objective) {
  OptimizeSettings s;
  s.objective = objective;
  s.min_margin = -0.3;
  s.joint_limits = false;
  return s;
}

// Huang's objective (the largest minimum margin) and the knee peak pull the hip different ways:
// each optimum is much better than the other in its own objective, and the default optimizer
// finds the margin optimum from every starting configuration to within 1 mm.
TEST(Optimize, MarginOptimumDiffersFromTheKneeOptimumAndIsStableAcrossStarts) {
  const OptimizeResult knee =
      optimize_gait(table1_model(), starts()[0], stability_settings(GaitObjective::knee_peak));
  ASSERT_TRUE(knee.feasible) << knee.message;
  std::vector<OptimizeResult> margin;
  for (const GaitParams& start : {starts()[0], starts()[2]}) {
    margin.push_back(optimize_gait(table1_model(), start, stability_settings(GaitObjective::margin)));
    ASSERT_TRUE(margin.back().feasible) << margin.back().message;
  }
  const OptimizeResult& m = margin.front();
  // Measured (10 ms sampling): margins -0.058 against -0.21 m, knee peaks 203 against 178 N m,
  // H_min 0.46 against 0.54 m.
  EXPECT_GT(m.after.min_margin, knee.after.min_margin + 0.1);
  EXPECT_LT(knee.after.knee_peak, m.after.knee_peak - 15);
  EXPECT_GT(std::abs(m.params.hip_height_min - knee.params.hip_height_min), 0.05);
  for (const OptimizeResult& r : margin) EXPECT_NEAR(r.after.min_margin, m.after.min_margin, 1e-3);
}

// The knee-peak landscape is multimodal (a peak over steps and legs): single COBYLA searches
// from spread starting points end in different local optima (multistart's nine end between 185
// and 221 N m on this scenario, several infeasible), which is why the default runs a global
// stage first. With it the starts end within 6 % of each other (measured at 10 ms sampling since
// the designed start of main 2ac25b1: 178.40 N m from Table 1, 178.41 from x_ed 0.15, x_sd 0.20,
// H 0.58/0.60; multistart 178.55; before that change the spread was 5.1 %, hence the 6 %).
TEST(Optimize, KneePeakOptimumIsStableAcrossStartsWithinSixPercent) {
  std::vector<double> values;
  for (const GaitParams& start : {starts()[0], starts()[1]}) {
    const OptimizeResult r = optimize_gait(table1_model(), start, stability_settings(GaitObjective::knee_peak));
    ASSERT_TRUE(r.feasible) << r.message;
    EXPECT_GE(r.after.min_margin, -0.3);
    values.push_back(r.after.knee_peak);
  }
  const double best = *std::min_element(values.begin(), values.end());
  for (double v : values) EXPECT_LE(v, 1.06 * best);
  // Multistart (COBYLA from Table 1 and eight Halton points) ends within 6 % of the default too.
  OptimizeSettings s = stability_settings(GaitObjective::knee_peak);
  s.algorithm = OptimizeAlgorithm::multistart;
  const OptimizeResult multi = optimize_gait(table1_model(), starts()[0], s);
  ASSERT_TRUE(multi.feasible) << multi.message;
  ASSERT_EQ(multi.local_values.size(), 9u);
  EXPECT_NEAR(multi.after.knee_peak, values[0], 0.06 * values[0]);
}

TEST(Optimize, ImpossibleMarginIsInfeasibleWithTheBestMarginFound) {
  const GaitParams start = scenario("level", 0.01);
  OptimizeSettings s;
  s.min_margin = 0.2;  // the foot is 0.25 m long: no ZMP keeps 0.2 m from both of its edges
  s.joint_limits = false;
  s.global_evaluations = 300;
  const OptimizeResult r = optimize_gait(table1_model(), start, s);
  EXPECT_FALSE(r.feasible);
  EXPECT_LT(r.best_margin, 0.2);
  EXPECT_GT(r.best_margin, evaluate_design(table1_model(), start).objectives.min_margin);
  EXPECT_THAT(r.message, HasSubstr("min_margin = 0.2 m is infeasible: the largest minimum stability margin found"));
  // The point reported is that margin, evaluated again.
  EXPECT_NEAR(evaluate_design(table1_model(), r.params).objectives.min_margin, r.best_margin, 1e-12);
}

TEST(Optimize, WithNarrowAnkleLimitsNothingIsFeasibleAndTheMessageSaysWhy) {
  const GaitParams start = scenario("level", 0.01);
  OptimizeSettings s;
  s.min_margin = -1;
  s.global_evaluations = 200;
  const OptimizeResult r = optimize_gait(narrow_ankles(table1_model()), start, s);
  EXPECT_FALSE(r.feasible);
  EXPECT_THAT(r.message, HasSubstr("no feasible point within the bounds"));
  EXPECT_THAT(r.message, HasSubstr("ankle is"));
  EXPECT_THAT(r.message, HasSubstr("rad beyond its URDF limit"));
}

// The gradients of the gradient-based algorithms (automatic differentiation through the whole
// walk) against central differences of evaluate_design, for every objective and constraint and
// every design variable, at points where no two samples tie for a peak (Table 1's x_ed = x_sd
// on level ground is such a tie: there a peak is a kink and only a subgradient exists).
// (This test found that Eigen 3.4's FullPivLU solve loses derivatives of AutoDiffScalar in the
// spline fit of the designed start's long first block; spline.hpp and vandermonde.hpp now
// solve with a column-pivoting QR for such scalars.)
TEST(DesignGradient, MatchesCentralDifferences) {
  struct At {
    const char* scenario;
    double x_ed, x_sd, h_min, h_max, pitch;
  };
  for (const At& at : {At{"level", 0.21, 0.23, 0.60, 0.62, 0.05}, At{"slope-down-8", 0.19, 0.20, 0.58, 0.60, 0.05},
                       At{"slope-up-10", 0.23, 0.23, 0.60, 0.62, -0.05}}) {
    SCOPED_TRACE(at.scenario);
    GaitParams p = scenario(at.scenario, 0.01);
    p.x_ed = at.x_ed;
    p.x_sd = at.x_sd;
    p.hip_height_min = at.h_min;
    p.hip_height_max = at.h_max;
    p.torso_pitch = at.pitch;
    const DesignEvaluation d = evaluate_design(table1_model(), p);
    ASSERT_TRUE(d.valid) << d.failure;
    const DesignGradient g = design_gradient(table1_model(), p, d);
    ASSERT_TRUE(g.valid);
    const double h = 1e-6;
    for (std::size_t i = 0; i < design_variable_count; ++i) {
      const auto v = static_cast<DesignVariable>(i);
      SCOPED_TRACE(to_string(v));
      GaitParams plus = p, minus = p;
      set(plus, v, get(p, v) + h);
      set(minus, v, get(p, v) - h);
      const DesignEvaluation a = evaluate_design(table1_model(), plus), b = evaluate_design(table1_model(), minus);
      // Relative 1e-5; the energy 1e-4, as a sum of |τ q̇| it has a kink wherever a joint's
      // power changes sign, and a few of its thousands of terms do within ±h (measured: 0.008 %
      // on −8° for H_min).
      const auto expect = [&](double analytic, double fa, double fb, const char* what) {
        const double central = (fa - fb) / (2 * h);
        const double relative = std::string(what) == "energy" ? 1e-4 : 1e-5;
        EXPECT_NEAR(analytic, central, relative * std::max(1.0, std::abs(central))) << what;
      };
      expect(g.knee_peak[i], a.objectives.knee_peak, b.objectives.knee_peak, "knee_peak");
      expect(g.knee_rms[i], a.objectives.knee_rms, b.objectives.knee_rms, "knee_rms");
      expect(g.energy[i], a.objectives.energy, b.objectives.energy, "energy");
      expect(g.min_margin[i], a.objectives.min_margin, b.objectives.min_margin, "min_margin");
      expect(g.reach_deficit[i], a.reach_deficit, b.reach_deficit, "reach_deficit");
      expect(g.joint_excess[i], a.joint_excess, b.joint_excess, "joint_excess");
      expect(g.velocity_excess[i], a.velocity_excess, b.velocity_excess, "velocity_excess");
      expect(g.effort_excess[i], a.effort_excess, b.effort_excess, "effort_excess");
      expect(g.objective(GaitObjective::margin)[i], -a.objectives.min_margin, -b.objectives.min_margin, "-margin");
    }
    // Not all zero: the torso pitch moves the knee torque and the margin.
    EXPECT_GT(std::abs(g.knee_peak[4]), 1.0);
    EXPECT_GT(std::abs(g.min_margin[4]), 0.01);
  }
}

// The gradient-based local algorithms from Table 1 beat it by far in a few dozen walks; MMA
// reaches the derivative-free default's optimum within 2 %, SLSQP (whose quasi-Newton model
// suits the kinks of a peak less) is allowed 15 % (measured at 10 ms: default 178.4 N m in 1350
// walks, MMA 175.0 in 39, SLSQP 179.5 in 38; before main's designed start SLSQP was 10 % off).
TEST(Optimize, GradientBasedAlgorithmsReachTheSameOptimum) {
  const GaitParams start = scenario("level", 0.01);
  OptimizeSettings s;
  s.min_margin = -0.2967;
  s.joint_limits = false;
  const OptimizeResult reference = optimize_gait(table1_model(), start, s);
  ASSERT_TRUE(reference.feasible) << reference.message;
  for (OptimizeAlgorithm a : {OptimizeAlgorithm::mma, OptimizeAlgorithm::slsqp}) {
    SCOPED_TRACE(to_string(a));
    s.algorithm = a;
    const OptimizeResult r = optimize_gait(table1_model(), start, s);
    ASSERT_TRUE(r.feasible) << r.message;
    EXPECT_GE(r.after.min_margin, -0.2967);
    // Both lower the knee peak; SLSQP less (by 6 %, ending 9.5 % above the default's optimum,
    // since the stability margin leaves the hand-overs out).
    EXPECT_LT(r.after.knee_peak, (a == OptimizeAlgorithm::mma ? 0.9 : 0.95) * r.before.knee_peak);
    // The knee peak is a maximum over samples (not smooth), so local searches stop a few per cent
    // apart: no worse than the default's optimum by more than `tolerance` (wrong slopes would
    // end far worse), and not better by more than 3 % (the default would have missed the
    // optimum). MMA ended 2.0 % below the default when the IK's last bits changed.
    const double tolerance = a == OptimizeAlgorithm::mma ? 0.02 : 0.15;
    EXPECT_LE(r.after.knee_peak, (1 + tolerance) * reference.after.knee_peak);
    EXPECT_GE(r.after.knee_peak, 0.97 * reference.after.knee_peak);
    EXPECT_LT(r.evaluations, reference.evaluations / 5);  // a local search with slopes: far fewer walks
  }
}

TEST(OptimizeSettings, BadSettingsNameTheSettingAndTheRange) {
  const GaitParams start = scenario("level", 0.01);
  OptimizeSettings s;
  s.bounds[static_cast<std::size_t>(DesignVariable::x_ed)] = {0.3, 0.1};
  EXPECT_THAT([&] { optimize_gait(table1_model(), start, s); },
              ::testing::ThrowsMessage<Error>(HasSubstr("bounds of x_ed = 0.3..0.1 must be finite with lower < upper")));
  s = OptimizeSettings{};
  s.bounds[static_cast<std::size_t>(DesignVariable::hip_height_min)] = {0, 0.6};
  EXPECT_THAT([&] { validate(s); }, ::testing::ThrowsMessage<Error>(HasSubstr("bounds of hip_height_min = 0..0.6 m must be positive")));
  s = OptimizeSettings{};
  s.bounds[static_cast<std::size_t>(DesignVariable::torso_pitch)] = {-2, 0.3};
  EXPECT_THAT([&] { validate(s); }, ::testing::ThrowsMessage<Error>(HasSubstr("strictly between -1.5708 and 1.5708 rad")));
  s = OptimizeSettings{};
  s.min_margin = std::nan("");
  EXPECT_THAT([&] { validate(s); }, ::testing::ThrowsMessage<Error>(HasSubstr("min_margin = nan m must be a finite number")));
  s = OptimizeSettings{};
  s.local_evaluations = 0;
  EXPECT_THAT([&] { validate(s); }, ::testing::ThrowsMessage<Error>(HasSubstr("local_evaluations = 0 must be at least 1")));
  EXPECT_THAT([] { parse_objective("speed"); },
              ::testing::ThrowsMessage<Error>(HasSubstr("objective = speed is not one of knee-peak (default), knee-rms, energy, margin")));
  EXPECT_THAT([] { parse_algorithm("newton"); },
              ::testing::ThrowsMessage<Error>(HasSubstr("algorithm = newton is not one of auto (default), direct-cobyla")));
  EXPECT_THAT([] { parse_design_variable("step_length"); },
              ::testing::ThrowsMessage<Error>(HasSubstr("unknown variable 'step_length'")));
  for (GaitObjective o : {GaitObjective::knee_peak, GaitObjective::knee_rms, GaitObjective::energy, GaitObjective::margin})
    EXPECT_EQ(parse_objective(to_string(o)), o);
  for (OptimizeAlgorithm a : {OptimizeAlgorithm::direct_cobyla, OptimizeAlgorithm::multistart, OptimizeAlgorithm::cobyla,
                              OptimizeAlgorithm::isres, OptimizeAlgorithm::direct_slsqp, OptimizeAlgorithm::slsqp,
                              OptimizeAlgorithm::mma, OptimizeAlgorithm::automatic})
    EXPECT_EQ(parse_algorithm(to_string(a)), a);
  GaitParams huang, balanced;
  huang.hip_motion = HipMotion::huang;
  balanced.hip_motion = HipMotion::balanced;
  EXPECT_EQ(resolve(OptimizeAlgorithm::automatic, huang), OptimizeAlgorithm::direct_cobyla);
  EXPECT_EQ(resolve(OptimizeAlgorithm::automatic, balanced), OptimizeAlgorithm::cobyla);
  EXPECT_EQ(resolve(OptimizeAlgorithm::mma, balanced), OptimizeAlgorithm::mma);
}

}  // namespace
}  // namespace biped7
