#pragma once
/// \file walk_evaluator.hpp
/// The walk's evaluator: one sample of the whole walk, filled in order into one workspace
/// (WalkSample) — the planned motion (motion/gait_plan.hpp), both legs' IK (motion/ik.hpp), the
/// links' motion (motion/kinematics.hpp), the contacts (contacts.hpp), the ZMP two ways (zmp.hpp)
/// and the stability margin (support_polygon.hpp), the ground reactions and joint torques from
/// the floating-base dynamics (dynamics/dynamics.hpp); and the heel-strike impact of every step
/// (dynamics/impact.hpp). A sample that cannot be evaluated returns a failure record (WalkFailure:
/// when, which leg, what failed and by how much), so that no caller re-plans to explain it.
/// Feasibility (feasibility.hpp), the fixed ZMP's torso (fixed_zmp.hpp), the summaries
/// (walk_summary.hpp) and the objectives (optimize/) are passes over this evaluator.
///
/// Torques are those of the gait as planned with the feet held by the ground (docs/conventions.md):
/// - single support: the stance foot's ground wrench (f_x, f_z, n_y) and the six torques are the
///   unique solution of H q̈ + C q̇ + G = Sᵀτ + J_stanceᵀ λ;
/// - double support (more unknowns than equations), the **distribution rule**: the total ground
///   reaction R and its ZMP follow from the whole robot's motion (Newton–Euler, eq. (30)); each
///   foot carries a force parallel to R, so that it needs no more friction than the robot as a
///   whole (the ratio |R_t|/R_n, reported); with R's line of action (through the ZMP) between
///   the rear foot's front contact and the front foot's rear contact, R is shared between those
///   two points with no moment about the ZMP (on one line, the lever rule w_rear = (s_front − s)
///   / (s_front − s_rear)), which keeps both forces pushing (unilateral) exactly while the ZMP is
///   inside the polygon; otherwise the foot on that side carries all of R where its line of
///   action meets that foot's own ground (so on stairs each centre of pressure lies on its own
///   tread). With the ZMP outside the polygon that point lies off the foot's contacts, as for a
///   foot held by the ground: what the negative margin reports. The six torques then follow
///   from the joint rows; the base rows hold by construction, and their residual is returned so
///   that tests can check it.
///
/// Per-sample work is noexcept, allocates nothing and reports failure through WalkStatus.

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <utility>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "biped7/dynamics/dynamics.hpp"
#include "biped7/core/error.hpp"
#include "biped7/model/gait_params.hpp"
#include "biped7/motion/ik.hpp"
#include "biped7/dynamics/impact.hpp"
#include "biped7/motion/kinematics.hpp"
#include "biped7/model/model.hpp"
#include "biped7/walk/stability.hpp"
#include "biped7/walk/support_polygon.hpp"
#include "biped7/motion/gait_plan.hpp"
#include "biped7/walk/contacts.hpp"
#include "biped7/walk/hip_balance.hpp"
#include "biped7/walk/torso_balance.hpp"
#include "biped7/walk/zmp.hpp"

namespace biped7 {

/// True when every coefficient of `m` is a finite number (its value, for AutoDiff scalars).
template <class Derived>
bool all_finite(const Eigen::MatrixBase<Derived>& m) noexcept {
  for (Eigen::Index i = 0; i < m.size(); ++i)
    if (!std::isfinite(scalar_value(m.derived().coeff(i)))) return false;
  return true;
}

/// What failed at one sample of the walk.
enum class WalkStatus : int {
  ok = 0,
  ik_failed = 1,           ///< a leg cannot reach (see WalkSample::joints.legs)
  no_contact = 2,          ///< neither foot touches the ground
  no_ground_reaction = 3,  ///< the ground would have to pull the robot down (no ZMP exists)
  foot_below_ground = 4,   ///< a foot would cut into the ground (more than ground_tolerance)
  not_finite = 5,          ///< a number of the sample is inf or nan (beyond double precision)
};

/// How far WalkEvaluator::evaluate goes, in the order of its work; each stage includes those
/// before it.
enum class WalkStage : int {
  reach = 0,       ///< the plan sample, the IK and the ground check of the planned feet
  kinematics = 1,  ///< the plan sample, the IK, the links' motion and the ground check
  contacts = 2,    ///< and the floating-base coordinates, the contacts and the support polygon
  zmp = 3,         ///< and the ZMP of eq. (30) and the stability margin
  dynamics = 4,    ///< and the ground reactions, the joint torques and the ZMP from the reactions
};

/// The record of a sample that could not be evaluated: when, where, what and by how much.
struct WalkFailure {
  WalkStatus what = WalkStatus::ok;  ///< ok: the sample was evaluated
  double time = 0;                   ///< [s]
  int step = 0;                      ///< step index of the sample (GaitSample::step)
  Phase phase = Phase::double_support;
  Side side = Side::left;  ///< ik_failed: the leg; foot_below_ground: the foot
  /// By how much: ik_failed, the span asked beyond the leg's reach (too_close: the span short
  /// of the shortest) [m]; foot_below_ground, the depth [m]; no_contact, the least height of a
  /// foot meant to bear load [m]; no_ground_reaction, the normal ground reaction (≤ 0) [N].
  double amount = 0;
  IkStatus ik = IkStatus::ok;  ///< ik_failed: the leg's IK status
  double distance = 0;         ///< ik_failed: the hip-to-ankle span asked [m]
  double reach = 0;            ///< ik_failed: the leg's reach [m] (its shortest, for too_close)
  const char* quantity = "";   ///< not_finite: which of the sample's numbers, with their CSV columns

