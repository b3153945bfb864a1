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
///   the λ that a real foot can give: measured as forces at the feet's points (heel and toe of a
///   flat foot, the one point of a foot on its heel or toe), the least squared sum of forces
///   that keeps every point pushing on the ground with a margin (split_generalized_force): no
///   squeeze, each flat foot's centre of pressure near its middle, and a foot that would have to
///   pull unloaded to zero instead. τ = b_j − J_jᵀ λ. The internal force changes the contact
///   forces only, never the motion (Nᵀ Jᵀ = 0 on the admissible motions); on the held plant the
///   contact forces are whatever holds the feet (simulate.hpp reports any that would pull), on
///   the contact plant a point that would pull lifts.
///
/// ## Computed torque (the baseline)
///   q̈_cmd,j = q̈_d − K_v (q̇ − q̇_d) − K_p (q − q_d),   q̈_cmd = lift(q̈_cmd,j; J q̈ = −J̇ q̇),
///   b = Ĥ q̈_cmd + Ĉ q̇ + Ĝ (the controller's model), τ from b as above.
/// With the exact model the joint errors obey ë + K_v ė + K_p e = 0 in single support.
///
/// Per-control-step functions are noexcept, allocate nothing and report failure by status.

#include <algorithm>
#include <array>
#include <cstddef>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "biped7/model/contact_state.hpp"
#include "biped7/control/control_config.hpp"
#include "biped7/dynamics/dynamics.hpp"
#include "biped7/dynamics/ldlt.hpp"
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
  FootKinematics<Scalar> feet[2];       ///< indexed by Side; a free foot's is not computed (stale)
  ContactConstraints<Scalar> c;         ///< J (rows × 9) and J̇ q̇
  Eigen::Matrix<Scalar, 3, 3> jbtjb;    ///< J_bᵀ J_b
  Eigen::LLT<Eigen::Matrix<Scalar, 3, 3>> jbtjb_llt;
  /// The torque split's metric and conditions (split_generalized_force): W⁻¹ = M Mᵀ (rows ×
  /// rows), M the map from the forces at the feet's points to the rows; and the normal force
  /// at each point as a row on λ (heel then toe of a flat foot, left foot first), and each
  /// held foot's total normal and tangential force as rows on λ (left first).
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6> w_inv;
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, 0, 4, 6> point_normal;
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, 0, 2, 6> foot_normal, foot_tangent;
  /// Double support (rows m > 3): U, an orthonormal basis of the complement of range(J_b)
  /// (m × (m − 3)); B = Uᵀ J_j, the conditions a joint motion must meet to be admissible; and
  /// B Bᵀ factorized.
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 3> u;
  Eigen::Matrix<Scalar, Eigen::Dynamic, 6, 0, 3, 6> b;
  Eigen::LLT<Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 3>> bbt_llt;
};

