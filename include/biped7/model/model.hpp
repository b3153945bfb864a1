#pragma once
/// \file model.hpp
/// The robot: a read-only description of the planar seven-link biped, loaded once from a URDF
/// (see load_model in urdf_loader.hpp) and then shared by every algorithm.
///
/// Planar convention (docs/conventions.md): every vector is the (x, z) pair of a 3-D vector in the
/// sagittal plane, y = 0. A pitch angle θ is a rotation about +y, which maps a vector
/// (x, z) expressed in the rotated frame to (x cos θ + z sin θ, −x sin θ + z cos θ) in the
/// parent frame, so that a positive torso pitch leans the torso's z axis forward (+x).

#include <array>
#include <cmath>
#include <cstddef>
#include <string>

#include <Eigen/Core>

#include "biped7/core/vectors.hpp"

namespace biped7 {

/// The two legs, in the order of the arrays of Model and of the joint vector.
enum class Side : int { left = 0, right = 1 };

/// "left" or "right", as in URDF names and the CSV.
inline const char* side_name(Side side) noexcept { return side == Side::left ? "left" : "right"; }

/// The other leg.
inline Side other(Side side) noexcept { return side == Side::left ? Side::right : Side::left; }

/// Number of actuated joints, in the order of joint_names (URDF joint convention).
inline constexpr std::size_t joint_count = 6;

/// The six URDF joints, in the order used by every joint vector of biped7 and by the gait CSV:
/// left hip, knee, ankle, then right hip, knee, ankle.
inline constexpr std::array<const char*, joint_count> joint_names = {
    "left_hip", "left_knee", "left_ankle", "right_hip", "right_knee", "right_ankle"};

/// Index of a joint of a leg in the joint vector: `joint_index(Side::right, 1)` is right_knee.
/// \param joint 0 hip, 1 knee, 2 ankle
inline constexpr std::size_t joint_index(Side side, std::size_t joint) noexcept {
  return static_cast<std::size_t>(side) * 3 + joint;
}

/// Mass properties of one link, in its own URDF link frame.
struct LinkInertia {
  double mass = 0;         ///< mass in [kg]
  Vector2d com{0, 0};      ///< centre of mass (x, z) in the link frame in [m]
  double inertia = 0;      ///< pitch moment of inertia I_yy about the centre of mass in [kg·m²]
};

/// Limits of one revolute joint, from its URDF `<limit>` (infinite where the URDF gives none).
struct JointLimits {
  double lower = -1e300;   ///< lowest joint angle in [rad]
  double upper = 1e300;    ///< highest joint angle in [rad]
  double effort = 1e300;   ///< largest |torque| in [N·m]
  double velocity = 1e300; ///< largest |velocity| in [rad/s]
};

/// Constants of a leg's inverse kinematics (ik.hpp) that depend only on its knee and ankle
/// origins: computing them once per model instead of once per sample takes two square roots
/// and three divisions off each leg's IK.
struct LegIkConstants {
  Vector2d knee_origin{0, 0};   ///< the origins they were derived from (a staleness check)
  Vector2d ankle_origin{0, 0};
  double thigh_length = 0;      ///< l1 = |knee_origin| in [m]
  double shank_length = 0;      ///< l2 = |ankle_origin| in [m]
  double sum_of_squares = 0;    ///< l1² + l2² in [m²]
  double inv_two_l1_l2 = 0;     ///< 1 / (2 l1 l2) in [1/m²]
  /// sin γ and cos γ of each link vector's hang angle, v = R(γ) (0, −|v|): sin γ = −v_x/|v|,
  /// cos γ = −v_z/|v|.
  double thigh_sin_hang = 0, thigh_cos_hang = 1, shank_sin_hang = 0, shank_cos_hang = 1;
  double hang_difference = 0;   ///< γ_thigh − γ_shank in [rad]

