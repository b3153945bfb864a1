#pragma once
/// \file simulate.hpp
/// Closed-loop simulation of the biped through the phases of the planned walk under a joint
/// controller (controller.hpp: computed torque; adaptive_control.hpp: Slotine–Li), with the
/// controller's model possibly wrong on purpose.
///
/// The plant is the true floating-base model (dynamics.hpp) with the feet held by the ground:
/// - the phases follow the plan's schedule (trajectory.hpp; step k begins at t_k =
///   breakpoints().step_begin(k)): in step k ≥ 1 the double support [t_k, t_k + T_d) holds the
///   rear foot on its toe and the front foot on its heel (step 0: both feet flat until its rear
///   foot starts to turn, then that foot on its toe and the front foot flat; the final double
///   support after the last step: the rear foot flat);
///   single support holds the stance foot flat; forward dynamics is the KKT system of
///   forward_dynamics, which also gives the contact forces;
/// - at every heel strike (t = t_k, k ≥ 1) the rigid inelastic impact of impact.hpp with the
///   stance foot flat and the striking heel, and when the front foot comes down flat (t = t_k +
///   T_d) the same impact map onto the flat foot; both are zero for the plan itself, whose heel
///   lands and whose foot comes flat at rest, and non-zero when tracking errors make the foot
///   arrive moving. The schedule is the plan's: a strike happens at the planned instant wherever
///   the heel then is; its height above the ground is reported;
/// - unilateral contact is checked, not enforced: at each control step a contact whose normal
///   force would pull on the ground, or a flat foot whose centre of pressure leaves its sole
///   (the held foot supplying a moment a real foot could not), is counted per step and flagged
///   in the row;
/// - integration: fixed-step RK4 with `substeps` steps per control period of (q, q̇) and the work
///   of the joint torques ∫ τᵀ q̇_j dt; the torque is held over the control period (zero-order
///   hold) and the controller runs at its own rate (control_period, default 1 ms); the
///   constraints are integrated at the acceleration level, their drift is reported.
///
/// Model error: `mass_error` scales each link's mass and pitch inertia in the controller's model
/// (1 + e; centres of mass and lengths stay exact), so θ̂ starts at the base parameters of that
/// model; `state_errors` add joint angle and velocity errors to the state at a given time (at
/// t = 0: an initial-state error; later: a push), kept consistent with the held feet (the
/// contact points stay where they are, the velocities admissible).
///
/// The whole run is run_simulation(); Simulation::step() is one control period, noexcept and
/// allocation-free.

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "biped7/control/adaptive_control.hpp"
#include "biped7/dynamics/contact_state.hpp"
#include "biped7/control/control_config.hpp"
#include "biped7/control/controller.hpp"
#include "biped7/dynamics/dynamics.hpp"
#include "biped7/dynamics/dynamics_parameters.hpp"
#include "biped7/core/error.hpp"
#include "biped7/model/gait_params.hpp"
#include "biped7/motion/gait_sample.hpp"
#include "biped7/motion/ik.hpp"
#include "biped7/dynamics/impact.hpp"
#include "biped7/model/model.hpp"
#include "biped7/motion/gait_plan.hpp"
#include "biped7/motion/sample_times.hpp"
#include "biped7/walk/walk.hpp"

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

/// Outcome of one control step of the simulation.
enum class SimulationStatus : int {
  ok = 0,
  done = 1,               ///< the walk is over: nothing was simulated
  ik_failed = 2,          ///< the plan's reference could not be computed
  controller_failed = 3,  ///< the controller could not hold the feet (ControlStatus)
  dynamics_failed = 4,    ///< singular mass matrix or constraints in the plant
  diverged = 5,           ///< the state left any sensible range (|q̇| > 1e3 or not finite)
};

