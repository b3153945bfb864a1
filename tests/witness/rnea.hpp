#pragma once
/// \file rnea.hpp
/// Recursive algorithms on a planar kinematic tree, written by hand from the Model: the
/// recursive Newton–Euler inverse dynamics (RNEA), the composite-rigid-body algorithm (CRBA)
/// for H, forward kinematics and the kinetic and potential energies.
///
/// They are the independent witness of the generated closed form (generated/*.hpp, from
/// tools/codegen/derive_dynamics.py): they share no code and no derivation with it, only the
/// Model. They also serve as a generic path for trees the generator does not cover.
///
/// Everything is computed in the world frame, in the sagittal plane (x forward, z up; gravity
/// along −z). A pitch θ about +y maps body (x, z) to (x cos θ + z sin θ, −x sin θ + z cos θ);
/// an angular velocity ω about +y gives a point at r the velocity ω × r = ω (r_z, −r_x), and a
/// force f at r the moment (r × f)_y = r_z f_x − r_x f_z.

#include <array>
#include <cmath>
#include <cstddef>

#include <Eigen/Core>

#include "biped7/model/contact_state.hpp"
#include "biped7/model/model.hpp"

namespace biped7 {

/// std::array sized by a (non-negative) int, as Eigen sizes are.
template <class T, int N>
using NArray = std::array<T, static_cast<std::size_t>(N)>;

/// The kind of joint that moves a body of a PlanarTree relative to its parent.
enum class PlanarJointType : int {
  revolute = 0,     ///< rotation about +y through the joint origin: θ = θ_parent + offset + sign q
  prismatic_x = 1,  ///< translation by q along the x axis of the joint frame
  prismatic_z = 2,  ///< translation by q along the z axis of the joint frame
};

/// A planar tree of N bodies, each moved by one joint (coordinate), read-only once built.
///
/// Body i's frame has its origin at its joint; its pitch is θ_parent + joint_pitch[i]
/// (+ axis_sign[i] q for a revolute joint). Bodies are ordered so that parent[i] < i.
template <int N>
struct PlanarTree {
  NArray<int, N> parent{};                ///< parent body, −1 for the world
  NArray<int, N> coordinate{};            ///< index of the body's joint in q
  NArray<PlanarJointType, N> type{};      ///< joint kind
  NArray<Vector2d, N> joint_origin{};     ///< joint origin in the parent body frame [m]
  NArray<double, N> joint_pitch{};        ///< fixed pitch of the joint frame [rad]
  NArray<double, N> axis_sign{};          ///< +1 or −1: the sense of a revolute coordinate
  NArray<double, N> mass{};               ///< body mass [kg]
  NArray<Vector2d, N> com{};              ///< centre of mass in the body frame [m]
  NArray<double, N> inertia{};            ///< pitch inertia about the centre of mass [kg m²]
  double gravity = 9.81;                      ///< g along world −z [m/s²]
};

/// Per-body world-frame kinematics of a PlanarTree (positions, velocities, accelerations).
template <class Scalar, int N>
struct PlanarTreeState {
  NArray<Scalar, N> angle{};                                 ///< body pitch [rad]
  NArray<Scalar, N> omega{};                                 ///< angular velocity [rad/s]
  NArray<Scalar, N> alpha{};                                 ///< angular acceleration [rad/s²]
  NArray<Eigen::Matrix<Scalar, 2, 1>, N> origin{};           ///< body origin [m]
  NArray<Eigen::Matrix<Scalar, 2, 1>, N> velocity{};         ///< body origin velocity [m/s]
  NArray<Eigen::Matrix<Scalar, 2, 1>, N> acceleration{};     ///< origin acceleration [m/s²]
  NArray<Eigen::Matrix<Scalar, 2, 1>, N> com{};              ///< centre of mass [m]
  NArray<Eigen::Matrix<Scalar, 2, 1>, N> com_velocity{};     ///< [m/s]
  NArray<Eigen::Matrix<Scalar, 2, 1>, N> com_acceleration{}; ///< [m/s²]
};

namespace rnea_detail {

template <class Scalar>
using V2 = Eigen::Matrix<Scalar, 2, 1>;

template <class Scalar>
inline V2<Scalar> rot(const Scalar& theta, const V2<Scalar>& v) noexcept {
  using std::cos;
  using std::sin;
  const Scalar c = cos(theta);
  const Scalar s = sin(theta);
  return V2<Scalar>(v.x() * c + v.y() * s, -v.x() * s + v.y() * c);
}

/// ω × r for ω about +y.
template <class Scalar>
inline V2<Scalar> wcross(const Scalar& w, const V2<Scalar>& r) noexcept {
  return V2<Scalar>(w * r.y(), -w * r.x());
}

/// (r × f)_y.
template <class Scalar>
inline Scalar moment(const V2<Scalar>& r, const V2<Scalar>& f) noexcept {
  return r.y() * f.x() - r.x() * f.y();
}

template <class Scalar, int N>
inline V2<Scalar> cast2(const Vector2d& v) noexcept {
  return V2<Scalar>(Scalar(v.x()), Scalar(v.y()));
}

/// Unit vector of a prismatic joint in its joint frame.
inline Vector2d prismatic_axis(PlanarJointType t) noexcept {
  return t == PlanarJointType::prismatic_x ? Vector2d(1, 0) : Vector2d(0, 1);
}

}  // namespace rnea_detail

/// Forward kinematics with velocities and accelerations (the forward pass of the RNEA).
/// \param q, qd, qdd  N joint positions [m or rad], velocities and accelerations
template <class Scalar, int N, class D1, class D2, class D3>
void planar_tree_kinematics(const PlanarTree<N>& tree, const Eigen::MatrixBase<D1>& q,
                            const Eigen::MatrixBase<D2>& qd, const Eigen::MatrixBase<D3>& qdd,
                            PlanarTreeState<Scalar, N>& s) noexcept {
  using namespace rnea_detail;
  for (int i = 0; i < N; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    const int p = tree.parent[iu];
    const auto pu = static_cast<std::size_t>(p < 0 ? 0 : p);
    const Scalar th_p = p < 0 ? Scalar(0) : s.angle[pu];
    const Scalar w_p = p < 0 ? Scalar(0) : s.omega[pu];
    const Scalar a_p = p < 0 ? Scalar(0) : s.alpha[pu];
    const V2<Scalar> o_p = p < 0 ? V2<Scalar>::Zero() : s.origin[pu];
    const V2<Scalar> v_p = p < 0 ? V2<Scalar>::Zero() : s.velocity[pu];
    const V2<Scalar> acc_p = p < 0 ? V2<Scalar>::Zero() : s.acceleration[pu];
    const auto k = static_cast<Eigen::Index>(tree.coordinate[iu]);
    const Scalar qi = q(k), qdi = qd(k), qddi = qdd(k);
    const Scalar phi = th_p + Scalar(tree.joint_pitch[iu]);  // joint frame pitch
    V2<Scalar> r = rot(th_p, cast2<Scalar, N>(tree.joint_origin[iu]));
    V2<Scalar> slide_v = V2<Scalar>::Zero();
    V2<Scalar> slide_a = V2<Scalar>::Zero();
    if (tree.type[iu] == PlanarJointType::revolute) {
      const Scalar sg(tree.axis_sign[iu]);
      s.angle[iu] = phi + sg * qi;
      s.omega[iu] = w_p + sg * qdi;
      s.alpha[iu] = a_p + sg * qddi;
    } else {
      const V2<Scalar> e = rot(phi, cast2<Scalar, N>(prismatic_axis(tree.type[iu])));
      r += e * qi;
      slide_v = e * qdi;
      // d/dt of e q' in the rotating parent: ω × e q' + e q''; the other ω × e q' comes from
      // d/dt (ω × r).
      slide_a = e * qddi + Scalar(2) * wcross(w_p, V2<Scalar>(e * qdi));
      s.angle[iu] = phi;
      s.omega[iu] = w_p;
      s.alpha[iu] = a_p;
    }
    s.origin[iu] = o_p + r;
    s.velocity[iu] = v_p + wcross(w_p, r) + slide_v;
    s.acceleration[iu] = acc_p + wcross(a_p, r) - w_p * w_p * r + slide_a;
    const V2<Scalar> rc = rot(s.angle[iu], cast2<Scalar, N>(tree.com[iu]));
    const Scalar w = s.omega[iu];
    s.com[iu] = s.origin[iu] + rc;
    s.com_velocity[iu] = s.velocity[iu] + wcross(w, rc);
    s.com_acceleration[iu] = s.acceleration[iu] + wcross(s.alpha[iu], rc) - w * w * rc;
  }
}

/// Recursive Newton–Euler inverse dynamics: the generalized forces tau = H qdd + C qd + G
/// with no external force (Luh, Walker & Paul 1980, in the world frame).
/// \param[out] tau N generalized forces [N or N·m]
template <class Scalar, int N, class D1, class D2, class D3>
void rnea(const PlanarTree<N>& tree, const Eigen::MatrixBase<D1>& q,
          const Eigen::MatrixBase<D2>& qd, const Eigen::MatrixBase<D3>& qdd,
          Eigen::Matrix<Scalar, N, 1>& tau) noexcept {
  using namespace rnea_detail;
  PlanarTreeState<Scalar, N> s;
  planar_tree_kinematics<Scalar, N>(tree, q, qd, qdd, s);
  NArray<V2<Scalar>, N> f;  // force of the parent on body i (world)
  NArray<Scalar, N> n;      // moment of the parent on body i about its origin
  const V2<Scalar> g(Scalar(0), Scalar(tree.gravity));  // −(gravity vector)
  for (int i = 0; i < N; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    const Scalar m(tree.mass[iu]);
    // Newton and Euler for the body alone: f = m (a_c − g_vec), n = I α + (c − o) × f.
    f[iu] = m * (s.com_acceleration[iu] + g);
    n[iu] = Scalar(tree.inertia[iu]) * s.alpha[iu] +
            moment(V2<Scalar>(s.com[iu] - s.origin[iu]), f[iu]);
  }
  for (int i = N - 1; i >= 0; --i) {
    const auto iu = static_cast<std::size_t>(i);
    const auto k = static_cast<Eigen::Index>(tree.coordinate[iu]);
    if (tree.type[iu] == PlanarJointType::revolute) {
      tau(k) = Scalar(tree.axis_sign[iu]) * n[iu];
    } else {
      const Scalar th_p = tree.parent[iu] < 0
                              ? Scalar(0)
                              : s.angle[static_cast<std::size_t>(tree.parent[iu])];
      const V2<Scalar> e = rot(Scalar(th_p + Scalar(tree.joint_pitch[iu])),
                               cast2<Scalar, N>(prismatic_axis(tree.type[iu])));
      tau(k) = e.dot(f[iu]);
    }
    const int p = tree.parent[iu];
    if (p >= 0) {
      // The child's joint load acts on the parent with the opposite sign; carry it over,
      // moving the moment from the child's origin to the parent's.
      const auto pu = static_cast<std::size_t>(p);
      f[pu] += f[iu];
      n[pu] += n[iu] + moment(V2<Scalar>(s.origin[iu] - s.origin[pu]), f[iu]);
    }
  }
}

/// Composite-rigid-body algorithm: H(q), N×N, from the composite inertia of every subtree
/// (mass, first moment and inertia about the world origin) paired with the joints' unit
/// twists: H_ij = S_i^T (I^c_j S_j) for i an ancestor of j or i = j.
template <class Scalar, int N, class D1>
void crba(const PlanarTree<N>& tree, const Eigen::MatrixBase<D1>& q,
          Eigen::Matrix<Scalar, N, N>& H) noexcept {
  using namespace rnea_detail;
  const Eigen::Matrix<Scalar, N, 1> zero = Eigen::Matrix<Scalar, N, 1>::Zero();
  PlanarTreeState<Scalar, N> s;
  planar_tree_kinematics<Scalar, N>(tree, q, zero, zero, s);
  // Composite inertia of the subtree of i, about the world origin.
  NArray<Scalar, N> cm;
  NArray<V2<Scalar>, N> ch;
  NArray<Scalar, N> ci;
  for (int i = 0; i < N; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    const Scalar m(tree.mass[iu]);
    cm[iu] = m;
    ch[iu] = m * s.com[iu];
    ci[iu] = Scalar(tree.inertia[iu]) + m * s.com[iu].squaredNorm();
  }
  for (int i = N - 1; i >= 0; --i) {
    const int p = tree.parent[static_cast<std::size_t>(i)];
    if (p < 0) continue;
    const auto iu = static_cast<std::size_t>(i), pu = static_cast<std::size_t>(p);
    cm[pu] += cm[iu];
    ch[pu] += ch[iu];
    ci[pu] += ci[iu];
  }
  // Unit twist of joint i as (ω, v0): v(x) = v0 + ω × x, v0 the velocity of the point at the
  // world origin.
  NArray<Scalar, N> tw;
  NArray<V2<Scalar>, N> tv;
  for (int i = 0; i < N; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    if (tree.type[iu] == PlanarJointType::revolute) {
      tw[iu] = Scalar(tree.axis_sign[iu]);
      tv[iu] = -wcross(tw[iu], s.origin[iu]);
    } else {
      const int p = tree.parent[iu];
      const Scalar th_p = p < 0 ? Scalar(0) : s.angle[static_cast<std::size_t>(p)];
      tw[iu] = Scalar(0);
      tv[iu] = rot(Scalar(th_p + Scalar(tree.joint_pitch[iu])),
                   cast2<Scalar, N>(prismatic_axis(tree.type[iu])));
    }
  }
  H.setZero();
  for (int j = 0; j < N; ++j) {
    const auto ju = static_cast<std::size_t>(j);
    // Momentum of composite j moving with twist j: L = M v0 + ω × h, K_O = I_O ω + h × v0.
    const V2<Scalar> L = cm[ju] * tv[ju] + wcross(tw[ju], ch[ju]);
    const Scalar K = ci[ju] * tw[ju] + moment(ch[ju], tv[ju]);
    for (int i = j; i >= 0; i = tree.parent[static_cast<std::size_t>(i)]) {
      const auto iu = static_cast<std::size_t>(i);
      const Scalar hij = tw[iu] * K + tv[iu].dot(L);
      const auto a = static_cast<Eigen::Index>(tree.coordinate[iu]);
      const auto b = static_cast<Eigen::Index>(tree.coordinate[ju]);
      H(a, b) = hij;
      H(b, a) = hij;
    }
  }
}

/// Kinetic energy ½ Σ (m |v_c|² + I ω²) [J], from the body velocities (not from H).
template <class Scalar, int N, class D1, class D2>
Scalar kinetic_energy(const PlanarTree<N>& tree, const Eigen::MatrixBase<D1>& q,
                      const Eigen::MatrixBase<D2>& qd) noexcept {
  const Eigen::Matrix<Scalar, N, 1> zero = Eigen::Matrix<Scalar, N, 1>::Zero();
  PlanarTreeState<Scalar, N> s;
  planar_tree_kinematics<Scalar, N>(tree, q, qd, zero, s);
  Scalar t(0);
  for (std::size_t i = 0; i < static_cast<std::size_t>(N); ++i)
    t += Scalar(0.5) * (Scalar(tree.mass[i]) * s.com_velocity[i].squaredNorm() +
                        Scalar(tree.inertia[i]) * s.omega[i] * s.omega[i]);
  return t;
}

/// Potential energy Σ m g z_c [J] (zero at world z = 0).
template <class Scalar, int N, class D1>
Scalar potential_energy(const PlanarTree<N>& tree, const Eigen::MatrixBase<D1>& q) noexcept {
  const Eigen::Matrix<Scalar, N, 1> zero = Eigen::Matrix<Scalar, N, 1>::Zero();
  PlanarTreeState<Scalar, N> s;
  planar_tree_kinematics<Scalar, N>(tree, q, zero, zero, s);
  Scalar v(0);
  for (std::size_t i = 0; i < static_cast<std::size_t>(N); ++i)
    v += Scalar(tree.mass[i]) * Scalar(tree.gravity) * s.com[i].y();
  return v;
}

/// World position of a point fixed in a body (body frame coordinates `point`) [m].
template <class Scalar, int N, class D1>
Eigen::Matrix<Scalar, 2, 1> body_point(const PlanarTree<N>& tree, const Eigen::MatrixBase<D1>& q,
                                       int body, const Vector2d& point) noexcept {
  const Eigen::Matrix<Scalar, N, 1> zero = Eigen::Matrix<Scalar, N, 1>::Zero();
  PlanarTreeState<Scalar, N> s;
  planar_tree_kinematics<Scalar, N>(tree, q, zero, zero, s);
  const auto b = static_cast<std::size_t>(body);
  return s.origin[b] + rnea_detail::rot(s.angle[b], rnea_detail::cast2<Scalar, N>(point));
}

/// Body indices of the floating-base tree: 0, 1 the massless x and z sliders, 2 the torso,
/// 3–5 the left thigh, shank, foot, 6–8 the right ones. The coordinates are those of the
/// floating-base model: q = [base_x, base_z, base_pitch, joints in joint_names order].
inline constexpr int floating_base_foot_body(Side side) noexcept {
  return side == Side::left ? 5 : 8;
}

/// The floating-base tree of a Model (9 bodies, 9 coordinates; see floating_base_foot_body).
inline PlanarTree<9> make_floating_base_tree(const Model& model, double gravity = 9.81) {
  PlanarTree<9> t;
  t.gravity = gravity;
  for (int i = 0; i < 9; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    t.parent[iu] = i - 1;
    t.coordinate[iu] = i;
    t.type[iu] = PlanarJointType::revolute;
    t.joint_origin[iu] = Vector2d::Zero();
    t.com[iu] = Vector2d::Zero();  // Eigen leaves vectors uninitialized: the sliders need it
    t.axis_sign[iu] = 1;
  }
  t.type[0] = PlanarJointType::prismatic_x;
  t.type[1] = PlanarJointType::prismatic_z;
  t.mass[2] = model.torso.mass;
  t.com[2] = model.torso.com;
  t.inertia[2] = model.torso.inertia;
  for (int sd = 0; sd < 2; ++sd) {
    const Leg& leg = model.legs[static_cast<std::size_t>(sd)];
    const auto b = static_cast<std::size_t>(3 + 3 * sd);
    t.parent[b] = 2;  // both hips hang from the torso
    t.joint_origin[b] = leg.hip_origin;
    t.joint_origin[b + 1] = leg.knee_origin;
    t.joint_origin[b + 2] = leg.ankle_origin;
    const LinkInertia* li[3] = {&leg.thigh, &leg.shank, &leg.foot};
    for (std::size_t k = 0; k < 3; ++k) {
      t.mass[b + k] = li[k]->mass;
      t.com[b + k] = li[k]->com;
      t.inertia[b + k] = li[k]->inertia;
    }
  }
  return t;
}

/// A point of a foot, in the foot frame.
inline Vector2d foot_point(const Leg& leg, FootPoint point) noexcept {
  return point == FootPoint::heel ? leg.heel : (point == FootPoint::toe ? leg.toe : leg.sole);
}

/// The stance-pivot tree: rooted at a pivot point of the stance foot, fixed at the world
/// origin, on a ground of slope `slope` [rad] (positive uphill). Bodies, in order: stance foot
/// (frame at the pivot), shank (frame at the ankle), thigh (frame at the knee), torso (frame at
/// the stance hip), swing thigh, shank, foot (URDF frames). The coordinates are those of the
/// chain: q = [q0, stance hip, knee, ankle, swing hip, knee, ankle], q0 the foot's rotation
/// relative to the ground; the stance joints turn the reversed chain with sign −1.
inline PlanarTree<7> make_stance_chain_tree(const Model& model, Side stance, FootPoint pivot,
                                            double slope, double gravity = 9.81) {
  const Leg& st = model.leg(stance);
  const Leg& sw = model.leg(other(stance));
  const Vector2d c = foot_point(st, pivot);
  PlanarTree<7> t;
  t.gravity = gravity;
  t.parent = {-1, 0, 1, 2, 3, 4, 5};
  t.coordinate = {0, 3, 2, 1, 4, 5, 6};
  t.type.fill(PlanarJointType::revolute);
  t.joint_pitch = {-slope, 0, 0, 0, 0, 0, 0};  // a foot flat on an uphill slope pitches by −λ
  t.axis_sign = {1, -1, -1, -1, 1, 1, 1};
  t.joint_origin = {Vector2d(0, 0), Vector2d(-c), Vector2d(-st.ankle_origin),
                    Vector2d(-st.knee_origin), Vector2d(sw.hip_origin - st.hip_origin),
                    sw.knee_origin, sw.ankle_origin};
  const LinkInertia* li[7] = {&st.foot, &st.shank, &st.thigh, &model.torso,
                              &sw.thigh, &sw.shank, &sw.foot};
  const Vector2d shift[7] = {c, st.ankle_origin, st.knee_origin, st.hip_origin,
                             Vector2d::Zero(), Vector2d::Zero(), Vector2d::Zero()};
  for (std::size_t i = 0; i < 7; ++i) {
    t.mass[i] = li[i]->mass;
    t.com[i] = li[i]->com - shift[i];
    t.inertia[i] = li[i]->inertia;
  }
  return t;
}

}  // namespace biped7