  bool failed() const noexcept { return what != WalkStatus::ok; }
};

/// Everything about one sample of the walk.
template <class Scalar>
struct WalkSample {
  GaitSample<Scalar> plan;           ///< the planned feet and base
  JointMotion<Scalar> joints;        ///< URDF joint q, q̇, q̈ from the IK
  RobotKinematics<Scalar> kinematics;///< every link's motion
  Vector9<Scalar> q, qd, qdd;        ///< floating-base coordinates (base x, z, pitch, joints)
  Vector6<Scalar> tau;               ///< joint torques, joint_names order [N·m]
  std::array<FootReaction<Scalar>, 2> feet;  ///< indexed by Side
  SupportPolygon<Scalar> polygon;    ///< hull of the contact points
  Vector2<Scalar> line_tangent{Vector2<Scalar>::Zero()};  ///< unit vector along the polygon line
  ZmpPoint<Scalar> zmp;              ///< eq. (30), from the links' motion
  ZmpPoint<Scalar> zmp_from_reaction;///< centre of pressure of the ground reaction forces
  Scalar margin{0};                  ///< zmp_margin: signed distance of `zmp` to the polygon's nearer end [m]
  bool in_margin_window = false;     ///< counts toward the walk's stability margin (stability.hpp)
  Scalar friction_ratio{0};          ///< |tangential| / normal of the total ground reaction
  Vector9<Scalar> eom_residual;      ///< H q̈ + C q̇ + G − Sᵀτ − Σ Jᵀλ: zero up to rounding
  Vector2<Scalar> total_reaction{Vector2<Scalar>::Zero()};  ///< Σ ground forces [N]

  const FootReaction<Scalar>& foot(Side side) const noexcept { return feet[static_cast<std::size_t>(side)]; }
  FootReaction<Scalar>& foot(Side side) noexcept { return feet[static_cast<std::size_t>(side)]; }
};

/// The walk of a robot and a gait: built once (the plan and the dynamics parameters), then
/// evaluated at any time without allocation. With zmp_mode: fixed the torso profile is the fixed
/// ZMP pass's (fixed_zmp.hpp, which make_walk in walk.hpp applies); until it is set the torso
/// holds the design's constant pitch.
template <class Scalar>
class WalkEvaluator {
 public:
  /// Throws biped7::Error for invalid parameters. Whether every sample can be evaluated is found
  /// sample by sample (evaluate), or over the whole plan by feasibility.hpp.
  WalkEvaluator(const Model& model, const GaitParams& params)
      : WalkEvaluator(model, params, HipDesign<Scalar>::of(params)) {}

  /// As above, with the hip variables (x_ed, x_sd, H_min, H_max, torso pitch) from `design`:
  /// with automatic-differentiation scalars seeded there, every output of evaluate() carries
  /// its derivatives with respect to them (optimize.hpp's gradients).
  WalkEvaluator(const Model& model, const GaitParams& params, const HipDesign<Scalar>& design)
      : model_(model),
        params_(params),
        plan_(model, params, design),
        dynamics_(FloatingBaseParameters<Scalar>::from_model(model, params.gravity)) {}

