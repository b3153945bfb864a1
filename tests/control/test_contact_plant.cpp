// The contact plant (contact_plant.hpp): its equations of motion against recursive Newton–Euler
// with the feet's point forces, the touchdown of a dropped robot against free fall, the lift-off
// and friction conditions of the active set, a standing robot without torques falling, and the
// energy bookkeeping through impacts and slips against the witness's energies.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "biped7/control/contact_plant.hpp"
#include "biped7/control/controller.hpp"
#include "biped7/control/simulate.hpp"
#include "biped7/walk/walk.hpp"
#include "support/motion_fixtures.hpp"
#include "witness/rnea.hpp"

namespace {

using namespace biped7;
using biped7::testing::table1_model;

constexpr double g = 9.81;

// The plan's pose at t = 0 (both feet flat on level ground) and the ground of that walk.
struct Standing {
  GaitParams gait;
  GaitPlan<double> plan{table1_model(), gait};
  FloatingBaseParameters<double> par = FloatingBaseParameters<double>::from_model(table1_model(), g);
  Vector9<double> q = Vector9<double>::Zero();
  Standing() {
    SimulationOptions o;
    o.plant = PlantKind::contact;
    const Simulation sim(table1_model(), gait, o);
    q = sim.q();
  }
  ContactPlant plant(double mu = 1.0) const { return ContactPlant(table1_model(), par, plan.terrain(), mu, 1.0); }
};

const Standing& standing() {
  static const Standing s;
  return s;
}

ContactState both_flat() { return {FootContact::flat, FootContact::flat}; }

// H q̈ + C q̇ + G (recursive Newton–Euler, an independent witness) equals Sᵀτ plus the feet's
// forces put back at their points: the heel's and toe's normal forces there, the tangential force
// at the contact point; the held rows do not accelerate, and a sliding foot's tangential force is
// μ f_n against its slip. Random modes, torques and velocities that the contacts admit (the
// points on the ground do not move along its normal, a sticking foot's not along it either), in
// the standing pose with both feet on the ground.
// The Schur complement's small solve, both branches (L D Lᵀ for the symmetric positive definite
// complement, elimination with partial pivoting when a foot slides), against Eigen's full
// pivoting LU on random systems of every size; and its refusal of redundant rows.
TEST(ContactPlant, SmallSolveMatchesFullPivotingLuAndRefusesRedundantRows) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int n = 1; n <= 6; ++n)
    for (int trial = 0; trial < 50; ++trial)
      for (bool symmetric : {true, false}) {
        Eigen::MatrixXd a(n, n);
        for (Eigen::Index i = 0; i < n; ++i)
          for (Eigen::Index j = 0; j < n; ++j) a(i, j) = u(rng);
        if (symmetric) a = a * a.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
        Eigen::VectorXd r(n);
        for (Eigen::Index i = 0; i < n; ++i) r(i) = u(rng);
        const Eigen::VectorXd expected = a.fullPivLu().solve(r);
        Eigen::Matrix<double, 6, 6> m = Eigen::Matrix<double, 6, 6>::Constant(std::nan(""));
        contact_detail::RowValues x = contact_detail::RowValues::Constant(std::nan(""));
        m.topLeftCorner(n, n) = a;
        if (symmetric) m.topLeftCorner(n, n).triangularView<Eigen::StrictlyUpper>().setConstant(std::nan(""));  // not read
        x.head(n) = r;
        ASSERT_TRUE(contact_detail::solve_small(m, x, n, symmetric)) << "n " << n;
        const double scale = a.norm() * expected.norm() + r.norm();
        EXPECT_LT((x.head(n) - expected).cwiseAbs().maxCoeff(), 1e-10 * (1 + expected.norm())) << "n " << n;
        EXPECT_LT((a * x.head(n) - r).norm(), 1e-12 * scale) << "n " << n;
      }
  // A repeated row (two contact rows that are the same constraint) is singular either way (many
  // draws: without the pivot test, L D Lᵀ alone lets about one in five through).
  for (int trial = 0; trial < 50; ++trial) {
    for (bool symmetric : {true, false}) {
      Eigen::Matrix<double, 3, 9> rows;
      for (Eigen::Index i = 0; i < 2; ++i)
        for (Eigen::Index j = 0; j < 9; ++j) rows(i, j) = u(rng);
      rows.row(2) = rows.row(0);
      Eigen::Matrix<double, 6, 6> m = Eigen::Matrix<double, 6, 6>::Zero();
      m.topLeftCorner<3, 3>() = rows * rows.transpose();
      if (!symmetric) m(0, 1) += 0.5, m(2, 1) += 0.5;  // still two equal rows
      contact_detail::RowValues x = contact_detail::RowValues::Ones();
      EXPECT_FALSE(contact_detail::solve_small(m, x, 3, symmetric)) << "symmetric " << symmetric << ", draw " << trial;
    }
  }
}

