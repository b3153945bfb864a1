#pragma once
/// \file impact.hpp
/// Heel strike as a rigid, perfectly inelastic impact (after Westervelt 2003, Lum et al. 1999, as
/// the chapter cites): at touchdown the striking heel's velocity drops to zero in an instant
/// while the stance foot stays held flat. With the floating-base inertia H and the stacked
/// constraint Jacobian J of the stance foot (3 rows) and the striking heel (2 rows),
///   H (q̇⁺ − q̇⁻) = Jᵀ Λ,   J q̇⁺ = 0   ⇒   Λ = −(J H⁻¹ Jᵀ)⁻¹ J q̇⁻,
/// and the kinetic energy lost is ½ Δq̇ᵀ H Δq̇ ≥ 0. A plan whose heel arrives at rest (J q̇⁻ = 0)
/// suffers no jump.

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "biped7/dynamics/dynamics.hpp"
#include "biped7/core/planar.hpp"

namespace biped7 {

/// The effect of one heel strike on the planned motion.
template <class Scalar>
struct ImpactReport {
  Scalar time{0};                 ///< instant of the strike [s]
  int step = 0;                   ///< the step that the strike begins
  Side striking = Side::left;     ///< the foot that lands
  Vector2<Scalar> heel_velocity{Vector2<Scalar>::Zero()};  ///< striking heel before [m/s], world
  Vector2<Scalar> impulse{Vector2<Scalar>::Zero()};        ///< ground impulse on the heel [N·s], world
  Vector9<Scalar> velocity_jump{Vector9<Scalar>::Zero()};  ///< q̇⁺ − q̇⁻ (floating-base order)
  Scalar max_joint_velocity_jump{0};  ///< largest |Δq̇| of the six joints [rad/s]
  Scalar energy_lost{0};              ///< kinetic energy lost [J]
  Scalar energy_before{0};            ///< kinetic energy just before [J]
  bool pulls = false;                 ///< the impulse would pull the heel into the air
};

namespace impact_detail {

/// The pieces of one impact solve at (q, q̇⁻): H, the stacked constraints J, J q̇⁻, the
/// impulse Λ and the velocity jump Δq̇ = H⁻¹ Jᵀ Λ. Fixed maximum sizes: no allocation.
template <class Scalar>
struct ImpactSolve {
  using MaxVec = Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, 6, 1>;
  Matrix9<Scalar> H;
  ContactConstraints<Scalar> cc;
  MaxVec jv, impulse;
  Vector9<Scalar> jump{Vector9<Scalar>::Zero()};
};

/// Λ = −(J H⁻¹ Jᵀ)⁻¹ J q̇⁻ by two Cholesky factorizations; false if either matrix is singular.
template <class Scalar>
bool solve(const FloatingBaseParameters<Scalar>& par, const ContactState& contacts, const Vector9<Scalar>& q,
           const Vector9<Scalar>& v, ImpactSolve<Scalar>& s) noexcept {
  contact_constraints(par, contacts, q, v, s.cc);
  mass_matrix(par, q, s.H);
  s.jump.setZero();
  s.jv.resize(s.cc.rows);
  s.impulse.resize(s.cc.rows);
  if (s.cc.rows == 0) return true;
  const Eigen::LLT<Matrix9<Scalar>> llt(s.H);
  if (llt.info() != Eigen::Success) return false;
  using HinvJt = Eigen::Matrix<Scalar, 9, Eigen::Dynamic, 0, 9, 6>;
  using MaxMat = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
  const HinvJt Y = llt.solve(s.cc.jacobian.transpose());
  const MaxMat A = s.cc.jacobian * Y;
  const Eigen::LLT<MaxMat> schur(A);
  if (schur.info() != Eigen::Success) return false;
  s.jv.noalias() = s.cc.jacobian * v;
  s.impulse = schur.solve(-s.jv);
  s.jump.noalias() = Y * s.impulse;
  return true;
}

}  // namespace impact_detail

/// The impact of the `striking` heel with the `stance` foot held flat, at floating-base state
/// (q, q̇⁻). Returns false (and leaves `out` zero) if H or J H⁻¹ Jᵀ is singular. No allocation.
/// \param surface_normal upward unit normal of the ground under the heel, to judge `pulls`
template <class Scalar, class DQ, class DV>
bool heel_strike(const FloatingBaseParameters<Scalar>& par, Side stance, const Eigen::MatrixBase<DQ>& q,
                 const Eigen::MatrixBase<DV>& qd_minus, const Vector2<Scalar>& surface_normal,
                 ImpactReport<Scalar>& out) noexcept {
  const Side striking = other(stance);
  out.striking = striking;
  const Vector9<Scalar> v(qd_minus);
  ContactState contacts;
  (stance == Side::left ? contacts.left : contacts.right) = FootContact::flat;
  (striking == Side::left ? contacts.left : contacts.right) = FootContact::heel;
  impact_detail::ImpactSolve<Scalar> s;
  if (!impact_detail::solve(par, contacts, Vector9<Scalar>(q), v, s)) return false;
  out.velocity_jump = s.jump;
  // Rows of the heel in the stacked constraints: the left foot's rows come first.
  const Eigen::Index heel_row = striking == Side::left ? 0 : 3;
  out.heel_velocity = s.jv.template segment<2>(heel_row);
  out.impulse = s.impulse.template segment<2>(heel_row);
  out.max_joint_velocity_jump = out.velocity_jump.template tail<6>().cwiseAbs().maxCoeff();
  out.energy_before = Scalar(0.5) * v.dot(s.H * v);
  out.energy_lost = Scalar(0.5) * out.velocity_jump.dot(s.H * out.velocity_jump);
  out.pulls = out.impulse.dot(surface_normal) < Scalar(0);
  return true;
}

/// The rigid, perfectly inelastic impact onto any contact state (the general form of
/// heel_strike): the feet's contact points of `contacts` are stopped in an instant,
///   H (q̇⁺ − q̇⁻) = Jᵀ Λ,   J q̇⁺ = 0   ⇒   Λ = −(J H⁻¹ Jᵀ)⁻¹ J q̇⁻,
/// with J the stacked constraints of `contacts` (contact_constraints row order). The closed-loop
/// simulation (simulate.hpp) uses it at heel strike (stance foot flat and striking heel) and when
/// a foot turning on its heel comes down flat. Returns false if H or J H⁻¹ Jᵀ is singular. No
/// allocation.
/// \param[out] qd_plus 9 post-impact velocities
/// \param[out] impulse Λ, one per constraint row [N·s, N·m·s]
/// \param[out] energy_lost ½ Δq̇ᵀ H Δq̇ ≥ 0 [J]
template <class Scalar, class DQ, class DV>
bool impact_map(const FloatingBaseParameters<Scalar>& par, const ContactState& contacts,
                const Eigen::MatrixBase<DQ>& q, const Eigen::MatrixBase<DV>& qd_minus,
                Vector9<Scalar>& qd_plus, Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, 6, 1>& impulse,
                Scalar& energy_lost) noexcept {
  const Vector9<Scalar> v(qd_minus);
  qd_plus = v;
  energy_lost = Scalar(0);
  impact_detail::ImpactSolve<Scalar> s;
  if (!impact_detail::solve(par, contacts, Vector9<Scalar>(q), v, s)) return false;
  impulse = s.impulse;
  qd_plus = v + s.jump;
  energy_lost = Scalar(0.5) * s.jump.dot(s.H * s.jump);
  return true;
}

}  // namespace biped7