  /// Sets the torso pitch profile found by the fixed ZMP pass, and its report.
  void set_torso(const TorsoBalance& balance) {
    plan_.set_torso_pitch(balance.pitch);
    torso_balance_ = balance.report;
  }
  /// Adds the balanced hip's offset to the hip's horizontal motion, and keeps its report.
  void set_hip(const HipBalance& balance) {
    plan_.set_hip_offset(balance.offset);
    hip_balance_ = balance.report;
  }
  /// The balanced hip's report, once set_hip was called.
  const std::optional<HipBalanceReport>& hip_balance() const noexcept { return hip_balance_; }
  /// The fixed ZMP's report, once set_torso was called.
  const std::optional<TorsoBalanceReport>& torso_balance() const noexcept { return torso_balance_; }

  const Model& model() const noexcept { return model_; }
  const GaitParams& params() const noexcept { return params_; }
  const GaitPlan<Scalar>& plan() const noexcept { return plan_; }
  const FloatingBaseParameters<Scalar>& dynamics() const noexcept { return dynamics_; }

  /// Evaluates the walk at time `t` [s] up to stage `last` into `out`; returns the failure
  /// record (failed() false when the sample was evaluated). No allocation, never throws.
  WalkFailure evaluate(const Scalar& t, WalkSample<Scalar>& out, WalkStage last = WalkStage::dynamics) const noexcept;

  /// The heel strike that begins step `step` (1 … step_count()), at t_start + step · T_c: the foot
  /// that swung in step − 1 lands on its heel while the other stays flat.
  bool impact(int step, ImpactReport<Scalar>& out) const noexcept;

 private:
  // Single support on a flat foot: the unique wrench of the held-foot dynamics. The base rows
  // of H q̈ + C q̇ + G = Sᵀτ + J_soleᵀ (f_x, f_z) + J_pitchᵀ n_y carry no torque, and their
  // Jacobian block is unit lower triangular (∂sole/∂(x, z) = I, ∂pitch/∂pitch = 1): solve down.
  void single_support(Side stance, const FootKinematics<Scalar>& fk, const Vector9<Scalar>& demand,
                      WalkSample<Scalar>& out, Vector9<Scalar>& ground) const noexcept;

  // Double support (and any other contact set): the distribution rule of the file comment.
  void distribute(const FootKinematics<Scalar> (&feet)[2], const Vector9<Scalar>& demand, WalkSample<Scalar>& out,
                  Vector9<Scalar>& ground) const noexcept;

  // ground += Jᵀ λ for a foot held by the ground: force `force` at its sole point and moment n_y
  // about +y (the flat-foot constraint rows of dynamics.hpp: sole x, z and the foot pitch).
  static void add_foot_force(Side side, const Vector2<Scalar>& force, const Scalar& n_y,
                             const FootKinematics<Scalar>& fk, Vector9<Scalar>& ground) noexcept {
    ground.noalias() += fk.jacobian.template middleRows<2>(2 * static_cast<int>(FootPoint::sole)).transpose() * force;
    // The foot pitch is base pitch + hip + knee + ankle of that leg.
    ground(2) += n_y;
    ground.template segment<3>(first_joint_coordinate(side)).array() += n_y;
  }

