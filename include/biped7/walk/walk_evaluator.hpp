#pragma once
/// \file walk_evaluator.hpp
/// The whole walk, sample by sample: the planned motion (trajectory.hpp), both legs' IK
/// (ik.hpp), the links' motion (kinematics.hpp), the ground reactions and joint torques from the
/// floating-base dynamics (dynamics.hpp), the ZMP two ways (zmp.hpp) and the stability margin
/// (support_polygon.hpp); and the heel-strike impact of every step (impact.hpp).
///
/// Contacts: a foot touches the ground at those of its heel and toe that lie on the terrain
/// (within 1e-7 m), so a flat foot contacts along heel–toe and a foot turning about its toe or
/// heel at that one point. The support polygon is the hull of all contact points; the ZMP lies
/// on its line (the ground surface, or on stairs the line through the two feet's contacts).
///
/// Torques are those of the gait as planned with the feet held by the ground (CONVENTIONS.md):
/// - single support: the stance foot's ground wrench (f_x, f_z, n_y) and the six torques are the
///   unique solution of H q̈ + C q̇ + G = Sᵀτ + J_stanceᵀ λ;
/// - double support (more unknowns than equations), the **distribution rule**: the total ground
///   reaction R and its ZMP follow from the whole robot's motion (Newton–Euler, eq. (30)); each
///   foot carries a force parallel to R, so that it needs no more friction than the robot as a
///   whole (the ratio |R_t|/R_n, reported); the foot whose contact interval holds the ZMP carries
///   all of R at the ZMP; with the ZMP between the feet, R is shared by the lever rule between
///   the rear foot's front contact and the front foot's rear contact (w_rear = (s_front − s) /
///   (s_front − s_rear)), which keeps both forces pushing (unilateral) exactly while the ZMP is
///   inside the polygon. With the ZMP outside it, the foot nearer the ZMP carries all of R at the
///   ZMP, as a foot held by the ground would: its centre of pressure then lies off its contact,
///   which is what the negative margin reports. The six torques then follow from the joint rows;
///   the base rows hold by construction, and their residual is returned so that tests can check
///   it.
///
/// Per-sample work is noexcept, allocates nothing and reports failure through WalkStatus.

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "biped7/dynamics/dynamics.hpp"
#include "biped7/core/error.hpp"
#include "biped7/model/gait_params.hpp"
#include "biped7/motion/ik.hpp"
#include "biped7/dynamics/impact.hpp"
#include "biped7/motion/kinematics.hpp"
#include "biped7/model/model.hpp"
#include "biped7/walk/support_polygon.hpp"
#include "biped7/motion/gait_plan.hpp"
#include "biped7/walk/zmp.hpp"

namespace biped7 {

/// Outcome of evaluating one sample of the walk.
enum class WalkStatus : int {
  ok = 0,
  ik_failed = 1,           ///< a leg cannot reach (see WalkSample::joints.legs)
  no_contact = 2,          ///< neither foot touches the ground
  no_ground_reaction = 3,  ///< the ground would have to pull the robot down (no ZMP exists)
  foot_below_ground = 4,   ///< a foot would cut into the ground (more than ground_tolerance)
};

/// How the ground holds one foot at one sample.
template <class Scalar>
struct FootReaction {
  bool in_contact = false;
  bool heel_down = false;   ///< the heel touches the ground
  bool toe_down = false;    ///< the toe touches the ground
  Scalar rear{0}, front{0}; ///< the foot's contact interval along the polygon line [m]
  Vector2<Scalar> force{Vector2<Scalar>::Zero()};  ///< ground force on the foot, world [N]
  Vector2<Scalar> cop{Vector2<Scalar>::Zero()};    ///< its centre of pressure, world [m]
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
  Scalar margin{0};                  ///< signed stability margin of `zmp` [m]
  Scalar friction_ratio{0};          ///< |tangential| / normal of the total ground reaction
  Vector9<Scalar> eom_residual;      ///< H q̈ + C q̇ + G − Sᵀτ − Σ Jᵀλ: zero up to rounding
  Vector2<Scalar> total_reaction{Vector2<Scalar>::Zero()};  ///< Σ ground forces [N]