TEST(ContactPlant, DynamicsBalanceNewtonEulerWithThePointForces) {
  const Standing& s = standing();
  const PlanarTree<9> tree = make_floating_base_tree(table1_model(), g);
  const std::array<FootGeometry, 2> geometry = FootGeometry::of(table1_model());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  const double mu = 0.6;
  int checked = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Vector9<double>& q = s.q;
    Vector9<double> qd;
    for (int i = 0; i < 9; ++i) qd(i) = u(rng);
    Vector6<double> tau;
    for (int i = 0; i < 6; ++i) tau(i) = 50 * u(rng);
    ContactMode mode;
    for (std::size_t f = 0; f < 2; ++f) {
      const int kind = trial % 4 + static_cast<int>(f);
      mode.feet[f].on = {kind % 4 != 1, kind % 4 != 2};
      mode.feet[f].slip = (trial / 4) % 3 - 1;
    }
    const std::array<GroundFrame, 2> ground{};  // level
    // q̇ projected onto the motions the contacts admit.
    Eigen::Matrix<double, Eigen::Dynamic, 9, 0, 6, 9> rows(0, 9);
    for (Side side : {Side::left, Side::right}) {
      const FootMode& m = mode.feet[static_cast<std::size_t>(side)];
      FootKinematics<double> fk;
      foot_kinematics(s.par, side, q, qd, fk);
      const auto add = [&](const Eigen::Matrix<double, 1, 9>& r) {
        rows.conservativeResize(rows.rows() + 1, 9);
        rows.bottomRows<1>() = r;
      };
      for (std::size_t p = 0; p < foot_points; ++p)
        if (m.on[p]) add(fk.jacobian.row(2 * static_cast<Eigen::Index>(p) + 1));
      if (m.contact() != FootContact::free && m.slip == 0) add(fk.jacobian.row(2 * static_cast<int>(contact_point(m.contact()))));
    }
    if (rows.rows() > 0) qd -= rows.transpose() * (rows * rows.transpose()).ldlt().solve(rows * qd);
    ContactSolution sol;
    if (contact_dynamics(s.par, geometry, mode, ground, mu, q, qd, tau, sol) != DynamicsStatus::ok) continue;
    Vector9<double> b;
    rnea<double, 9>(tree, q, qd, sol.qdd, b);
    Vector9<double> applied = Vector9<double>::Zero();
    applied.tail<6>() = tau;
    for (Side side : {Side::left, Side::right}) {
      const auto f = static_cast<std::size_t>(side);
      const FootMode& m = mode.feet[f];
      if (m.contact() == FootContact::free) continue;
      FootKinematics<double> fk;
      foot_kinematics(s.par, side, q, qd, fk);
      const FootForces& ff = sol.feet[f];
      for (std::size_t p = 0; p < foot_points; ++p) {
        if (m.on[p]) {
          applied += fk.jacobian.middleRows<2>(2 * static_cast<Eigen::Index>(p)).transpose() * (ff.point[p] * ground[f].normal);
          EXPECT_NEAR(sol.normal_acceleration[f][p], 0, 1e-9) << "trial " << trial;
        } else {
          EXPECT_EQ(ff.point[p], 0.0);
        }
      }
      const int at = static_cast<int>(contact_point(m.contact()));
      applied += fk.jacobian.middleRows<2>(2 * at).transpose() * (ff.tangential * ground[f].tangent);
      EXPECT_NEAR(ff.normal, ff.point[0] + ff.point[1], 1e-9 * (1 + std::abs(ff.normal)));
      const Eigen::Matrix<double, 2, 9> jc = fk.jacobian.middleRows<2>(2 * at);
      if (m.slip != 0) {
        EXPECT_NEAR(ff.tangential, -mu * m.slip * ff.normal, 1e-12 * (1 + std::abs(ff.normal)));
      } else {
        EXPECT_NEAR(ground[f].tangent.dot(jc * sol.qdd + fk.jdot_qd.segment<2>(2 * at)), 0, 1e-9) << "trial " << trial;
      }
    }
    EXPECT_LT((b - applied).cwiseAbs().maxCoeff(), 1e-9 * (1 + b.cwiseAbs().maxCoeff())) << "trial " << trial;
    ++checked;
  }
  EXPECT_GT(checked, 150);
}

