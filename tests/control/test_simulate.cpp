// Closed-loop simulation: simulate.hpp with the controllers of controller.hpp and
// adaptive_control.hpp. The list — exact tracking up to the first heel strike, impact
// disturbances that decay within the next single support, the adaptive controller against
// computed torque under a 30 % mass error, the Lyapunov function of Slotine–Li, the energy
// bookkeeping — and the witnesses of the pieces: RK4's order, the zero-order hold's, the plant's
// contact forces against recursive Newton–Euler, the controller's single-support model against
// the pinned stance chain, the general impact map against heel_strike, and the allocation-free
// control step.
#define EIGEN_RUNTIME_NO_MALLOC

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <vector>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "biped7/control/adaptive_control.hpp"
#include "biped7/control/controller.hpp"
#include "biped7/dynamics/impact.hpp"
#include "witness/rnea.hpp"
#include "biped7/control/simulate.hpp"
#include "biped7/walk/walk.hpp"
#include "support/motion_fixtures.hpp"

#include "support/allocation_counter.hpp"

namespace {

using namespace biped7;
using biped7::testing::table1_model;

// Table 1's level walk on the chapter's hip (eqs. 9-10), the plan the thresholds below were
// measured on.
GaitParams level_walk(int steps) {
  GaitParams g;
  g.hip_motion = HipMotion::huang;
  g.terrain[0].steps = steps;
  return g;
}

// The held plant's options: this file tests the controllers with the feet held on the plan's
// schedule (test_contact_plant.cpp has the real feet).
SimulationOptions with(ControllerKind kind, double mass_error = 0, double period = 0.001) {
  SimulationOptions o;
  o.plant = PlantKind::held;
  o.controller = kind;
  o.mass_error.fill(mass_error);
  o.control_period = period;
  return o;
}

// Runs until `until` [s] (or the end), collecting the rows.
std::vector<SimulationRow> simulate_until(const GaitParams& gait, const SimulationOptions& o, double until) {
  Simulation sim(table1_model(), gait, o);
  std::vector<SimulationRow> rows;
  SimulationRow row;
  while (!sim.done()) {
    EXPECT_EQ(sim.step(row), SimulationStatus::ok) << "at t = " << row.time;
    rows.push_back(row);
    if (row.time >= until) break;
  }
  return rows;
}

double max_tracking_error(const std::vector<SimulationRow>& rows, double before) {
  double m = 0;
  for (const SimulationRow& r : rows)
    if (r.time < before) m = std::max(m, r.max_error);
  return m;
}

const char* kind_name(ControllerKind k) { return to_string(k); }

// When step k begins (its heel strike for k ≥ 1) [s].
double step_begin(const GaitParams& gait, int k) {
  const GaitPlan<double> plan(table1_model(), gait);
  return static_cast<double>(plan.breakpoints().step_begin(k));
}

// ---- exact parameters and state ---------------------------------------------------------------

// With the exact model and initial state both controllers follow the plan; what is left is the
// zero-order hold's error, second order in the control period (next test): at 10 kHz it is below
// 1e-6 rad through the first double and single support up to the first heel strike.
TEST(Simulate, ExactModelTracksThePlanUpToTheFirstHeelStrike) {
  const GaitParams gait = level_walk(2);
  const double strike = step_begin(gait, 1);
  ASSERT_GT(strike, 1.0);
  for (ControllerKind kind : {ControllerKind::computed_torque, ControllerKind::adaptive}) {
    const std::vector<SimulationRow> rows = simulate_until(gait, with(kind, 0, 1e-4), strike);
    ASSERT_GT(rows.size(), 10000u);
    EXPECT_LT(max_tracking_error(rows, strike), 1e-6) << kind_name(kind);
    EXPECT_GT(max_tracking_error(rows, strike), 0) << kind_name(kind);  // a real simulation
  }
}

// The exact model's remaining error is the zero-order hold's: halving the control period
// divides it by about four (and at the default 1 kHz it is about 1e-5 rad, a measured figure the
// README quotes).
TEST(Simulate, ZeroOrderHoldErrorIsSecondOrderInTheControlPeriod) {
  const GaitParams gait = level_walk(2);
  for (ControllerKind kind : {ControllerKind::computed_torque, ControllerKind::adaptive}) {
    const double until = step_begin(gait, 1);
    const double e1 = max_tracking_error(simulate_until(gait, with(kind, 0, 1e-3), until), until);
    const double e2 = max_tracking_error(simulate_until(gait, with(kind, 0, 5e-4), until), until);
    EXPECT_GT(e1 / e2, 3.0) << kind_name(kind) << " " << e1 << " " << e2;
    EXPECT_LT(e1 / e2, 5.5) << kind_name(kind) << " " << e1 << " " << e2;
    EXPECT_LT(e1, 5e-5) << kind_name(kind);
  }
}

// A strike with a non-zero heel velocity: the plan's heels land at rest, so the swing leg is
// pushed (a joint-velocity error on its hip and knee) 5 ms before the first heel strike. The
// heel then strikes moving; the impact's disturbance decays within the following single support.
TEST(Simulate, ImpactDisturbanceDecaysWithinTheFollowingSingleSupport) {
  const GaitParams gait = level_walk(3);
  for (ControllerKind kind : {ControllerKind::computed_torque, ControllerKind::adaptive}) {
    SimulationOptions o = with(kind);
    StateError push;
    push.time = step_begin(gait, 1) - 0.005;
    push.qd[0] = -1.0;  // left hip: the swing leg (step 0 swings the left foot)
    push.qd[1] = 1.5;   // left knee
    o.state_errors.push_back(push);
    const SimulationResult r = run_simulation(table1_model(), gait, o, [](const SimulationRow&) {});
    const StepSummary& s = r.steps[1];
    ASSERT_TRUE(s.struck);
    EXPECT_GT(s.heel_speed, 0.05) << kind_name(kind);
    EXPECT_GT(s.strike_energy_lost, 1e-3) << kind_name(kind);
    EXPECT_GT(s.peak_error, 1e-3) << kind_name(kind);
    // By the end of the step (its single support) the error is back near the undisturbed level.
    EXPECT_LT(s.end_error, 0.05 * s.peak_error) << kind_name(kind) << " peak " << s.peak_error;
    EXPECT_LT(s.end_velocity_error, 0.05 * s.peak_velocity_error) << kind_name(kind);
    std::printf("%s: heel %.3g m/s, lost %.3g J, peak error %.3g rad -> %.3g rad at the end of single support\n",
                kind_name(kind), s.heel_speed, s.strike_energy_lost, s.peak_error, s.end_error);
    // The undisturbed run for comparison: the push's strike is what lost the energy.
    const SimulationResult clean = run_simulation(table1_model(), gait, with(kind), [](const SimulationRow&) {});
    EXPECT_LT(clean.steps[1].heel_speed, 1e-3) << kind_name(kind);
    EXPECT_LT(clean.steps[1].strike_energy_lost, 1e-6) << kind_name(kind);
  }
}

// ---- 30 % mass error --------------------------------------------------------------------------

// Every link 30 % too heavy in the controller's model. Over ten steps the adaptive controller's
// RMS tracking error in the last step (9) is below a fifth of its first step's and below the
// computed-torque controller's with the same wrong model.
TEST(Simulate, AdaptiveControlLearnsAThirtyPercentMassError) {
  const GaitParams gait = level_walk(10);
  const SimulationResult a =
      run_simulation(table1_model(), gait, with(ControllerKind::adaptive, 0.3), [](const SimulationRow&) {});
  const SimulationResult c =
      run_simulation(table1_model(), gait, with(ControllerKind::computed_torque, 0.3), [](const SimulationRow&) {});
  ASSERT_EQ(a.steps.size(), 11u);
  const double first = a.steps[0].rms_error, last = a.steps[9].rms_error;
  EXPECT_LT(last, first / 5) << first << " -> " << last;
  EXPECT_LT(last, c.steps[9].rms_error) << last << " vs computed torque " << c.steps[9].rms_error;
  // The estimate moved towards the truth and the baseline's did not move at all.
  EXPECT_LT(a.steps[9].parameter_error, 0.5 * a.steps[0].parameter_error + 0.15);
  EXPECT_NEAR(c.steps[9].parameter_error, 0.3, 1e-12);
  EXPECT_NEAR((a.theta_initial - 1.3 * a.theta_true).norm(), 0, 1e-9 * a.theta_true.norm());
}

// V = ½ sᵀ H s + ½ θ̃ᵀ Γ⁻¹ θ̃ does not increase within single support (sampled loop: a relative
// tolerance of 1e-6 per control step), and it does decrease: the test can fail.
TEST(Simulate, SlotineLiLyapunovFunctionDoesNotIncreaseInSingleSupport) {
  const GaitParams gait = level_walk(4);
  std::vector<SimulationRow> rows;
  run_simulation(table1_model(), gait, with(ControllerKind::adaptive, 0.3),
                 [&](const SimulationRow& r) { rows.push_back(r); });
  int checked = 0, phases = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const SimulationRow &a = rows[i - 1], &b = rows[i];
    if (a.phase != Phase::single_support || b.phase != Phase::single_support || a.step != b.step) continue;
    ASSERT_TRUE(std::isfinite(b.lyapunov));
    EXPECT_LE(b.lyapunov, a.lyapunov * (1 + 1e-6)) << "t = " << b.time;
    ++checked;
  }
  for (std::size_t i = 1; i + 1 < rows.size(); ++i)
    if (rows[i].phase == Phase::single_support && rows[i - 1].phase == Phase::double_support) {
      std::size_t j = i;
      while (j + 1 < rows.size() && rows[j + 1].phase == Phase::single_support) ++j;
      EXPECT_LT(rows[j].lyapunov, 0.999 * rows[i].lyapunov) << "step " << rows[i].step;
      ++phases;
    }
  EXPECT_GT(checked, 2000);
  EXPECT_EQ(phases, 4);
}

