#pragma once
/// \file ik.hpp
/// Inverse kinematics of the legs (chapter eqs. (14)-(15)): given the hip (base) and each
/// ankle, find the thigh and shank pitches. The chapter solves the two-link equations
///   l_1 cos(π − θ_1) + l_2 cos(π − θ_2) = a,  l_1 sin(π − θ_1) + l_2 sin(π − θ_2) = b   (14)
/// (and eq. (15) for the swing leg with c, d) with Matlab's fsolve; here the same equations,
/// written for the URDF's link vectors in world coordinates,
///   R(φ_thigh) k + R(φ_shank) a_v = p_ankle − p_hip,
/// are solved by Newton's method started from the closed-form two-link solution on the
/// knee-forward branch (knee angle > 0), to a residual of 1e-12 m. φ are absolute world pitches
/// (the chapter's θ_1, θ_2 up to its angle origin π/2 and sign), k is the knee origin in the
/// thigh frame and a_v the ankle origin in the shank frame.
///
/// Joint rates follow from the leg Jacobian J = [R'(φ_thigh) k, R'(φ_shank) a_v]:
/// J φ̇ = ṗ and J φ̈ = p̈ + R(φ_thigh) k φ̇_thigh² + R(φ_shank) a_v φ̇_shank² (since R'' = −R).
/// URDF joints: hip = φ_thigh − base pitch, knee = φ_shank − φ_thigh, ankle = foot pitch − φ_shank.
///
/// Per-sample functions are noexcept, allocate nothing and report failure in their result: a
/// target out of reach, one too close to the hip, or a straight (singular) knee, with the
/// time, the leg, the distance asked for and the reach.

#include <cmath>
#include <cstddef>
#include <type_traits>

#include <Eigen/Core>

#include "biped7/core/atan2_pair.hpp"
#include "biped7/motion/gait_sample.hpp"
#include "biped7/model/model.hpp"
#include "biped7/core/planar.hpp"