/// One interval of the schedule: fixed contacts between two events.
struct ScheduleSegment {
  double begin = 0, end = 0;  ///< [s]
  int step = 0;
  Phase phase = Phase::double_support;
  Side support = Side::right;    ///< as in the gait CSV
  ContactState contacts{};
  std::array<Vector2<double>, 2> normal{{Vector2<double>(0, 1), Vector2<double>(0, 1)}};  ///< ground normal under each foot
  enum class Event { none, heel_strike, foot_flat } event = Event::none;  ///< what happens at `begin`
  Side striking = Side::left;   ///< heel_strike / foot_flat: the foot that lands / comes down
};

/// The plan's contact schedule (see the file comment). Step k begins at
/// breakpoints().step_begin(k); the designed first double support holds both feet flat until
/// step 0's swing foot starts turning about its toe, T_d before lift-off.
template <class Scalar>
std::vector<ScheduleSegment> contact_schedule(const GaitPlan<Scalar>& plan) {
  const GaitParams& p = plan.params();
  const int n = plan.step_count();
  const double td = p.double_support_time;
  const auto begin_of = [&](int k) { return static_cast<double>(plan.breakpoints().step_begin(k)); };
  const auto normal_of = [&](int foothold) {
    const double a = static_cast<double>(plan.terrain().foothold(foothold).angle);
    return Vector2<double>(-std::sin(a), std::cos(a));
  };
  const auto set = [](ContactState& c, Side side, FootContact f) { (side == Side::left ? c.left : c.right) = f; };
  std::vector<ScheduleSegment> s;
  for (int k = 0; k <= n; ++k) {
    const Side swing = k < n ? plan.breakpoints().swings[static_cast<std::size_t>(k)].side
                             : other(plan.breakpoints().swings.back().side);
    ScheduleSegment ds;
    ds.begin = begin_of(k);
    ds.end = k < n ? begin_of(k) + td : static_cast<double>(plan.duration());
    ds.step = k;
    ds.phase = Phase::double_support;
    ds.support = other(swing);  // the front foot
    // The rear foot (about to swing) turns on its toe; at the end it stays flat.
    set(ds.contacts, swing, k < n ? FootContact::toe : FootContact::flat);
    set(ds.contacts, other(swing), k == 0 ? FootContact::flat : FootContact::heel);
    ds.normal[static_cast<std::size_t>(swing)] = normal_of(k);
    ds.normal[static_cast<std::size_t>(other(swing))] = normal_of(k + 1);
    if (k > 0) {
      ds.event = ScheduleSegment::Event::heel_strike;
      ds.striking = other(swing);
    }
    if (k == 0 && ds.begin > 0) {
      // The designed start: both feet flat until the rear foot starts to turn.
      ScheduleSegment stand = ds;
      stand.begin = 0;
      stand.end = ds.begin;
      set(stand.contacts, swing, FootContact::flat);
      s.push_back(stand);
    }
    s.push_back(ds);
    if (k == n) break;
    ScheduleSegment ss;
    ss.begin = begin_of(k) + td;
    ss.end = begin_of(k + 1);
    ss.step = k;
    ss.phase = Phase::single_support;
    ss.support = other(swing);
    set(ss.contacts, other(swing), FootContact::flat);
    ss.normal = ds.normal;
    if (k > 0) {
      ss.event = ScheduleSegment::Event::foot_flat;
      ss.striking = other(swing);
    }
    s.push_back(ss);
  }
  return s;
}

/// One control instant of the simulation (the state at `time` and the controller's output).
struct SimulationRow {
  double time = 0;  ///< [s]
  int step = 0;
  Phase phase = Phase::double_support;
  Side support = Side::right;
  ContactState contacts{};
  Vector9<double> q = Vector9<double>::Zero();   ///< actual floating-base coordinates
  Vector9<double> qd = Vector9<double>::Zero();  ///< and velocities
  JointReference<double> ref{};                  ///< the plan's joint motion
  Vector6<double> tau = Vector6<double>::Zero(); ///< torques applied over the next period [N·m]
  BaseParameterVector<double> theta = BaseParameterVector<double>::Zero();  ///< θ̂ used for tau
  /// The plant's contact multipliers at this instant under tau (contact_constraints row order).
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1> lambda;
  std::array<double, 2> normal_force{};  ///< ground normal force on each foot [N] (0 in the air)
  std::array<bool, 2> pulls{};           ///< that foot's normal force is negative
  std::array<bool, 2> cop_outside{};     ///< a flat foot's centre of pressure is off its sole
  double lyapunov = 0;     ///< ½ sᵀ H s + ½ θ̃ᵀ Γ⁻¹ θ̃ (adaptive; NaN for computed torque) [J]
  double work = 0;         ///< ∫ τᵀ q̇_j dt from t = 0 [J]
  double impact_loss = 0;  ///< kinetic energy lost in the impacts so far [J]
  double max_error = 0;    ///< max_j |q_j − q_d,j| [rad]
};