/// hold_feet's W⁻¹ and point normal rows. A foot on one point has its (x, z) force there (M = I)
/// and its normal taken as the vertical; a flat foot's rows (f_x, f_z, n_y) at its sole point
/// are the force along its sole and the normal forces at heel and toe, n the sole's normal and
/// a_h, a_t the heel's and toe's offsets along the sole from the sole point: f = f_t t +
/// (f_heel + f_toe) n and n_y = −(a_h f_heel + a_t f_toe) (the pitch row's multiplier is the
/// moment Σ (∂p/∂θ)·f of the point forces), so M has columns (t; 0), (n; −a_h), (n; −a_t).
template <class Scalar>
void split_metric(HeldFeet<Scalar>& out) noexcept {
  using std::sqrt;
  const int m = out.c.rows;
  out.w_inv.setIdentity(m, m);
  int points = 0;
  for (FootContact f : {out.contacts.left, out.contacts.right})
    points += f == FootContact::flat ? 2 : (f == FootContact::free ? 0 : 1);
  out.point_normal.setZero(points, m);
  const int feet = (out.contacts.left != FootContact::free) + (out.contacts.right != FootContact::free);
  out.foot_normal.setZero(feet, m);
  out.foot_tangent.setZero(feet, m);
  int r0 = 0, k = 0, foot = 0;
  for (Side side : {Side::left, Side::right}) {
    const FootContact f = side == Side::left ? out.contacts.left : out.contacts.right;
    if (f == FootContact::free) continue;
    if (f == FootContact::flat) {
      const Eigen::Matrix<Scalar, 6, 1>& p = out.feet[static_cast<std::size_t>(side)].position;
      const Vector2<Scalar> heel(p(0), p(1)), toe(p(2), p(3)), sole(p(4), p(5));
      const Vector2<Scalar> d = toe - heel;
      const Vector2<Scalar> t = d / sqrt(d.squaredNorm());
      const Vector2<Scalar> n(-t.y(), t.x());
      const Scalar a_h = (heel - sole).dot(t), a_t = (toe - sole).dot(t);
      Eigen::Matrix<Scalar, 3, 3> map;
      map << t.x(), n.x(), n.x(), t.y(), n.y(), n.y(), Scalar(0), -a_h, -a_t;
      out.w_inv.template block<3, 3>(r0, r0) = map * map.transpose();
      // f_toe = (−n_y − a_h f_n) / (a_t − a_h), f_heel = f_n − f_toe, f_n = n·(f_x, f_z).
      const Eigen::Matrix<Scalar, 1, 3> normal(n.x(), n.y(), Scalar(0));
      const Eigen::Matrix<Scalar, 1, 3> toe_row = (-a_h * normal - Eigen::Matrix<Scalar, 1, 3>(Scalar(0), Scalar(0), Scalar(1))) / (a_t - a_h);
      out.point_normal.block(k, r0, 1, 3) = normal - toe_row;
      out.point_normal.block(k + 1, r0, 1, 3) = toe_row;
      out.foot_normal.block(foot, r0, 1, 2) = n.transpose();
      out.foot_tangent.block(foot, r0, 1, 2) = t.transpose();
      k += 2;
    } else {
      out.point_normal(k, r0 + 1) = Scalar(1);
      out.foot_normal(foot, r0 + 1) = Scalar(1);
      out.foot_tangent(foot, r0) = Scalar(1);
      k += 1;
    }
    ++foot;
    r0 += constraint_count(f);
  }
}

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
  split_metric(out);
  // With three rows (a flat foot) J_b is square and the lift is direct (see lift).
  if (m == 3) return ControlStatus::ok;
  // x_b is fixed by x_j through J_b's range; the rest of J x = rhs, projected on U, is what the
  // joint part must satisfy: B x_j = Uᵀ (rhs − ...). U: the last m − 3 columns of Q in the
  // Householder QR J_b = Q R, Q = H₀ H₁ H₂, H_k = I − τ_k v_k v_kᵀ (Eigen's convention; written
  // out, since Eigen's QR and its Q run their general code at these sizes).
  using std::sqrt;
  Eigen::Matrix<Scalar, 6, 3> r, v = Eigen::Matrix<Scalar, 6, 3>::Zero();
  r.topRows(m) = out.c.jacobian.leftCols(3);
  Scalar tau[3];
  for (int k = 0; k < 3; ++k) {
    Scalar tail(0);
    for (int i = k + 1; i < m; ++i) tail += r(i, k) * r(i, k);
    const Scalar c0 = r(k, k);
    v(k, k) = Scalar(1);
    if (!(tail > Scalar(0))) {
      tau[k] = Scalar(0);
      continue;
    }
    Scalar beta = sqrt(c0 * c0 + tail);
    if (c0 >= Scalar(0)) beta = -beta;
    for (int i = k + 1; i < m; ++i) v(i, k) = r(i, k) / (c0 - beta);
    tau[k] = (beta - c0) / beta;
    for (int j = k + 1; j < 3; ++j) {
      Scalar dot(0);
      for (int i = k; i < m; ++i) dot += v(i, k) * r(i, j);
      for (int i = k; i < m; ++i) r(i, j) -= tau[k] * dot * v(i, k);
    }
  }
  out.u.setZero(m, m - 3);
  for (int c = 0; c < m - 3; ++c) {
    out.u(3 + c, c) = Scalar(1);
    for (int k = 2; k >= 0; --k) {
      Scalar dot(0);
      for (int i = k; i < m; ++i) dot += v(i, k) * out.u(i, c);
      for (int i = k; i < m; ++i) out.u(i, c) -= tau[k] * dot * v(i, k);
    }
  }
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

/// J̇(q, a) b of one contact point of `side`'s foot, from the point's Jacobian rows at q (2 × 9).
/// The chain is planar: the column of each pitch coordinate k (base pitch, then the leg's hip,
/// knee and ankle, in chain order) is J_k = P (p − o_k), P the quarter turn r ↦ (r_z, −r_x) of
/// rotate_pitch_derivative and o_k the joint's position; the base's x and z move neither p − o_k.
/// Differentiating, ∂J_k/∂q_j = P J_max(j,k) over those coordinates (a joint before k in the
/// chain turns p − o_k with it, one after k turns p alone), so
///   J̇(q, a) b = Σ_k P J_k (a_k Σ_{j≤k} b_j + b_k Σ_{j<k} a_j),
/// symmetric in a and b, with J̇(q, q̇) q̇ the point's J̇ q̇ (the tests check both against the
/// generated kinematics and finite differences).
template <class Scalar, class DJ, class DA, class DB>
Vector2<Scalar> point_jdot(Side side, const Eigen::MatrixBase<DJ>& jacobian, const Eigen::MatrixBase<DA>& a,
                           const Eigen::MatrixBase<DB>& b) noexcept {
  const int j0 = first_joint_coordinate(side);
  const int chain[4] = {2, j0, j0 + 1, j0 + 2};
  Scalar a_before(0), b_through(0), x(0), z(0);
  for (const int k : chain) {
    b_through += b(k);
    const Scalar w = a(k) * b_through + b(k) * a_before;
    a_before += a(k);
    // P J_k = (J_k,z, −J_k,x).
    x += jacobian(1, k) * w;
    z -= jacobian(0, k) * w;
  }
  return Vector2<Scalar>(x, z);
}