// Dropped from 5 cm at rest without torques, the robot falls freely (every link accelerates at g,
// so its joints stay put) and its four foot points touch the ground together at √(2h/g): the
// event is located to a nanosecond, and the mechanical energy (the witness's) that is left at
// the end of that period plus what the impact took is the energy at the start.
TEST(ContactPlant, DroppedRobotTouchesDownAtTheFreeFallInstant) {
  const Standing& s = standing();
  ContactPlant plant = s.plant();
  const double h = 0.05;
  Vector9<double> q = s.q;
  q(1) += h;
  plant.reset(q, Vector9<double>::Zero(), ContactState{});
  const Vector6<double> zero = Vector6<double>::Zero();
  const double expected = std::sqrt(2 * h / g);
  double t = 0;
  std::vector<ContactEvent> events;
  while (t < 0.2 && events.empty()) {
    plant.clear_events();
    ASSERT_EQ(plant.advance(t, 0.001, 1, zero), PlantStatus::ok);
    for (std::size_t i = 0; i < plant.event_count(); ++i) events.push_back(plant.events()[i]);
    t += 0.001;
  }
  ASSERT_EQ(events.size(), 4u);
  for (const ContactEvent& e : events) {
    EXPECT_TRUE(e.made);
    EXPECT_NEAR(e.time, expected, 1e-9);
    EXPECT_NEAR(e.speed, g * expected, 1e-6);
  }
  EXPECT_EQ(plant.mode().state().left, FootContact::flat);
  EXPECT_EQ(plant.mode().state().right, FootContact::flat);
  const PlanarTree<9> tree = make_floating_base_tree(table1_model(), g);
  const double before = potential_energy<double, 9>(tree, q);
  const double after = kinetic_energy<double, 9>(tree, plant.q(), plant.qd()) + potential_energy<double, 9>(tree, plant.q());
  const double fall_energy = table1_model().total_mass() * g * h;  // all kinetic at touchdown
  EXPECT_GT(plant.impact_loss(), 0.1 * fall_energy);
  EXPECT_LT(plant.impact_loss(), fall_energy);
  EXPECT_NEAR(after + plant.impact_loss() + plant.friction_loss(), before, 1e-9 * fall_energy);
}

// Standing without torques, the knees give way: the plant reports a fall within two seconds.
TEST(ContactPlant, StandingRobotWithoutTorquesFalls) {
  const Standing& s = standing();
  ContactPlant plant = s.plant();
  plant.reset(s.q, Vector9<double>::Zero(), both_flat());
  double t = 0;
  PlantStatus st = PlantStatus::ok;
  while (t < 2 && st == PlantStatus::ok) {
    plant.clear_events();
    st = plant.advance(t, 0.001, 1, Vector6<double>::Zero());
    t += 0.001;
  }
  ASSERT_EQ(st, PlantStatus::fell);
  EXPECT_NE(plant.fall(), FallCause::none);
  EXPECT_LT(plant.fall_time(), 2.0);
}