  const FootReaction<Scalar>& foot(Side side) const noexcept { return feet[static_cast<std::size_t>(side)]; }
  FootReaction<Scalar>& foot(Side side) noexcept { return feet[static_cast<std::size_t>(side)]; }
};

/// The walk of a robot and a gait: built once (the plan, with its feasibility check, and the
/// dynamics parameters), then evaluated at any time without allocation.
template <class Scalar>
class WalkEvaluator {
 public:
  /// Throws biped7::Error for invalid parameters. The plan's feasibility (every pose within
  /// reach, no foot below the ground) is checked by evaluate() sample by sample, which does the
  /// IK anyway, rather than by a second pass over the plan (GaitPlan's checked constructor):
  /// run_walk turns the first failure into the checked plan's InfeasibleError, which names the
  /// parameter to blame.
  WalkEvaluator(const Model& model, const GaitParams& params)
      : model_(model),
        params_(params),
        plan_(GaitPlan<Scalar>::unchecked(model, params)),
        dynamics_(FloatingBaseParameters<Scalar>::from_model(model, params.gravity)) {}

  /// As above, with the hip variables (x_ed, x_sd, H_min, H_max, torso pitch) from `design`:
  /// with automatic-differentiation scalars seeded there, every output of evaluate() carries
  /// its derivatives with respect to them (optimize.hpp's gradients).
  WalkEvaluator(const Model& model, const GaitParams& params, const HipDesign<Scalar>& design)
      : model_(model),
        params_(params),
        plan_(GaitPlan<Scalar>::unchecked(model, params, design)),
        dynamics_(FloatingBaseParameters<Scalar>::from_model(model, params.gravity)) {}

  const Model& model() const noexcept { return model_; }
  const GaitParams& params() const noexcept { return params_; }
  const GaitPlan<Scalar>& plan() const noexcept { return plan_; }
  const FloatingBaseParameters<Scalar>& dynamics() const noexcept { return dynamics_; }

  /// Evaluates the walk at time `t` [s]. No allocation, never throws.
  WalkStatus evaluate(const Scalar& t, WalkSample<Scalar>& out) const noexcept;

  /// The heel strike that begins step `step` (1 … step_count()), at t_start + step · T_c: the foot
  /// that swung in step − 1 lands on its heel while the other stays flat.
  bool impact(int step, ImpactReport<Scalar>& out) const noexcept;

 private:
  // Which of each foot's heel and toe touch the terrain (by the soles' gaps, indexed by
  // Side); the polygon and its line.
  bool find_contacts(const typename Terrain<Scalar>::SoleGaps (&gaps)[2], WalkSample<Scalar>& out) const noexcept;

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
    ground.noalias() += fk.jacobian.template middleRows<2>(4).transpose() * force;
    // The foot pitch is base pitch + hip + knee + ankle of that leg.
    ground(2) += n_y;
    ground.template segment<3>(3 + 3 * static_cast<Eigen::Index>(side)).array() += n_y;
  }

  Model model_;
  GaitParams params_;
  GaitPlan<Scalar> plan_;
  FloatingBaseParameters<Scalar> dynamics_;
};

template <class Scalar>
WalkStatus WalkEvaluator<Scalar>::evaluate(const Scalar& t, WalkSample<Scalar>& out) const noexcept {
  plan_.evaluate(t, out.plan);
  if (solve_ik(model_, out.plan, out.joints) != IkStatus::ok) return WalkStatus::ik_failed;
  // The links' motion, reusing the IK's sines and cosines of the thigh and shank pitches.
  forward_kinematics(model_, out.plan, out.joints, out.kinematics);
  // Each sole's gaps above the ground, at its heel and toe from the kinematics (the IK's
  // 1e-12 m from the plan's): one terrain query for the check and for the contacts.
  typename Terrain<Scalar>::SoleGaps gaps[2];
  for (Side side : {Side::left, Side::right}) {
    const auto s = static_cast<std::size_t>(side);
    gaps[s] = plan_.terrain().sole_gaps(out.kinematics.heel[s], out.kinematics.toe[s]);
    if (gaps[s].least < -Scalar(ground_tolerance)) return WalkStatus::foot_below_ground;
  }
  const BaseState<Scalar>& b = out.plan.base;
  out.q << b.position.x(), b.position.y(), b.pitch, out.joints.q;
  out.qd << b.velocity.x(), b.velocity.y(), b.pitch_d, out.joints.qd;
  out.qdd << b.acceleration.x(), b.acceleration.y(), b.pitch_dd, out.joints.qdd;
  if (!find_contacts(gaps, out)) return WalkStatus::no_contact;

  // The ZMP of eq. (30) on the polygon line, from the links' motion alone.
  LinkAccelerations<Scalar> links;
  for (std::size_t i = 0; i < link_count; ++i) {
    links.com[i] = out.kinematics.links[i].com;
    links.com_acc[i] = out.kinematics.links[i].com_acceleration;
    links.angular_acc[i] = out.kinematics.links[i].alpha;
  }
  if (!zmp_from_links(model_, links, Scalar(params_.gravity), out.polygon.rear, out.line_tangent, out.zmp))
    return WalkStatus::no_ground_reaction;
  out.margin = stability_margin(out.polygon, out.zmp.point);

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
  return WalkStatus::ok;
}

