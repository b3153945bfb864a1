#pragma once
/// \file contact_plant.hpp
/// The contact plant of the closed-loop simulation (`plant: contact`, control/simulate.hpp): the
/// true floating-base model (dynamics/dynamics.hpp) on unilateral feet with Coulomb friction.
/// Unlike the held plant (control/plant.hpp) it does not know the plan: which points touch the
/// ground follows from the state and the forces alone.
///
/// ## Contact points and modes
/// Each foot touches the ground at its heel and toe (Leg::heel, Leg::toe). A foot whose heel and
/// toe are both on the ground is flat, held by its sole point and its pitch (3 rows, as in
/// forward_dynamics), and its normal force is split between the heel and the toe by its moment
/// about the sole point: the sole is a straight line, so with a_h, a_t the heel's and toe's
/// offsets along it, f_n = f_h + f_t and n_y = −(a_h f_h + a_t f_t) (tangential forces on the
/// sole line have no moment about the sole point). A foot on one point is held by that point
/// (2 rows). The rows are written in the ground frame under the foot: normal n (up) and tangent
/// t = (n_z, −n_x) (forward). A sticking foot keeps its tangential row; a sliding foot drops it
/// and instead feels the kinetic friction −μ s f_n along t (s = ±1 the sign of its slip), which
/// enters the equations through the normal row's force direction:
///   H q̈ + C q̇ + G = Sᵀ τ + Dᵀ λ,   A q̈ = −Ȧ q̇,   D = A + (−μ s) T (the sliding rows),
/// a non-symmetric KKT system when a foot slides, solved by the Schur complement A H⁻¹ Dᵀ
/// (L D Lᵀ when no foot slides, Gaussian elimination with partial pivoting when one does; at most 6×6).
///
/// ## The active set (solved at every integration step, not taken from the plan)
/// Starting from the points in contact, the mode is corrected until it is consistent:
/// - a point whose normal force would pull (f < 0) is released: lift-off (a flat foot tips onto
///   the other point, a foot on one point becomes free);
/// - a released point still touching the ground that would accelerate into it is taken back;
/// - a sticking foot whose tangential force leaves the friction cone (|f_t| > μ f_n) slides,
///   against the force that would have held it; a sliding foot whose slip has stopped sticks
///   again (what is left of its slip velocity, below 1 µm/s, is removed by an impact onto the
///   new mode, which leaves a foot that still slides sliding, and is counted in the impact
///   losses), and slides the other way if the cone cannot hold it.
/// The mode is then held over one RK4 step, up to the first event inside it.
///
/// ## Events located in time: touchdowns and stopping slips
/// A point in the air that ends an RK4 step below the ground has touched it inside the step, and
/// a sliding foot whose slip velocity ends the step reversed has stopped inside it (held beyond
/// that instant, its kinetic friction would push it along and do positive work): the earliest
/// such instant is found by regula falsi (Illinois) on the point's height or the foot's slip
/// velocity over the step (each trial a fresh RK4 step from the step's start), and the state is
/// advanced to it. At a touchdown the rigid inelastic impact (dynamics/impact.hpp's map, here on
/// the mode's own rows in the ground's frame) stops every point then on the ground (sticking
/// impacts); a point whose impulse would pull is left out of the impact and stays free. The
/// energy lost is counted. At a stopped slip the next active-set pass decides (above). A step
/// is cut at most seven times; its eighth part integrates what is left, locating nothing (a
/// point that chatters on the ground is then met at the next step).
///
/// ## Falls
/// The robot has fallen when a point of a link other than a foot (the torso's top, its hip, a
/// knee) reaches the ground, or when the torso pitches beyond `fall_pitch` from upright. A
/// joint turning faster than its URDF velocity limit also ends the run as a fall: the
/// controller has lost the robot (a foot spinning on its toe under torques computed for a
/// flat foot, say), and what follows would not be a motion its motors could make.
///
/// ## Energy bookkeeping
/// The plant integrates on the RK4 stages the work of the joint torques ∫ τᵀ q̇_j and the power of
/// the contact forces ∫ λᵀ D q̇ (the kinetic friction while a foot slides, which dissipates since
/// no slip is carried past its stop, and the rows' drift power, which is negligible); with the
/// impact losses they balance the change of mechanical energy: W_τ = ΔE + E_impact + E_friction.
/// Everything is noexcept and allocation-free.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "biped7/core/planar.hpp"
#include "biped7/dynamics/dynamics.hpp"
#include "biped7/dynamics/ldlt.hpp"
#include "biped7/model/contact_state.hpp"
#include "biped7/model/model.hpp"
#include "biped7/motion/terrain.hpp"

namespace biped7 {

/// The two contact points of a foot that the contact plant knows.
inline constexpr std::size_t foot_points = 2;  // FootPoint::heel, FootPoint::toe

/// How a foot touches the ground in the contact plant: its points and its slip.
struct FootMode {
  std::array<bool, foot_points> on{};  ///< heel, toe on the ground
  int slip = 0;                        ///< 0 sticking, +1 / −1 sliding forward / backward along t

