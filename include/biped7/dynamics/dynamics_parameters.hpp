#pragma once
/// \file dynamics_parameters.hpp
/// The parameter vectors of the generated dynamics (generated/*.hpp), filled once from a Model:
/// the standard vector p (every length, centre of mass, mass, inertia, contact point, slope and
/// gravity, in the layout of the generated `Param` enums) and the base-parameter vector θ of
/// the regressors (Y θ = H q̈_r + C q̇_r + G).
///
/// Base parameters. With m, h = m c (first moment about a reference point ρ on the link) and
/// I_ρ (pitch inertia about ρ) the kinetic energy of a link is ½ m |v_ρ|² + v_ρ·(ω × R h) +
/// ½ I_ρ ω² and its potential energy g (m z_ρ + (R h)_z): linear in (m, h, I_ρ). If ρ_j of a
/// child link j is a point fixed in its parent p (at e_j from ρ_p, parent frame), the terms in
/// m_j are exactly those of a point mass m_j at e_j on the parent, so m_j can be moved to the
/// parent: m_p += m_j, h_p += m_j e_j, I_p += m_j |e_j|² (children first). What remains is
/// (h, I) per link plus the root's mass (floating base: the total mass; the stance chain's root
/// is pinned, so its mass drops out): 22 parameters for the floating base, 21 for the chain.
/// The tests check Y θ against H q̈ + C q̇ + G and that the stacked regressor has full column
/// rank (no further regrouping is possible).

#include <array>
#include <cstddef>

#include <Eigen/Core>

#include "biped7/model/contact_state.hpp"
#include "biped7/dynamics/generated/floating_base_dynamics.hpp"
#include "biped7/dynamics/generated/floating_base_fast.hpp"
#include "biped7/dynamics/generated/floating_base_regressor.hpp"
#include "biped7/dynamics/generated/stance_chain_dynamics.hpp"
#include "biped7/dynamics/generated/stance_chain_regressor.hpp"
#include "biped7/model/model.hpp"