// The active set: an ankle torque that would make a flat foot pull at its heel tips it onto its
// toe, and then the toe pushes and the freed heel leaves the ground (complementarity).
TEST(ContactPlant, AHeelThatWouldPullLiftsAndTheFootTipsOntoItsToe) {
  const Standing& s = standing();
  const std::array<FootGeometry, 2> geometry = FootGeometry::of(table1_model());
  for (double ankle : {150.0, -150.0}) {
    Vector6<double> tau = Vector6<double>::Zero();
    tau(2) = ankle;  // left ankle
    ContactSolution held;
    ASSERT_EQ(contact_dynamics(s.par, geometry, contact_mode(both_flat()), {}, 1.0, s.q, Vector9<double>::Zero(), tau, held),
              DynamicsStatus::ok);
    const bool heel_pulls = held.feet[0].point[0] < 0, toe_pulls = held.feet[0].point[1] < 0;
    ASSERT_NE(heel_pulls, toe_pulls) << "ankle " << ankle;
    ContactPlant plant = s.plant();
    plant.reset(s.q, Vector9<double>::Zero(), both_flat());
    ContactSolution sol;
    ASSERT_EQ(plant.settle(0, tau, sol), DynamicsStatus::ok);
    const std::size_t lifted = heel_pulls ? 0 : 1, kept = 1 - lifted;
    EXPECT_FALSE(plant.mode().feet[0].on[lifted]) << "ankle " << ankle;
    EXPECT_TRUE(plant.mode().feet[0].on[kept]);
    EXPECT_GT(sol.feet[0].point[kept], 0);
    EXPECT_GT(sol.normal_acceleration[0][lifted], 0);
    ASSERT_EQ(plant.event_count(), 1u);
    EXPECT_FALSE(plant.events()[0].made);
    EXPECT_EQ(plant.events()[0].point, lifted == 0 ? FootPoint::heel : FootPoint::toe);
  }
}

// Friction: with a low μ, hip torques that need more tangential force than the cone holds make
// the feet slide, on the cone's edge and in the direction their points then accelerate.
TEST(ContactPlant, AFootOutsideTheFrictionConeSlidesOnItsEdge) {
  const Standing& s = standing();
  const double mu = 0.05;
  Vector6<double> tau = Vector6<double>::Zero();
  tau(0) = 80;   // left hip
  tau(3) = -80;  // right hip: the legs pushed apart
  ContactPlant plant = s.plant(mu);
  plant.reset(s.q, Vector9<double>::Zero(), both_flat());
  ContactSolution sol;
  ASSERT_EQ(plant.settle(0, tau, sol), DynamicsStatus::ok);
  int sliding = 0;
  FootKinematics<double> fk;
  for (Side side : {Side::left, Side::right}) {
    const auto f = static_cast<std::size_t>(side);
    const FootMode& m = plant.mode().feet[f];
    ASSERT_NE(m.contact(), FootContact::free);
    if (m.slip == 0) {
      EXPECT_LE(std::abs(sol.feet[f].tangential), mu * sol.feet[f].normal * (1 + 1e-9));
      continue;
    }
    ++sliding;
    EXPECT_NEAR(std::abs(sol.feet[f].tangential), mu * sol.feet[f].normal, 1e-9 * sol.feet[f].normal);
    foot_kinematics(s.par, side, plant.q(), Vector9<double>::Zero(), fk);
    const int at = static_cast<int>(contact_point(m.contact()));
    const double slip_acceleration = (fk.jacobian.middleRows<2>(2 * at) * sol.qdd).x();
    EXPECT_GT(slip_acceleration * m.slip, 0) << side_name(side);
  }
  EXPECT_GE(sliding, 1);
}

