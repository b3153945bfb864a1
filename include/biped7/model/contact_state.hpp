#pragma once
/// \file contact_state.hpp
/// Which points of the feet touch the ground: what the gait plan holds each foot by, and the
/// contact state that forward dynamics and the stance-pivot chain take.

namespace biped7 {

/// A contact point of a foot (Leg::heel, Leg::toe, Leg::sole in the foot frame).
enum class FootPoint : int { heel = 0, toe = 1, sole = 2 };

/// How one foot touches the ground.
enum class FootContact : int {
  free = 0,  ///< in the air: no constraint
  flat = 1,  ///< held flat: the sole point and the foot pitch are fixed (3 constraints)
  heel = 2,  ///< pivoting about the heel point, which is fixed (2 constraints)
  toe = 3,   ///< pivoting about the toe point, which is fixed (2 constraints)
};

/// "none", "flat", "heel" or "toe", as the simulation CSV's contact_<side> columns write it.
inline constexpr const char* contact_name(FootContact c) noexcept {
  return c == FootContact::flat ? "flat" : (c == FootContact::heel ? "heel" : (c == FootContact::toe ? "toe" : "none"));
}

/// The point of the foot that a contact holds: its heel or toe, or for a flat foot its sole
/// point (with the foot's pitch).
inline constexpr FootPoint contact_point(FootContact c) noexcept {
  return c == FootContact::heel ? FootPoint::heel : (c == FootContact::toe ? FootPoint::toe : FootPoint::sole);
}

/// Number of scalar constraints that a foot contact imposes.
inline constexpr int constraint_count(FootContact c) noexcept {
  return c == FootContact::flat ? 3 : (c == FootContact::free ? 0 : 2);
}

/// The contact state of both feet, indexed like Model::legs.
struct ContactState {
  FootContact left = FootContact::free;
  FootContact right = FootContact::free;
};

}  // namespace biped7