/// What one step of the simulated walk comes to (the CLI prints one line per step).
struct StepSummary {
  int step = 0;
  double begin = 0, end = 0;    ///< [s]
  std::size_t samples = 0;      ///< control instants in the step
  double rms_error = 0;         ///< RMS of q − q_d over the step's instants and the six joints [rad]
  double peak_error = 0;        ///< max |q_j − q_d,j| [rad]
  double end_error = 0;         ///< max_j |q_j − q_d,j| at the step's last instant [rad]
  double end_velocity_error = 0;  ///< max_j |q̇_j − q̇_d,j| there [rad/s]
  double peak_velocity_error = 0; ///< max |q̇_j − q̇_d,j| over the step [rad/s]
  double parameter_error = 0;   ///< |θ̂ − θ| / |θ| at the step's end
  double peak_tau = 0;          ///< max |τ| [N·m] ...
  int peak_tau_joint = 0;       ///< ... of this joint (joint_names index)
  bool struck = false;          ///< a heel strike began the step
  Side striking = Side::left;
  double heel_speed = 0;        ///< striking heel's speed before the strike [m/s]
  double heel_gap = 0;          ///< its height above the ground at the strike [m]
  double strike_energy_lost = 0;  ///< [J]
  bool strike_pulls = false;    ///< the strike's impulse would pull the heel down
  double flat_energy_lost = 0;  ///< lost when the front foot came down flat [J]
  int pull_samples = 0;         ///< instants with a contact pulling on the ground
  int cop_outside_samples = 0;  ///< instants with a flat foot's centre of pressure off its sole
  double max_constraint_drift = 0;  ///< largest drift of a held contact from where it was held, at the ends of the step's phases [m, rad]
};

/// The whole run.
struct SimulationResult {
  ControllerKind controller = ControllerKind::adaptive;
  std::vector<StepSummary> steps;    ///< steps 0 … N (N: the final double support)
  BaseParameterVector<double> theta_true = BaseParameterVector<double>::Zero();
  BaseParameterVector<double> theta_initial = BaseParameterVector<double>::Zero();
  BaseParameterVector<double> theta_final = BaseParameterVector<double>::Zero();
  std::size_t samples = 0;           ///< rows
  double duration = 0;               ///< [s]
  double impact_energy_lost = 0;     ///< [J]
  double work = 0;                   ///< ∫ τᵀ q̇_j dt [J]
};