// Energy: dropped from a few millimetres moving forward at 0.5 m/s onto ground with μ = 0.3 while
// computed torque holds the standing pose, the robot lands (impacts), slides and stops; the work
// of the torques equals the change of mechanical energy (the witness's kinetic and potential
// energies) plus the impact and friction losses, to 1e-6 of the energies involved, at every
// control instant. Four RK4 steps per 1 ms period: a sliding foot under computed torque at one
// step per period is unstable (its stick–slip changes are met only at step ends). The landing
// is chaotic: from 5 mm, a drop 1e-12 m higher turned a friction loss of 0.30 J into 1.0 J and
// an impact loss of 6.9 J into 16.3 J. So three drops are balanced, and each must show both
// losses (impacts over 1 J, friction over 0.1 J and slip over 1 mm; the least measured were
// 6.9 J, 0.27 J and 1.9 mm), whatever the rounding makes of its landing.
TEST(ContactPlant, WorkEqualsEnergyChangePlusImpactAndFrictionLosses) {
  const Standing& s = standing();
  const PlanarTree<9> tree = make_floating_base_tree(table1_model(), g);
  for (double drop : {0.004, 0.005, 0.006}) {
    SCOPED_TRACE("drop " + std::to_string(drop) + " m");
    ContactPlant plant = s.plant(0.3);
    Vector9<double> q = s.q, qd = Vector9<double>::Zero();
    q(1) += drop;
    qd(0) = 0.5;
    ComputedTorqueController<double> hold(s.par, ControlGains{});
    JointReference<double> pose;
    pose.q = s.q.tail<6>();
    plant.reset(q, qd, ContactState{});
    const auto energy = [&] {
      return kinetic_energy<double, 9>(tree, plant.q(), plant.qd()) + potential_energy<double, 9>(tree, plant.q());
    };
    const double e0 = energy();
    double worst = 0, scale = 0;
    for (double t = 0; t < 1.0; t += 0.001) {
      // The feet as they are on the ground, or flat while in the air.
      Vector6<double> tau;
      if (hold.compute(plant.mode().state(), plant.q(), plant.qd(), pose, tau) != ControlStatus::ok) {
        ASSERT_EQ(hold.compute(both_flat(), plant.q(), plant.qd(), pose, tau), ControlStatus::ok);
      }
      plant.clear_events();
      ASSERT_EQ(plant.advance(t, 0.001, 4, tau), PlantStatus::ok) << "t = " << t;
      const double balance = plant.work() - (energy() - e0) - plant.impact_loss() - plant.friction_loss();
      worst = std::max(worst, std::abs(balance));
      scale = std::max({scale, std::abs(plant.work()), plant.impact_loss() + plant.friction_loss()});
    }
    std::printf("drop %.3f m: impact loss %.3f J, friction loss %.3f J, slip %.4f m, worst balance %.2e J of %.2f J\n",
                drop, plant.impact_loss(), plant.friction_loss(), plant.slip_distance()[0] + plant.slip_distance()[1],
                worst, scale);
    EXPECT_GT(plant.impact_loss(), 1.0);
    EXPECT_GT(plant.friction_loss(), 0.1);
    EXPECT_GT(plant.slip_distance()[0] + plant.slip_distance()[1], 1e-3);
    EXPECT_LT(worst, 1e-6 * scale) << "worst " << worst << " J of " << scale << " J";
  }
}

