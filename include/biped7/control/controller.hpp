#pragma once
/// \file controller.hpp
/// Joint-space tracking control of the biped with its feet held by the ground, and the
/// computed-torque controller (the non-adaptive baseline of the closed-loop simulation); the
/// Slotine–Li adaptive controller (adaptive_control.hpp) shares the formulation below.
///
/// ## Which system the controllers act on
/// The six joints are actuated; the base (torso x, z, pitch) is not. The feet held by the ground
/// (contact_state.hpp: a flat foot 3 constraints, a heel or toe 2) make the floating-base system
///   H q̈ + C q̇ + G = Sᵀ τ + Jᵀ λ,   J q̇ = 0,   J q̈ = −J̇ q̇          (eq. (31) with contacts)
/// a constrained one, and the controllers work on that held system, in the floating-base
/// coordinates q = [base x, z, pitch, joints] with a single parameter vector θ (the 22 base
/// parameters of the floating base, dynamics_parameters.hpp, which do not depend on which foot
/// stands, so one estimate serves every step):
/// - **Single support** (stance foot flat, 3 constraints): the base block J_b of J is 3×3 and
///   invertible (unit lower triangular), so the six joints are independent coordinates of the
///   held system: every joint velocity v_j lifts to exactly one admissible q̇ = [−J_b⁻¹ J_j v_j; v_j].
///   This is the stance-pivot chain of dynamics.hpp with its foot pinned, H_jj the chain's 6×6
///   joint block; the tests check the two agree.
/// - **Double support** (rear toe and front heel: 4 constraints, 5 degrees of freedom; at the start
///   and end of the walk one foot flat: 5 constraints, 4 degrees of freedom): the closed chain is
///   over-actuated (six joints, fewer degrees of freedom) and not every joint motion is
///   admissible. A joint-space command is lifted to the admissible motion nearest to it: the q̇
///   (or q̈) minimizing |S q̇ − v_j|² subject to J q̇ = 0 (or J q̈ = −J̇ q̇). With a consistent plan
///   and no tracking error the lift returns the plan itself.
/// - **Torques**: the model's generalized force b (9) that the motion needs must be supplied by
///   Sᵀ τ + Jᵀ λ. The base rows J_bᵀ λ = b_b fix the contact forces when J_b is square (single
///   support); in double support the internal (squeeze) force is free and the controller takes
///   the least-norm λ = J_b (J_bᵀ J_b)⁻¹ b_b, i.e. no squeeze: the feet's normal forces then
///   follow the lever rule of the ZMP. τ = b_j − J_jᵀ λ. The internal force changes the contact
///   forces only, never the motion (Nᵀ Jᵀ = 0 on the admissible motions), and the plant's
///   contact forces are whatever holds the feet (simulate.hpp reports any that would pull).
///
/// ## Computed torque (the baseline)
///   q̈_cmd,j = q̈_d − K_v (q̇ − q̇_d) − K_p (q − q_d),   q̈_cmd = lift(q̈_cmd,j; J q̈ = −J̇ q̇),
///   b = Ĥ q̈_cmd + Ĉ q̇ + Ĝ (the controller's model), τ from b as above.
/// With the exact model the joint errors obey ë + K_v ė + K_p e = 0 in single support.
///
/// Per-control-step functions are noexcept, allocate nothing and report failure by status.

#include <array>
#include <cstddef>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Householder>
#include <Eigen/QR>

#include "biped7/model/contact_state.hpp"
#include "biped7/control/control_config.hpp"
#include "biped7/dynamics/dynamics.hpp"
#include "biped7/model/model.hpp"