/// J̇(q, q̇) v for the constraints of `contacts`, from the feet's kinematics at q (point_jdot;
/// the flat foot's pitch row is constant, its rate zero). Needed for the exact derivative of a
/// lifted reference velocity: d/dt (J q̇_r) = J q̈_r + J̇(q, q̇) q̇_r = 0.
template <class Scalar, class DV, class DW>
void constraint_jdot(const ContactState& contacts, const FootKinematics<Scalar> (&feet)[2],
                     const Eigen::MatrixBase<DV>& qd, const Eigen::MatrixBase<DW>& v,
                     Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, 6, 1>& out) noexcept {
  out.resize(constraint_count(contacts.left) + constraint_count(contacts.right));
  int r0 = 0;
  for (Side side : {Side::left, Side::right}) {
    const FootContact f = side == Side::left ? contacts.left : contacts.right;
    if (f == FootContact::free) continue;
    const Eigen::Index row = 2 * static_cast<Eigen::Index>(contact_point(f));
    out.template segment<2>(r0) =
        point_jdot<Scalar>(side, feet[static_cast<std::size_t>(side)].jacobian.template middleRows<2>(row), qd, v);
    if (f == FootContact::flat) out(r0 + 2) = Scalar(0);
    r0 += constraint_count(f);
  }
}

/// The share of the load each point of the feet keeps at least, while the load can be shared so,
/// and the share of the friction coefficient a foot's force may use (split_generalized_force).
inline constexpr double point_load_margin = 0.02;
inline constexpr double friction_use = 0.8;

