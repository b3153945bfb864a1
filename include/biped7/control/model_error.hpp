#pragma once
/// \file model_error.hpp
/// The errors a closed-loop simulation puts in on purpose (set by the options of
/// control/control_config.hpp):
/// - `mass_error` scales each link's mass and pitch inertia in the controller's model by 1 + e
///   (centres of mass and lengths stay exact), so θ̂ starts at the base parameters of that model;
/// - `state_errors` add joint angle and velocity errors to the state at a given time (at t = 0:
///   an initial-state error; later: a push), kept consistent with the held feet: the contact
///   points stay where they are and the velocities admissible.

#include <array>
#include <cstddef>

#include <Eigen/Core>

#include "biped7/control/control_config.hpp"
#include "biped7/control/controller.hpp"
#include "biped7/control/plant.hpp"
#include "biped7/model/contact_state.hpp"
#include "biped7/dynamics/dynamics.hpp"
#include "biped7/model/model.hpp"

namespace biped7 {

/// The robot as the controller believes it: masses and inertias scaled by 1 + mass_error.
inline Model model_with_mass_error(const Model& model, const std::array<double, link_count>& mass_error) {
  Model m = model;
  for (std::size_t i = 0; i < link_count; ++i) {
    LinkInertia& link = link_inertia(m, static_cast<LinkId>(i));
    link.mass *= 1 + mass_error[i];
    link.inertia *= 1 + mass_error[i];
  }
  return m;
}

namespace detail {

// Adds the state error `e` to (q, q̇) with the feet `contacts` held where `anchor` says
// (held_contact_positions, control/plant.hpp). The joint angles move to q_j + e.q by
// Gauss–Newton on the lift of control/controller.hpp: each iterate is the correction nearest
// to the remaining joint error that also takes the contacts back to the anchor. Then q̇ is the
// admissible velocity nearest to q̇_j + e.qd. False if the feet cannot be held (the state is
// then partly changed).
inline bool add_state_error(const FloatingBaseParameters<double>& truth, const ContactState& contacts,
                            const Eigen::Matrix<double, 6, 1>& anchor, const StateError& e, Vector9<double>& q,
                            Vector9<double>& qd) noexcept {
  HeldFeet<double> held;
  const Vector6<double> dq = Eigen::Map<const Vector6<double>>(e.q.data());
  const Vector6<double> dqd = Eigen::Map<const Vector6<double>>(e.qd.data());
  const Vector6<double> target = q.tail<6>() + dq;
  Eigen::Matrix<double, 6, 1> now;
  for (int it = 0; it < 20; ++it) {
    if (hold_feet(truth, contacts, q, qd, held) != ControlStatus::ok) return false;
    held_contact_positions(truth, contacts, q, now);
    const Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1> rhs = (anchor - now).head(held.c.rows);
    Vector9<double> dx;
    lift(held, Vector6<double>(target - q.tail<6>()), rhs, dx);
    q += dx;
    if (dx.cwiseAbs().maxCoeff() < 1e-14) break;
  }
  if (hold_feet(truth, contacts, q, qd, held) != ControlStatus::ok) return false;
  Vector9<double> v;
  lift(held, Vector6<double>(qd.tail<6>() + dqd), Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>::Zero(held.c.rows),
       v);
  qd = v;
  return true;
}

}  // namespace detail

}  // namespace biped7