// When one sliding foot sticks, the other slides on: the stop removes the stopping foot's slip
// alone. Both feet flat and sliding forward, the left at 0.4 m/s and the right at 0.2 m/s (the
// least-norm velocity with those slips that keeps every point on the ground), μ = 0.6, no
// torques (the robot sags; both feet stay flat until the left one stops): the right foot stops
// first, and the left foot, still moving, slides on and stops later by friction.
TEST(ContactPlant, WhenOneFootSticksTheOtherSlidesOn) {
  const Standing& s = standing();
  ContactPlant plant = s.plant(0.6);
  FootKinematics<double> fk[2];
  Eigen::Matrix<double, 6, 9> rows;
  Eigen::Matrix<double, 6, 1> rhs;
  for (Side side : {Side::left, Side::right}) {
    const auto i = static_cast<Eigen::Index>(side);
    foot_kinematics(s.par, side, s.q, Vector9<double>::Zero(), fk[i]);
    rows.row(3 * i) = fk[i].jacobian.row(1);      // heel z
    rows.row(3 * i + 1) = fk[i].jacobian.row(3);  // toe z
    rows.row(3 * i + 2) = fk[i].jacobian.row(4);  // sole x
    rhs.segment<3>(3 * i) << 0, 0, side == Side::left ? 0.4 : 0.2;
  }
  const Vector9<double> qd = rows.completeOrthogonalDecomposition().solve(rhs);
  ASSERT_LT((rows * qd - rhs).norm(), 1e-12);
  plant.reset(s.q, qd, both_flat());
  double right_stops = -1, left_stops = -1, left_speed_then = 0;
  for (double t = 0; t < 0.2 && left_stops < 0; t += 0.001) {
    ASSERT_EQ(plant.advance(t, 0.001, 4, Vector6<double>::Zero()), PlantStatus::ok) << "t = " << t;
    ASSERT_EQ(plant.mode().state().left, FootContact::flat) << "t = " << t;
    ASSERT_EQ(plant.mode().state().right, FootContact::flat) << "t = " << t;
    if (right_stops < 0 && plant.mode().feet[1].slip == 0) {
      right_stops = t;
      foot_kinematics(s.par, Side::left, plant.q(), plant.qd(), fk[0]);
      left_speed_then = (fk[0].jacobian.row(4) * plant.qd()).value();
    }
    if (left_stops < 0 && plant.mode().feet[0].slip == 0) left_stops = t;
  }
  ASSERT_GT(right_stops, 0);
  EXPECT_GT(left_speed_then, 0.05) << "the left foot's speed as the right one stops at " << right_stops << " s";
  EXPECT_GT(left_stops, right_stops + 0.01);
}

// ---- the closed loop on the contact plant ----------------------------------------------------

SimulationOptions on_contact(ControllerKind kind, double mass_error = 0) {
  SimulationOptions o;
  o.plant = PlantKind::contact;
  o.controller = kind;
  o.mass_error.fill(mass_error);
  return o;
}

// The balanced gait (the default: the balanced hip keeps the ZMP on the feet) under computed
// torque with the exact model: on real feet the robot walks the whole gait, its joints within
// 1e-3 rad RMS of the plan in every step, every planned contact made or lost within 10 ms of its
// instant, and no fall.
TEST(ContactPlantWalk, BalancedGaitWalksOnRealFeet) {
  GaitParams gait;
  const SimulationResult r = run_simulation(table1_model(), gait, on_contact(ControllerKind::computed_torque),
                                            [](const SimulationRow&) {});
  EXPECT_EQ(r.fall, FallCause::none);
  EXPECT_NEAR(r.duration, standing().plan.duration(), 1e-9);
  int offsets = 0;
  for (const StepSummary& s : r.steps) {
    EXPECT_LT(s.rms_error, 1e-3) << "step " << s.step;
    EXPECT_EQ(s.missed_contacts, 0) << "step " << s.step;
    EXPECT_GT(s.least_normal_force, 0) << "step " << s.step;
    for (double o : s.contact_offset)
      if (!std::isnan(o)) {
        EXPECT_LT(std::abs(o), 0.01) << "step " << s.step;
        ++offsets;
      }
  }
  EXPECT_GE(offsets, 12);  // heel strikes, foot flats, heel lifts and toe offs of four steps
}

// Table 1's gait (Huang's hip, the moving ZMP) leaves the support polygon first at the start of
// step 0's single support (t = 0.9 s, the walk's zmp_margin < 0 from there): on real feet the
// stance foot tips there, and the robot is lost in that step.
TEST(ContactPlantWalk, UnbalancedGaitTipsWhereItsZmpLeavesTheSole) {
  GaitParams gait;
  gait.hip_motion = HipMotion::huang;
  const WalkEvaluator<double> walk = make_walk(table1_model(), gait);
  double leaves = -1;
  WalkSample<double> sample;
  for (double t = 0; t < 2 && leaves < 0; t += 0.001) {
    ASSERT_FALSE(walk.evaluate(t, sample).failed());
    if (sample.margin < 0) leaves = t;
  }
  ASSERT_NEAR(leaves, 0.9, 1e-6);
  std::vector<SimulationRow> rows;
  const SimulationResult r = run_simulation(table1_model(), gait, on_contact(ControllerKind::computed_torque),
                                            [&](const SimulationRow& row) { rows.push_back(row); });
  ASSERT_NE(r.fall, FallCause::none);
  EXPECT_EQ(r.fall_step, 0);
  EXPECT_GT(r.fall_time, leaves);
  EXPECT_LT(r.fall_time, leaves + 0.1);
  // Until the ZMP leaves, the feet are as planned and the joints on the plan.
  for (const SimulationRow& row : rows)
    if (row.time < leaves - 0.01) {
      EXPECT_LT(row.max_error, 1e-4) << "t = " << row.time;
    }
  EXPECT_EQ(rows.back().time, r.fall_time);
}

