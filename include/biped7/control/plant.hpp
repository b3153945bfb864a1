#pragma once
/// \file plant.hpp
/// The plant of the closed-loop simulation (control/simulate.hpp): the true floating-base model
/// (dynamics/dynamics.hpp) with the feet held as the contact schedule says
/// (control/contact_schedule.hpp).
/// - Forward dynamics: eq. (31) with the held contacts, H q̈ + C q̇ + G = Sᵀ τ + Jᵀ λ and
///   J q̈ = −J̇ q̇ (control/controller.hpp), solved as the KKT system of forward_dynamics, which
///   also gives the contact forces λ. The constraints are integrated at the acceleration level,
///   so the held contacts drift; the drift is reported.
/// - Integration: fixed-step RK4 of (q, q̇) and of the work of the joint torques ∫ τᵀ q̇_j dt,
///   with the torque held over the step.
/// - Impacts: at every heel strike (t = t_k, k ≥ 1) the rigid inelastic impact of
///   dynamics/impact.hpp with the stance foot flat and the striking heel, and when the front
///   foot comes down flat (t = t_k + T_d) the same impact map onto the flat foot. Both are zero
///   for the plan itself, whose heel lands and whose foot comes flat at rest, and non-zero when
///   tracking errors make the foot arrive moving. The heel's height above the ground at the
///   strike is reported.
/// - Unilateral contact is checked, not enforced: a contact whose normal force would pull on the
///   ground, or a flat foot whose centre of pressure leaves its sole (the held foot supplying a
///   moment a real foot could not), is flagged in the row and counted in the step's summary.
/// Everything here is noexcept and allocation-free; it serves the Simulation only.

#include <algorithm>
#include <cmath>
#include <cstddef>

#include <Eigen/Core>

#include "biped7/control/contact_schedule.hpp"
#include "biped7/control/simulation_result.hpp"
#include "biped7/core/planar.hpp"
#include "biped7/model/contact_state.hpp"
#include "biped7/dynamics/dynamics.hpp"
#include "biped7/dynamics/impact.hpp"
#include "biped7/model/model.hpp"
#include "biped7/motion/terrain.hpp"