template <class Scalar>
bool WalkEvaluator<Scalar>::impact(int step, ImpactReport<Scalar>& out) const noexcept {
  const Scalar t = plan_.breakpoints().step_begin(step);
  WalkSample<Scalar> s;
  if (evaluate(t, s) != WalkStatus::ok) return false;
  const Side striking = plan_.breakpoints().swings[static_cast<std::size_t>(step - 1)].side;
  const Vector2<Scalar> n(-s.line_tangent.y(), s.line_tangent.x());
  const bool ok = heel_strike(dynamics_, other(striking), s.q, s.qd, n, out);
  out.time = t;
  out.step = step;
  return ok;
}

template <class Scalar>
bool WalkEvaluator<Scalar>::find_contacts(const typename Terrain<Scalar>::SoleGaps (&gaps)[2],
                                          WalkSample<Scalar>& out) const noexcept {
  using std::abs;
  constexpr double tolerance = 1e-7;  // [m]: far above the IK's 1e-12, far below any lift
  Vector2<Scalar> points[4];
  int n = 0;
  for (Side side : {Side::left, Side::right}) {
    const auto s = static_cast<std::size_t>(side);
    FootReaction<Scalar>& f = out.feet[s];
    f = FootReaction<Scalar>{};
    // In single support only the stance foot bears load, also at the lift-off instant itself,
    // where the rear toe still touches the ground with zero force.
    if (!out.plan.foot(side).on_ground) continue;
    if (out.plan.phase == Phase::single_support && side != out.plan.support) continue;
    const Vector2<Scalar>& heel = out.kinematics.heel[s];
    const Vector2<Scalar>& toe = out.kinematics.toe[s];
    f.heel_down = abs(gaps[s].heel) < Scalar(tolerance);
    f.toe_down = abs(gaps[s].toe) < Scalar(tolerance);
    f.in_contact = f.heel_down || f.toe_down;
    if (f.heel_down) points[n++] = heel;
    if (f.toe_down) points[n++] = toe;
  }
  if (n == 0) return false;
  out.polygon = hull_along(points, n, Vector2<Scalar>(Scalar(1), Scalar(0)));
  const Vector2<Scalar> d = out.polygon.front - out.polygon.rear;
  const Scalar length = d.norm();
  out.line_tangent = length > Scalar(0) ? Vector2<Scalar>(d / length) : Vector2<Scalar>(Scalar(1), Scalar(0));
  for (Side side : {Side::left, Side::right}) {
    const auto s = static_cast<std::size_t>(side);
    FootReaction<Scalar>& f = out.feet[s];
    if (!f.in_contact) continue;
    const Scalar heel = along_polygon(out.polygon, out.kinematics.heel[s]);
    const Scalar toe = along_polygon(out.polygon, out.kinematics.toe[s]);
    f.rear = f.heel_down ? heel : toe;
    f.front = f.toe_down ? toe : heel;
  }
  return true;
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
  // The total ground reaction R = Σ m (a − g⃗): the base x, z rows of H q̈ + C q̇ + G.
  const Vector2<Scalar> total(demand(0), demand(1));
  const Scalar s = along_polygon(out.polygon, out.zmp.point);
  // Rear and front foot by their contact intervals.
  const bool left_rear = !out.feet[1].in_contact ||
                         (out.feet[0].in_contact && out.feet[0].rear <= out.feet[1].rear);
  const Side rear = left_rear ? Side::left : Side::right;
  const Side front = other(rear);
  FootReaction<Scalar>& r = out.foot(rear);
  FootReaction<Scalar>& f = out.foot(front);
  Scalar w_rear(1), rear_at = s, front_at = s;
  if (!f.in_contact) {
    w_rear = Scalar(1);
  } else if (!r.in_contact) {
    w_rear = Scalar(0);
  } else if (s <= r.front) {
    w_rear = Scalar(1);
  } else if (s >= f.rear) {
    w_rear = Scalar(0);
  } else {
    w_rear = (f.rear - s) / (f.rear - r.front);
    rear_at = r.front;
    front_at = f.rear;
  }
  const Vector2<Scalar> origin = out.polygon.rear;
  r.force = w_rear * total;
  f.force = (Scalar(1) - w_rear) * total;
  r.cop = origin + rear_at * out.line_tangent;
  f.cop = origin + front_at * out.line_tangent;
  // Each foot is held by the ground (CONVENTIONS.md): its force at its centre of pressure is
  // the force at its sole point plus the moment n_y that puts it there. For a foot turning on
  // its heel or toe with the ZMP inside the polygon that centre is the pivot itself; with the
  // ZMP outside, the foot carrying R has its centre of pressure off its contact (at the ZMP):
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

/// What a whole walk comes to (the CLI prints it on standard error).
struct WalkSummary {
  int steps = 0;                 ///< number of steps
  double duration = 0;           ///< [s]
  std::size_t samples = 0;       ///< rows evaluated
  double min_margin = 1e300;     ///< smallest stability margin [m] ...
  double min_margin_time = 0;    ///< ... at this time [s] ...
  int min_margin_step = 0;       ///< ... in this step ...
  Phase min_margin_phase = Phase::double_support;  ///< ... and phase
  std::array<double, joint_count> peak_tau{};       ///< largest |τ| per joint [N·m]
  std::array<double, joint_count> peak_tau_time{};  ///< when [s]
  std::array<double, joint_count> rms_tau{};        ///< root mean square τ per joint over the samples [N·m]
  double peak_friction_ratio = 0;                   ///< largest |R_t| / R_n
  double max_eom_residual = 0;                      ///< largest |EOM residual| [N or N·m]
  std::vector<ImpactReport<double>> impacts;        ///< one per heel strike
  double impact_energy_lost = 0;                    ///< Σ energy lost [J]

  /// Peak |knee torque| over both legs [N·m].
  double peak_knee_torque() const noexcept {
    return peak_tau[1] > peak_tau[4] ? peak_tau[1] : peak_tau[4];
  }
};

/// The output times of a walk: 0, sample_period, 2 sample_period, … and its end.
struct WalkTimes {
  double period = 0;      ///< [s]
  double end = 0;         ///< [s]
  std::size_t count = 0;  ///< number of samples

  explicit WalkTimes(const WalkEvaluator<double>& walk)
      : period(walk.params().sample_period), end(walk.plan().duration()) {
    const auto whole = static_cast<std::size_t>(std::floor(end / period + 1e-9));
    // the end is a sample of its own unless the last period lands on it
    count = whole + (end - static_cast<double>(whole) * period <= 1e-9 * period ? 1 : 2);
  }
  /// Time of sample i [s].
  double at(std::size_t i) const noexcept {
    const double t = static_cast<double>(i) * period;
    return i + 1 == count || t > end ? end : t;
  }
};

/// Throws the InfeasibleError of a sample that could not be evaluated: the checked plan's, which
/// names the parameter to blame and the legs' reach, or else one naming the time and the leg.
[[noreturn]] void throw_walk_failure(const WalkEvaluator<double>& walk, WalkStatus status, double t,
                                            const WalkSample<double>& sample);

/// Adds one sample to a summary (rms_tau holds sums of squares until finish_summary).
void accumulate(WalkSummary& summary, const WalkSample<double>& sample) noexcept;

/// Merges the summary of a later stretch of samples into `summary` (ties keep the earlier).
void merge(WalkSummary& summary, const WalkSummary& later) noexcept;

/// Completes a summary: the RMS torques, the walk's steps and duration, and its heel strikes.
void finish_summary(const WalkEvaluator<double>& walk, WalkSummary& summary);

/// Evaluates samples [begin, end) of the walk, calling `sink(const WalkSample<double>&)` for each
/// in time order, and returns their (unfinished) summary. Throws InfeasibleError on a sample that
/// cannot be evaluated.
template <class Sink>
WalkSummary run_walk_samples(const WalkEvaluator<double>& walk, const WalkTimes& times, std::size_t begin,
                             std::size_t end, Sink&& sink) {
  WalkSummary summary;
  WalkSample<double> sample;
  for (std::size_t i = begin; i < end; ++i) {
    const double t = times.at(i);
    const WalkStatus status = walk.evaluate(t, sample);
    if (status != WalkStatus::ok) throw_walk_failure(walk, status, t, sample);
    accumulate(summary, sample);
    sink(static_cast<const WalkSample<double>&>(sample));
  }
  return summary;
}

/// Evaluates the whole walk at its output times (every sample_period, and its end) and calls
/// `sink(const WalkSample<double>&)` for each, in time order; returns the summary. The
/// optimizer calls it with a sink that does nothing, the CLI streams the CSV (walk_csv.hpp).
/// Throws biped7::InfeasibleError naming the time and the leg if a sample cannot be evaluated.
template <class Sink>
WalkSummary run_walk(const WalkEvaluator<double>& walk, Sink&& sink) {
  const WalkTimes times(walk);
  WalkSummary summary = run_walk_samples(walk, times, 0, times.count, std::forward<Sink>(sink));
  finish_summary(walk, summary);
  return summary;
}

}  // namespace biped7