namespace biped7 {

/// Number of base parameters θ the controllers estimate (the floating base's).
inline constexpr int controller_parameter_count = generated::floating_base::base_param_count;

/// The base-parameter vector θ (22, layout generated::floating_base::base_param::BaseParam).
template <class Scalar>
using BaseParameterVector = Eigen::Matrix<Scalar, controller_parameter_count, 1>;

/// Outcome of one control step.
enum class ControlStatus : int {
  ok = 0,
  no_contact = 1,            ///< no foot held: the base cannot be balanced by joint torques
  singular_constraints = 2,  ///< the held feet's constraints are redundant (J_b rank deficient)
};

/// The planned joint motion at one instant (URDF joints, joint_names order).
template <class Scalar>
struct JointReference {
  Vector6<Scalar> q = Vector6<Scalar>::Zero();    ///< q_d [rad]
  Vector6<Scalar> qd = Vector6<Scalar>::Zero();   ///< q̇_d [rad/s]
  Vector6<Scalar> qdd = Vector6<Scalar>::Zero();  ///< q̈_d [rad/s²]
};

/// The feet held by the ground at one state: their kinematics, the stacked constraints and the
/// factorizations of the lift (see the file comment). Filled by hold_feet once per control step.
template <class Scalar>
struct HeldFeet {
  ContactState contacts;
  FootKinematics<Scalar> feet[2];       ///< indexed by Side
  ContactConstraints<Scalar> c;         ///< J (rows × 9) and J̇ q̇
  Eigen::Matrix<Scalar, 3, 3> jbtjb;    ///< J_bᵀ J_b
  Eigen::LLT<Eigen::Matrix<Scalar, 3, 3>> jbtjb_llt;
  /// Double support (rows m > 3): U, an orthonormal basis of the complement of range(J_b)
  /// (m × (m − 3)); B = Uᵀ J_j, the conditions a joint motion must meet to be admissible; and
  /// B Bᵀ factorized.
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 3> u;
  Eigen::Matrix<Scalar, Eigen::Dynamic, 6, 0, 3, 6> b;
  Eigen::LLT<Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 3>> bbt_llt;
};

/// The constraints of the held feet at (q, q̇) and the factorizations of the lift and the torque
/// split. Fails if no foot is held or J_b has rank < 3.
template <class Scalar, class DQ, class DV>
ControlStatus hold_feet(const FloatingBaseParameters<Scalar>& par, const ContactState& contacts,
                        const Eigen::MatrixBase<DQ>& q, const Eigen::MatrixBase<DV>& qd,
                        HeldFeet<Scalar>& out) noexcept {
  out.contacts = contacts;
  if (contacts.left == FootContact::free && contacts.right == FootContact::free) return ControlStatus::no_contact;
  // Only the held feet's kinematics are needed.
  if (contacts.left != FootContact::free) foot_kinematics(par, Side::left, q, qd, out.feet[0]);
  if (contacts.right != FootContact::free) foot_kinematics(par, Side::right, q, qd, out.feet[1]);
  contact_constraints(contacts, out.feet, out.c);
  const int m = out.c.rows;
  if (m < 3) return ControlStatus::singular_constraints;  // a single heel or toe: base not held
  out.jbtjb.noalias() = out.c.jacobian.leftCols(3).transpose() * out.c.jacobian.leftCols(3);
  out.jbtjb_llt.compute(out.jbtjb);
  if (out.jbtjb_llt.info() != Eigen::Success) return ControlStatus::singular_constraints;
  // With three rows (a flat foot) J_b is square and the lift is direct (see lift).
  if (m == 3) return ControlStatus::ok;
  // x_b is fixed by x_j through J_b's range; the rest of J x = rhs, projected on U, is what the
  // joint part must satisfy: B x_j = Uᵀ (rhs − ...). U from a Householder QR of J_b.
  using Jb = Eigen::Matrix<Scalar, Eigen::Dynamic, 3, 0, 6, 3>;
  const Jb jb = out.c.jacobian.leftCols(3);
  const Eigen::HouseholderQR<Jb> qr(jb);
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6> qfull(m, m);
  qfull.setIdentity();
  qfull.applyOnTheLeft(qr.householderQ());
  out.u = qfull.rightCols(m - 3);
  out.b.noalias() = out.u.transpose() * out.c.jacobian.rightCols(6);
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 3> bbt(m - 3, m - 3);
  bbt.noalias() = out.b * out.b.transpose();
  out.bbt_llt.compute(bbt);
  if (out.bbt_llt.info() != Eigen::Success) return ControlStatus::singular_constraints;
  return ControlStatus::ok;
}

/// The lift: the generalized vector x (9) nearest in its joint part to `joints` that satisfies
/// J x = rhs (rows of the held constraints).
template <class Scalar, class DJ, class DR>
void lift(const HeldFeet<Scalar>& held, const Eigen::MatrixBase<DJ>& joints, const Eigen::MatrixBase<DR>& rhs,
          Vector9<Scalar>& x) noexcept {
  const int m = held.c.rows;
  // The joint part: x_j = joints + y with y the least-norm solution of B y = Uᵀ (rhs − J_j
  // joints) (none needed with three rows: J_b is square and every joint motion admissible).
  x.template tail<6>() = joints;
  if (m > 3) {
    Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, 6, 1> r = rhs;
    r.noalias() -= held.c.jacobian.rightCols(6) * x.template tail<6>();
    const Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, 3, 1> c = held.u.transpose() * r;
    const Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, 3, 1> w = held.bbt_llt.solve(c);
    x.template tail<6>().noalias() += held.b.transpose() * w;
  }
  // The base part: x_b = (J_bᵀ J_b)⁻¹ J_bᵀ (rhs − J_j x_j), exact since the rest is consistent.
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, 6, 1> r = rhs;
  r.noalias() -= held.c.jacobian.rightCols(6) * x.template tail<6>();
  const Eigen::Matrix<Scalar, 3, 1> y = held.c.jacobian.leftCols(3).transpose() * r;
  x.template head<3>() = held.jbtjb_llt.solve(y);
}

/// J̇(q, q̇) v for the held constraints, by polarization of the symmetric bilinear form
/// B(a, b) = Σ ∂²p/∂q_i∂q_k a_i b_k of each contact point p (B(v, v) = J̇(q, v) v is what the
/// generated foot kinematics return): B(q̇, v) = ¼ [B(q̇ + v, q̇ + v) − B(q̇ − v, q̇ − v)]. The
/// flat foot's pitch row is constant (zero). Needed for the exact derivative of a lifted
/// reference velocity: d/dt (J q̇_r) = J q̈_r + J̇(q, q̇) q̇_r = 0.
template <class Scalar, class DQ, class DV, class DW>
void constraint_jdot(const FloatingBaseParameters<Scalar>& par, const ContactState& contacts,
                     const Eigen::MatrixBase<DQ>& q, const Eigen::MatrixBase<DV>& qd,
                     const Eigen::MatrixBase<DW>& v,
                     Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, 6, 1>& out) noexcept {
  const Vector9<Scalar> plus = qd + v, minus = qd - v;
  FootKinematics<Scalar> fp[2], fm[2];
  for (Side side : {Side::left, Side::right}) {
    if ((side == Side::left ? contacts.left : contacts.right) == FootContact::free) continue;
    const auto i = static_cast<std::size_t>(side);
    foot_kinematics(par, side, q, plus, fp[i]);
    foot_kinematics(par, side, q, minus, fm[i]);
  }
  ContactConstraints<Scalar> cp, cm;
  contact_constraints(contacts, fp, cp);
  contact_constraints(contacts, fm, cm);
  out = Scalar(0.25) * (cp.jdot_qd - cm.jdot_qd);
}

/// The joint torques τ (6) and least-norm contact multipliers λ that supply the generalized
/// force b (9): J_bᵀ λ = b_b, τ = b_j − J_jᵀ λ (see the file comment).
template <class Scalar>
void split_generalized_force(const HeldFeet<Scalar>& held, const Vector9<Scalar>& b, Vector6<Scalar>& tau,
                             Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, 6, 1>& lambda) noexcept {
  const Eigen::Matrix<Scalar, 3, 1> y = held.jbtjb_llt.solve(Eigen::Matrix<Scalar, 3, 1>(b.template head<3>()));
  lambda.noalias() = held.c.jacobian.leftCols(3) * y;
  tau = b.template tail<6>();
  tau.noalias() -= held.c.jacobian.rightCols(6).transpose() * lambda;
}

/// Computed-torque control on the held system with a fixed model.
template <class Scalar>
class ComputedTorqueController {
 public:
  /// \param model the controller's (possibly wrong) model of the robot
  ComputedTorqueController(const FloatingBaseParameters<Scalar>& model, const ControlGains& gains)
      : model_(model), gains_(gains) {}