namespace biped7 {

/// Gravitational acceleration used when none is given [m/s²] (GaitParams::gravity's default).
inline constexpr double default_gravity = 9.81;

namespace dynamics_detail {

/// Writes the 24 leg entries in the order of the generated leg block, starting at `first`.
template <class Vec>
void write_leg(Vec& p, int first, const Leg& leg) {
  const Vector2d* points[] = {&leg.hip_origin, &leg.knee_origin, &leg.ankle_origin};
  int k = first;
  for (const Vector2d* v : points) {
    p(k++) = v->x();
    p(k++) = v->y();
  }
  for (const LinkInertia* li : {&leg.thigh, &leg.shank, &leg.foot}) {
    p(k++) = li->mass;
    p(k++) = li->com.x();
    p(k++) = li->com.y();
    p(k++) = li->inertia;
  }
  for (const Vector2d* v : {&leg.heel, &leg.toe, &leg.sole}) {
    p(k++) = v->x();
    p(k++) = v->y();
  }
}

/// Standard parameters of a link about a point r of its frame: (m, h = m (c − r), I_r).
struct Lumped {
  double m = 0;
  Vector2d h{0, 0};
  double inertia = 0;
};

inline Lumped about(const LinkInertia& li, const Vector2d& r) {
  const Vector2d d = li.com - r;
  return {li.mass, li.mass * d, li.inertia + li.mass * d.squaredNorm()};
}

/// Moves the mass of `child` (reference point at e in the parent's frame, from the parent's
/// reference point) into `parent`.
inline void merge(Lumped& parent, Lumped& child, const Vector2d& e) {
  parent.m += child.m;
  parent.h += child.m * e;
  parent.inertia += child.m * e.squaredNorm();
  child.m = 0;
}

}  // namespace dynamics_detail

/// The standard parameter vector of the floating-base model (layout
/// generated::floating_base::param::Param).
inline Eigen::Matrix<double, generated::floating_base::param_count, 1>
floating_base_parameter_vector(const Model& model, double gravity = default_gravity) {
  namespace fb = generated::floating_base;
  Eigen::Matrix<double, fb::param_count, 1> p;
  p(fb::param::torso_mass) = model.torso.mass;
  p(fb::param::torso_com_x) = model.torso.com.x();
  p(fb::param::torso_com_z) = model.torso.com.y();
  p(fb::param::torso_inertia) = model.torso.inertia;
  dynamics_detail::write_leg(p, fb::param::left_hip_origin_x, model.leg(Side::left));
  dynamics_detail::write_leg(p, fb::param::right_hip_origin_x, model.leg(Side::right));
  p(fb::param::gravity) = gravity;
  return p;
}

/// The standard parameter vector of the stance-pivot chain (layout
/// generated::stance_chain::param::Param) for a stance leg, a pivot point of its foot and a slope
/// [rad] (positive uphill).
inline Eigen::Matrix<double, generated::stance_chain::param_count, 1>
stance_chain_parameter_vector(const Model& model, Side stance, FootPoint pivot, double slope,
                              double gravity = default_gravity) {
  namespace sc = generated::stance_chain;
  Eigen::Matrix<double, sc::param_count, 1> p;
  p(sc::param::torso_mass) = model.torso.mass;
  p(sc::param::torso_com_x) = model.torso.com.x();
  p(sc::param::torso_com_z) = model.torso.com.y();
  p(sc::param::torso_inertia) = model.torso.inertia;
  const Leg& st = model.leg(stance);
  dynamics_detail::write_leg(p, sc::param::stance_hip_origin_x, st);
  dynamics_detail::write_leg(p, sc::param::swing_hip_origin_x, model.leg(other(stance)));
  const Vector2d& c = pivot == FootPoint::heel ? st.heel : (pivot == FootPoint::toe ? st.toe : st.sole);
  p(sc::param::pivot_x) = c.x();
  p(sc::param::pivot_z) = c.y();
  p(sc::param::slope) = slope;
  p(sc::param::gravity) = gravity;
  return p;
}

/// The base parameters θ of the floating-base regressor (layout
/// generated::floating_base::base_param::BaseParam), by the regrouping described in the file comment.
inline Eigen::Matrix<double, generated::floating_base::base_param_count, 1>
floating_base_base_parameters(const Model& model) {
  using dynamics_detail::about;
  using dynamics_detail::Lumped;
  using dynamics_detail::merge;
  // Every floating-base link's reference point is its frame origin (its joint).
  std::array<Lumped, 7> l;
  l[0] = about(model.torso, Vector2d::Zero());
  for (std::size_t s = 0; s < 2; ++s) {
    const Leg& leg = model.legs[s];
    const std::size_t b = 1 + 3 * s;
    l[b] = about(leg.thigh, Vector2d::Zero());
    l[b + 1] = about(leg.shank, Vector2d::Zero());
    l[b + 2] = about(leg.foot, Vector2d::Zero());
    merge(l[b + 1], l[b + 2], leg.ankle_origin);  // foot into shank
    merge(l[b], l[b + 1], leg.knee_origin);       // shank into thigh
    merge(l[0], l[b], leg.hip_origin);            // thigh into torso
  }
  Eigen::Matrix<double, generated::floating_base::base_param_count, 1> theta;
  theta(0) = l[0].m;
  for (std::size_t a = 0; a < 7; ++a) {
    const auto k = static_cast<Eigen::Index>(1 + 3 * a);
    theta(k) = l[a].h.x();
    theta(k + 1) = l[a].h.y();
    theta(k + 2) = l[a].inertia;
  }
  return theta;
}

/// The base parameters θ of the stance-chain regressor (layout
/// generated::stance_chain::base_param::BaseParam). Reference points: the pivot (stance foot), the stance
/// ankle (shank), knee (thigh), hip (torso), the frame origins of the swing links.
inline Eigen::Matrix<double, generated::stance_chain::base_param_count, 1>
stance_chain_base_parameters(const Model& model, Side stance, FootPoint pivot) {
  using dynamics_detail::about;
  using dynamics_detail::Lumped;
  using dynamics_detail::merge;
  const Leg& st = model.leg(stance);
  const Leg& sw = model.leg(other(stance));
  const Vector2d& c = pivot == FootPoint::heel ? st.heel : (pivot == FootPoint::toe ? st.toe : st.sole);
  // chain order: stance foot, shank, thigh, torso, swing thigh, shank, foot
  std::array<Lumped, 7> l = {about(st.foot, c),          about(st.shank, st.ankle_origin),
                             about(st.thigh, st.knee_origin), about(model.torso, st.hip_origin),
                             about(sw.thigh, Vector2d::Zero()), about(sw.shank, Vector2d::Zero()),
                             about(sw.foot, Vector2d::Zero())};
  merge(l[5], l[6], sw.ankle_origin);                  // swing foot into swing shank
  merge(l[4], l[5], sw.knee_origin);                   // swing shank into swing thigh
  merge(l[3], l[4], sw.hip_origin - st.hip_origin);    // swing thigh into torso
  merge(l[2], l[3], -st.knee_origin);                  // torso (at the hip) into stance thigh
  merge(l[1], l[2], -st.ankle_origin);                 // thigh (at the knee) into stance shank
  merge(l[0], l[1], -c);                               // shank (at the ankle) into the foot
  Eigen::Matrix<double, generated::stance_chain::base_param_count, 1> theta;
  for (std::size_t a = 0; a < 7; ++a) {
    const auto k = static_cast<Eigen::Index>(3 * a);
    theta(k) = l[a].h.x();
    theta(k + 1) = l[a].h.y();
    theta(k + 2) = l[a].inertia;
  }
  return theta;
}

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

}  // namespace biped7