/// The joint torques τ (6) and contact multipliers λ that supply the generalized force b (9):
/// J_bᵀ λ = b_b, τ = b_j − J_jᵀ λ (see the file comment). With one flat foot λ is unique; with
/// more rows, of the λ that supply b_b the one of least λᵀ W λ (hold_feet's metric: the squared
/// sum of the point forces) whose point normal forces are each at least point_load_margin of
/// the vertical load over the points and whose feet's forces stay within friction_use of the
/// friction cone |f_t| ≤ μ f_n; failing that, the same with the points at zero; failing that
/// (the ZMP outside the feet) the least λᵀ W λ. A convex QP with at most eight inequalities,
/// solved by enumerating their active sets (as many as the free rows, at most three): each is
/// an equality-constrained least squares, and the cheapest feasible one is the optimum; one that
/// is feasible with no negative multiplier on its active inequalities meets the QP's KKT
/// conditions, so it is the optimum (W is positive definite) and ends the search. No allocation.
/// \param friction the ground's friction coefficient μ that the split assumes
template <class Scalar>
void split_generalized_force(const HeldFeet<Scalar>& held, const Vector9<Scalar>& b, Vector6<Scalar>& tau,
                             Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, 6, 1>& lambda,
                             const Scalar& friction = Scalar(1)) noexcept {
  using std::abs;
  const int m = held.c.rows;
  const Eigen::Matrix<Scalar, 3, 1> bb = b.template head<3>();
  if (m == 3) {
    const Eigen::Matrix<Scalar, 3, 1> y = held.jbtjb_llt.solve(bb);
    lambda.noalias() = held.c.jacobian.leftCols(3) * y;
  } else {
    // The conditions as rows e on λ: J_bᵀ's three (e λ = b_b), then the inequalities e λ ≥ h:
    // the points' normal forces, then each foot's two cone edges.
    const int points = static_cast<int>(held.point_normal.rows()), feet = static_cast<int>(held.foot_normal.rows());
    const int k = points + 2 * feet, n = 3 + k;
    Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, 0, 11, 6> e(n, m);
    e.topRows(3) = held.c.jacobian.leftCols(3).transpose();
    e.middleRows(3, points) = held.point_normal;
    const Scalar mu = Scalar(friction_use) * friction;
    for (int f = 0; f < feet; ++f) {
      e.row(3 + points + 2 * f) = mu * held.foot_normal.row(f) - held.foot_tangent.row(f);
      e.row(3 + points + 2 * f + 1) = mu * held.foot_normal.row(f) + held.foot_tangent.row(f);
    }
    // With the conditions S held as equalities, λ = W⁻¹ e_Sᵀ x where (e_S W⁻¹ e_Sᵀ) x = r_S:
    // every candidate is a principal block of one Gram matrix e W⁻¹ eᵀ, and its feasibility is
    // read from the columns of S. A column c of y = W⁻¹ eᵀ and of the Gram matrix is computed
    // when a candidate first needs it (most splits end at the first candidate, which needs three).
    Eigen::Matrix<Scalar, 6, 11> y;
    Eigen::Matrix<Scalar, 11, 11> gram;
    bool computed[11] = {};
    const auto column = [&](int c) {
      if (computed[c]) return;
      computed[c] = true;
      for (int r = 0; r < m; ++r) {
        Scalar v(0);
        for (int j = 0; j < m; ++j) v += held.w_inv(r, j) * e(c, j);
        y(r, c) = v;
      }
      for (int i = 0; i < n; ++i) {
        Scalar v(0);
        for (int r = 0; r < m; ++r) v += e(i, r) * y(r, c);
        gram(i, c) = v;
      }
    };
    const Scalar load = abs(bb(1)), tolerance = Scalar(1e-9) * (load + Scalar(1));
    Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, 8, 1> h(k);
    // The least λᵀ W λ with e λ = b_b and the inequalities `active` held as equalities: its
    // multipliers x and cost; false if those conditions are dependent or (when checked) another
    // inequality fails; `optimal` if moreover no active multiplier is negative.
    int index[6] = {0, 1, 2, 0, 0, 0};
    Eigen::Matrix<Scalar, 6, 1> x, rhs;
    const auto candidate = [&](const int* active, int count, bool check, Scalar& cost, bool& optimal) {
      const int rows = 3 + count;
      rhs.template head<3>() = bb;
      for (int i = 0; i < count; ++i) {
        index[3 + i] = 3 + active[i];
        rhs(3 + i) = h(active[i]);
      }
      for (int i = 0; i < rows; ++i) column(index[i]);
      Eigen::Matrix<Scalar, 6, 6> block;
      for (int i = 0; i < rows; ++i)
        for (int j = 0; j <= i; ++j) block(i, j) = gram(index[i], index[j]);
      x.head(rows) = rhs.head(rows);
      if (!dynamics_detail::ldlt_solve<Scalar, 6>(block, x, rows, Scalar(1e-12))) return false;  // dependent
      cost = rhs.head(rows).dot(x.head(rows));
      if (check)
        for (int i = 0; i < k; ++i) {
          Scalar value(0);  // e_i λ
          for (int j = 0; j < rows; ++j) value += gram(3 + i, index[j]) * x(j);
          if (value < h(i) - tolerance) return false;
        }
      optimal = check;
      for (int i = 0; i < count; ++i) optimal = optimal && x(3 + i) >= Scalar(0);
      return true;
    };
    const auto multipliers = [&](int count) {
      lambda.setZero(m);
      for (int j = 0; j < 3 + count; ++j) lambda.noalias() += y.col(index[j]).head(m) * x(j);
    };
    bool found = false;
    int active[3] = {0, 0, 0};
    const int most = std::min(m - 3, 3);
    for (const Scalar floor : {Scalar(point_load_margin) * load / Scalar(points > 0 ? points : 1), Scalar(0)}) {
      h.setZero();
      h.head(points).setConstant(floor);
      Scalar best(0), cost(0);
      bool optimal = false;
      const auto consider = [&](int count) {
        if (optimal) return;
        if (candidate(active, count, true, cost, optimal) && (!found || cost < best)) {
          best = cost;
          multipliers(count);
          found = true;
        }
      };
      // The unconstrained least first: if it is feasible it is the optimum. Then every active
      // set of at most `most` inequalities, until one meets the KKT conditions.
      consider(0);
      if (found) break;
      for (int a = 0; a < k && most >= 1 && !optimal; ++a) {
        active[0] = a;
        consider(1);
        for (int c = a + 1; c < k && most >= 2 && !optimal; ++c) {
          active[1] = c;
          consider(2);
          for (int d = c + 1; d < k && most >= 3 && !optimal; ++d) {
            active[2] = d;
            consider(3);
          }
        }
      }
      if (found) break;
    }
    if (!found) {
      Scalar cost(0);
      bool optimal = false;
      candidate(active, 0, false, cost, optimal);
      multipliers(0);
    }
  }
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
    split_generalized_force(held_, b, tau, lambda_, Scalar(gains_.friction));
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
