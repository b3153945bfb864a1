#pragma once
/// \file dynamics.hpp
/// Rigid-body dynamics of the planar seven-link biped, in closed form (generated from the
/// Lagrangian derivation of tools/codegen/derive_dynamics.py, eq. 31 of the chapter derived
/// afresh): H(q) q̈ + C(q, q̇) q̇ + G(q) = S^T τ + J^T λ.
///
/// Two models:
/// - the floating-base model, q = [base_x, base_z, base_pitch, the six joints in joint_names
///   order] (9): the torso frame in the world and URDF joint angles; S^T τ puts the six joint
///   torques on the joint rows; contacts enter through the foot constraints below;
/// - the stance-pivot chain (7): q = [q0, stance hip, knee, ankle, swing hip, knee, ankle] with
///   q0 the stance foot's rotation relative to the ground line of slope λ about a pivot point
///   (heel, toe or sole) fixed in the world (q0 = 0: foot flat; q0 > 0 turns the toe down, so
///   q0 > 0 about the toe lifts the heel). The joint angles are URDF angles, only reordered by
///   stance leg (see chain_coordinates).
///
/// Foot constraints (floating base): a flat foot fixes its sole point (x, z) and its pitch
/// (3 rows, multiplier λ = (f_x, f_z, n_y): the ground force at the sole point, world frame, in
/// [N], and the ground moment about +y in [N·m]); a heel or toe contact fixes that point (2 rows,
/// λ = (f_x, f_z)).
///
/// Real-time rules (CONVENTIONS.md): every function here is noexcept, allocates nothing and
/// reports failure through DynamicsStatus; the parameter structs are built once, from the
/// Model, at configuration time.

#include <cstddef>
#include <type_traits>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "biped7/dynamics/contact_state.hpp"
#include "biped7/dynamics/dynamics_parameters.hpp"
#include "biped7/dynamics/generated/floating_base_contacts.hpp"
#include "biped7/dynamics/generated/floating_base_dynamics.hpp"
#include "biped7/dynamics/generated/floating_base_fast.hpp"
#include "biped7/dynamics/generated/floating_base_regressor.hpp"
#include "biped7/dynamics/generated/stance_chain_dynamics.hpp"
#include "biped7/dynamics/generated/stance_chain_regressor.hpp"
#include "biped7/model/model.hpp"
#include "biped7/core/planar.hpp"

namespace biped7 {

/// Fixed-size vectors and matrices of the dynamics.
template <class Scalar> using Vector6 = Eigen::Matrix<Scalar, 6, 1>;
template <class Scalar> using Vector7 = Eigen::Matrix<Scalar, 7, 1>;
template <class Scalar> using Vector9 = Eigen::Matrix<Scalar, 9, 1>;
template <class Scalar> using Matrix7 = Eigen::Matrix<Scalar, 7, 7>;
template <class Scalar> using Matrix9 = Eigen::Matrix<Scalar, 9, 9>;

/// Result of a dynamics computation that can fail.
enum class DynamicsStatus : int {
  ok = 0,
  singular_mass_matrix = 1,  ///< H not positive definite (non-physical parameters)
  singular_constraints = 2,  ///< J H⁻¹ J^T not positive definite (redundant contacts)
};

/// Parameters of the floating-base model, built once from a Model.
template <class Scalar = double>
struct FloatingBaseParameters {
  /// Standard parameters, layout generated::floating_base::param::Param.
  Eigen::Matrix<Scalar, generated::floating_base::param_count, 1> p;
  /// Base inertial parameters of the regressor, layout generated::floating_base::base_param::BaseParam.
  Eigen::Matrix<Scalar, generated::floating_base::base_param_count, 1> theta;
  /// The robot-only subexpressions of the fast closed form, computed from p once per model
  /// (generated::floating_base::fast::precompute); call update_constants() after changing p.
  Eigen::Matrix<Scalar, generated::floating_base::fast::constant_count, 1> k;

  /// Recomputes k from p.
  void update_constants() noexcept { generated::floating_base::fast::precompute<Scalar>(p, k); }

