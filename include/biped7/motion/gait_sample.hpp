#pragma once
/// \file gait_sample.hpp
/// One sample of the planned gait (the output of GaitPlan::evaluate, the input of the IK): the
/// phase, the support foot, each foot's ankle and pitch, and the base (torso) motion, each with
/// its first and second time derivatives, in world coordinates (docs/conventions.md).

#include <array>
#include <cstddef>

#include "biped7/core/planar.hpp"
#include "biped7/model/contact_state.hpp"
#include "biped7/model/model.hpp"

namespace biped7 {

/// Which of the two phases of a step (chapter §2) a sample lies in.
enum class Phase : int { double_support = 0, single_support = 1 };

/// "double" or "single", as in the gait CSV.
inline const char* phase_name(Phase phase) noexcept {
  return phase == Phase::double_support ? "double" : "single";
}

/// The motion of one foot at one instant, world frame.
template <class Scalar>
struct FootState {
  Vector2<Scalar> ankle{Vector2<Scalar>::Zero()};     ///< ankle joint centre (x, z) in [m]
  Vector2<Scalar> ankle_d{Vector2<Scalar>::Zero()};   ///< its velocity in [m/s]
  Vector2<Scalar> ankle_dd{Vector2<Scalar>::Zero()};  ///< its acceleration in [m/s²]
  /// World pitch of the foot in [rad], docs/conventions.md sense (positive turns the toe down): the
  /// chapter's foot angle θ_a (eqs. (1)-(2), positive toe-up) is −pitch.
  Scalar pitch{0};
  Scalar pitch_d{0};   ///< [rad/s]
  Scalar pitch_dd{0};  ///< [rad/s²]
  /// cos and sin of pitch, kept with it by set_pitch (the plan has them at hand; the forward
  /// kinematics of a sample reuses them instead of a second sine and cosine).
  Scalar pitch_cos{1};
  Scalar pitch_sin{0};
  /// How the plan holds the foot: flat (heel and toe down), turning about its toe (the heel has
  /// begun to lift) or its heel (the toe not yet down), or free in the air. The plan knows it
  /// exactly from its breakpoints: a heel that has begun to lift is not down however small its
  /// height still is.
  FootContact contact = FootContact::flat;

  /// false while the foot is in the air (between lift-off and strike)
  bool on_ground() const noexcept { return contact != FootContact::free; }
  /// Whether the plan has the heel (toe) on the ground: flat, or turning about it.
  bool heel_down() const noexcept { return contact == FootContact::flat || contact == FootContact::heel; }
  bool toe_down() const noexcept { return contact == FootContact::flat || contact == FootContact::toe; }

  void set_pitch(const Scalar& value, const Scalar& cos_value, const Scalar& sin_value) noexcept {
    pitch = value;
    pitch_cos = cos_value;
    pitch_sin = sin_value;
  }
  void set_pitch(const Scalar& value) noexcept {
    pitch = value;
    sin_cos(value, pitch_sin, pitch_cos);
  }
};

/// The motion of the base (the `torso` frame, at the hip joint centre), world frame.
template <class Scalar>
struct BaseState {
  Vector2<Scalar> position{Vector2<Scalar>::Zero()};      ///< (x, z) in [m]
  Vector2<Scalar> velocity{Vector2<Scalar>::Zero()};      ///< [m/s]
  Vector2<Scalar> acceleration{Vector2<Scalar>::Zero()};  ///< [m/s²]
  Scalar pitch{0};     ///< torso pitch in [rad], positive leans forward
  Scalar pitch_d{0};   ///< [rad/s]
  Scalar pitch_dd{0};  ///< [rad/s²]
};

/// One sample of the gait.
template <class Scalar>
struct GaitSample {
  Scalar time{0};  ///< [s]
  /// Step index k (0-based): step k spans [k T_c, (k+1) T_c), its double support first. The
  /// final double support, after the last step lands, has index step_count().
  int step = 0;
  Phase phase = Phase::double_support;
  /// The stance foot of single support, the front foot of double support (docs/conventions.md).
  Side support = Side::right;
  std::array<FootState<Scalar>, 2> feet{};  ///< indexed by Side
  BaseState<Scalar> base{};

  const FootState<Scalar>& foot(Side side) const noexcept { return feet[static_cast<std::size_t>(side)]; }
  FootState<Scalar>& foot(Side side) noexcept { return feet[static_cast<std::size_t>(side)]; }
};

}  // namespace biped7