// The energy books over whole walks on real feet, every touchdown and slip included: at every
// row the work of the torques equals the change of mechanical energy (the witness's kinetic and
// potential energies of the row's state) plus the impact and friction losses so far, to 1e-6 of
// the energy that went through the books (the work, the losses and the largest change of
// energy). The balanced gait under the plan's torques with a PD (it walks, through eight
// touchdowns), and Table 1's gait (its stance foot tips and the robot falls), at four RK4 steps
// per period as a stiff fall needs.
TEST(ContactPlantWalk, WorkEqualsEnergyChangePlusLossesOverWholeWalks) {
  const PlanarTree<9> tree = make_floating_base_tree(table1_model(), g);
  for (HipMotion hip : {HipMotion::balanced, HipMotion::huang}) {
    GaitParams gait;
    gait.hip_motion = hip;
    SimulationOptions o = on_contact(ControllerKind::feedforward_pd);
    o.substeps = 4;
    double e0 = std::nan(""), worst = 0, scale = 0, impact = 0, friction = 0;
    const SimulationResult r = run_simulation(table1_model(), gait, o, [&](const SimulationRow& row) {
      const double e = kinetic_energy<double, 9>(tree, row.q, row.qd) + potential_energy<double, 9>(tree, row.q);
      if (std::isnan(e0)) e0 = e;
      worst = std::max(worst, std::abs(row.work - (e - e0) - row.impact_loss - row.friction_loss));
      scale = std::max({scale, std::abs(row.work), std::abs(e - e0), row.impact_loss + row.friction_loss});
      impact = row.impact_loss;
      friction = row.friction_loss;
    });
    const char* name = hip == HipMotion::huang ? "Table 1's gait" : "the balanced gait";
    EXPECT_EQ(r.fall != FallCause::none, hip == HipMotion::huang) << name;
    if (hip == HipMotion::balanced) {
      EXPECT_GT(impact, 0) << name;  // Table 1's falls before a touchdown
    }
    EXPECT_GE(friction, 0) << name;
    EXPECT_LT(worst, 1e-6 * scale) << name << ": worst " << worst << " J of " << scale << " J";
  }
}

// Kinetic friction only takes energy: a foot's slide is never carried past its stop (the
// instant its slip velocity crosses zero), beyond which its friction would push it along. Under
// adaptive control with every link 30 % too heavy the robot is lost in step 0 on real feet, a
// heel sliding to and fro under forces of kilonewtons: in no period does the friction loss fall
// by more than 1e-6 J. (Stops met only at step ends gave back 0.58 J in one period. What is left
// is the drift power of sticking rows, held at the acceleration level: kilonewtons times a
// velocity drift of about 1e-7 m/s, up to 3e-7 J a period in this run.)
TEST(ContactPlantWalk, FrictionNeverGivesEnergyBack) {
  GaitParams gait;
  double previous = 0, least = 0;
  const SimulationResult r = run_simulation(table1_model(), gait, on_contact(ControllerKind::adaptive, 0.3),
                                            [&](const SimulationRow& row) {
                                              least = std::min(least, row.friction_loss - previous);
                                              previous = row.friction_loss;
                                            });
  ASSERT_NE(r.fall, FallCause::none);
  EXPECT_GT(r.steps[0].slip_distance, 1e-3);  // it slid
  EXPECT_GT(least, -1e-6) << "friction gave back " << -least << " J in one period";
  EXPECT_GE(r.friction_energy_lost, 0);
}

}  // namespace