/// A closed-loop simulation: built once (plan, schedule, models, controller), then stepped one
/// control period at a time without allocation.
class Simulation {
 public:
  /// Throws biped7::Error (bad options or gait) or biped7::InfeasibleError (an infeasible plan).
  Simulation(const Model& model, const GaitParams& gait, const SimulationOptions& options)
      : model_(model),
        options_((validate(options), options)),
        plan_(feasible_plan(model, gait)),
        times_(options.control_period, plan_.duration()),
        schedule_(contact_schedule(plan_)),
        truth_(FloatingBaseParameters<double>::from_model(model, gait.gravity)),
        estimate_(FloatingBaseParameters<double>::from_model(model_with_mass_error(model, options.mass_error),
                                                             gait.gravity)),
        computed_torque_(estimate_, options.gains),
        adaptive_(estimate_, options.gains, model.leg(Side::left).thigh_length()) {
    period_ = options.control_period;
    h_ = period_ / options.substeps;
    end_ = times_.duration();
    result_.controller = options.controller;
    result_.theta_true = truth_.theta;
    result_.theta_initial = estimate_.theta;
    result_.duration = end_;
    result_.steps.resize(static_cast<std::size_t>(plan_.step_count() + 1));
    for (std::size_t k = 0; k < result_.steps.size(); ++k) {
      StepSummary& s = result_.steps[k];
      s.step = static_cast<int>(k);
      const int kk = static_cast<int>(k);
      s.begin = kk == 0 ? 0.0 : static_cast<double>(plan_.breakpoints().step_begin(kk));
      s.end = kk >= plan_.step_count() ? end_ : static_cast<double>(plan_.breakpoints().step_begin(kk + 1));
    }
    // The initial state: the plan at t = 0.
    JointReference<double> ref;
    if (reference(0, ref) != SimulationStatus::ok)
      throw InfeasibleError("gait", "t = 0", "the plan's initial pose cannot be solved");
    q_ = base_and_joints(0, ref.q, 0);
    qd_ = base_and_joints(0, ref.qd, 1);
    anchor();
    for (const StateError& e : options.state_errors) errors_.push_back(e);
  }

  const GaitPlan<double>& plan() const noexcept { return plan_; }
  const std::vector<ScheduleSegment>& schedule() const noexcept { return schedule_; }
  const SimulationOptions& options() const noexcept { return options_; }
  const FloatingBaseParameters<double>& truth() const noexcept { return truth_; }
  const FloatingBaseParameters<double>& estimate() const noexcept { return estimate_; }
  /// Number of rows (control instants, the end of the walk included).
  std::size_t sample_count() const noexcept { return times_.size(); }
  bool done() const noexcept { return k_ >= times_.size(); }
  /// The result so far (complete once done()).
  const SimulationResult& result() const noexcept { return result_; }
  /// The current state.
  const Vector9<double>& q() const noexcept { return q_; }
  const Vector9<double>& qd() const noexcept { return qd_; }