  /// The constants of a leg with these knee and ankle origins (both non-zero).
  static LegIkConstants of(const Vector2d& knee, const Vector2d& ankle) noexcept {
    LegIkConstants c;
    c.knee_origin = knee;
    c.ankle_origin = ankle;
    c.thigh_length = knee.norm();
    c.shank_length = ankle.norm();
    c.sum_of_squares = knee.squaredNorm() + ankle.squaredNorm();
    c.inv_two_l1_l2 = 1.0 / (2.0 * c.thigh_length * c.shank_length);
    c.thigh_sin_hang = -knee.x() / c.thigh_length;
    c.thigh_cos_hang = -knee.y() / c.thigh_length;
    c.shank_sin_hang = -ankle.x() / c.shank_length;
    c.shank_cos_hang = -ankle.y() / c.shank_length;
    c.hang_difference = std::atan2(c.thigh_sin_hang, c.thigh_cos_hang) - std::atan2(c.shank_sin_hang, c.shank_cos_hang);
    return c;
  }
  /// Whether they were derived from exactly these origins.
  bool derived_from(const Vector2d& knee, const Vector2d& ankle) const noexcept {
    return knee_origin.x() == knee.x() && knee_origin.y() == knee.y() && ankle_origin.x() == ankle.x() &&
           ankle_origin.y() == ankle.y();
  }
};

/// One leg: three links (thigh, shank, foot) hung from the torso by hip, knee and ankle.
///
/// Frames: the thigh frame sits at the hip joint centre, the shank frame at the knee, the foot
/// frame at the ankle; at zero joint angles they are parallel to the torso frame (URDF joint
/// origins carry no rotation). The leg hangs along −z.
struct Leg {
  Vector2d hip_origin{0, 0};    ///< hip joint centre in the torso frame in [m]
  Vector2d knee_origin{0, 0};   ///< knee joint centre in the thigh frame in [m]
  Vector2d ankle_origin{0, 0};  ///< ankle joint centre in the shank frame in [m]
  LinkInertia thigh, shank, foot;
  Vector2d heel{0, 0};          ///< heel contact point in the foot frame in [m]
  Vector2d toe{0, 0};           ///< toe contact point in the foot frame in [m]
  Vector2d sole{0, 0};          ///< sole point under the ankle in the foot frame in [m]
  std::array<JointLimits, 3> limits{};  ///< hip, knee, ankle
  /// Derived from knee_origin and ankle_origin by update_ik_constants() (load_model calls it).
  /// The IK uses them only while they match the origins, so a leg edited by hand stays correct,
  /// only slower, until update_ik_constants() is called again.
  LegIkConstants ik_constants;

  /// Recomputes ik_constants from the current knee and ankle origins.
  void update_ik_constants() noexcept { ik_constants = LegIkConstants::of(knee_origin, ankle_origin); }

  /// Thigh length (hip to knee) in [m].
  double thigh_length() const noexcept { return knee_origin.norm(); }
  /// Shank length (knee to ankle) in [m].
  double shank_length() const noexcept { return ankle_origin.norm(); }
  /// The foot profile of the chapter's Fig. 1.7, in [m]: ankle height l_an ...
  double ankle_height() const noexcept { return -sole.y(); }
  /// ... ankle-to-heel l_ab ...
  double ankle_to_heel() const noexcept { return -heel.x(); }
  /// ... and ankle-to-toe l_af.
  double ankle_to_toe() const noexcept { return toe.x(); }
  /// Foot length, heel to toe, in [m].
  double foot_length() const noexcept { return toe.x() - heel.x(); }
};

/// The robot: torso plus two legs, every number read from the URDF.
struct Model {
  std::string name;        ///< the URDF's robot name
  std::string source;      ///< the file it was read from (for error messages)
  LinkInertia torso;       ///< torso mass properties in the torso frame (origin at the hip)
  double torso_length = 0; ///< hip to the top of the torso in [m] (drawing only)
  std::array<Leg, 2> legs; ///< indexed by Side

  const Leg& leg(Side side) const noexcept { return legs[static_cast<std::size_t>(side)]; }
  Leg& leg(Side side) noexcept { return legs[static_cast<std::size_t>(side)]; }