// Energy: the work of the joint torques equals the change of mechanical energy (from the
// recursive witness's kinetic and potential energies) plus what the impacts took, to the
// integrator's accuracy, at every instant of a walk with non-zero impacts.
TEST(Simulate, WorkOfTheTorquesEqualsEnergyChangePlusImpactLosses) {
  const GaitParams gait = level_walk(4);
  const PlanarTree<9> tree = make_floating_base_tree(table1_model(), gait.gravity);
  std::vector<SimulationRow> rows;
  const SimulationResult r = run_simulation(table1_model(), gait, with(ControllerKind::computed_torque, 0.3),
                                            [&](const SimulationRow& row) { rows.push_back(row); });
  ASSERT_GT(r.impact_energy_lost, 1e-4);  // the wrong model makes the feet land moving
  const auto energy = [&](const SimulationRow& row) {
    return kinetic_energy<double, 9>(tree, row.q, row.qd) + potential_energy<double, 9>(tree, row.q);
  };
  const double e0 = energy(rows.front());
  double worst = 0, scale = 0;
  for (const SimulationRow& row : rows) {
    worst = std::max(worst, std::abs(row.work - (energy(row) - e0) - row.impact_loss));
    scale = std::max(scale, std::abs(row.work));
  }
  EXPECT_GT(scale, 10.0);
  EXPECT_LT(worst, 1e-6 * scale) << "worst " << worst << " J of " << scale << " J";
}