  /// One control period: fills `row` with the state at the current instant and the controller's
  /// torques, then integrates to the next instant through any event. No allocation, never throws.
  SimulationStatus step(SimulationRow& row) noexcept {
    if (done()) return SimulationStatus::done;
    const double t = times_[k_];
    row.time = t;
    while (segment_ + 1 < schedule_.size() && schedule_[segment_ + 1].begin <= t + 1e-9 * period_) {
      ++segment_;
      apply_event();
    }
    const ScheduleSegment& seg = schedule_[segment_];
    SimulationStatus st = reference(t, row.ref);
    if (st != SimulationStatus::ok) return st;
    const Vector9<double> qdd_now = planned_acceleration();
    // The torque is held over the period (zero-order hold): to second order in the period it
    // should be the one the motion needs at the middle of the period. The controller is
    // therefore evaluated half a period ahead: at the reference of t + T/2 and at the state
    // predicted there from the measured one with the plan's accelerations (Taylor, O(T³)).
    JointReference<double> mid;
    st = reference(std::min(t + 0.5 * period_, end_), mid);
    if (st != SimulationStatus::ok) return st;
    const Vector9<double> qdd_mid = planned_acceleration();
    apply_state_errors(t, seg);
    const double th = std::min(t + 0.5 * period_, end_) - t;
    q_ctrl_ = q_ + th * qd_ + (th * th / 6) * (2 * qdd_now + qdd_mid);
    qd_ctrl_ = qd_ + (th / 2) * (qdd_now + qdd_mid);
    row.step = seg.step;
    row.phase = seg.phase;
    row.support = seg.support;
    row.contacts = seg.contacts;
    row.q = q_;
    row.qd = qd_;
    ControlStatus cs;
    if (options_.controller == ControllerKind::adaptive) {
      row.theta = adaptive_.theta();
      cs = adaptive_.compute(seg.contacts, q_ctrl_, qd_ctrl_, mid, period_, row.tau);
    } else {
      row.theta = computed_torque_.theta();
      cs = computed_torque_.compute(seg.contacts, q_ctrl_, qd_ctrl_, mid, row.tau);
    }
    if (cs != ControlStatus::ok) return SimulationStatus::controller_failed;
    if (options_.controller == ControllerKind::adaptive) {
      Matrix9<double> H;
      mass_matrix(truth_, q_ctrl_, H);
      const Vector9<double>& s = adaptive_.s();
      const BaseParameterVector<double> err = row.theta - truth_.theta;
      row.lyapunov = 0.5 * s.dot(H * s) + 0.5 * err.cwiseProduct(adaptive_.gamma().cwiseInverse()).dot(err);
    } else {
      row.lyapunov = std::numeric_limits<double>::quiet_NaN();
    }
    // The plant's contact forces now, and the unilateral checks.
    ForwardDynamicsResult<double> fd;
    if (forward_dynamics(truth_, seg.contacts, q_, qd_, row.tau, fd) != DynamicsStatus::ok)
      return SimulationStatus::dynamics_failed;
    row.lambda = fd.lambda;
    check_contacts(seg, row);
    row.work = work_;
    row.impact_loss = result_.impact_energy_lost;
    row.max_error = (q_.tail<6>() - row.ref.q).cwiseAbs().maxCoeff();
    accumulate(seg, row);
    ++result_.samples;
    ++k_;
    if (done()) {
      record_drift(segment_);
      result_.theta_final = row.theta;
      result_.work = work_;
      return SimulationStatus::ok;
    }
    // Integrate to the next instant, through the events inside the period.
    const double t_next = times_[k_];
    double a = t;
    std::size_t seg_index = segment_;
    while (true) {
      const bool boundary = seg_index + 1 < schedule_.size() && schedule_[seg_index + 1].begin < t_next - 1e-9 * period_;
      const double b = boundary ? schedule_[seg_index + 1].begin : t_next;
      // The first RK4 stage at the current state is the forward dynamics just computed.
      if (!integrate(schedule_[seg_index].contacts, row.tau, a, b, a == t ? &fd.qdd : nullptr))
        return SimulationStatus::dynamics_failed;
      if (!boundary) break;
      ++seg_index;
      segment_ = seg_index;
      apply_event();
      a = b;
    }
    if (!q_.allFinite() || !qd_.allFinite() || qd_.cwiseAbs().maxCoeff() > 1e3) return SimulationStatus::diverged;
    return SimulationStatus::ok;
  }

 private:
  // The plan's joint reference at t.
  SimulationStatus reference(double t, JointReference<double>& ref) noexcept {
    plan_.evaluate(t, sample_);
    if (solve_ik(model_, sample_, joints_) != IkStatus::ok) return SimulationStatus::ik_failed;
    ref.q = joints_.q;
    ref.qd = joints_.qd;
    ref.qdd = joints_.qdd;
    return SimulationStatus::ok;
  }

  // The plan's 9 generalized accelerations of the last reference's sample.
  Vector9<double> planned_acceleration() const noexcept {
    const BaseState<double>& b = sample_.base;
    Vector9<double> a;
    a << b.acceleration.x(), b.acceleration.y(), b.pitch_dd, joints_.qdd;
    return a;
  }

  // [base; joints] of the last reference's sample (order 0 position, 1 velocity).
  Vector9<double> base_and_joints(double, const Vector6<double>& j, int order) const noexcept {
    const BaseState<double>& b = sample_.base;
    Vector9<double> v;
    if (order == 0)
      v << b.position.x(), b.position.y(), b.pitch, j;
    else
      v << b.velocity.x(), b.velocity.y(), b.pitch_d, j;
    return v;
  }

  // Where the held contacts are (positions and flat pitches), to measure drift.
  void contact_positions(const ContactState& c, const Vector9<double>& q,
                         Eigen::Matrix<double, 6, 1>& out) const noexcept {
    out.setZero();
    FootKinematics<double> fk;
    const Vector9<double> zero = Vector9<double>::Zero();
    int r = 0;
    for (Side side : {Side::left, Side::right}) {
      const FootContact f = side == Side::left ? c.left : c.right;
      if (f == FootContact::free) continue;
      foot_kinematics(truth_, side, q, zero, fk);
      const int point = static_cast<int>(contact_point(f));
      out(r++) = fk.position(2 * point);
      out(r++) = fk.position(2 * point + 1);
      if (f == FootContact::flat) out(r++) = q(2) + q.segment<3>(first_joint_coordinate(side)).sum();
    }
  }
  void anchor() noexcept { contact_positions(schedule_[segment_].contacts, q_, anchor_); }