  Model model_;
  GaitParams params_;
  GaitPlan<Scalar> plan_;
  FloatingBaseParameters<Scalar> dynamics_;
  std::optional<TorsoBalanceReport> torso_balance_;
  std::optional<HipBalanceReport> hip_balance_;
};

template <class Scalar>
WalkFailure WalkEvaluator<Scalar>::evaluate(const Scalar& t, WalkSample<Scalar>& out, WalkStage last) const noexcept {
  plan_.evaluate(t, out.plan);
  const auto failure = [&](WalkStatus what, Side side, const Scalar& amount) noexcept {
    WalkFailure f;
    f.what = what;
    f.time = scalar_value(out.plan.time);
    f.step = out.plan.step;
    f.phase = out.plan.phase;
    f.side = side;
    f.amount = scalar_value(amount);
    return f;
  };
  if (solve_ik(model_, out.plan, out.joints) != IkStatus::ok) {
    const LegIk<Scalar>& leg = out.joints.legs[0].status != IkStatus::ok ? out.joints.legs[0] : out.joints.legs[1];
    WalkFailure f = failure(WalkStatus::ik_failed, leg.side,
                            leg.status == IkStatus::too_close ? Scalar(leg.reach - leg.distance)
                                                              : Scalar(leg.distance - leg.reach));
    f.ik = leg.status;
    f.distance = scalar_value(leg.distance);
    f.reach = scalar_value(leg.reach);
    return f;
  }
  // The validated ranges keep every number finite; these checks are the backstop that turns a
  // result beyond double precision into a failure record rather than nan in a CSV.
  const auto not_finite = [&](const char* quantity) noexcept {
    WalkFailure f = failure(WalkStatus::not_finite, out.plan.support, Scalar(0));
    f.quantity = quantity;
    return f;
  };
  if (!all_finite(out.joints.q) || !all_finite(out.joints.qd) || !all_finite(out.joints.qdd))
    return not_finite("the joint motion (q_*, qd_*, qdd_*)");
  if (last == WalkStage::reach) {
    // The soles' corners from the planned foot poses (what the IK reached, to 1e-12 m): the
    // feasibility pass's check without the links' motion.
    for (Side side : {Side::left, Side::right}) {
      const FootState<Scalar>& foot = out.plan.foot(side);
      const Leg& leg = model_.leg(side);
      const Vector2<Scalar> heel = foot.ankle + rotate_pitch(foot.pitch_cos, foot.pitch_sin, leg.heel);
      const Vector2<Scalar> toe = foot.ankle + rotate_pitch(foot.pitch_cos, foot.pitch_sin, leg.toe);
      const Scalar least = plan_.terrain().clearance(heel, toe);
      if (least < -Scalar(ground_tolerance)) return failure(WalkStatus::foot_below_ground, side, Scalar(-least));
    }
    return {};
  }
  // The links' motion, reusing the IK's sines and cosines of the thigh and shank pitches.
  forward_kinematics(model_, out.plan, out.joints, out.kinematics);
  // Each sole's gaps above the ground, at its heel and toe from the kinematics (the IK's
  // 1e-12 m from the plan's): one terrain query for the check and for the contacts.
  SolesGaps<Scalar> gaps;
  for (Side side : {Side::left, Side::right}) {
    const auto s = static_cast<std::size_t>(side);
    gaps[s] = plan_.terrain().sole_gaps(out.kinematics.heel[s], out.kinematics.toe[s]);
    if (gaps[s].least < -Scalar(ground_tolerance))
      return failure(WalkStatus::foot_below_ground, side, Scalar(-gaps[s].least));
  }
  if (last == WalkStage::kinematics) return {};
  const BaseState<Scalar>& b = out.plan.base;
  out.q << b.position.x(), b.position.y(), b.pitch, out.joints.q;
  out.qd << b.velocity.x(), b.velocity.y(), b.pitch_d, out.joints.qd;
  out.qdd << b.acceleration.x(), b.acceleration.y(), b.pitch_dd, out.joints.qdd;
  if (!find_contacts(out.plan, out.kinematics, gaps, out.feet, out.polygon, out.line_tangent)) {
    const Side loaded = out.plan.phase == Phase::single_support ? out.plan.support
                        : gaps[0].least < gaps[1].least      ? Side::left
                                                             : Side::right;
    return failure(WalkStatus::no_contact, loaded, gaps[static_cast<std::size_t>(loaded)].least);
  }
  if (last == WalkStage::contacts) return {};

  // The ZMP of eq. (30) on the polygon line, from the links' motion alone.
  if (!zmp_from_links(model_, link_accelerations(out.kinematics), Scalar(params_.gravity), out.polygon.rear, out.line_tangent, out.zmp))
    return std::isfinite(scalar_value(out.zmp.normal_force))
               ? failure(WalkStatus::no_ground_reaction, out.plan.support, out.zmp.normal_force)
               : not_finite("the ZMP's normal ground reaction");
  if (!all_finite(out.zmp.point)) return not_finite("the ZMP (zmp_x, zmp_z)");
  out.margin = stability_margin(out.polygon, out.zmp.point);
  out.in_margin_window = counts_toward_stability_margin(params_, plan_.breakpoints(), out.plan);
  if (last == WalkStage::zmp) return {};

  // b = H q̈ + C q̇ + G, the generalized force the ground and the motors must supply, and both
  // feet's contact kinematics, in one generated call that never forms H.
  Vector9<Scalar> demand;
  FootKinematics<Scalar> feet[2];
  // The link pitches' cosines and sines from the kinematics (the IK's and the plan's), in
  // LinkId order as the generated code takes them.
  Scalar cos_th[link_count], sin_th[link_count];
  for (std::size_t i = 0; i < link_count; ++i) {
    cos_th[i] = out.kinematics.links[i].cos_pitch;
    sin_th[i] = out.kinematics.links[i].sin_pitch;
  }
  generalized_forces_and_feet(dynamics_, out.q, out.qd, out.qdd, cos_th, sin_th, demand, feet);

  const int touching = int(out.feet[0].in_contact) + int(out.feet[1].in_contact);
  const Side stance = out.feet[0].in_contact ? Side::left : Side::right;
  Vector9<Scalar> ground = Vector9<Scalar>::Zero();  // Σ Jᵀλ
  if (touching == 1 && out.foot(stance).heel_down && out.foot(stance).toe_down) {
    single_support(stance, feet[static_cast<std::size_t>(stance)], demand, out, ground);
  } else {
    distribute(feet, demand, out, ground);
  }
  out.tau = demand.template tail<6>() - ground.template tail<6>();
  out.eom_residual = demand - ground;
  out.eom_residual.template tail<6>() -= out.tau;

  // The ZMP again, now from the ground reaction forces.
  Vector2<Scalar> forces[2], points[2];
  int n = 0;
  out.total_reaction.setZero();
  for (std::size_t s = 0; s < 2; ++s)
    if (out.feet[s].in_contact) {
      forces[n] = out.feet[s].force;
      points[n] = out.feet[s].cop;
      out.total_reaction += forces[n];
      ++n;
    }
  zmp_from_contact_forces(forces, points, n, out.polygon.rear, out.line_tangent, out.zmp_from_reaction);
  const Vector2<Scalar> normal(-out.line_tangent.y(), out.line_tangent.x());
  const Scalar rn = out.total_reaction.dot(normal);
  using std::abs;
  out.friction_ratio = rn > Scalar(0) ? abs(out.total_reaction.dot(out.line_tangent)) / rn : Scalar(0);
  if (!all_finite(out.tau)) return not_finite("the joint torques (tau_*)");
  if (!all_finite(out.total_reaction) || !all_finite(out.zmp_from_reaction.point)) return not_finite("the ground reactions (grf_*, cop_*)");
  return {};
}

template <class Scalar>
bool WalkEvaluator<Scalar>::impact(int step, ImpactReport<Scalar>& out) const noexcept {
  const Scalar t = plan_.breakpoints().step_begin(step);
  WalkSample<Scalar> s;
  if (evaluate(t, s).failed()) return false;
  const Side striking = plan_.breakpoints().swings[static_cast<std::size_t>(step - 1)].side;
  const Vector2<Scalar> n(-s.line_tangent.y(), s.line_tangent.x());
  const bool ok = heel_strike(dynamics_, other(striking), s.q, s.qd, n, out);
  out.time = t;
  out.step = step;
  return ok;
}

template <class Scalar>
void WalkEvaluator<Scalar>::single_support(Side stance, const FootKinematics<Scalar>& fk, const Vector9<Scalar>& demand,
                    WalkSample<Scalar>& out, Vector9<Scalar>& ground) const noexcept {
  FootReaction<Scalar>& f = out.foot(stance);
  f.force = Vector2<Scalar>(demand(0), demand(1));
  const Scalar n_y = demand(2) - fk.jacobian(4, 2) * f.force.x() - fk.jacobian(5, 2) * f.force.y();
  // Centre of pressure: where the wrench (force at the sole point plus moment n_y) has no
  // moment, on the sole line.
  const Vector2<Scalar>& sole = out.kinematics.sole[static_cast<std::size_t>(stance)];
  const Scalar moment = n_y + sole.y() * f.force.x() - sole.x() * f.force.y();
  ZmpPoint<Scalar> cop;
  f.cop = zero_moment_point_on_line(f.force, moment, out.polygon.rear, out.line_tangent, cop) ? cop.point : sole;
  add_foot_force(stance, f.force, n_y, fk, ground);
}

template <class Scalar>
void WalkEvaluator<Scalar>::distribute(const FootKinematics<Scalar> (&feet)[2], const Vector9<Scalar>& demand, WalkSample<Scalar>& out,
                Vector9<Scalar>& ground) const noexcept {
  // The total ground reaction R = Σ m (a − g⃗): the base x, z rows of H q̈ + C q̇ + G. It acts
  // along the line through the ZMP Z; c(P) = ((P − Z) × R)_y, R's moment about Z when placed at
  // P, is positive behind that line and negative ahead of it (R pointing up).
  const Vector2<Scalar> total(demand(0), demand(1));
  const Vector2<Scalar>& zmp = out.zmp.point;
  const auto moment_about_zmp = [&](const Vector2<Scalar>& p) {
    return (p.y() - zmp.y()) * total.x() - (p.x() - zmp.x()) * total.y();
  };
  // Rear and front foot by their contact intervals; the rear foot is always in contact (with
  // one foot down, it is that foot).
  const bool left_rear = !out.feet[1].in_contact ||
                         (out.feet[0].in_contact && out.feet[0].rear <= out.feet[1].rear);
  const Side rear = left_rear ? Side::left : Side::right;
  const Side front = other(rear);
  FootReaction<Scalar>& r = out.foot(rear);
  FootReaction<Scalar>& f = out.foot(front);
  const auto contact_point = [&](Side side, bool front_most) {
    const FootReaction<Scalar>& foot = out.foot(side);
    const auto k = static_cast<std::size_t>(side);
    return (front_most ? foot.toe_down : !foot.heel_down) ? out.kinematics.toe[k] : out.kinematics.heel[k];
  };
  // Where a foot that carries all of R has its centre of pressure: on its own ground, where R's
  // line of action meets it (a flat foot's heel–toe line; the feet can stand on different
  // planes, so this is not the polygon line). A foot on one point has it there when the ZMP is
  // at that point, and off it, at the ZMP, when the ZMP has left the polygon.
  const auto on_own_ground = [&](Side side) -> Vector2<Scalar> {
    const FootReaction<Scalar>& foot = out.foot(side);
    if (!(foot.heel_down && foot.toe_down)) return zmp;
    const auto k = static_cast<std::size_t>(side);
    const Vector2<Scalar> d = out.kinematics.toe[k] - out.kinematics.heel[k];
    ZmpPoint<Scalar> cop;
    const Scalar moment_origin = zmp.y() * total.x() - zmp.x() * total.y();
    return zero_moment_point_on_line(total, moment_origin, out.kinematics.heel[k], Vector2<Scalar>(d / d.norm()), cop)
               ? cop.point
               : zmp;
  };
  Scalar w_rear(1);
  if (!f.in_contact) {
    r.cop = on_own_ground(rear);
  } else {
    // The unloaded foot's centre of pressure is where the shared case leaves it as its share
    // goes to zero: its contact nearest the other foot.
    const Vector2<Scalar> rear_point = contact_point(rear, true), front_point = contact_point(front, false);
    const Scalar c_rear = moment_about_zmp(rear_point), c_front = moment_about_zmp(front_point);
    if (!(c_rear > Scalar(0))) {  // R's line meets the ground at or behind the rear foot's front contact
      r.cop = on_own_ground(rear);
      f.cop = front_point;
    } else if (!(c_front < Scalar(0))) {  // at or ahead of the front foot's rear contact
      w_rear = Scalar(0);
      r.cop = rear_point;
      f.cop = on_own_ground(front);
    } else {
      // Between the feet: parallel forces w R at the rear contact and (1 − w) R at the front one
      // with no moment about Z, w c_rear + (1 − w) c_front = 0. On one line this is the lever
      // rule along it; across a riser it keeps each centre of pressure at its own contact.
      w_rear = c_front / (c_front - c_rear);
      r.cop = rear_point;
      f.cop = front_point;
    }
  }
  r.force = w_rear * total;
  f.force = (Scalar(1) - w_rear) * total;
  // Each foot is held by the ground (docs/conventions.md): its force at its centre of pressure is
  // the force at its sole point plus the moment n_y that puts it there. For a foot turning on
  // its heel or toe with the ZMP inside the polygon that centre is the pivot itself; with the
  // ZMP outside, the foot carrying R has its centre of pressure off its contact:
  // the moment that a held foot must then supply is exactly what the negative margin reports.
  for (Side side : {rear, front}) {
    FootReaction<Scalar>& foot = out.foot(side);
    if (!foot.in_contact) continue;
    const auto k = static_cast<std::size_t>(side);
    const Vector2<Scalar> arm = foot.cop - out.kinematics.sole[k];
    const Scalar n_y = arm.y() * foot.force.x() - arm.x() * foot.force.y();
    add_foot_force(side, foot.force, n_y, feet[k], ground);
  }
}


// The double-precision walk is compiled once, in the library (src/walk/walk_evaluator.cpp); other scalar
// types (automatic differentiation) instantiate the definitions above.
extern template class WalkEvaluator<double>;

}  // namespace biped7