  /// \param gravity g along world −z [m/s²]
  static FloatingBaseParameters from_model(const Model& model, double gravity = default_gravity) {
    FloatingBaseParameters r;
    r.p = floating_base_parameter_vector(model, gravity).template cast<Scalar>();
    r.theta = floating_base_base_parameters(model).template cast<Scalar>();
    r.update_constants();
    return r;
  }
};

/// Parameters of the stance-pivot chain for one stance leg, pivot point and slope.
template <class Scalar = double>
struct StanceChainParameters {
  /// Standard parameters, layout generated::stance_chain::param::Param.
  Eigen::Matrix<Scalar, generated::stance_chain::param_count, 1> p;
  /// Base inertial parameters of the regressor, layout generated::stance_chain::base_param::BaseParam.
  Eigen::Matrix<Scalar, generated::stance_chain::base_param_count, 1> theta;
  Side stance = Side::left;          ///< the stance leg
  FootPoint pivot = FootPoint::sole; ///< the pivot point of its foot

  /// \param slope ground slope λ [rad], positive uphill
  /// \param gravity g along world −z [m/s²]
  static StanceChainParameters from_model(const Model& model, Side stance, FootPoint pivot,
                                          double slope = 0, double gravity = default_gravity) {
    StanceChainParameters r;
    r.p = stance_chain_parameter_vector(model, stance, pivot, slope, gravity)
              .template cast<Scalar>();
    r.theta = stance_chain_base_parameters(model, stance, pivot).template cast<Scalar>();
    r.stance = stance;
    r.pivot = pivot;
    return r;
  }
};

// ------------------------------------------------------------------------------------------
// Floating base: H, C, G
// ------------------------------------------------------------------------------------------

/// The three terms of the equation of motion at one state.
template <class Scalar>
struct DynamicsTerms {
  Matrix9<Scalar> H;    ///< 9×9 inertia matrix [kg, kg·m, kg·m²]
  Vector9<Scalar> cqd;  ///< C(q, q̇) q̇, 9 [N, N·m]
  Vector9<Scalar> G;    ///< gravity vector, 9 [N, N·m]
};

namespace dynamics_detail {

/// The argument itself when it already is the fixed-size vector the generated code takes (no
/// copy), otherwise a copy of it in that type.
template <class Scalar, int N, class D>
decltype(auto) fixed_vector(const Eigen::MatrixBase<D>& v) noexcept {
  if constexpr (std::is_same_v<D, Eigen::Matrix<Scalar, N, 1>>)
    return static_cast<const D&>(v.derived());
  else
    return Eigen::Matrix<Scalar, N, 1>(v);
}

/// In-place L D L^T factorization of a symmetric positive definite n×n matrix (n ≤ MaxN,
/// lower triangle read): on return the strict lower triangle holds the unit lower factor L and `d_inv` the
/// inverses of D. No square roots; the fixed bounds let the compiler unroll. Returns false if
/// a pivot is not positive (the matrix is not positive definite).
template <class Scalar, int MaxN>
bool ldlt_in_place(Eigen::Matrix<Scalar, MaxN, MaxN>& a, Eigen::Matrix<Scalar, MaxN, 1>& d_inv,
                   int n = MaxN) noexcept {
  for (int j = 0; j < n; ++j) {
    // a(j, k) for k < j holds L(j, k) D(k); turn it into L(j, k) after use.
    Scalar dj = a(j, j);
    for (int k = 0; k < j; ++k) dj -= a(j, k) * a(j, k) * d_inv(k);
    if (!(dj > Scalar(0))) return false;
    d_inv(j) = Scalar(1) / dj;
    for (int i = j + 1; i < n; ++i) {
      Scalar s = a(i, j);
      for (int k = 0; k < j; ++k) s -= a(i, k) * a(j, k) * d_inv(k);
      a(i, j) = s;  // L(i, j) D(j)
    }
  }
  for (int j = 0; j < n; ++j)
    for (int i = j + 1; i < n; ++i) a(i, j) *= d_inv(j);
  return true;
}

/// x ← L⁻¹ x (unit lower L from ldlt_in_place).
template <class Scalar, int MaxN, class X>
void forward_substitute(const Eigen::Matrix<Scalar, MaxN, MaxN>& l, X& x, int n = MaxN) noexcept {
  for (int j = 0; j < n; ++j)
    for (int i = j + 1; i < n; ++i) x(i) -= l(i, j) * x(j);
}

/// x ← L⁻ᵀ x.
template <class Scalar, int MaxN, class X>
void back_substitute(const Eigen::Matrix<Scalar, MaxN, MaxN>& l, X& x, int n = MaxN) noexcept {
  for (int j = n - 1; j >= 0; --j)
    for (int i = j + 1; i < n; ++i) x(j) -= l(i, j) * x(i);
}

}  // namespace dynamics_detail

/// H(q), 9×9, symmetric positive definite.
template <class Scalar, class DQ>
void mass_matrix(const FloatingBaseParameters<Scalar>& par, const Eigen::MatrixBase<DQ>& q,
                 Matrix9<Scalar>& H) noexcept {
  generated::floating_base::fast::mass_matrix<Scalar>(
      par.k, dynamics_detail::fixed_vector<Scalar, 9>(q), H);
}

/// C(q, q̇), 9×9, from Christoffel symbols (Ḣ − 2C is skew-symmetric).
template <class Scalar, class DQ, class DV>
void coriolis_matrix(const FloatingBaseParameters<Scalar>& par, const Eigen::MatrixBase<DQ>& q,
                     const Eigen::MatrixBase<DV>& qd, Matrix9<Scalar>& C) noexcept {
  generated::floating_base::coriolis_matrix<Scalar>(par.p, Vector9<Scalar>(q),
                                                    Vector9<Scalar>(qd), C);
}

/// C(q, q̇) q̇, 9.
template <class Scalar, class DQ, class DV>
void coriolis_times_velocity(const FloatingBaseParameters<Scalar>& par,
                             const Eigen::MatrixBase<DQ>& q, const Eigen::MatrixBase<DV>& qd,
                             Vector9<Scalar>& cqd) noexcept {
  generated::floating_base::coriolis_times_velocity<Scalar>(par.p, Vector9<Scalar>(q),
                                                            Vector9<Scalar>(qd), cqd);
}

/// G(q) = ∂V/∂q, 9.
template <class Scalar, class DQ>
void gravity_vector(const FloatingBaseParameters<Scalar>& par, const Eigen::MatrixBase<DQ>& q,
                    Vector9<Scalar>& G) noexcept {
  generated::floating_base::gravity<Scalar>(par.p, Vector9<Scalar>(q), G);
}

/// H, C q̇ and G at once.
template <class Scalar, class DQ, class DV>
void dynamics_terms(const FloatingBaseParameters<Scalar>& par, const Eigen::MatrixBase<DQ>& q,
                    const Eigen::MatrixBase<DV>& qd, DynamicsTerms<Scalar>& out) noexcept {
  generated::floating_base::fast::dynamics_terms<Scalar>(
      par.k, dynamics_detail::fixed_vector<Scalar, 9>(q),
      dynamics_detail::fixed_vector<Scalar, 9>(qd), out.H, out.cqd, out.G);
}

/// The generalized forces H q̈ + C q̇ + G (9) of the free floating base, without forming H:
/// the inverse dynamics that Pinocchio's rnea computes.
template <class Scalar, class DQ, class DV, class DA>
void generalized_forces(const FloatingBaseParameters<Scalar>& par, const Eigen::MatrixBase<DQ>& q,
                        const Eigen::MatrixBase<DV>& qd, const Eigen::MatrixBase<DA>& qdd,
                        Vector9<Scalar>& f) noexcept {
  Eigen::Matrix<Scalar, 2, 9> left_sole, right_sole;
  generated::floating_base::fast::inverse_dynamics_terms<Scalar>(
      par.k, dynamics_detail::fixed_vector<Scalar, 9>(q),
      dynamics_detail::fixed_vector<Scalar, 9>(qd), dynamics_detail::fixed_vector<Scalar, 9>(qdd),
      f, left_sole, right_sole);
}

/// Regressor Y (9 × 22) with Y θ = H q̈_r + C(q, q̇) q̇_r + G; θ = par.theta for the model.
template <class Scalar, class DQ, class DV, class DVR, class DAR>
void regressor(const FloatingBaseParameters<Scalar>& par, const Eigen::MatrixBase<DQ>& q,
               const Eigen::MatrixBase<DV>& qd, const Eigen::MatrixBase<DVR>& qd_r,
               const Eigen::MatrixBase<DAR>& qdd_r,
               Eigen::Matrix<Scalar, 9, generated::floating_base::base_param_count>& Y) noexcept {
  generated::floating_base::regressor<Scalar>(par.p, Vector9<Scalar>(q), Vector9<Scalar>(qd),
                                              Vector9<Scalar>(qd_r), Vector9<Scalar>(qdd_r), Y);
}

// ------------------------------------------------------------------------------------------
// Floating base: contacts
// ------------------------------------------------------------------------------------------

/// Heel, toe and sole of one foot: positions, Jacobians and J̇ q̇ (rows heel x, z, toe x, z,
/// sole x, z; world frame).
template <class Scalar>
struct FootKinematics {
  Eigen::Matrix<Scalar, 6, 1> position;  ///< 6 [m]
  Eigen::Matrix<Scalar, 6, 9> jacobian;  ///< 6×9 ∂position/∂q [m, m/rad]
  Eigen::Matrix<Scalar, 6, 1> jdot_qd;   ///< 6 J̇ q̇ [m/s²]
};

/// Kinematics of the contact points of one foot.
template <class Scalar, class DQ, class DV>
void foot_kinematics(const FloatingBaseParameters<Scalar>& par, Side side,
                     const Eigen::MatrixBase<DQ>& q, const Eigen::MatrixBase<DV>& qd,
                     FootKinematics<Scalar>& out) noexcept {
  const Vector9<Scalar> qq(q), vv(qd);
  if (side == Side::left)
    generated::floating_base::left_foot_points<Scalar>(par.p, qq, vv, out.position, out.jacobian,
                                                       out.jdot_qd);
  else
    generated::floating_base::right_foot_points<Scalar>(par.p, qq, vv, out.position,
                                                        out.jacobian, out.jdot_qd);
}

/// Stacked contact constraints of a contact state: rows for the left foot first, then the right
/// (see the file comment for their meaning), at most 6.
template <class Scalar>
struct ContactConstraints {
  int rows = 0;                                                           ///< 0…6
  Eigen::Matrix<Scalar, Eigen::Dynamic, 9, 0, 6, 9> jacobian;              ///< rows×9
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, 6, 1> jdot_qd;               ///< rows
};

/// H, C q̇, G and the contact-point kinematics of both feet (indexed by Side), sharing one
/// evaluation of the link sines and cosines.
template <class Scalar, class DQ, class DV>
void dynamics_terms_and_feet(const FloatingBaseParameters<Scalar>& par,
                             const Eigen::MatrixBase<DQ>& q, const Eigen::MatrixBase<DV>& qd,
                             DynamicsTerms<Scalar>& terms, FootKinematics<Scalar> (&feet)[2]) noexcept {
  generated::floating_base::fast::dynamics_terms_and_feet<Scalar>(
      par.k, dynamics_detail::fixed_vector<Scalar, 9>(q),
      dynamics_detail::fixed_vector<Scalar, 9>(qd), terms.H, terms.cqd, terms.G,
      feet[0].position, feet[0].jacobian, feet[0].jdot_qd, feet[1].position, feet[1].jacobian,
      feet[1].jdot_qd);
}

/// The generalized forces b = H q̈ + C q̇ + G (9) and the contact-point kinematics of both feet
/// (indexed by Side), in one generated call without forming H: what the walk's held-foot
/// inverse dynamics needs per sample. This overload takes the cosines and sines of the seven
/// link pitches in LinkId order (link_pitches), which a caller with the links' kinematics
/// already has: th0 = q2 (torso), th1, th2, th3 = q2 + q3, + q4, + q5 (left thigh, shank,
/// foot), th4, th5, th6 (right).
template <class Scalar, class DQ, class DV, class DA>
void generalized_forces_and_feet(const FloatingBaseParameters<Scalar>& par,
                                 const Eigen::MatrixBase<DQ>& q, const Eigen::MatrixBase<DV>& qd,
                                 const Eigen::MatrixBase<DA>& qdd, const Scalar (&cos_th)[7],
                                 const Scalar (&sin_th)[7], Vector9<Scalar>& b,
                                 FootKinematics<Scalar> (&feet)[2]) noexcept {
  generated::floating_base::fast::inverse_dynamics_terms_and_feet<Scalar>(
      par.k, dynamics_detail::fixed_vector<Scalar, 9>(q),
      dynamics_detail::fixed_vector<Scalar, 9>(qd), dynamics_detail::fixed_vector<Scalar, 9>(qdd),
      cos_th, sin_th, b, feet[0].position, feet[0].jacobian, feet[0].jdot_qd, feet[1].position,
      feet[1].jacobian, feet[1].jdot_qd);
}

/// The same, with the link pitches' cosines and sines computed from q.
template <class Scalar, class DQ, class DV, class DA>
void generalized_forces_and_feet(const FloatingBaseParameters<Scalar>& par,
                                 const Eigen::MatrixBase<DQ>& q, const Eigen::MatrixBase<DV>& qd,
                                 const Eigen::MatrixBase<DA>& qdd, Vector9<Scalar>& b,
                                 FootKinematics<Scalar> (&feet)[2]) noexcept {
  Scalar th[link_count], cos_th[link_count], sin_th[link_count];
  link_pitches(Scalar(q[2]), q.template tail<6>(), th);
  for (std::size_t i = 0; i < link_count; ++i) sin_cos(th[i], sin_th[i], cos_th[i]);
  generalized_forces_and_feet(par, q, qd, qdd, cos_th, sin_th, b, feet);
}

/// The constraint rows of one foot's contact (appended to `out`), from its kinematics.
template <class Scalar>
void append_foot_constraint(Side side, FootContact contact, const FootKinematics<Scalar>& fk,
                            ContactConstraints<Scalar>& out) noexcept {
  if (contact == FootContact::free) return;
  const int point = static_cast<int>(contact_point(contact));
  const int r0 = out.rows;
  const int n = constraint_count(contact);
  out.jacobian.conservativeResize(r0 + n, 9);  // within the fixed maximum: no allocation
  out.jdot_qd.conservativeResize(r0 + n);
  out.jacobian.template middleRows<2>(r0) = fk.jacobian.template middleRows<2>(2 * point);
  out.jdot_qd.template segment<2>(r0) = fk.jdot_qd.template segment<2>(2 * point);
  if (contact == FootContact::flat) {
    // The foot pitch is base_pitch + hip + knee + ankle of that leg: a constant row.
    out.jacobian.row(r0 + 2).setZero();
    out.jacobian(r0 + 2, 2) = Scalar(1);
    const auto j0 = static_cast<Eigen::Index>(first_joint_coordinate(side));
    out.jacobian.row(r0 + 2).template segment<3>(j0).setOnes();
    out.jdot_qd(r0 + 2) = Scalar(0);
  }
  out.rows = r0 + n;
}

/// The constraints of a whole contact state, from both feet's kinematics (indexed by Side).
template <class Scalar>
void contact_constraints(const ContactState& contacts, const FootKinematics<Scalar> (&feet)[2],
                         ContactConstraints<Scalar>& out) noexcept {
  out.rows = 0;
  out.jacobian.resize(0, 9);
  out.jdot_qd.resize(0);
  append_foot_constraint(Side::left, contacts.left, feet[0], out);
  append_foot_constraint(Side::right, contacts.right, feet[1], out);
}

/// The constraints of a whole contact state at (q, q̇).
template <class Scalar, class DQ, class DV>
void contact_constraints(const FloatingBaseParameters<Scalar>& par, const ContactState& contacts,
                         const Eigen::MatrixBase<DQ>& q, const Eigen::MatrixBase<DV>& qd,
                         ContactConstraints<Scalar>& out) noexcept {
  FootKinematics<Scalar> feet[2];
  foot_kinematics(par, Side::left, q, qd, feet[0]);
  foot_kinematics(par, Side::right, q, qd, feet[1]);
  contact_constraints(contacts, feet, out);
}

// ------------------------------------------------------------------------------------------
// Floating base: inverse and forward dynamics
// ------------------------------------------------------------------------------------------

/// Inverse dynamics in single support with the stance foot held flat: the joint torques τ and
/// the ground wrench λ = (f_x, f_z, n_y) on the stance foot (force at its sole point in the
/// world frame [N], moment about +y [N·m]) such that
///   H q̈ + C q̇ + G = S^T τ + J_stance^T λ.
/// The three base rows fix λ (their Jacobian block is unit lower triangular, so the solution
/// always exists and is unique); the joint rows then give τ. q̈ should satisfy the contact
/// (J q̈ + J̇ q̇ = 0) for the result to be the held-foot motion; this is not checked.
/// \param[out] tau 6 joint torques in joint_names order [N·m]
/// \param[out] wrench 3 (f_x, f_z, n_y)
template <class Scalar, class DQ, class DV, class DA>
void inverse_dynamics_single_support(const FloatingBaseParameters<Scalar>& par, Side stance,
                                     const Eigen::MatrixBase<DQ>& q,
                                     const Eigen::MatrixBase<DV>& qd,
                                     const Eigen::MatrixBase<DA>& qdd, Vector6<Scalar>& tau,
                                     Eigen::Matrix<Scalar, 3, 1>& wrench) noexcept {
  // b = H q̈ + C q̇ + G and the sole Jacobians in one generated call, without forming H.
  Vector9<Scalar> b;
  Eigen::Matrix<Scalar, 2, 9> sole[2];
  generated::floating_base::fast::inverse_dynamics_terms<Scalar>(
      par.k, dynamics_detail::fixed_vector<Scalar, 9>(q),
      dynamics_detail::fixed_vector<Scalar, 9>(qd), dynamics_detail::fixed_vector<Scalar, 9>(qdd),
      b, sole[0], sole[1]);
  const Eigen::Matrix<Scalar, 2, 9>& js = sole[static_cast<std::size_t>(stance)];
  // J^T λ on the base rows: rows 0, 1 carry f_x, f_z (∂sole/∂(x, z) = I); row 2 carries
  // (∂sole/∂pitch)·f + n_y.
  wrench(0) = b(0);
  wrench(1) = b(1);
  wrench(2) = b(2) - js(0, 2) * wrench(0) - js(1, 2) * wrench(1);
  const auto j0 = static_cast<Eigen::Index>(3 * static_cast<int>(stance));
  for (Eigen::Index j = 0; j < 6; ++j) {
    Scalar tj = b(3 + j) - js(0, 3 + j) * wrench(0) - js(1, 3 + j) * wrench(1);
    if (j >= j0 && j < j0 + 3) tj -= wrench(2);  // the foot pitch row has ones on its leg
    tau(j) = tj;
  }
}

/// Result of forward dynamics.
template <class Scalar>
struct ForwardDynamicsResult {
  Vector9<Scalar> qdd;  ///< 9 generalized accelerations [m/s², rad/s²]
  /// Contact multipliers, one per constraint row (0…6, in the row order of
  /// contact_constraints): forces [N], moments [N·m]. Fixed maximum size: no allocation.
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, 6, 1> lambda;
};

/// Forward dynamics of the floating base: q̈ (and the contact multipliers λ) from τ and the
/// contact state, solving the KKT system
///   [H  −J^T] [q̈]   [S^T τ − C q̇ − G]
///   [J    0 ] [λ] = [−J̇ q̇          ]
/// by a fixed-size Cholesky factorization of H and of the Schur complement J H⁻¹ J^T.
/// \param tau 6 joint torques [N·m]
template <class Scalar, class DQ, class DV, class DT>
DynamicsStatus forward_dynamics(const FloatingBaseParameters<Scalar>& par,
                                const ContactState& contacts, const Eigen::MatrixBase<DQ>& q,
                                const Eigen::MatrixBase<DV>& qd, const Eigen::MatrixBase<DT>& tau,
                                ForwardDynamicsResult<Scalar>& out) noexcept {
  DynamicsTerms<Scalar> t;
  FootKinematics<Scalar> feet[2];
  const bool flight = contacts.left == FootContact::free && contacts.right == FootContact::free;
  if (flight)
    dynamics_terms(par, q, qd, t);  // no contact: skip the feet's kinematics
  else
    dynamics_terms_and_feet(par, q, qd, t, feet);
  // H = Lᵀ D L with the tree's sparsity (no fill-in, straight-line generated code);
  // y = L⁻ᵀ (S^T τ − C q̇ − G).
  namespace fast = generated::floating_base::fast;
  Vector9<Scalar> d_inv;
  if (!fast::ltdl_factor<Scalar>(t.H, d_inv)) return DynamicsStatus::singular_mass_matrix;
  Vector9<Scalar> y = -t.cqd - t.G;
  y.template tail<6>() += tau;
  fast::ltdl_solve_lt<Scalar>(t.H, y);
  out.lambda.resize(0);
  if (flight) {
    out.qdd = d_inv.cwiseProduct(y);
    fast::ltdl_solve_l<Scalar>(t.H, out.qdd);
    return DynamicsStatus::ok;
  }
  // With Z = L⁻ᵀ Jᵀ: J H⁻¹ Jᵀ = Zᵀ D⁻¹ Z, J H⁻¹ (rhs) = Zᵀ D⁻¹ y, and
  // q̈ = L⁻¹ D⁻¹ (y + Z λ) with λ = −(Zᵀ D⁻¹ Z)⁻¹ (Zᵀ D⁻¹ y + J̇ q̇).
  Eigen::Matrix<Scalar, 9, 6> z;
  Eigen::Matrix<Scalar, 6, 1> rhs;
  int rows = 0;
  for (Side side : {Side::left, Side::right}) {
    const FootContact c = side == Side::left ? contacts.left : contacts.right;
    if (c == FootContact::free) continue;
    const FootKinematics<Scalar>& fk = feet[static_cast<std::size_t>(side)];
    const int point = static_cast<int>(contact_point(c));
    for (int r = 0; r < 2; ++r) {
      z.col(rows) = fk.jacobian.row(2 * point + r).transpose();
      rhs(rows) = fk.jdot_qd(2 * point + r);
      ++rows;
    }
    if (c == FootContact::flat) {
      // The foot pitch is base_pitch + hip + knee + ankle of that leg: a constant row.
      z.col(rows).setZero();
      z(2, rows) = Scalar(1);
      z.col(rows).template segment<3>(first_joint_coordinate(side)).setOnes();
      rhs(rows) = Scalar(0);
      ++rows;
    }
  }
  for (int r = 0; r < rows; ++r) fast::ltdl_solve_lt<Scalar>(t.H, z.col(r));
  Eigen::Matrix<Scalar, 6, 6> a;
  Eigen::Matrix<Scalar, 9, 1> dy = d_inv.cwiseProduct(y);
  for (int r = 0; r < rows; ++r) {
    const Eigen::Matrix<Scalar, 9, 1> dz = d_inv.cwiseProduct(z.col(r));
    for (int c = r; c < rows; ++c) a(c, r) = dz.dot(z.col(c));
    rhs(r) = -(rhs(r) + dz.dot(y));
  }
  Eigen::Matrix<Scalar, 6, 1> a_inv;
  if (!dynamics_detail::ldlt_in_place<Scalar, 6>(a, a_inv, rows))
    return DynamicsStatus::singular_constraints;
  dynamics_detail::forward_substitute<Scalar, 6>(a, rhs, rows);
  for (int r = 0; r < rows; ++r) rhs(r) *= a_inv(r);
  dynamics_detail::back_substitute<Scalar, 6>(a, rhs, rows);
  out.lambda.resize(rows);
  for (int r = 0; r < rows; ++r) {
    out.lambda(r) = rhs(r);
    dy.noalias() += (d_inv.cwiseProduct(z.col(r))) * rhs(r);
  }
  out.qdd = dy;
  fast::ltdl_solve_l<Scalar>(t.H, out.qdd);
  return DynamicsStatus::ok;
}

// ------------------------------------------------------------------------------------------
// Stance-pivot chain
// ------------------------------------------------------------------------------------------

/// Chain coordinates [q0, stance hip, knee, ankle, swing hip, knee, ankle] from q0 and the six
/// URDF joint angles in joint_names order.
template <class Scalar, class DJ>
Vector7<Scalar> chain_coordinates(Side stance, const Scalar& q0,
                                  const Eigen::MatrixBase<DJ>& joints) noexcept {
  Vector7<Scalar> c;
  c(0) = q0;
  const auto s = static_cast<Eigen::Index>(3 * static_cast<int>(stance));
  const auto w = static_cast<Eigen::Index>(3 * static_cast<int>(other(stance)));
  for (Eigen::Index k = 0; k < 3; ++k) {
    c(1 + k) = joints(s + k);
    c(4 + k) = joints(w + k);
  }
  return c;
}

/// The six URDF joint entries (joint_names order) of a chain vector (angles or torques);
/// entry 0 (q0, or the pivot moment) is dropped.
template <class Scalar, class DC>
Vector6<Scalar> chain_to_joints(Side stance, const Eigen::MatrixBase<DC>& chain) noexcept {
  Vector6<Scalar> j;
  const auto s = static_cast<Eigen::Index>(3 * static_cast<int>(stance));
  const auto w = static_cast<Eigen::Index>(3 * static_cast<int>(other(stance)));
  for (Eigen::Index k = 0; k < 3; ++k) {
    j(s + k) = chain(1 + k);
    j(w + k) = chain(4 + k);
  }
  return j;
}

/// H(q), 7×7, of the stance-pivot chain (q in chain coordinates).
template <class Scalar, class DQ>
void mass_matrix(const StanceChainParameters<Scalar>& par, const Eigen::MatrixBase<DQ>& q,
                 Matrix7<Scalar>& H) noexcept {
  generated::stance_chain::mass_matrix<Scalar>(par.p, Vector7<Scalar>(q), H);
}

/// C(q, q̇), 7×7, of the stance-pivot chain.
template <class Scalar, class DQ, class DV>
void coriolis_matrix(const StanceChainParameters<Scalar>& par, const Eigen::MatrixBase<DQ>& q,
                     const Eigen::MatrixBase<DV>& qd, Matrix7<Scalar>& C) noexcept {
  generated::stance_chain::coriolis_matrix<Scalar>(par.p, Vector7<Scalar>(q),
                                                   Vector7<Scalar>(qd), C);
}

/// C(q, q̇) q̇, 7, of the stance-pivot chain.
template <class Scalar, class DQ, class DV>
void coriolis_times_velocity(const StanceChainParameters<Scalar>& par,
                             const Eigen::MatrixBase<DQ>& q, const Eigen::MatrixBase<DV>& qd,
                             Vector7<Scalar>& cqd) noexcept {
  generated::stance_chain::coriolis_times_velocity<Scalar>(par.p, Vector7<Scalar>(q),
                                                           Vector7<Scalar>(qd), cqd);
}

/// G(q), 7, of the stance-pivot chain.
template <class Scalar, class DQ>
void gravity_vector(const StanceChainParameters<Scalar>& par, const Eigen::MatrixBase<DQ>& q,
                    Vector7<Scalar>& G) noexcept {
  generated::stance_chain::gravity<Scalar>(par.p, Vector7<Scalar>(q), G);
}

/// Regressor Y (7 × 21) with Y θ = H q̈_r + C(q, q̇) q̇_r + G; θ = par.theta for the model.
template <class Scalar, class DQ, class DV, class DVR, class DAR>
void regressor(const StanceChainParameters<Scalar>& par, const Eigen::MatrixBase<DQ>& q,
               const Eigen::MatrixBase<DV>& qd, const Eigen::MatrixBase<DVR>& qd_r,
               const Eigen::MatrixBase<DAR>& qdd_r,
               Eigen::Matrix<Scalar, 7, generated::stance_chain::base_param_count>& Y) noexcept {
  generated::stance_chain::regressor<Scalar>(par.p, Vector7<Scalar>(q), Vector7<Scalar>(qd),
                                             Vector7<Scalar>(qd_r), Vector7<Scalar>(qdd_r), Y);
}

/// Inverse dynamics of the chain (eq. 31): [τ0, τ] = H q̈ + C q̇ + G in chain order; τ0 is the
/// moment the ground exerts about the pivot (zero for a freely pivoting foot).
template <class Scalar, class DQ, class DV, class DA>
void inverse_dynamics(const StanceChainParameters<Scalar>& par, const Eigen::MatrixBase<DQ>& q,
                      const Eigen::MatrixBase<DV>& qd, const Eigen::MatrixBase<DA>& qdd,
                      Vector7<Scalar>& tau) noexcept {
  const Vector7<Scalar> aa(qdd);
  Matrix7<Scalar> H;
  Vector7<Scalar> cqd, G;
  generated::stance_chain::dynamics_terms<Scalar>(par.p, Vector7<Scalar>(q), Vector7<Scalar>(qd),
                                                  H, cqd, G);
  tau = cqd + G;
  tau.noalias() += H * aa;
}

/// Forward dynamics of the chain: q̈ = H⁻¹ (τ − C q̇ − G) with τ in chain order (τ(0) the moment
/// applied at the pivot: 0 for a pinned pivot), by a fixed-size Cholesky factorization.
template <class Scalar, class DQ, class DV, class DT>
DynamicsStatus forward_dynamics(const StanceChainParameters<Scalar>& par,
                                const Eigen::MatrixBase<DQ>& q, const Eigen::MatrixBase<DV>& qd,
                                const Eigen::MatrixBase<DT>& tau, Vector7<Scalar>& qdd) noexcept {
  Matrix7<Scalar> H;
  Vector7<Scalar> cqd, G;
  generated::stance_chain::dynamics_terms<Scalar>(par.p, Vector7<Scalar>(q), Vector7<Scalar>(qd),
                                                  H, cqd, G);
  const Eigen::LLT<Matrix7<Scalar>> llt(H);
  if (llt.info() != Eigen::Success) return DynamicsStatus::singular_mass_matrix;
  qdd = llt.solve(Vector7<Scalar>(tau - cqd - G));
  return DynamicsStatus::ok;
}

}  // namespace biped7