  // The event that begins segment_ (see the file comment).
  // The drift of the held contacts of the segment before segment_ (which ends now) from where
  // they were held; it grows with time, so its value at the segment's end is its largest.
  void record_drift(std::size_t segment) noexcept {
    const ScheduleSegment& seg = schedule_[segment];
    Eigen::Matrix<double, 6, 1> now;
    contact_positions(seg.contacts, q_, now);
    StepSummary& s = result_.steps[static_cast<std::size_t>(seg.step)];
    s.max_constraint_drift = std::max(s.max_constraint_drift, (now - anchor_).cwiseAbs().maxCoeff());
  }

  void apply_event() noexcept {
    record_drift(segment_ - 1);
    const ScheduleSegment& seg = schedule_[segment_];
    StepSummary& sum = result_.steps[static_cast<std::size_t>(seg.step)];
    if (seg.event == ScheduleSegment::Event::heel_strike) {
      ContactState c;
      (seg.striking == Side::left ? c.right : c.left) = FootContact::flat;
      (seg.striking == Side::left ? c.left : c.right) = FootContact::heel;
      FootKinematics<double> fk;
      foot_kinematics(truth_, seg.striking, q_, qd_, fk);
      sum.struck = true;
      sum.striking = seg.striking;
      sum.heel_speed = (fk.jacobian.topRows<2>() * qd_).norm();
      const Vector2<double> heel(fk.position(0), fk.position(1));
      sum.heel_gap = (heel.y() - static_cast<double>(plan_.terrain().height(heel.x()))) *
                     seg.normal[static_cast<std::size_t>(seg.striking)].y();
      Vector9<double> plus;
      Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1> impulse;
      double lost = 0;
      if (impact_map(truth_, c, q_, qd_, plus, impulse, lost)) {
        qd_ = plus;
        sum.strike_energy_lost += lost;
        result_.impact_energy_lost += lost;
        // The striking heel's rows come first when it is the left foot.
        const Eigen::Index r = seg.striking == Side::left ? 0 : 3;
        sum.strike_pulls = Vector2<double>(impulse(r), impulse(r + 1)).dot(seg.normal[static_cast<std::size_t>(seg.striking)]) < 0;
      }
    } else if (seg.event == ScheduleSegment::Event::foot_flat) {
      Vector9<double> plus;
      Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1> impulse;
      double lost = 0;
      if (impact_map(truth_, seg.contacts, q_, qd_, plus, impulse, lost)) {
        qd_ = plus;
        sum.flat_energy_lost += lost;
        result_.impact_energy_lost += lost;
      }
    }
    anchor();
  }

  // Adds the state errors due at t, keeping the held contacts where they are (Gauss–Newton on
  // the lift: each iterate is the nearest admissible correction) and the velocities admissible.
  void apply_state_errors(double t, const ScheduleSegment& seg) noexcept {
    for (std::size_t i = applied_; i < errors_.size(); ++i) {
      StateError& e = errors_[i];
      if (e.time > t + 0.5 * period_ || e.time < -1) continue;
      e.time = -2;  // applied
      HeldFeet<double> held;
      const Vector6<double> dq = Eigen::Map<const Vector6<double>>(e.q.data());
      const Vector6<double> dqd = Eigen::Map<const Vector6<double>>(e.qd.data());
      const Vector6<double> target = q_.tail<6>() + dq;
      Eigen::Matrix<double, 6, 1> now;
      for (int it = 0; it < 20; ++it) {
        if (hold_feet(truth_, seg.contacts, q_, qd_, held) != ControlStatus::ok) return;
        contact_positions(seg.contacts, q_, now);
        const Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1> rhs = (anchor_ - now).head(held.c.rows);
        Vector9<double> dx;
        lift(held, Vector6<double>(target - q_.tail<6>()), rhs, dx);
        q_ += dx;
        if (dx.cwiseAbs().maxCoeff() < 1e-14) break;
      }
      if (hold_feet(truth_, seg.contacts, q_, qd_, held) != ControlStatus::ok) return;
      Vector9<double> v;
      lift(held, Vector6<double>(qd_.tail<6>() + dqd),
           Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>::Zero(held.c.rows), v);
      qd_ = v;
    }
  }