// ---- witnesses of the pieces --------------------------------------------------------------------

// The plant's integrator is fourth order: over a stretch of double support (no event), halving the
// integration step divides the error of the state by about 16 (coarse 10 ms control so that the
// error is well above rounding).
TEST(Simulate, Rk4IsFourthOrder) {
  const GaitParams gait = level_walk(2);
  const auto final_state = [&](int substeps) {
    SimulationOptions o = with(ControllerKind::computed_torque, 0.3, 0.01);
    o.gains.kp = 100;
    o.gains.kv = 20;
    o.substeps = substeps;
    const std::vector<SimulationRow> rows = simulate_until(gait, o, 0.15);
    return Vector9<double>(rows.back().q);
  };
  const Vector9<double> ref = final_state(64);
  const double e1 = (final_state(1) - ref).norm(), e2 = (final_state(2) - ref).norm(),
               e4 = (final_state(4) - ref).norm();
  EXPECT_GT(e1, 1e-12);
  EXPECT_NEAR(std::log2(e1 / e2), 4.0, 0.5) << e1 << " " << e2;
  EXPECT_NEAR(std::log2(e2 / e4), 4.0, 0.5) << e2 << " " << e4;
}

// The plant's contact forces: with the simulated τ and λ, recursive Newton–Euler (rnea.hpp, an
// independent witness) balances H q̈ + C q̇ + G = Sᵀτ + Jᵀλ, and the held contacts do not
// accelerate, in every phase.
TEST(Simulate, PlantContactForcesBalanceNewtonEuler) {
  const GaitParams gait = level_walk(2);
  const PlanarTree<9> tree = make_floating_base_tree(table1_model(), gait.gravity);
  const FloatingBaseParameters<double> par = FloatingBaseParameters<double>::from_model(table1_model());
  std::vector<SimulationRow> rows;
  run_simulation(table1_model(), gait, with(ControllerKind::adaptive, 0.3),
                 [&](const SimulationRow& r) { rows.push_back(r); });
  int checked[2] = {0, 0};
  for (std::size_t i = 0; i < rows.size(); i += 37) {
    const SimulationRow& r = rows[i];
    ForwardDynamicsResult<double> fd;
    ASSERT_EQ(forward_dynamics(par, r.contacts, r.q, r.qd, r.tau, fd), DynamicsStatus::ok);
    Eigen::Matrix<double, 9, 1> b;
    rnea<double, 9>(tree, r.q, r.qd, fd.qdd, b);
    ContactConstraints<double> cc;
    contact_constraints(par, r.contacts, r.q, r.qd, cc);
    Vector9<double> rhs = cc.jacobian.transpose() * r.lambda;
    rhs.tail<6>() += r.tau;
    EXPECT_LT((b - rhs).cwiseAbs().maxCoeff(), 1e-9 * (1 + b.cwiseAbs().maxCoeff())) << "t = " << r.time;
    EXPECT_LT((cc.jacobian * fd.qdd + cc.jdot_qd).cwiseAbs().maxCoeff(), 1e-9) << "t = " << r.time;
    ASSERT_EQ(r.lambda.size(), cc.rows);
    ++checked[static_cast<int>(r.phase)];
  }
  EXPECT_GT(checked[0], 5);
  EXPECT_GT(checked[1], 20);
}