namespace biped7 {

/// Outcome of an IK solve.
enum class IkStatus : int {
  ok = 0,
  out_of_reach,   ///< hip-to-ankle distance longer than thigh + shank
  too_close,      ///< shorter than |thigh − shank|
  singular,       ///< within singular_tolerance of full extension: a straight knee
  not_converged,  ///< Newton did not reach the tolerance (should not happen from the closed form)
};

inline const char* to_string(IkStatus status) noexcept {
  switch (status) {
    case IkStatus::ok: return "ok";
    case IkStatus::out_of_reach: return "out of reach";
    case IkStatus::too_close: return "too close to the hip";
    case IkStatus::singular: return "singular (straight knee)";
    case IkStatus::not_converged: return "not converged";
  }
  return "?";
}

/// Settings of the leg IK.
struct IkSettings {
  double tolerance = 1e-12;            ///< Newton stops when |residual| ≤ this, in [m]
  int max_iterations = 20;
  /// A target closer than this to full extension (thigh + shank) is reported singular, in [m]:
  /// there the leg Jacobian loses rank and joint rates grow without bound.
  double singular_tolerance = 1e-6;
};

/// The IK of one leg at one instant.
template <class Scalar>
struct LegIk {
  IkStatus status = IkStatus::ok;
  Side side = Side::left;
  Scalar time{0};      ///< the sample time in [s] (for reports)
  Scalar distance{0};  ///< hip joint to ankle distance asked for in [m]
  Scalar reach{0};     ///< the leg's reach in [m]: thigh + shank (|thigh − shank| for too_close)
  int iterations = 0;  ///< Newton iterations used
  Scalar residual{0};  ///< final |residual| in [m]
  Scalar thigh_pitch{0};  ///< absolute world pitch of the thigh in [rad]
  Scalar shank_pitch{0};  ///< absolute world pitch of the shank in [rad]
  /// cos and sin of those pitches, as the solve found them (reused for the rates).
  Scalar thigh_cos{1}, thigh_sin{0}, shank_cos{1}, shank_sin{0};
};

/// Joint angles, velocities and accelerations of the six URDF joints (joint_names order), and
/// the per-leg IK reports.
template <class Scalar>
struct JointMotion {
  using Vector6 = Eigen::Matrix<Scalar, 6, 1>;
  Vector6 q{Vector6::Zero()};    ///< [rad]
  Vector6 qd{Vector6::Zero()};   ///< [rad/s]
  Vector6 qdd{Vector6::Zero()};  ///< [rad/s²]
  std::array<LegIk<Scalar>, 2> legs{};  ///< indexed by Side
  /// ok, or the status of the first leg that failed.
  IkStatus status() const noexcept {
    return legs[0].status != IkStatus::ok ? legs[0].status : legs[1].status;
  }
};

/// Solves the positions of one leg: thigh and shank pitches such that the ankle joint reaches
/// `ankle` from the hip joint at `hip` (both world (x, z) in [m]). No allocation.
template <class Scalar, class DerivedH, class DerivedA>
LegIk<Scalar> solve_leg_position(const Leg& leg, Side side, const Scalar& time,
                                 const Eigen::MatrixBase<DerivedH>& hip,
                                 const Eigen::MatrixBase<DerivedA>& ankle,
                                 const IkSettings& settings = {}) noexcept {
  using std::abs;
  using std::atan2;
  using std::cos;
  using std::sin;
  using std::sqrt;
  LegIk<Scalar> r;
  r.side = side;
  r.time = time;
  const Vector2<Scalar> k = leg.knee_origin.cast<Scalar>();
  const Vector2<Scalar> a = leg.ankle_origin.cast<Scalar>();
  // The leg's constant lengths and hang angles, computed once by the loader; recomputed here
  // for a leg whose origins were edited since (LegIkConstants::derived_from).
  LegIkConstants fresh;
  const LegIkConstants* lc = &leg.ik_constants;
  if (!lc->derived_from(leg.knee_origin, leg.ankle_origin)) {
    fresh = LegIkConstants::of(leg.knee_origin, leg.ankle_origin);
    lc = &fresh;
  }
  const Scalar l1 = Scalar(lc->thigh_length);
  const Scalar l2 = Scalar(lc->shank_length);
  // Scalars rather than Vector2 temporaries throughout: a 16-byte load of a vector just
  // written as two 8-byte halves stalls on store forwarding, which dominated this function.
  const Scalar dx = Scalar(ankle.x()) - Scalar(hip.x());
  const Scalar dz = Scalar(ankle.y()) - Scalar(hip.y());
  const Scalar dist = sqrt(dx * dx + dz * dz);
  r.distance = dist;
  r.reach = l1 + l2;
  if (dist > l1 + l2) {
    r.status = IkStatus::out_of_reach;
    return r;
  }
  if (dist < abs(l1 - l2) + Scalar(settings.singular_tolerance)) {
    r.status = IkStatus::too_close;
    r.reach = abs(l1 - l2);
    return r;
  }
  if (l1 + l2 - dist < Scalar(settings.singular_tolerance)) {
    r.status = IkStatus::singular;
    return r;
  }
  // Closed form on the effective (offset-free) link angles φ' = φ + γ, for which each link
  // vector is −l (sin φ', cos φ'): u = −d = l1 e(φ1') + l2 e(φ1' + κ), e(φ) = (sin φ, cos φ).
  // In the complex number w = z + i x, e(φ) is e^{iφ} and u = e^{iφ1'} (l1 + l2 e^{iκ}), so
  // e^{iφ1'} = (u/r) e^{−iβ} with e^{iβ} = (l1 + l2 e^{iκ})/r: sines and cosines by algebra,
  // one atan2 per angle. γ from the link vector v = R(γ)(0, −l): sin γ = −v_x/l, cos γ = −v_z/l.
  // (Divisions by the same value are multiplications by its reciprocal: fewer divides.)
  Scalar c = (dist * dist - Scalar(lc->sum_of_squares)) * Scalar(lc->inv_two_l1_l2);
  if (c > Scalar(1)) c = Scalar(1);
  if (c < Scalar(-1)) c = Scalar(-1);
  const Scalar sk = sqrt(Scalar(1) - c * c);  // sin κ ≥ 0: the knee-forward branch
  const Scalar inv_dist = Scalar(1) / dist;
  const Scalar cb = (l1 + l2 * c) * inv_dist;  // cos β
  const Scalar sb = l2 * sk * inv_dist;        // sin β
  const Scalar ux = -dx * inv_dist;
  const Scalar uz = -dz * inv_dist;
  const Scalar s1e = ux * cb - uz * sb;  // sin φ1'
  const Scalar c1e = uz * cb + ux * sb;  // cos φ1'
  const Scalar s2e = s1e * c + c1e * sk;  // sin(φ1' + κ)
  const Scalar c2e = c1e * c - s1e * sk;  // cos(φ1' + κ)
  const Scalar sg1 = Scalar(lc->thigh_sin_hang), cg1 = Scalar(lc->thigh_cos_hang);
  const Scalar sg2 = Scalar(lc->shank_sin_hang), cg2 = Scalar(lc->shank_cos_hang);
  // φ = φ' − γ.
  Scalar s1 = s1e * cg1 - c1e * sg1, c1 = c1e * cg1 + s1e * sg1;
  Scalar s2 = s2e * cg2 - c2e * sg2, c2 = c2e * cg2 + s2e * sg2;
  // φ2 − φ1 = κ + γ1 − γ2 (φ1' = φ1 + γ1, φ2' = φ1' + κ = φ2 + γ2): the knee's atan2 needs only
  // c and sin κ, so it runs beside the chain to φ1 instead of after it.
  // In double both atan2 share one SSE2 register (atan2_pair.hpp).
  Scalar phi1, knee;
  if constexpr (std::is_same_v<Scalar, double>) {
    atan2_pair(s1, c1, sk, c, phi1, knee);
  } else {
    phi1 = atan2(s1, c1);
    knee = atan2(sk, c);
  }
  Scalar phi2 = phi1 + knee + Scalar(lc->hang_difference);
  // Newton on eqs. (14)-(15): F(φ) = R(φ1) k + R(φ2) a − d, J = [R'(φ1) k, R'(φ2) a].
  for (int it = 0;; ++it) {
    const Scalar fx = k.x() * c1 + k.y() * s1 + a.x() * c2 + a.y() * s2 - dx;
    const Scalar fz = -k.x() * s1 + k.y() * c1 - a.x() * s2 + a.y() * c2 - dz;
    const Scalar squared = fx * fx + fz * fz;
    r.iterations = it;
    // Squared against squared: no square root on the path of a sample that needs no step.
    if (squared <= Scalar(settings.tolerance * settings.tolerance)) {
      r.residual = sqrt(squared);
      break;
    }
    r.residual = sqrt(squared);
    if (it >= settings.max_iterations) {
      r.status = IkStatus::not_converged;
      break;
    }
    const Scalar j00 = -k.x() * s1 + k.y() * c1, j10 = -k.x() * c1 - k.y() * s1;
    const Scalar j01 = -a.x() * s2 + a.y() * c2, j11 = -a.x() * c2 - a.y() * s2;
    const Scalar det = j00 * j11 - j01 * j10;
    phi1 -= (j11 * fx - j01 * fz) / det;
    phi2 -= (-j10 * fx + j00 * fz) / det;
    c1 = cos(phi1);
    s1 = sin(phi1);
    c2 = cos(phi2);
    s2 = sin(phi2);
  }
  r.thigh_cos = c1;
  r.thigh_sin = s1;
  r.shank_cos = c2;
  r.shank_sin = s2;
  r.thigh_pitch = phi1;
  r.shank_pitch = phi2;
  return r;
}

/// World position of a leg's hip joint: base + R(base pitch) hip_origin, with its velocity and
/// acceleration.
template <class Scalar>
void hip_joint_motion(const Leg& leg, const BaseState<Scalar>& base, Vector2<Scalar>& p,
                      Vector2<Scalar>& v, Vector2<Scalar>& a) noexcept {
  const Vector2<Scalar> o = leg.hip_origin.cast<Scalar>();
  if (leg.hip_origin.isZero()) {  // hip joint at the torso origin (the bundled URDF): no trig
    p = base.position;
    v = base.velocity;
    a = base.acceleration;
    return;
  }
  const Vector2<Scalar> r = rotate_pitch(base.pitch, o);
  const Vector2<Scalar> rd = rotate_pitch_derivative(base.pitch, o);
  p = base.position + r;
  v = base.velocity + rd * base.pitch_d;
  a = base.acceleration + rd * base.pitch_dd - r * (base.pitch_d * base.pitch_d);
}

/// The IK of both legs at one gait sample: joint angles, velocities and accelerations (URDF
/// convention). Returns the overall status; `out.legs` says which leg failed and why. No
/// allocation.
template <class Scalar>
IkStatus solve_ik(const Model& model, const GaitSample<Scalar>& sample, JointMotion<Scalar>& out,
                  const IkSettings& settings = {}) noexcept {
  for (Side side : {Side::left, Side::right}) {
    const Leg& leg = model.leg(side);
    const FootState<Scalar>& foot = sample.foot(side);
    Vector2<Scalar> hp, hv, ha;
    hip_joint_motion(leg, sample.base, hp, hv, ha);
    LegIk<Scalar>& ik = out.legs[static_cast<std::size_t>(side)];
    ik = solve_leg_position(leg, side, sample.time, hp, foot.ankle, settings);
    const std::size_t i0 = joint_index(side, 0);
    if (ik.status != IkStatus::ok) {
      for (std::size_t j = 0; j < 3; ++j) {
        out.q[static_cast<Eigen::Index>(i0 + j)] = Scalar(0);
        out.qd[static_cast<Eigen::Index>(i0 + j)] = Scalar(0);
        out.qdd[static_cast<Eigen::Index>(i0 + j)] = Scalar(0);
      }
      continue;
    }
    const Vector2<Scalar> k = leg.knee_origin.cast<Scalar>();
    const Vector2<Scalar> a = leg.ankle_origin.cast<Scalar>();
    const Scalar p1 = ik.thigh_pitch;
    const Scalar p2 = ik.shank_pitch;
    const Scalar c1 = ik.thigh_cos, s1 = ik.thigh_sin, c2 = ik.shank_cos, s2 = ik.shank_sin;
    // R(φ) v from one sincos per link (planar.hpp), and dR/dφ v = ((R v)_z, −(R v)_x): the
    // columns of J. In scalars (see solve_leg_position).
    const Scalar rkx = k.x() * c1 + k.y() * s1, rkz = -k.x() * s1 + k.y() * c1;
    const Scalar rax = a.x() * c2 + a.y() * s2, raz = -a.x() * s2 + a.y() * c2;
    const Scalar j00 = rkz, j10 = -rkx, j01 = raz, j11 = -rax;
    const Scalar inv_det = Scalar(1) / (j00 * j11 - j01 * j10);
    // J φ̇ = ṗ_ankle − ṗ_hip.
    const Scalar vx = foot.ankle_d.x() - hv.x(), vz = foot.ankle_d.y() - hv.y();
    const Scalar w1 = (j11 * vx - j01 * vz) * inv_det;
    const Scalar w2 = (-j10 * vx + j00 * vz) * inv_det;
    // J φ̈ + J̇ φ̇ = p̈, with J̇ φ̇ = −R(φ1) k φ̇1² − R(φ2) a φ̇2².
    const Scalar bx = foot.ankle_dd.x() - ha.x() + rkx * (w1 * w1) + rax * (w2 * w2);
    const Scalar bz = foot.ankle_dd.y() - ha.y() + rkz * (w1 * w1) + raz * (w2 * w2);
    const Scalar al1 = (j11 * bx - j01 * bz) * inv_det;
    const Scalar al2 = (-j10 * bx + j00 * bz) * inv_det;
    const auto at = [&](std::size_t jn) { return static_cast<Eigen::Index>(i0 + jn); };
    out.q[at(0)] = p1 - sample.base.pitch;
    out.q[at(1)] = p2 - p1;
    out.q[at(2)] = foot.pitch - p2;
    out.qd[at(0)] = w1 - sample.base.pitch_d;
    out.qd[at(1)] = w2 - w1;
    out.qd[at(2)] = foot.pitch_d - w2;
    out.qdd[at(0)] = al1 - sample.base.pitch_dd;
    out.qdd[at(1)] = al2 - al1;
    out.qdd[at(2)] = foot.pitch_dd - al2;
  }
  return out.status();
}

}  // namespace biped7