  // Normal forces, pulls and centres of pressure of the held feet under the row's λ.
  void check_contacts(const ScheduleSegment& seg, SimulationRow& row) const noexcept {
    int r = 0;
    for (Side side : {Side::left, Side::right}) {
      const auto s = static_cast<std::size_t>(side);
      const FootContact f = side == Side::left ? seg.contacts.left : seg.contacts.right;
      row.normal_force[s] = 0;
      row.pulls[s] = false;
      row.cop_outside[s] = false;
      if (f == FootContact::free) continue;
      const Vector2<double> force(row.lambda(r), row.lambda(r + 1));
      const Vector2<double>& n = seg.normal[s];
      row.normal_force[s] = force.dot(n);
      row.pulls[s] = row.normal_force[s] < 0;
      if (f == FootContact::flat) {
        // Centre of pressure at d along the ground from the sole point: the moment of the force
        // there about the sole point is n_y = d (t_z f_x − t_x f_z), t the ground tangent.
        const Vector2<double> tangent(n.y(), -n.x());
        const double arm = tangent.y() * force.x() - tangent.x() * force.y();
        const double n_y = row.lambda(r + 2);
        const Leg& leg = model_.leg(side);
        const double rear = leg.heel.x() - leg.sole.x(), front = leg.toe.x() - leg.sole.x();
        const double d = arm != 0 ? n_y / arm : 0;
        row.cop_outside[s] = !(d >= rear && d <= front);
      }
      r += constraint_count(f);
    }
  }

  void accumulate(const ScheduleSegment& seg, const SimulationRow& row) noexcept {
    StepSummary& s = result_.steps[static_cast<std::size_t>(seg.step)];
    const Vector6<double> e = row.q.tail<6>() - row.ref.q;
    const Vector6<double> ed = row.qd.tail<6>() - row.ref.qd;
    ++s.samples;
    s.rms_error += e.squaredNorm();  // a sum until the step ends
    s.peak_error = std::max(s.peak_error, e.cwiseAbs().maxCoeff());
    s.end_error = e.cwiseAbs().maxCoeff();
    s.end_velocity_error = ed.cwiseAbs().maxCoeff();
    s.peak_velocity_error = std::max(s.peak_velocity_error, s.end_velocity_error);
    s.parameter_error = (row.theta - truth_.theta).norm() / truth_.theta.norm();
    for (Eigen::Index j = 0; j < 6; ++j)
      if (std::abs(row.tau(j)) > s.peak_tau) {
        s.peak_tau = std::abs(row.tau(j));
        s.peak_tau_joint = static_cast<int>(j);
      }
    if (row.pulls[0] || row.pulls[1]) ++s.pull_samples;
    if (row.cop_outside[0] || row.cop_outside[1]) ++s.cop_outside_samples;
  }

 public:
  /// Finishes the per-step RMS values (run_simulation calls it at the end).
  void finish() noexcept {
    for (StepSummary& s : result_.steps)
      if (s.samples > 0 && !finished_) s.rms_error = std::sqrt(s.rms_error / (6.0 * static_cast<double>(s.samples)));
    finished_ = true;
  }