  /// The torques for the state (q, q̇) with `contacts` held, tracking `ref`.
  ControlStatus compute(const ContactState& contacts, const Vector9<Scalar>& q, const Vector9<Scalar>& qd,
                        const JointReference<Scalar>& ref, Vector6<Scalar>& tau) noexcept {
    const ControlStatus st = hold_feet(model_, contacts, q, qd, held_);
    if (st != ControlStatus::ok) return st;
    const Vector6<Scalar> e = q.template tail<6>() - ref.q;
    const Vector6<Scalar> ed = qd.template tail<6>() - ref.qd;
    const Vector6<Scalar> a = ref.qdd - Scalar(gains_.kv) * ed - Scalar(gains_.kp) * e;
    Vector9<Scalar> qdd_cmd;
    lift(held_, a, -held_.c.jdot_qd, qdd_cmd);
    Vector9<Scalar> b;
    generalized_forces(model_, q, qd, qdd_cmd, b);
    split_generalized_force(held_, b, tau, lambda_);
    return ControlStatus::ok;
  }

  /// The model's base parameters (constant).
  const BaseParameterVector<Scalar>& theta() const noexcept { return model_.theta; }
  /// The held feet of the last compute().
  const HeldFeet<Scalar>& held() const noexcept { return held_; }

 private:
  FloatingBaseParameters<Scalar> model_;
  ControlGains gains_;
  HeldFeet<Scalar> held_;
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, 6, 1> lambda_;
};

}  // namespace biped7