namespace biped7::detail {

// Where the held contacts of `c` are at q, to measure their drift: for each held foot, left
// first, its contact point's x and z and, when flat, the foot's pitch (torso pitch plus the
// leg's three joint angles); zeros after the last.
inline void held_contact_positions(const FloatingBaseParameters<double>& truth, const ContactState& c,
                                   const Vector9<double>& q, Eigen::Matrix<double, 6, 1>& out) noexcept {
  out.setZero();
  FootKinematics<double> fk;
  const Vector9<double> zero = Vector9<double>::Zero();
  int r = 0;
  for (Side side : {Side::left, Side::right}) {
    const FootContact f = side == Side::left ? c.left : c.right;
    if (f == FootContact::free) continue;
    foot_kinematics(truth, side, q, zero, fk);
    const int point = static_cast<int>(contact_point(f));
    out(r++) = fk.position(2 * point);
    out(r++) = fk.position(2 * point + 1);
    if (f == FootContact::flat) out(r++) = q(2) + q.segment<3>(first_joint_coordinate(side)).sum();
  }
}

// RK4 of the held system from a to b with fixed contacts and torques, in ⌈(b − a)/max_step⌉
// equal steps, with the work of the torques integrated on the same stages into `work`.
// first_acceleration, if given, is q̈ at (q, q̇): the first stage. False if the dynamics became
// singular (the state is then partly advanced).
inline bool integrate_held(const FloatingBaseParameters<double>& truth, const ContactState& contacts,
                           const Vector6<double>& tau, double a, double b, double max_step,
                           const Vector9<double>* first_acceleration, Vector9<double>& q, Vector9<double>& qd,
                           double& work) noexcept {
  const double span = b - a;
  if (!(span > 0)) return true;
  const int n = std::max(1, static_cast<int>(std::ceil(span / max_step - 1e-9)));
  const double h = span / n;
  ForwardDynamicsResult<double> fd;
  for (int i = 0; i < n; ++i) {
    Vector9<double> k1v, k2v, k3v, k4v, k1a, k2a, k3a, k4a;
    const auto accel = [&](const Vector9<double>& x, const Vector9<double>& v, Vector9<double>& acc) {
      if (forward_dynamics(truth, contacts, x, v, tau, fd) != DynamicsStatus::ok) return false;
      acc = fd.qdd;
      return true;
    };
    k1v = qd;
    if (i == 0 && first_acceleration != nullptr)
      k1a = *first_acceleration;
    else if (!accel(q, qd, k1a))
      return false;
    k2v = qd + 0.5 * h * k1a;
    if (!accel(Vector9<double>(q + 0.5 * h * k1v), k2v, k2a)) return false;
    k3v = qd + 0.5 * h * k2a;
    if (!accel(Vector9<double>(q + 0.5 * h * k2v), k3v, k3a)) return false;
    k4v = qd + h * k3a;
    if (!accel(Vector9<double>(q + h * k3v), k4v, k4a)) return false;
    // The work rate τᵀ q̇_j integrated with the same stages.
    work += h / 6 * tau.dot(k1v.tail<6>() + 2 * k2v.tail<6>() + 2 * k3v.tail<6>() + k4v.tail<6>());
    q += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    qd += h / 6 * (k1a + 2 * k2a + 2 * k3a + k4a);
  }
  return true;
}

// The impact that begins `seg` (see the file comment): q̇ jumps to the post-impact velocity
// (dynamics/impact.hpp: Λ = −(J H⁻¹ Jᵀ)⁻¹ J q̇⁻); the strike (the heel's speed and height, whether
// its impulse would pull) and the energy lost go to the step's summary `sum`, the energy lost
// also to `total_lost`. A singular impact leaves q̇ as it is.
inline void apply_impact(const FloatingBaseParameters<double>& truth, const Terrain<double>& terrain,
                         const ScheduleSegment& seg, const Vector9<double>& q, Vector9<double>& qd,
                         StepSummary& sum, double& total_lost) noexcept {
  if (seg.event == ScheduleSegment::Event::heel_strike) {
    ContactState c;
    (seg.striking == Side::left ? c.right : c.left) = FootContact::flat;
    (seg.striking == Side::left ? c.left : c.right) = FootContact::heel;
    FootKinematics<double> fk;
    foot_kinematics(truth, seg.striking, q, qd, fk);
    sum.struck = true;
    sum.striking = seg.striking;
    sum.heel_speed = (fk.jacobian.topRows<2>() * qd).norm();
    const Vector2<double> heel(fk.position(0), fk.position(1));
    sum.heel_gap = (heel.y() - terrain.height(heel.x())) * seg.normal[static_cast<std::size_t>(seg.striking)].y();
    Vector9<double> plus;
    Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1> impulse;
    double lost = 0;
    if (impact_map(truth, c, q, qd, plus, impulse, lost)) {
      qd = plus;
      sum.strike_energy_lost += lost;
      total_lost += lost;
      // The striking heel's rows come first when it is the left foot.
      const Eigen::Index r = seg.striking == Side::left ? 0 : 3;
      sum.strike_pulls = Vector2<double>(impulse(r), impulse(r + 1)).dot(seg.normal[static_cast<std::size_t>(seg.striking)]) < 0;
    }
  } else if (seg.event == ScheduleSegment::Event::foot_flat) {
    Vector9<double> plus;
    Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1> impulse;
    double lost = 0;
    if (impact_map(truth, seg.contacts, q, qd, plus, impulse, lost)) {
      qd = plus;
      sum.flat_energy_lost += lost;
      total_lost += lost;
    }
  }
}

// The unilateral checks of the held feet of `seg` under the row's λ: each foot's normal force,
// whether it pulls on the ground and, for a flat foot, whether its centre of pressure is off
// the sole (between heel and toe along the ground).
inline void check_contacts(const Model& model, const ScheduleSegment& seg, SimulationRow& row) noexcept {
  int r = 0;
  for (Side side : {Side::left, Side::right}) {
    const auto s = static_cast<std::size_t>(side);
    const FootContact f = side == Side::left ? seg.contacts.left : seg.contacts.right;
    row.normal_force[s] = 0;
    row.tangential_force[s] = 0;
    row.pulls[s] = false;
    row.cop_outside[s] = false;
    if (f == FootContact::free) continue;
    const Vector2<double> force(row.lambda(r), row.lambda(r + 1));
    const Vector2<double>& n = seg.normal[s];
    const Vector2<double> tangent(n.y(), -n.x());
    row.normal_force[s] = force.dot(n);
    row.tangential_force[s] = force.dot(tangent);
    row.pulls[s] = row.normal_force[s] < 0;
    if (f == FootContact::flat) {
      // Centre of pressure at d along the ground from the sole point: the moment of the force
      // there about the sole point is n_y = d (t_z f_x − t_x f_z), t the ground tangent.
      const double arm = tangent.y() * force.x() - tangent.x() * force.y();
      const double n_y = row.lambda(r + 2);
      const Leg& leg = model.leg(side);
      const double rear = leg.heel.x() - leg.sole.x(), front = leg.toe.x() - leg.sole.x();
      const double d = arm != 0 ? n_y / arm : 0;
      row.cop_outside[s] = !(d >= rear && d <= front);
    }
    r += constraint_count(f);
  }
}

}  // namespace biped7::detail