  /// The forward-dynamics contact of these points: both flat, one heel or toe, none free.
  FootContact contact() const noexcept {
    return on[0] && on[1] ? FootContact::flat
                          : (on[0] ? FootContact::heel : (on[1] ? FootContact::toe : FootContact::free));
  }
};

/// Both feet's modes (indexed by Side).
struct ContactMode {
  std::array<FootMode, 2> feet{};
  /// What the feet's sensors report: the contact of each foot.
  ContactState state() const noexcept { return {feet[0].contact(), feet[1].contact()}; }
};

/// The mode that holds the points of a contact state, sticking.
inline ContactMode contact_mode(const ContactState& c) noexcept {
  ContactMode m;
  for (std::size_t s = 0; s < 2; ++s) {
    const FootContact f = s == 0 ? c.left : c.right;
    m.feet[s].on = {f == FootContact::flat || f == FootContact::heel, f == FootContact::flat || f == FootContact::toe};
  }
  return m;
}

/// The ground frame under a foot: upward normal n and forward tangent t = (n_z, −n_x).
struct GroundFrame {
  Vector2<double> normal{0, 1};
  Vector2<double> tangent{1, 0};
};

/// One foot's contact forces from the ground, in its ground frame.
struct FootForces {
  double normal = 0;      ///< f_n, the total normal force [N]
  double tangential = 0;  ///< f_t along the tangent [N]
  std::array<double, foot_points> point{};  ///< the normal force at the heel and at the toe [N]
  double slip_velocity = 0;  ///< the contact point's velocity along the tangent [m/s]
};

/// The contact dynamics at one state and mode.
struct ContactSolution {
  Vector9<double> qdd = Vector9<double>::Zero();
  std::array<FootForces, 2> feet{};
  double contact_power = 0;  ///< λᵀ D q̇: the power of the contact forces [W]
  /// Per foot, heel and toe: normal velocity and acceleration (along n) [m/s, m/s²].
  std::array<std::array<double, foot_points>, 2> normal_velocity{}, normal_acceleration{};
};

/// The geometry the contact dynamics need of each foot: the heel's and toe's offsets from the
/// sole point along the sole [m].
struct FootGeometry {
  std::array<double, foot_points> along{};
  static std::array<FootGeometry, 2> of(const Model& model) noexcept {
    std::array<FootGeometry, 2> g;
    for (Side side : {Side::left, Side::right}) {
      const Leg& leg = model.leg(side);
      g[static_cast<std::size_t>(side)].along = {leg.heel.x() - leg.sole.x(), leg.toe.x() - leg.sole.x()};
    }
    return g;
  }
};

namespace contact_detail {

// The velocity along the ground's tangent of the point that holds a foot in contact c (its
// slip velocity) [m/s].
inline double slip_velocity(FootContact c, const GroundFrame& ground, const FootKinematics<double>& foot,
                            const Vector9<double>& qd) noexcept {
  const Eigen::Index row = 2 * static_cast<Eigen::Index>(contact_point(c));
  return ground.tangent.dot(foot.jacobian.middleRows<2>(row) * qd);
}

// At most six rows (two flat feet): fixed-size storage, the first `rows` used.
using Rows = Eigen::Matrix<double, 6, 9>;
using RowValues = Eigen::Matrix<double, 6, 1>;
using Column = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;

// The rows of `mode` in the ground frames (see the file comment): A (constraints), D (the
// directions the multipliers push along) and Ȧ q̇; first[s] the first row of foot s (−1 free).
inline int contact_rows(const ContactMode& mode, const std::array<GroundFrame, 2>& ground, double mu,
                        const FootKinematics<double> (&feet)[2], Rows& a, Rows& d, RowValues& adot,
                        std::array<int, 2>& first) noexcept {
  first = {-1, -1};
  int rows = 0;
  for (std::size_t s = 0; s < 2; ++s) {
    const FootMode& m = mode.feet[s];
    const FootContact c = m.contact();
    if (c == FootContact::free) continue;
    const int point = static_cast<int>(contact_point(c));
    const Eigen::Matrix<double, 2, 9> jp = feet[s].jacobian.middleRows<2>(2 * point);
    const Vector2<double> jd = feet[s].jdot_qd.segment<2>(2 * point);
    const Vector2<double>& n = ground[s].normal;
    const Vector2<double>& t = ground[s].tangent;
    first[s] = rows;
    a.row(rows) = n.transpose() * jp;
    adot(rows) = n.dot(jd);
    d.row(rows) = a.row(rows);
    if (m.slip != 0) d.row(rows) -= mu * m.slip * (t.transpose() * jp);
    ++rows;
    if (m.slip == 0) {
      a.row(rows) = t.transpose() * jp;
      adot(rows) = t.dot(jd);
      d.row(rows) = a.row(rows);
      ++rows;
    }
    if (c == FootContact::flat) {
      // The foot's pitch is base pitch + hip + knee + ankle of its leg: a constant row.
      a.row(rows).setZero();
      a(rows, 2) = 1;
      a.row(rows).segment<3>(first_joint_coordinate(static_cast<Side>(s))).setOnes();
      adot(rows) = 0;
      d.row(rows) = a.row(rows);
      ++rows;
    }
  }
  return rows;
}

// Solves the first n rows and columns of m x = r (n ≤ 6) in place: x in r's first n entries.
// Symmetric (no foot slides, m = A H⁻¹ Aᵀ positive definite, lower triangle read): L D Lᵀ
// (ldlt.hpp); otherwise Gaussian elimination with partial pivoting, written out because Eigen's
// LU runs its general blocked code even at fixed size, several times slower at these sizes.
// False if the system is singular: redundant rows leave a pivot at rounding level, so a pivot
// below 1e-12 of the largest is the test.
inline bool solve_small(Eigen::Matrix<double, 6, 6>& m, RowValues& r, int n, bool symmetric) noexcept {
  if (symmetric) return dynamics_detail::ldlt_solve<double, 6>(m, r, n, 1e-12);
  double largest = 0, smallest = std::numeric_limits<double>::infinity();
  for (int k = 0; k < n; ++k) {
    int p = k;
    for (int i = k + 1; i < n; ++i)
      if (std::abs(m(i, k)) > std::abs(m(p, k))) p = i;
    if (p != k) {
      for (int j = k; j < n; ++j) std::swap(m(k, j), m(p, j));
      std::swap(r(k), r(p));
    }
    const double pivot = m(k, k);
    largest = std::max(largest, std::abs(pivot));
    smallest = std::min(smallest, std::abs(pivot));
    for (int i = k + 1; i < n; ++i) {
      const double f = m(i, k) / pivot;
      for (int j = k + 1; j < n; ++j) m(i, j) -= f * m(k, j);
      r(i) -= f * r(k);
    }
  }
  if (!(smallest > 1e-12 * largest)) return false;
  for (int k = n - 1; k >= 0; --k) {
    double v = r(k);
    for (int j = k + 1; j < n; ++j) v -= m(k, j) * r(j);
    r(k) = v / m(k, k);
  }
  return true;
}

// Foot s's normal and tangential force (or impulse) and its heel's and toe's normal shares from
// the multipliers λ of its rows (contact_rows): f_h + f_t = f_n, a_h f_h + a_t f_t = −n_y.
inline void foot_forces(const FootMode& m, const FootGeometry& geometry, double mu, const Column& lambda, int r,
                        FootForces& out) noexcept {
  const FootContact c = m.contact();
  out.normal = lambda(r);
  out.tangential = m.slip == 0 ? lambda(r + 1) : -mu * m.slip * lambda(r);
  out.point = {0, 0};
  if (c == FootContact::flat) {
    const double moment = lambda(r + (m.slip == 0 ? 2 : 1));
    out.point[1] = (-moment - geometry.along[0] * out.normal) / (geometry.along[1] - geometry.along[0]);
    out.point[0] = out.normal - out.point[1];
  } else {
    out.point[c == FootContact::heel ? 0 : 1] = out.normal;
  }
}

}  // namespace contact_detail

/// The equations of motion with the contacts of `mode` (see the file comment): q̈, the feet's
/// forces, the contact power and, if `point_motion`, the points' normal motion (what the active
/// set needs; an integration stage does not, and leaves them zero). No allocation.
/// This overload takes the dynamics terms and the feet's kinematics at (q, q̇), computed once
/// for every use at one state (dynamics_terms_and_feet).
inline DynamicsStatus contact_dynamics(const DynamicsTerms<double>& terms, const FootKinematics<double> (&feet)[2],
                                       const std::array<FootGeometry, 2>& geometry, const ContactMode& mode,
                                       const std::array<GroundFrame, 2>& ground, double mu, const Vector9<double>& qd,
                                       const Vector6<double>& tau, ContactSolution& out,
                                       bool point_motion = true) noexcept {
  using namespace contact_detail;
  Rows a, d;
  RowValues adot;
  std::array<int, 2> first{};
  const int rows = contact_rows(mode, ground, mu, feet, a, d, adot, first);
  // H = Lᵀ D L with the tree's sparsity (dynamics.hpp's generated factorization): with
  // Z_A = L⁻ᵀ Aᵀ, Z_D = L⁻ᵀ Dᵀ and y = L⁻ᵀ f, the Schur complement A H⁻¹ Dᵀ = Z_Aᵀ D⁻¹ Z_D and
  // q̈ = L⁻¹ D⁻¹ (y + Z_D λ).
  namespace fast = generated::floating_base::fast;
  Vector9<double> d_inv;
  Matrix9<double> factor = terms.H;
  if (!fast::ltdl_factor<double>(factor, d_inv)) return DynamicsStatus::singular_mass_matrix;
  Vector9<double> y = -terms.cqd - terms.G;
  y.tail<6>() += tau;
  fast::ltdl_solve_lt<double>(factor, y);
  Eigen::Matrix<double, 9, 6> za, zd;
  bool sliding = false;
  for (int r = 0; r < rows; ++r) {
    za.col(r) = a.row(r).transpose();
    fast::ltdl_solve_lt<double>(factor, za.col(r));
    // Only a sliding foot's normal row (its first) can differ.
    const bool slides = (r == first[0] && mode.feet[0].slip != 0) || (r == first[1] && mode.feet[1].slip != 0);
    if (!slides || d.row(r) == a.row(r)) {
      zd.col(r) = za.col(r);
    } else {
      sliding = true;
      zd.col(r) = d.row(r).transpose();
      fast::ltdl_solve_lt<double>(factor, zd.col(r));
    }
  }
  Column lambda(rows);
  Vector9<double> x = d_inv.cwiseProduct(y);
  if (rows > 0) {
    Eigen::Matrix<double, 6, 6> schur;
    RowValues rhs;
    for (int i = 0; i < rows; ++i) {
      const Vector9<double> scaled = d_inv.cwiseProduct(za.col(i));
      // Symmetric unless a foot slides (D ≠ A): then its lower triangle is all solve_small reads.
      for (int j = 0; j < (sliding ? rows : i + 1); ++j) schur(i, j) = scaled.dot(zd.col(j));
      rhs(i) = -adot(i) - scaled.dot(y);
    }
    if (!solve_small(schur, rhs, rows, !sliding)) return DynamicsStatus::singular_constraints;
    lambda = rhs.head(rows);
    for (int j = 0; j < rows; ++j) x.noalias() += d_inv.cwiseProduct(zd.col(j)) * lambda(j);
  }
  fast::ltdl_solve_l<double>(factor, x);
  out.qdd = x;
  out.contact_power = 0;
  for (int r = 0; r < rows; ++r) out.contact_power += lambda(r) * d.row(r).dot(qd.transpose());
  for (std::size_t s = 0; s < 2; ++s) {
    const FootMode& m = mode.feet[s];
    FootForces& ff = out.feet[s];
    ff = FootForces{};
    const Vector2<double>& n = ground[s].normal;
    for (std::size_t p = 0; p < foot_points && point_motion; ++p) {
      const Eigen::Matrix<double, 2, 9> jp = feet[s].jacobian.middleRows<2>(2 * static_cast<Eigen::Index>(p));
      out.normal_velocity[s][p] = n.dot(jp * qd);
      out.normal_acceleration[s][p] = n.dot(jp * out.qdd + feet[s].jdot_qd.segment<2>(2 * static_cast<Eigen::Index>(p)));
    }
    if (m.contact() == FootContact::free) continue;
    ff.slip_velocity = slip_velocity(m.contact(), ground[s], feet[s], qd);
    foot_forces(m, geometry[s], mu, lambda, first[s], ff);
  }
  return DynamicsStatus::ok;
}

/// The same at (q, q̇), its terms computed here.
inline DynamicsStatus contact_dynamics(const FloatingBaseParameters<double>& par, const std::array<FootGeometry, 2>& geometry,
                                       const ContactMode& mode, const std::array<GroundFrame, 2>& ground, double mu,
                                       const Vector9<double>& q, const Vector9<double>& qd, const Vector6<double>& tau,
                                       ContactSolution& out, bool point_motion = true) noexcept {
  DynamicsTerms<double> terms;
  FootKinematics<double> feet[2];
  dynamics_terms_and_feet(par, q, qd, terms, feet);
  return contact_dynamics(terms, feet, geometry, mode, ground, mu, qd, tau, out, point_motion);
}

/// Why the robot fell.
enum class FallCause : int { none = 0, torso_pitch, torso_top, hip, left_knee, right_knee, joint_speed };

inline const char* to_string(FallCause cause) noexcept {
  switch (cause) {
    case FallCause::none: return "none";
    case FallCause::torso_pitch: return "the torso pitched beyond fall_pitch";
    case FallCause::torso_top: return "the torso's top touched the ground";
    case FallCause::hip: return "the hip touched the ground";
    case FallCause::left_knee: return "the left knee touched the ground";
    case FallCause::right_knee: return "the right knee touched the ground";
    case FallCause::joint_speed: return "a joint exceeded its URDF velocity limit: the controller lost the robot";
  }
  return "?";
}

/// A contact made (touchdown) or lost (lift-off) by the contact plant.
struct ContactEvent {
  double time = 0;  ///< [s]
  Side side = Side::left;
  FootPoint point = FootPoint::heel;
  bool made = true;
  double speed = 0;        ///< touchdown: the point's speed just before [m/s]
  double energy_lost = 0;  ///< touchdown: kinetic energy lost in the impact [J]
};

/// The outcome of ContactPlant::advance.
enum class PlantStatus : int { ok = 0, fell = 1, dynamics_failed = 2 };

/// The contact plant: its state, its mode and its energy accounts; advance() integrates it over
/// one control period under a held torque. No allocation after construction.
class ContactPlant {
 public:
  /// Events per control period that advance() records (more are counted in overflow()).
  static constexpr std::size_t max_events = 16;