// The controller's single-support model is the stance chain with its foot pinned: the split of
// Y θ on the lifted references equals rows 1…6 of the chain's H q̈_r + C q̇_r + G (independent
// generated code), and sᵀ H s of the floating base equals s_jᵀ H_jj s_j of the chain.
TEST(Simulate, SingleSupportControllerModelIsThePinnedStanceChain) {
  const Model& model = table1_model();
  const GaitParams gait = level_walk(2);
  const WalkEvaluator<double> walk = make_walk(model, gait);
  for (double t : {1.0, 1.3, 1.55, 2.0}) {
    WalkSample<double> s;
    ASSERT_EQ(walk.evaluate(t, s).what, WalkStatus::ok);
    ASSERT_EQ(s.plan.phase, Phase::single_support);
    const Side stance = s.plan.support;
    ContactState c;
    (stance == Side::left ? c.left : c.right) = FootContact::flat;
    // A state off the plan (so that s ≠ 0) but on the held foot: perturb the swing joints only.
    Vector9<double> q = s.q, qd = s.qd;
    for (Eigen::Index k = 0; k < 3; ++k) {
      const Eigen::Index j = 3 + 3 * static_cast<Eigen::Index>(other(stance)) + k;
      q(j) += 0.01 * static_cast<double>(k + 1);
      qd(j) += 0.2 * static_cast<double>(k + 1);
    }
    JointReference<double> ref;
    ref.q = s.q.tail<6>();
    ref.qd = s.qd.tail<6>();
    ref.qdd = s.qdd.tail<6>();
    ControlGains gains;
    gains.kd = 0;
    gains.gamma = 0;
    SlotineLiController<double> sl(walk.dynamics(), gains, 0.3);
    Vector6<double> tau;
    ASSERT_EQ(sl.compute(c, q, qd, ref, 0.001, tau), ControlStatus::ok);
    // The chain (pivot: the sole point, foot flat: q0 = 0) at the same joints.
    const StanceChainParameters<double> chain = StanceChainParameters<double>::from_model(model, stance, FootPoint::sole);
    const Vector6<double> e = q.tail<6>() - ref.q, ed = qd.tail<6>() - ref.qd;
    const Vector6<double> vr = ref.qd - gains.lambda * e, ar = ref.qdd - gains.lambda * ed;
    const Vector7<double> qc = chain_coordinates<double>(stance, 0.0, q.tail<6>());
    const Vector7<double> vc = chain_coordinates<double>(stance, 0.0, qd.tail<6>());
    const Vector7<double> vrc = chain_coordinates<double>(stance, 0.0, vr);
    const Vector7<double> arc = chain_coordinates<double>(stance, 0.0, ar);
    Matrix7<double> Hc, Cc;
    Vector7<double> Gc;
    mass_matrix(chain, qc, Hc);
    coriolis_matrix(chain, qc, vc, Cc);
    gravity_vector(chain, qc, Gc);
    const Vector7<double> tc = Hc * arc + Cc * vrc + Gc;
    const Vector6<double> expected = chain_to_joints<double>(stance, tc);
    EXPECT_LT((tau - expected).cwiseAbs().maxCoeff(), 1e-8 * expected.cwiseAbs().maxCoeff()) << "t = " << t;
    // The same s in both coordinates, and the same kinetic metric.
    Matrix9<double> H;
    mass_matrix(walk.dynamics(), q, H);
    const Vector9<double>& s9 = sl.s();
    const Vector7<double> sc = chain_coordinates<double>(stance, 0.0, Vector6<double>(qd.tail<6>() - vr));
    EXPECT_NEAR(s9.dot(H * s9), sc.dot(Hc * sc), 1e-9 * sc.dot(Hc * sc));
    EXPECT_GT(sc.norm(), 0.1);
  }
}