  /// Total mass of the seven links in [kg].
  double total_mass() const noexcept {
    double m = torso.mass;
    for (const Leg& l : legs) m += l.thigh.mass + l.shank.mass + l.foot.mass;
    return m;
  }
};

/// The seven links, in the order of link_names.
enum class LinkId : int { torso, left_thigh, left_shank, left_foot, right_thigh, right_shank, right_foot };

/// Number of links.
inline constexpr std::size_t link_count = 7;

/// URDF link names, in LinkId order.
inline constexpr std::array<const char*, link_count> link_names = {
    "torso", "left_thigh", "left_shank", "left_foot", "right_thigh", "right_shank", "right_foot"};

/// The link of a leg: `leg_link(Side::right, 1)` is right_shank.
/// \param segment 0 thigh, 1 shank, 2 foot
inline constexpr LinkId leg_link(Side side, int segment) noexcept {
  return static_cast<LinkId>(1 + 3 * static_cast<int>(side) + segment);
}

/// The absolute pitch [rad] of every link, in LinkId order, from the base pitch and the six
/// joint angles (joint_names order): a leg's link has the base pitch plus the angles of the
/// joints from the hip down to it.
template <class Scalar, class DQ>
void link_pitches(const Scalar& base_pitch, const Eigen::MatrixBase<DQ>& joints,
                  Scalar (&pitch)[link_count]) noexcept {
  pitch[0] = base_pitch;
  for (Side side : {Side::left, Side::right}) {
    Scalar p = base_pitch;
    for (std::size_t j = 0; j < 3; ++j) {
      p += Scalar(joints[static_cast<Eigen::Index>(joint_index(side, j))]);
      pitch[static_cast<std::size_t>(leg_link(side, static_cast<int>(j)))] = p;
    }
  }
}

/// Mass properties of a link.
inline const LinkInertia& link_inertia(const Model& model, LinkId link) noexcept {
  if (link == LinkId::torso) return model.torso;
  const int i = static_cast<int>(link) - 1;
  const Leg& leg = model.legs[static_cast<std::size_t>(i / 3)];
  return i % 3 == 0 ? leg.thigh : (i % 3 == 1 ? leg.shank : leg.foot);
}
inline LinkInertia& link_inertia(Model& model, LinkId link) noexcept {
  return const_cast<LinkInertia&>(link_inertia(static_cast<const Model&>(model), link));
}

/// Index in the floating-base coordinates q = (base x, base z, base pitch, joints in
/// joint_names order) of the hip joint of `side`'s leg; its knee and ankle follow. A foot's
/// world pitch is q(2) plus its leg's three joints.
inline constexpr int first_joint_coordinate(Side side) noexcept { return 3 + 3 * static_cast<int>(side); }

/// A link's length in [m]: torso hip to top, thigh hip to knee, shank knee to ankle, foot heel
/// to toe.
inline double link_length(const Model& model, LinkId link) noexcept {
  if (link == LinkId::torso) return model.torso_length;
  const int i = static_cast<int>(link) - 1;
  const Leg& leg = model.legs[static_cast<std::size_t>(i / 3)];
  return i % 3 == 0 ? leg.thigh_length() : (i % 3 == 1 ? leg.shank_length() : leg.foot_length());
}

/// A centre of mass measured along its link and across it, in [m].
struct AlongAcross {
  double along = 0;   ///< along the link's axis from its joint
  double across = 0;  ///< perpendicular to the axis
};

/// Where a link's centre of mass lies relative to the link: for the torso, along = height above
/// the hip and across = forward of the torso axis; for a thigh or shank, along = distance from
/// the proximal joint towards the distal one and across = forward of that line (at zero angles);
/// for a foot, along = forward of the ankle along the sole and across = above the ankle
/// (negative: below).
inline AlongAcross com_along_across(const Model& model, LinkId link) noexcept {
  const Vector2d& com = link_inertia(model, link).com;
  if (link == LinkId::torso) return {com.y(), com.x()};
  const int i = static_cast<int>(link) - 1;
  const Leg& leg = model.legs[static_cast<std::size_t>(i / 3)];
  if (i % 3 == 2) return {com.x(), com.y()};
  const Vector2d axis = i % 3 == 0 ? leg.knee_origin : leg.ankle_origin;
  const Vector2d u = axis / axis.norm();
  // Forward of a downward axis u = (0, −1) is +x: turn u by −90° about +y.
  const Vector2d v(-u.y(), u.x());
  return {com.dot(u), com.dot(v)};
}

}  // namespace biped7