  ContactPlant(const Model& model, const FloatingBaseParameters<double>& truth, const Terrain<double>& terrain,
               double friction, double fall_pitch)
      : model_(model), truth_(truth), terrain_(terrain), geometry_(FootGeometry::of(model)), mu_(friction),
        fall_pitch_(fall_pitch) {}

  /// Starts at (q, q̇) with the points of `contacts` on the ground, sticking.
  void reset(const Vector9<double>& q, const Vector9<double>& qd, const ContactState& contacts) noexcept {
    q_ = q;
    qd_ = qd;
    mode_ = contact_mode(contacts);
  }

  const Vector9<double>& q() const noexcept { return q_; }
  const Vector9<double>& qd() const noexcept { return qd_; }
  /// Sets the state (a push): the mode is kept.
  void set_state(const Vector9<double>& q, const Vector9<double>& qd) noexcept {
    q_ = q;
    qd_ = qd;
  }
  const ContactMode& mode() const noexcept { return mode_; }
  double work() const noexcept { return work_; }                  ///< ∫ τᵀ q̇_j dt [J]
  double impact_loss() const noexcept { return impact_loss_; }    ///< [J]
  double friction_loss() const noexcept { return friction_loss_; }  ///< −∫ λᵀ D q̇ dt [J]
  /// The distance each foot has slid [m].
  const std::array<double, 2>& slip_distance() const noexcept { return slip_distance_; }
  FallCause fall() const noexcept { return fall_; }
  double fall_time() const noexcept { return fall_time_; }
  /// The events since the last clear_events() (settle() and advance() record them).
  void clear_events() noexcept {
    event_count_ = 0;
  }
  const ContactEvent* events() const noexcept { return events_.data(); }
  std::size_t event_count() const noexcept { return event_count_; }
  std::size_t overflow() const noexcept { return overflow_; }