// The lift is the admissible motion nearest in its joint part: against the KKT system of that
// least-squares problem solved densely, for every contact state of the walk.
TEST(Simulate, LiftIsTheNearestAdmissibleMotion) {
  const WalkEvaluator<double> walk = make_walk(table1_model(), level_walk(2));
  const std::vector<ScheduleSegment> schedule = contact_schedule(walk.plan());
  int checked = 0;
  for (const ScheduleSegment& seg : schedule) {
    WalkSample<double> w;
    ASSERT_EQ(walk.evaluate(0.5 * (seg.begin + seg.end), w).what, WalkStatus::ok);
    HeldFeet<double> held;
    ASSERT_EQ(hold_feet(walk.dynamics(), seg.contacts, w.q, w.qd, held), ControlStatus::ok);
    const int m = held.c.rows;
    Vector6<double> target;
    target << 0.3, -0.2, 0.5, 0.1, 0.7, -0.4;
    Eigen::VectorXd rhs(m);
    for (int r = 0; r < m; ++r) rhs(r) = 0.1 * (r + 1);
    Vector9<double> x;
    lift(held, target, Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>(rhs), x);
    Eigen::MatrixXd k = Eigen::MatrixXd::Zero(9 + m, 9 + m);
    for (int j = 3; j < 9; ++j) k(j, j) = 1;
    k.block(0, 9, 9, m) = held.c.jacobian.transpose();
    k.block(9, 0, m, 9) = held.c.jacobian;
    Eigen::VectorXd b = Eigen::VectorXd::Zero(9 + m);
    b.segment(3, 6) = target;
    b.tail(m) = rhs;
    const Eigen::VectorXd sol = k.fullPivLu().solve(b);
    EXPECT_LT((x - sol.head(9)).cwiseAbs().maxCoeff(), 1e-10) << "rows " << m;
    EXPECT_LT((held.c.jacobian * x - rhs).cwiseAbs().maxCoeff(), 1e-12) << "rows " << m;
    ++checked;
  }
  EXPECT_EQ(checked, static_cast<int>(schedule.size()));
}