 private:
  // RK4 from a to b with fixed contacts and torques, in ⌈(b − a)/h⌉ equal steps.
  bool integrate(const ContactState& contacts, const Vector6<double>& tau, double a, double b,
                 const Vector9<double>* first_acceleration) noexcept {
    const double span = b - a;
    if (!(span > 0)) return true;
    const int n = std::max(1, static_cast<int>(std::ceil(span / h_ - 1e-9)));
    const double h = span / n;
    ForwardDynamicsResult<double> fd;
    for (int i = 0; i < n; ++i) {
      Vector9<double> k1v, k2v, k3v, k4v, k1a, k2a, k3a, k4a;
      const auto accel = [&](const Vector9<double>& q, const Vector9<double>& v, Vector9<double>& acc) {
        if (forward_dynamics(truth_, contacts, q, v, tau, fd) != DynamicsStatus::ok) return false;
        acc = fd.qdd;
        return true;
      };
      k1v = qd_;
      if (i == 0 && first_acceleration != nullptr)
        k1a = *first_acceleration;
      else if (!accel(q_, qd_, k1a))
        return false;
      k2v = qd_ + 0.5 * h * k1a;
      if (!accel(Vector9<double>(q_ + 0.5 * h * k1v), k2v, k2a)) return false;
      k3v = qd_ + 0.5 * h * k2a;
      if (!accel(Vector9<double>(q_ + 0.5 * h * k2v), k3v, k3a)) return false;
      k4v = qd_ + h * k3a;
      if (!accel(Vector9<double>(q_ + h * k3v), k4v, k4a)) return false;
      // The work rate τᵀ q̇_j integrated with the same stages.
      work_ += h / 6 * tau.dot(k1v.tail<6>() + 2 * k2v.tail<6>() + 2 * k3v.tail<6>() + k4v.tail<6>());
      q_ += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
      qd_ += h / 6 * (k1a + 2 * k2a + 2 * k3a + k4a);
    }
    return true;
  }

  Model model_;
  SimulationOptions options_;
  GaitPlan<double> plan_;
  SampleTimes times_;  // the control instants
  std::vector<ScheduleSegment> schedule_;
  FloatingBaseParameters<double> truth_, estimate_;
  ComputedTorqueController<double> computed_torque_;
  SlotineLiController<double> adaptive_;
  std::vector<StateError> errors_;
  std::size_t applied_ = 0;
  GaitSample<double> sample_;
  JointMotion<double> joints_;
  Vector9<double> q_ = Vector9<double>::Zero(), qd_ = Vector9<double>::Zero();
  Vector9<double> q_ctrl_ = Vector9<double>::Zero(), qd_ctrl_ = Vector9<double>::Zero();  // predicted
  Eigen::Matrix<double, 6, 1> anchor_ = Eigen::Matrix<double, 6, 1>::Zero();
  double period_ = 0.001, h_ = 0.001, end_ = 0, work_ = 0;
  std::size_t k_ = 0, segment_ = 0;
  bool finished_ = false;
  SimulationResult result_;
};

/// Runs the whole simulation, calling `sink(const SimulationRow&)` at every control instant, in
/// time order; returns the result with its per-step summaries. Throws biped7::Error on bad
/// options and biped7::InfeasibleError if the plan is infeasible or the simulation fails (the
/// message names the time and what failed, e.g. a diverging controller).
template <class Sink>
SimulationResult run_simulation(const Model& model, const GaitParams& gait, const SimulationOptions& options,
                                Sink&& sink) {
  Simulation sim(model, gait, options);
  SimulationRow row;
  while (!sim.done()) {
    const SimulationStatus st = sim.step(row);
    if (st != SimulationStatus::ok) {
      static const char* what[] = {"ok", "done", "the plan's IK failed", "the controller could not hold the feet",
                                   "the plant's dynamics became singular",
                                   "the simulation diverged (joint velocities beyond 1000 rad/s)"};
      const std::string when = "t = " + format_value(row.time) + " s";
      throw InfeasibleError("controller", to_string(options.controller),
                            std::string("simulate: ") + what[static_cast<int>(st)] + " at " + when + " under the " +
                                to_string(options.controller) + " controller; check its gains");
    }
    sink(static_cast<const SimulationRow&>(row));
  }
  sim.finish();
  return sim.result();
}

}  // namespace biped7