  /// The consistent mode at the current state under τ (see the file comment) and its dynamics.
  DynamicsStatus settle(double t, const Vector6<double>& tau, ContactSolution& out) noexcept;

  /// Integrates from t over `span` in `substeps` equal RK4 steps with τ held, through every
  /// touchdown, lift-off and slip change; stops at a fall.
  /// `settled`, if given, is settle()'s solution at the current state under τ: the first stage.
  PlantStatus advance(double t, double span, int substeps, const Vector6<double>& tau,
                      const ContactSolution* settled = nullptr) noexcept;

  /// The ground frame under each foot at q (at the sole point's x).
  std::array<GroundFrame, 2> ground(const Vector9<double>& q) const noexcept;

 private:
  // A point's height above the ground along the normal there (heel 0, toe 1) [m].
  void point_gaps(const Vector9<double>& q, const Vector9<double>& qd,
                  std::array<std::array<double, foot_points>, 2>& gap) const noexcept;
  void point_gaps(const FootKinematics<double> (&fk)[2], std::array<std::array<double, foot_points>, 2>& gap) const noexcept;
  // The dynamics terms and the feet's kinematics at one state.
  struct StateTerms {
    DynamicsTerms<double> terms;
    FootKinematics<double> feet[2];
    std::array<std::array<double, foot_points>, 2> gap{};  // point_gaps, once asked for
    bool has_gap = false;
  };
  // Those of (q, q̇), kept until another state is asked for: a reference to them is valid until then.
  const StateTerms& terms_at(const Vector9<double>& q, const Vector9<double>& qd) const noexcept;
  std::array<GroundFrame, 2> ground(const FootKinematics<double> (&fk)[2]) const noexcept;
  bool rk4(const ContactMode& mode, const Vector6<double>& tau, double h, const ContactSolution* first,
           Vector9<double>& q, Vector9<double>& qd, double& work, double& contact_work,
           std::array<double, 2>& slip) const noexcept;
  bool touchdown(double t, std::array<std::array<bool, foot_points>, 2> touching) noexcept;
  // Sliding foot s's slip velocity at (q, q̇) times its slip's sign (positive while it slides the
  // way its kinetic friction opposes; where it crosses zero the slip stops) [m/s].
  double slide_velocity(std::size_t s, const Vector9<double>& q, const Vector9<double>& qd) const noexcept;
  // An event inside an integration step: a point touching down (its value the point's gap), a
  // sliding foot's slip stopping (its slide_velocity); the value at the step's start and end.
  struct StepEvent {
    enum class Kind { none, touchdown, slip_stop };
    Kind kind = Kind::none;
    std::size_t side = 0, point = 0;
    double start = 0, end = 0;
  };
  bool impact(const ContactMode& next, Vector9<double>& plus, std::array<FootForces, 2>& impulses,
              double& lost) const noexcept;
  void update_slip(const std::array<GroundFrame, 2>& g, const FootKinematics<double> (&fk)[2]) noexcept;
  // The slip speed below which a sliding foot sticks, above which a sticking one slides [m/s].
  static constexpr double slip_speed = 1e-6;
  void record(double t, Side side, std::size_t point, bool made, double speed, double lost) noexcept;
  FallCause fallen(const Vector9<double>& q, const Vector9<double>& qd) const noexcept;