// impact_map onto {stance flat, striking heel} is heel_strike's impact; and it stops the
// contacts of any state.
TEST(Simulate, ImpactMapMatchesHeelStrike) {
  const Model& model = table1_model();
  const WalkEvaluator<double> walk = make_walk(model, level_walk(2));
  WalkSample<double> s;
  ASSERT_EQ(walk.evaluate(static_cast<double>(walk.plan().breakpoints().step_begin(1)), s).what, WalkStatus::ok);
  Vector9<double> v = s.qd;
  v(4) += 0.7;  // the left knee (the striking leg) moving
  v(3) -= 0.4;
  ImpactReport<double> report;
  ASSERT_TRUE(heel_strike(walk.dynamics(), Side::right, s.q, v, Vector2<double>(0, 1), report));
  ContactState c;
  c.right = FootContact::flat;
  c.left = FootContact::heel;
  Vector9<double> plus;
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1> impulse;
  double lost = 0;
  ASSERT_TRUE(impact_map(walk.dynamics(), c, s.q, v, plus, impulse, lost));
  EXPECT_LT((plus - v - report.velocity_jump).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(lost, report.energy_lost, 1e-12 * report.energy_before);
  EXPECT_GT(report.energy_lost, 1e-3);
  ContactConstraints<double> cc;
  contact_constraints(walk.dynamics(), c, s.q, plus, cc);
  EXPECT_LT((cc.jacobian * plus).cwiseAbs().maxCoeff(), 1e-12);
  // Kinetic energy before minus after is the loss (plastic impact).
  Matrix9<double> H;
  mass_matrix(walk.dynamics(), s.q, H);
  EXPECT_NEAR(0.5 * v.dot(H * v) - 0.5 * plus.dot(H * plus), lost, 1e-10);
}

// An initial-state error is applied consistently with the held feet: the contacts stay where the
// plan put them and the joints start off the plan; the controllers then bring them back.
TEST(Simulate, InitialStateErrorKeepsTheFeetHeld) {
  const GaitParams gait = level_walk(2);
  SimulationOptions o = with(ControllerKind::adaptive);
  StateError e;
  e.q = {0.02, -0.03, 0.01, 0.01, 0.02, -0.01};
  e.qd = {0.1, 0, 0, 0, -0.1, 0};
  o.state_errors.push_back(e);
  const SimulationResult r = run_simulation(table1_model(), gait, o, [](const SimulationRow&) {});
  EXPECT_GT(r.steps[0].peak_error, 0.005);
  EXPECT_LT(r.steps[0].max_constraint_drift, 1e-9);
  EXPECT_LT(r.steps[0].end_error, 0.05 * r.steps[0].peak_error);
}

// Schedule: the contact states of the plan's phases.
TEST(Simulate, ContactScheduleFollowsThePlan) {
  const WalkEvaluator<double> walk = make_walk(table1_model(), level_walk(3));
  const std::vector<ScheduleSegment> s = contact_schedule(walk.plan());
  // The designed start (both feet flat, then the rear foot on its toe), (single, double) × 2,
  // the last single support and the final double support.
  ASSERT_EQ(s.size(), 8u);
  EXPECT_EQ(s[0].begin, 0);
  EXPECT_EQ(s[0].contacts.left, FootContact::flat);
  EXPECT_EQ(s[0].contacts.right, FootContact::flat);
  EXPECT_EQ(s[1].contacts.left, FootContact::toe);
  EXPECT_EQ(s[1].contacts.right, FootContact::flat);
  EXPECT_EQ(s[1].event, ScheduleSegment::Event::none);
  EXPECT_EQ(s[2].contacts.left, FootContact::free);
  EXPECT_EQ(s[2].contacts.right, FootContact::flat);
  EXPECT_EQ(s[3].event, ScheduleSegment::Event::heel_strike);
  EXPECT_EQ(s[3].striking, Side::left);
  EXPECT_EQ(s[3].contacts.left, FootContact::heel);
  EXPECT_EQ(s[3].contacts.right, FootContact::toe);
  EXPECT_EQ(s[4].event, ScheduleSegment::Event::foot_flat);
  for (std::size_t i = 1; i < s.size(); ++i) EXPECT_EQ(s[i].begin, s[i - 1].end);
  // The last (third) swing is the left foot's: it lands on its heel beside the flat right foot.
  EXPECT_EQ(s[7].contacts.left, FootContact::heel);
  EXPECT_EQ(s[7].contacts.right, FootContact::flat);
  EXPECT_DOUBLE_EQ(s[7].end, static_cast<double>(walk.plan().duration()));
  // The plan itself agrees: each held point is on the ground with zero velocity.
  for (const ScheduleSegment& seg : s) {
    WalkSample<double> w;
    const double t = 0.5 * (seg.begin + seg.end);
    ASSERT_EQ(walk.evaluate(t, w).what, WalkStatus::ok);
    ContactConstraints<double> cc;
    contact_constraints(walk.dynamics(), seg.contacts, w.q, w.qd, cc);
    EXPECT_LT((cc.jacobian * w.qd).cwiseAbs().maxCoeff(), 1e-9) << "t = " << t;
    EXPECT_LT((cc.jacobian * w.qdd + cc.jdot_qd).cwiseAbs().maxCoeff(), 1e-8) << "t = " << t;
  }
}

// One control step — reference, controller, plant, events — allocates nothing and throws nothing.
TEST(Simulate, ControlStepAllocatesNothing) {
  static_assert(noexcept(std::declval<Simulation&>().step(std::declval<SimulationRow&>())));
  for (ControllerKind kind : {ControllerKind::computed_torque, ControllerKind::adaptive}) {
    SimulationOptions o = with(kind, 0.3);
    StateError push;
    push.time = 0.5;
    push.qd[1] = 0.5;
    o.state_errors.push_back(push);
    Simulation sim(table1_model(), level_walk(2), o);
    SimulationRow row;
    int steps = 0;
    allocations = 0;
    counting = true;
    Eigen::internal::set_is_malloc_allowed(false);
    while (!sim.done()) {
      if (sim.step(row) != SimulationStatus::ok) break;
      ++steps;
    }
    Eigen::internal::set_is_malloc_allowed(true);
    counting = false;
    EXPECT_EQ(allocations.load(), 0) << kind_name(kind);
    EXPECT_EQ(static_cast<std::size_t>(steps), sim.sample_count()) << kind_name(kind);
  }
}

// Bad options: one message naming the option, its value and the rule.
TEST(Simulate, BadOptionsAreRejectedWithTheirValue) {
  const auto message = [](SimulationOptions o) {
    try {
      validate(o);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  SimulationOptions o;
  o.control_period = 0;
  EXPECT_EQ(message(o), "control_period = 0 s must be positive");
  o = SimulationOptions{};
  o.substeps = 0;
  EXPECT_EQ(message(o), "substeps = 0 must be a whole number from 1 to 1000");
  o = SimulationOptions{};
  o.mass_error[2] = -1;
  EXPECT_EQ(message(o), "mass_error.left_shank = -1 must be greater than -1 (the model's mass is (1 + error) times the true one)");
  o = SimulationOptions{};
  o.gains.kd = -5;
  EXPECT_EQ(message(o), "kd = -5 1/s must be zero or positive");
}

}  // namespace