  Model model_;
  FloatingBaseParameters<double> truth_;
  Terrain<double> terrain_;
  std::array<FootGeometry, 2> geometry_;
  double mu_ = 1, fall_pitch_ = 1;
  Vector9<double> q_ = Vector9<double>::Zero(), qd_ = Vector9<double>::Zero();
  ContactMode mode_{};
  double work_ = 0, impact_loss_ = 0, friction_loss_ = 0;
  std::array<double, 2> slip_distance_{};
  FallCause fall_ = FallCause::none;
  double fall_time_ = 0;
  std::array<std::array<double, foot_points>, 2> gap_{};  // the points' gaps at the last settle
  std::array<GroundFrame, 2> ground_{};                   // and the ground under the feet
  std::array<ContactEvent, max_events> events_{};
  std::size_t event_count_ = 0, overflow_ = 0;
  // terms_at's last state and its terms: the end of a step, whose gaps advance() checks, is
  // where the next settle() starts, and where the contacts' dynamics are solved.
  mutable Vector9<double> terms_q_ = Vector9<double>::Constant(std::numeric_limits<double>::quiet_NaN());
  mutable Vector9<double> terms_qd_ = terms_q_;
  mutable StateTerms terms_{};
};

// ---- implementation --------------------------------------------------------------------------

inline std::array<GroundFrame, 2> ContactPlant::ground(const FootKinematics<double> (&fk)[2]) const noexcept {
  std::array<GroundFrame, 2> g;
  for (std::size_t s = 0; s < 2; ++s) {
    g[s].normal = terrain_.normal(fk[s].position(4));
    g[s].tangent = Vector2<double>(g[s].normal.y(), -g[s].normal.x());
  }
  return g;
}

inline const ContactPlant::StateTerms& ContactPlant::terms_at(const Vector9<double>& q,
                                                              const Vector9<double>& qd) const noexcept {
  if (!(q.array() == terms_q_.array()).all() || !(qd.array() == terms_qd_.array()).all()) {
    dynamics_terms_and_feet(truth_, q, qd, terms_.terms, terms_.feet);
    terms_.has_gap = false;
    terms_q_ = q;
    terms_qd_ = qd;
  }
  return terms_;
}

inline std::array<GroundFrame, 2> ContactPlant::ground(const Vector9<double>& q) const noexcept {
  FootKinematics<double> fk[2];
  for (Side side : {Side::left, Side::right}) foot_kinematics(truth_, side, q, q, fk[static_cast<std::size_t>(side)]);
  return ground(fk);
}

inline void ContactPlant::point_gaps(const FootKinematics<double> (&fk)[2],
                                     std::array<std::array<double, foot_points>, 2>& gap) const noexcept {
  for (std::size_t s = 0; s < 2; ++s)
    for (std::size_t p = 0; p < foot_points; ++p) {
      const double x = fk[s].position(2 * static_cast<Eigen::Index>(p));
      const double z = fk[s].position(2 * static_cast<Eigen::Index>(p) + 1);
      double height = 0;
      Vector2<double> normal;
      terrain_.height_and_normal(x, height, normal);
      // Along the normal of the plane under the point: the vertical gap times its cosine.
      gap[s][p] = (z - height) * normal.y();
    }
}

inline void ContactPlant::point_gaps(const Vector9<double>& q, const Vector9<double>& qd,
                                     std::array<std::array<double, foot_points>, 2>& gap) const noexcept {
  const StateTerms& at = terms_at(q, qd);
  if (!at.has_gap) {
    point_gaps(at.feet, terms_.gap);
    terms_.has_gap = true;
  }
  gap = at.gap;
}

inline void ContactPlant::record(double t, Side side, std::size_t point, bool made, double speed, double lost) noexcept {
  if (event_count_ == max_events) {
    ++overflow_;
    return;
  }
  events_[event_count_++] = ContactEvent{t, side, static_cast<FootPoint>(point), made, speed, lost};
}

inline DynamicsStatus ContactPlant::settle(double t, const Vector6<double>& tau, ContactSolution& out) noexcept {
  // Tolerances: a point counts as touching when within 1 nm of the ground and not leaving it
  // faster than 1 µm/s; forces and accelerations are compared to a part in 10⁹ of the weight's.
  constexpr double touching_gap = 1e-9, touching_speed = 1e-6, accel_tol = 1e-9 * default_gravity;
  const double force_tol = 1e-9 * model_.total_mass() * default_gravity;
  ground_ = ground(terms_at(q_, qd_).feet);
  const std::array<GroundFrame, 2>& g = ground_;
  update_slip(g, terms_at(q_, qd_).feet);
  // The state's terms, after update_slip (whose impact may have changed q̇).
  const StateTerms& at = terms_at(q_, qd_);
  std::array<std::array<double, foot_points>, 2>& gap = gap_;
  point_gaps(q_, qd_, gap);
  std::array<std::array<bool, foot_points>, 2> released{};
  DynamicsStatus st = DynamicsStatus::ok;
  for (int iteration = 0; iteration < 12; ++iteration) {
    st = contact_dynamics(at.terms, at.feet, geometry_, mode_, g, mu_, qd_, tau, out);
    if (st != DynamicsStatus::ok) return st;
    // A point that pulls is released: the one that pulls most.
    double worst = -force_tol;
    std::size_t ws = 2, wp = 0;
    for (std::size_t s = 0; s < 2; ++s)
      for (std::size_t p = 0; p < foot_points; ++p)
        if (mode_.feet[s].on[p] && out.feet[s].point[p] < worst) {
          worst = out.feet[s].point[p];
          ws = s;
          wp = p;
        }
    if (ws < 2) {
      mode_.feet[ws].on[wp] = false;
      released[ws][wp] = true;
      if (!mode_.feet[ws].on[1 - wp]) mode_.feet[ws].slip = 0;
      record(t, static_cast<Side>(ws), wp, false, 0, 0);
      continue;
    }
    // A released point that would go into the ground is taken back (once: no cycling).
    bool changed = false;
    for (std::size_t s = 0; s < 2 && !changed; ++s)
      for (std::size_t p = 0; p < foot_points && !changed; ++p)
        if (!mode_.feet[s].on[p] && !released[s][p] && gap[s][p] < touching_gap &&
            out.normal_velocity[s][p] < touching_speed && out.normal_acceleration[s][p] < -accel_tol) {
          mode_.feet[s].on[p] = true;
          released[s][p] = true;  // not released again in this settle
          changed = true;
          record(t, static_cast<Side>(s), p, true, 0, 0);
        }
    if (changed) continue;
    // A sticking foot outside the friction cone slides against the force that held it.
    for (std::size_t s = 0; s < 2 && !changed; ++s) {
      FootMode& m = mode_.feet[s];
      const FootForces& ff = out.feet[s];
      if (m.contact() == FootContact::free || m.slip != 0) continue;
      if (std::abs(ff.tangential) > mu_ * ff.normal + force_tol) {
        m.slip = ff.tangential > 0 ? -1 : 1;
        changed = true;
      }
    }
    if (!changed) break;
  }
  return st;
}

inline double ContactPlant::slide_velocity(std::size_t s, const Vector9<double>& q,
                                           const Vector9<double>& qd) const noexcept {
  const FootMode& m = mode_.feet[s];
  // In settle()'s ground frame, as update_slip() measures the slip.
  return m.slip * contact_detail::slip_velocity(m.contact(), ground_[s], terms_at(q, qd).feet[s], qd);
}

// A sticking foot that moves along the ground (set in motion so, or pushed) slides; a sliding
// foot whose slip velocity has stopped or reversed sticks: the impact onto the new mode removes
// what is left of its slip (a foot that still slides keeps its own), and the loss is counted.
inline void ContactPlant::update_slip(const std::array<GroundFrame, 2>& g, const FootKinematics<double> (&fk)[2]) noexcept {
  bool stop = false;
  for (std::size_t s = 0; s < 2; ++s) {
    FootMode& m = mode_.feet[s];
    if (m.contact() == FootContact::free) continue;
    const double v = contact_detail::slip_velocity(m.contact(), g[s], fk[s], qd_);
    if (m.slip == 0 && std::abs(v) > slip_speed) {
      m.slip = v > 0 ? 1 : -1;
    } else if (m.slip != 0 && v * m.slip <= slip_speed) {
      m.slip = 0;
      stop = true;
    }
  }
  if (!stop) return;
  Vector9<double> plus;
  std::array<FootForces, 2> impulses;
  double lost = 0;
  if (impact(mode_, plus, impulses, lost)) {
    qd_ = plus;
    impact_loss_ += lost;
  }
}

inline bool ContactPlant::rk4(const ContactMode& mode, const Vector6<double>& tau, double h, const ContactSolution* first,
                              Vector9<double>& q, Vector9<double>& qd, double& work, double& contact_work,
                              std::array<double, 2>& slip) const noexcept {
  const std::array<GroundFrame, 2>& g = ground_;  // settle's, at the step's start
  ContactSolution sol;
  Vector9<double> ka[4], kv[4];
  double power[4], slide_speed[4][2];
  // first, if given, is the solution at (q, q̇): the first stage.
  const auto stage = [&](int i, const Vector9<double>& x, const Vector9<double>& v) {
    kv[i] = v;
    if (i == 0 && first != nullptr)
      sol = *first;
    else if (contact_dynamics(truth_, geometry_, mode, g, mu_, x, v, tau, sol, false) != DynamicsStatus::ok)
      return false;
    ka[i] = sol.qdd;
    power[i] = sol.contact_power;
    for (std::size_t s = 0; s < 2; ++s) slide_speed[i][s] = mode.feet[s].slip != 0 ? std::abs(sol.feet[s].slip_velocity) : 0.0;
    return true;
  };
  if (!stage(0, q, qd)) return false;
  if (!stage(1, Vector9<double>(q + 0.5 * h * kv[0]), Vector9<double>(qd + 0.5 * h * ka[0]))) return false;
  if (!stage(2, Vector9<double>(q + 0.5 * h * kv[1]), Vector9<double>(qd + 0.5 * h * ka[1]))) return false;
  if (!stage(3, Vector9<double>(q + h * kv[2]), Vector9<double>(qd + h * ka[2]))) return false;
  const auto weighted = [h](double a, double b, double c, double d) { return h / 6 * (a + 2 * b + 2 * c + d); };
  work += h / 6 * tau.dot(kv[0].tail<6>() + 2 * kv[1].tail<6>() + 2 * kv[2].tail<6>() + kv[3].tail<6>());
  contact_work += weighted(power[0], power[1], power[2], power[3]);
  for (std::size_t s = 0; s < 2; ++s)
    slip[s] += weighted(slide_speed[0][s], slide_speed[1][s], slide_speed[2][s], slide_speed[3][s]);
  q += h / 6 * (kv[0] + 2 * kv[1] + 2 * kv[2] + kv[3]);
  qd += h / 6 * (ka[0] + 2 * ka[1] + 2 * ka[2] + ka[3]);
  return true;
}

// The impact onto `next` at the current state: the rows of `next` (contact_rows; a sliding
// foot's along its normal only) are stopped, Λ = −(A H⁻¹ Aᵀ)⁻¹ A q̇⁻ and q̇⁺ = q̇⁻ + H⁻¹ Aᵀ Λ, the
// energy lost ½ Δq̇ᵀ H Δq̇; `impulses` per foot as FootForces (normal shares at heel and toe).
// False if H or A H⁻¹ Aᵀ is singular.
inline bool ContactPlant::impact(const ContactMode& next, Vector9<double>& plus, std::array<FootForces, 2>& impulses,
                                 double& lost) const noexcept {
  using namespace contact_detail;
  const StateTerms& at = terms_at(q_, qd_);
  const DynamicsTerms<double>& terms = at.terms;
  const FootKinematics<double>(&feet)[2] = at.feet;
  const Eigen::LLT<Matrix9<double>> llt(terms.H);
  if (llt.info() != Eigen::Success) return false;
  Rows a, d;
  RowValues adot;
  std::array<int, 2> first{};
  const int rows = contact_rows(next, ground(feet), mu_, feet, a, d, adot, first);
  plus = qd_;
  lost = 0;
  impulses = {};
  if (rows == 0) return true;
  const Eigen::Matrix<double, 9, Eigen::Dynamic, 0, 9, 6> y = llt.solve(a.topRows(rows).transpose());
  using Square = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
  const Eigen::LLT<Square> schur(Square(a.topRows(rows) * y));
  if (schur.info() != Eigen::Success) return false;
  const Column lambda = schur.solve(Column(-(a.topRows(rows) * qd_)));
  const Vector9<double> jump = y * lambda;
  plus = qd_ + jump;
  lost = 0.5 * jump.dot(terms.H * jump);
  for (std::size_t s = 0; s < 2; ++s) {
    if (next.feet[s].contact() == FootContact::free) continue;
    FootMode frictionless = next.feet[s];
    foot_forces(frictionless, geometry_[s], 0.0, lambda, first[s], impulses[s]);
  }
  return true;
}

// The points `touching` reach the ground at t: the rigid inelastic impact stops them with the
// points already on the ground (sticking); if a touching point's impulse would pull, its foot
// lands sliding (stopped along the normal only), and if it still would, that point is left out
// (it separates). True if a point landed.
inline bool ContactPlant::touchdown(double t, std::array<std::array<bool, foot_points>, 2> touching) noexcept {
  // The feet's Jacobians at q (impact() asks for the same state's terms: they stay valid).
  const FootKinematics<double>(&fk)[2] = terms_at(q_, qd_).feet;
  const std::array<GroundFrame, 2> g = ground(fk);
  std::array<bool, 2> sliding{};
  for (int attempt = 0; attempt < 8; ++attempt) {
    ContactMode next = mode_;
    bool any = false;
    for (std::size_t s = 0; s < 2; ++s) {
      const bool lands = touching[s][0] || touching[s][1];
      any = any || lands;
      for (std::size_t p = 0; p < foot_points; ++p) next.feet[s].on[p] = next.feet[s].on[p] || touching[s][p];
      if (!lands) continue;
      if (!sliding[s]) {
        next.feet[s].slip = 0;
        continue;
      }
      const double v = contact_detail::slip_velocity(next.feet[s].contact(), g[s], fk[s], qd_);
      next.feet[s].slip = v < 0 ? -1 : 1;
    }
    if (!any) return false;
    Vector9<double> plus;
    std::array<FootForces, 2> impulses;
    double lost = 0;
    if (!impact(next, plus, impulses, lost)) return false;
    bool pulls = false;
    for (std::size_t s = 0; s < 2 && !pulls; ++s)
      for (std::size_t p = 0; p < foot_points && !pulls; ++p)
        if (touching[s][p] && impulses[s].point[p] < 0) {
          pulls = true;
          if (sliding[s])
            touching[s][p] = false;
          else
            sliding[s] = true;
        }
    if (pulls) continue;
    bool first_point = true;
    for (std::size_t s = 0; s < 2; ++s)
      for (std::size_t p = 0; p < foot_points; ++p)
        if (touching[s][p] && !mode_.feet[s].on[p]) {
          const Eigen::Index row = 2 * static_cast<Eigen::Index>(p);
          const double speed = (fk[s].jacobian.middleRows<2>(row) * qd_).norm();
          record(t, static_cast<Side>(s), p, true, speed, first_point ? lost : 0.0);  // the loss once
          first_point = false;
        }
    impact_loss_ += lost;
    qd_ = plus;
    mode_ = next;
    return true;
  }
  return false;
}

inline FallCause ContactPlant::fallen(const Vector9<double>& q, const Vector9<double>& qd) const noexcept {
  if (std::abs(q(2)) > fall_pitch_) return FallCause::torso_pitch;
  for (Side side : {Side::left, Side::right})
    for (std::size_t j = 0; j < 3; ++j)
      if (std::abs(qd(first_joint_coordinate(side) + static_cast<Eigen::Index>(j))) > model_.leg(side).limits[j].velocity)
        return FallCause::joint_speed;
  double pitch[link_count];
  link_pitches(q(2), q.tail<6>(), pitch);
  const Vector2<double> base(q(0), q(1));
  const auto below = [&](const Vector2<double>& p) { return p.y() < terrain_.height(p.x()); };
  if (below(base + rotate_pitch(q(2), Vector2<double>(0, model_.torso_length)))) return FallCause::torso_top;
  for (Side side : {Side::left, Side::right}) {
    const Leg& leg = model_.leg(side);
    const Vector2<double> hip = base + rotate_pitch(q(2), leg.hip_origin);
    if (below(hip)) return FallCause::hip;
    const Vector2<double> knee = hip + rotate_pitch(pitch[static_cast<std::size_t>(leg_link(side, 0))], leg.knee_origin);
    if (below(knee)) return side == Side::left ? FallCause::left_knee : FallCause::right_knee;
  }
  return FallCause::none;
}

inline PlantStatus ContactPlant::advance(double t, double span, int substeps, const Vector6<double>& tau,
                                         const ContactSolution* settled) noexcept {
  const double h = span / substeps;
  for (int i = 0; i < substeps; ++i) {
    double at = t + i * h, remaining = h;
    bool locate = true;  // touchdowns: off for the rest of the step after one that landed nothing
    for (int part = 0; part < 8 && remaining > 1e-15 * h; ++part) {
      const bool last = part == 7;  // integrates what is left of the step, locating nothing
      ContactSolution sol;
      if (i == 0 && part == 0 && settled != nullptr)
        sol = *settled;
      else if (settle(at, tau, sol) != DynamicsStatus::ok)
        return PlantStatus::dynamics_failed;
      const Vector9<double> q0 = q_, qd0 = qd_;
      Vector9<double> q1 = q0, qd1 = qd0;
      double work = 0, contact_work = 0;
      std::array<double, 2> slip{};
      if (!rk4(mode_, tau, remaining, &sol, q1, qd1, work, contact_work, slip)) return PlantStatus::dynamics_failed;
      // The first event inside the step, if any: a point in the air that ends below the ground
      // (its gap), or a sliding foot whose slip has reversed (its slip velocity along its slip).
      std::array<std::array<double, foot_points>, 2> gap1{};
      point_gaps(q1, qd1, gap1);
      // The slip velocities at q0 are in settle()'s solution; those at q1 use q1's terms, just
      // computed for its gaps.
      std::array<double, 2> slide0{}, slide1{};
      for (std::size_t s = 0; s < 2; ++s)
        if (mode_.feet[s].slip != 0) {
          slide0[s] = mode_.feet[s].slip * sol.feet[s].slip_velocity;
          slide1[s] = slide_velocity(s, q1, qd1);
        }
      // The touchdown is the deepest point's; a slip's stop comes first if its slip velocity,
      // interpolated linearly, crosses zero earlier than the point's height.
      StepEvent event;
      double deepest = -1e-10;
      for (std::size_t s = 0; s < 2; ++s)
        for (std::size_t p = 0; p < foot_points; ++p)
          if (!last && locate && !mode_.feet[s].on[p] && gap1[s][p] < deepest) {
            deepest = gap1[s][p];
            event = {StepEvent::Kind::touchdown, s, p, gap_[s][p], gap1[s][p]};
          }
      const auto crossing = [](double v0, double v1) { return v0 <= 0 ? 0.0 : v0 / (v0 - v1); };
      double earliest = event.kind == StepEvent::Kind::touchdown ? crossing(event.start, event.end) : 2.0;
      for (std::size_t s = 0; s < 2; ++s)
        // settle() leaves a foot sliding only while it moves along its slip (or starts to).
        if (!last && mode_.feet[s].slip != 0 && slide0[s] > slip_speed && slide1[s] < 0 &&
            crossing(slide0[s], slide1[s]) < earliest) {
          earliest = crossing(slide0[s], slide1[s]);
          event = {StepEvent::Kind::slip_stop, s, 0, slide0[s], slide1[s]};
        }
      // The event's value at a state: zero at the event, positive before it.
      const auto value = [&](const Vector9<double>& q, const Vector9<double>& qd) {
        if (event.kind == StepEvent::Kind::slip_stop) return slide_velocity(event.side, q, qd);
        std::array<std::array<double, foot_points>, 2> gs{};
        point_gaps(q, qd, gs);
        return gs[event.side][event.point];
      };
      double step = remaining;
      if (event.kind != StepEvent::Kind::none) {
        // Regula falsi (Illinois) on the fraction of the step at which the event's value is 0.
        double lo = 0, hi = 1, g_lo = event.start, g_hi = event.end;
        int side_kept = 0;
        double s = 1;
        if (g_lo <= 0) {
          s = 0;
        } else {
          for (int it = 0; it < 60; ++it) {
            s = (lo * g_hi - hi * g_lo) / (g_hi - g_lo);
            Vector9<double> qs = q0, qds = qd0;
            double w = 0, cw = 0;
            std::array<double, 2> sl{};
            if (!rk4(mode_, tau, s * remaining, &sol, qs, qds, w, cw, sl)) return PlantStatus::dynamics_failed;
            const double gv = value(qs, qds);
            if (std::abs(gv) < 1e-12 || (hi - lo) < 1e-12) break;
            if (gv > 0) {
              lo = s;
              g_lo = gv;
              if (side_kept == -1) g_hi *= 0.5;
              side_kept = -1;
            } else {
              hi = s;
              g_hi = gv;
              if (side_kept == 1) g_lo *= 0.5;
              side_kept = 1;
            }
          }
        }
        step = s * remaining;
        q1 = q0;
        qd1 = qd0;
        work = contact_work = 0;
        slip = {};
        if (step > 0 && !rk4(mode_, tau, step, &sol, q1, qd1, work, contact_work, slip))
          return PlantStatus::dynamics_failed;
      }
      q_ = q1;
      qd_ = qd1;
      work_ += work;
      friction_loss_ -= contact_work;
      for (std::size_t s = 0; s < 2; ++s) slip_distance_[s] += slip[s];
      at += step;
      remaining -= step;
      if ((fall_ = fallen(q_, qd_)) != FallCause::none) {
        fall_time_ = at;
        return PlantStatus::fell;
      }
      // A slip stopped: the next settle() sticks the foot (or slides it the other way).
      if (event.kind == StepEvent::Kind::touchdown) {
        // Every point in the air that is now on (or within a nanometre of) the ground lands.
        std::array<std::array<double, foot_points>, 2> gap{};
        point_gaps(q_, qd_, gap);
        std::array<std::array<bool, foot_points>, 2> lands{};
        for (std::size_t s = 0; s < 2; ++s)
          for (std::size_t p = 0; p < foot_points; ++p) lands[s][p] = !mode_.feet[s].on[p] && gap[s][p] < 1e-9;
        lands[event.side][event.point] = true;
        if (!touchdown(at, lands)) locate = false;
      }
    }
  }
  return PlantStatus::ok;
}

}  // namespace biped7
