#pragma once
/// \file simulate.hpp
/// Closed-loop simulation of the biped through the phases of the planned walk under a joint
/// controller (control/controller.hpp: computed torque; control/adaptive_control.hpp:
/// Slotine–Li; control/feedforward_pd.hpp: the plan's torques with a joint PD), with the
/// controller's model possibly wrong on purpose. The header to include; its parts:
/// - control/contact_schedule.hpp: which feet the ground holds, and how, between the plan's
///   events (heel strike, foot flat);
/// - control/plant.hpp: the held plant (`plant: held`): the true model with those feet held,
///   integrated by RK4, the impacts at the events and the unilateral checks of the contact forces;
/// - control/contact_plant.hpp: the contact plant (`plant: contact`): unilateral feet
///   with friction whose contacts follow from the forces, touchdowns located in time, falls. The
///   controllers hold the points that the feet's sensors find on the ground and that the plan
///   keeps there (a point the plan lifts is not held, so that the controller can lift it; one
///   the plan puts down is held once it has landed); when these leave the joints unable to hold
///   the base (one point on the ground, or none), the controller assumes the contacts its plan
///   expects. A fall ends the run: its row is the last;
/// - control/model_error.hpp: the controller's model with wrong masses, and the state errors
///   added during the run;
/// - control/simulation_result.hpp: the rows, the per-step summaries and the result.
///
/// The torque is held over the control period (zero-order hold); the controller runs at its own
/// rate (control_period, default 1 ms) and the plant at `substeps` RK4 steps per period.
/// The whole run is run_simulation(); Simulation::step() is one control period, noexcept and
/// allocation-free.

#include <algorithm>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "biped7/control/adaptive_control.hpp"
#include "biped7/control/contact_plant.hpp"
#include "biped7/control/contact_schedule.hpp"
#include "biped7/control/control_config.hpp"
#include "biped7/control/controller.hpp"
#include "biped7/control/feedforward_pd.hpp"
#include "biped7/control/model_error.hpp"
#include "biped7/control/plant.hpp"
#include "biped7/control/simulation_result.hpp"
#include "biped7/core/error.hpp"
#include "biped7/dynamics/dynamics.hpp"
#include "biped7/model/gait_params.hpp"
#include "biped7/model/model.hpp"
#include "biped7/motion/gait_plan.hpp"
#include "biped7/motion/gait_sample.hpp"
#include "biped7/motion/ik.hpp"
#include "biped7/motion/sample_times.hpp"
#include "biped7/walk/walk.hpp"

namespace biped7 {

/// The points on the ground in both `a` and `b`, foot by foot (a flat foot has its heel and toe).
inline ContactState common_points(const ContactState& a, const ContactState& b) noexcept {
  const auto common = [](FootContact x, FootContact y) {
    if (x == FootContact::flat) return y;
    if (y == FootContact::flat) return x;
    return x == y ? x : FootContact::free;
  };
  return {common(a.left, b.left), common(a.right, b.right)};
}

/// The controllers' gains, their torque split assuming the ground's friction coefficient.
inline ControlGains gains_assuming_friction(const SimulationOptions& o) noexcept {
  ControlGains g = o.gains;
  g.friction = o.friction;
  return g;
}

/// A closed-loop simulation: built once (plan, schedule, models, controller), then stepped one
/// control period at a time without allocation.
class Simulation {
 public:
  /// Throws biped7::Error (bad options or gait) or biped7::InfeasibleError (an infeasible plan).
  Simulation(const Model& model, const GaitParams& gait, const SimulationOptions& options);

  const GaitPlan<double>& plan() const noexcept { return plan_; }
  const std::vector<ScheduleSegment>& schedule() const noexcept { return schedule_; }
  const SimulationOptions& options() const noexcept { return options_; }
  const FloatingBaseParameters<double>& truth() const noexcept { return truth_; }
  const FloatingBaseParameters<double>& estimate() const noexcept { return estimate_; }
  /// The contact plant (its state is the simulation's when options().plant is contact).
  const ContactPlant& contact_plant() const noexcept { return plant_; }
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
  SimulationStatus step(SimulationRow& row) noexcept;

  /// Finishes the per-step RMS values (run_simulation calls it at the end).
  void finish() noexcept;

 private:
  SimulationStatus reference(double t, JointReference<double>& ref) noexcept;
  Vector9<double> planned_acceleration() const noexcept;
  Vector9<double> base_and_joints(const Vector6<double>& j, int order) const noexcept;
  SimulationStatus control(const ContactState& sensed, const ContactState& planned,
                           const JointReference<double>& mid, SimulationRow& row) noexcept;
  SimulationStatus feedforward_pd(const ContactState& planned, const JointReference<double>& mid,
                                  SimulationRow& row) noexcept;
  SimulationStatus advance_contact(double t, const Vector6<double>& tau, const ContactSolution& settled) noexcept;
  void contact_events() noexcept;
  bool uses_contact_plant() const noexcept { return options_.plant == PlantKind::contact; }
  SimulationStatus advance(double t, const Vector6<double>& tau, const Vector9<double>& qdd_now) noexcept;
  void apply_event() noexcept;
  void apply_state_errors(double t, const ScheduleSegment& seg) noexcept;
  void anchor() noexcept { detail::held_contact_positions(truth_, schedule_[segment_].contacts, q_, anchor_); }
  void record_drift(std::size_t segment) noexcept;

  Model model_;
  SimulationOptions options_;
  GaitPlan<double> plan_;
  SampleTimes times_;  // the control instants
  std::vector<ScheduleSegment> schedule_;
  FloatingBaseParameters<double> truth_, estimate_;
  ContactPlant plant_;
  std::vector<PlannedContactChange> planned_changes_;
  std::vector<bool> matched_;  // planned_changes_ that the plant made
  double slip_so_far_ = 0;     // the plant's slip distance at the last row
  bool fallen_ = false;
  ComputedTorqueController<double> computed_torque_;
  SlotineLiController<double> adaptive_;
  FeedforwardPdController feedforward_pd_;
  std::vector<StateError> errors_;  // those applied have time −2
  GaitSample<double> sample_;
  JointMotion<double> joints_;
  Vector9<double> q_ = Vector9<double>::Zero(), qd_ = Vector9<double>::Zero();
  Vector9<double> q_ctrl_ = Vector9<double>::Zero(), qd_ctrl_ = Vector9<double>::Zero();  // predicted
  Eigen::Matrix<double, 6, 1> anchor_ = Eigen::Matrix<double, 6, 1>::Zero();  // the held contacts (held_contact_positions)
  double period_ = 0.001, h_ = 0.001, end_ = 0, work_ = 0;
  std::size_t k_ = 0, segment_ = 0;
  bool finished_ = false;
  SimulationResult result_;
};

inline Simulation::Simulation(const Model& model, const GaitParams& gait, const SimulationOptions& options)
    : model_(model),
      options_((validate(options), options)),
      plan_(feasible_plan(model, gait)),
      times_(options.control_period, plan_.duration()),
      schedule_(contact_schedule(plan_)),
      truth_(FloatingBaseParameters<double>::from_model(model, gait.gravity)),
      estimate_(FloatingBaseParameters<double>::from_model(model_with_mass_error(model, options.mass_error),
                                                           gait.gravity)),
      plant_(model, truth_, plan_.terrain(), options.friction, options.fall_pitch),
      planned_changes_(contact_changes(schedule_)),
      matched_(planned_changes_.size(), false),
      computed_torque_(estimate_, gains_assuming_friction(options)),
      adaptive_(estimate_, gains_assuming_friction(options), model.leg(Side::left).thigh_length()),
      feedforward_pd_(estimate_, gains_assuming_friction(options)),
      errors_(options.state_errors) {
  period_ = options.control_period;
  h_ = period_ / options.substeps;
  end_ = times_.duration();
  result_.controller = options.controller;
  result_.plant = options.plant;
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
  q_ = base_and_joints(ref.q, 0);
  qd_ = base_and_joints(ref.qd, 1);
  anchor();
  plant_.reset(q_, qd_, schedule_.front().contacts);
}

inline SimulationStatus Simulation::step(SimulationRow& row) noexcept {
  if (done()) return SimulationStatus::done;
  const double t = fallen_ ? plant_.fall_time() : times_[k_];
  row.time = t;
  while (segment_ + 1 < schedule_.size() && schedule_[segment_ + 1].begin <= t + 1e-9 * period_) {
    ++segment_;
    if (!uses_contact_plant()) apply_event();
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
  row.contacts = uses_contact_plant() ? plant_.mode().state() : seg.contacts;
  row.q = q_;
  row.qd = qd_;
  st = control(uses_contact_plant() ? common_points(row.contacts, seg.contacts) : seg.contacts, seg.contacts, mid, row);
  if (st != SimulationStatus::ok) return st;
  StepSummary& summary = result_.steps[static_cast<std::size_t>(seg.step)];
  ForwardDynamicsResult<double> fd;
  ContactSolution settled;
  if (uses_contact_plant()) {
    // The contact plant settles its contacts under the new torques (lift-offs happen here); the
    // row reports the contacts and forces it holds over the coming period.
    plant_.clear_events();
    if (plant_.settle(t, row.tau, settled) != DynamicsStatus::ok) return SimulationStatus::dynamics_failed;
    // A foot whose slip stopped was stopped by an impact in settle(): the row holds the state
    // after it, with its loss.
    row.qd = plant_.qd();
    row.contacts = plant_.mode().state();
    row.lambda.resize(0);
    for (std::size_t s = 0; s < 2; ++s) {
      const bool touching = plant_.mode().feet[s].contact() != FootContact::free;
      row.normal_force[s] = touching ? settled.feet[s].normal : 0.0;
      row.tangential_force[s] = touching ? settled.feet[s].tangential : 0.0;
      row.pulls[s] = row.cop_outside[s] = false;  // unilateral by construction
      if (touching) summary.least_normal_force = std::min(summary.least_normal_force, row.normal_force[s]);
    }
    row.work = plant_.work();
    row.impact_loss = plant_.impact_loss();
    row.friction_loss = plant_.friction_loss();
    const double slip = plant_.slip_distance()[0] + plant_.slip_distance()[1];
    summary.slip_distance += slip - slip_so_far_;
    slip_so_far_ = slip;
  } else {
    // The plant's contact forces now, and the unilateral checks.
    if (forward_dynamics(truth_, seg.contacts, q_, qd_, row.tau, fd) != DynamicsStatus::ok)
      return SimulationStatus::dynamics_failed;
    row.lambda = fd.lambda;
    detail::check_contacts(model_, seg, row);
    row.work = work_;
    row.impact_loss = result_.impact_energy_lost;
    row.friction_loss = 0;
  }
  row.max_error = (q_.tail<6>() - row.ref.q).cwiseAbs().maxCoeff();
  detail::add_to_step_summary(row, truth_.theta, summary);
  ++result_.samples;
  ++k_;
  if (fallen_) k_ = times_.size();  // the fall's row is the last
  if (done()) {
    if (uses_contact_plant()) {
      contact_events();  // the lift-offs of the last settle
      result_.impact_energy_lost = plant_.impact_loss();
      result_.friction_energy_lost = plant_.friction_loss();
      result_.duration = t;
    } else {
      record_drift(segment_);
    }
    result_.theta_final = row.theta;
    result_.work = row.work;
    return SimulationStatus::ok;
  }
  // The first RK4 stage at the current state is the dynamics just computed.
  return uses_contact_plant() ? advance_contact(t, row.tau, settled) : advance(t, row.tau, fd.qdd);
}

inline void Simulation::finish() noexcept {
  if (finished_) return;
  for (StepSummary& s : result_.steps) detail::finish_step_summary(s);
  if (uses_contact_plant())
    for (std::size_t i = 0; i < planned_changes_.size(); ++i)
      if (!matched_[i] && planned_changes_[i].time <= result_.duration)
        ++result_.steps[static_cast<std::size_t>(planned_changes_[i].step)].missed_contacts;
  finished_ = true;
}

// The plan's joint reference at t.
inline SimulationStatus Simulation::reference(double t, JointReference<double>& ref) noexcept {
  plan_.evaluate(t, sample_);
  if (solve_ik(model_, sample_, joints_) != IkStatus::ok) return SimulationStatus::ik_failed;
  ref.q = joints_.q;
  ref.qd = joints_.qd;
  ref.qdd = joints_.qdd;
  return SimulationStatus::ok;
}

// The plan's 9 generalized accelerations of the last reference's sample.
inline Vector9<double> Simulation::planned_acceleration() const noexcept {
  const BaseState<double>& b = sample_.base;
  Vector9<double> a;
  a << b.acceleration.x(), b.acceleration.y(), b.pitch_dd, joints_.qdd;
  return a;
}

// [base; joints] of the last reference's sample (order 0 position, 1 velocity).
inline Vector9<double> Simulation::base_and_joints(const Vector6<double>& j, int order) const noexcept {
  const BaseState<double>& b = sample_.base;
  Vector9<double> v;
  if (order == 0)
    v << b.position.x(), b.position.y(), b.pitch, j;
  else
    v << b.velocity.x(), b.velocity.y(), b.pitch_d, j;
  return v;
}

// The controller's torques at the state predicted half a period ahead (q_ctrl_, q̇_ctrl_) and
// the reference there, with the θ̂ they use; for Slotine–Li also its Lyapunov function
// V = ½ sᵀ H s + ½ θ̃ᵀ Γ⁻¹ θ̃ (control/adaptive_control.hpp), H the true inertia.
// `sensed` are the contacts the controller is told of; if they cannot hold the base (a single
// point or no foot on the ground), the `planned` ones.
inline SimulationStatus Simulation::control(const ContactState& sensed, const ContactState& planned,
                                            const JointReference<double>& mid, SimulationRow& row) noexcept {
  if (options_.controller == ControllerKind::feedforward_pd) return feedforward_pd(planned, mid, row);
  const auto compute = [&](const ContactState& contacts) {
    if (options_.controller == ControllerKind::adaptive) {
      row.theta = adaptive_.theta();
      return adaptive_.compute(contacts, q_ctrl_, qd_ctrl_, mid, period_, row.tau);
    }
    row.theta = computed_torque_.theta();
    return computed_torque_.compute(contacts, q_ctrl_, qd_ctrl_, mid, row.tau);
  };
  ControlStatus cs = compute(sensed);
  if (cs != ControlStatus::ok) cs = compute(planned);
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
  return SimulationStatus::ok;
}

// The plan's torques half a period ahead (on the plan's state and contacts there: mid is the
// last reference evaluated, so sample_ holds its base) and the PD on the measured state against
// the plan now (row.ref). The controller sees no contacts.
inline SimulationStatus Simulation::feedforward_pd(const ContactState& planned, const JointReference<double>& mid,
                                                   SimulationRow& row) noexcept {
  row.theta = feedforward_pd_.theta();
  row.lyapunov = std::numeric_limits<double>::quiet_NaN();
  const ControlStatus cs = feedforward_pd_.compute(planned, base_and_joints(mid.q, 0), base_and_joints(mid.qd, 1), mid,
                                                   q_, qd_, row.ref, row.tau);
  return cs == ControlStatus::ok ? SimulationStatus::ok : SimulationStatus::controller_failed;
}

// Integrates from t to the next control instant under the held torque, through the events
// inside the period; qdd_now is the plant's q̈ at the current state.
inline SimulationStatus Simulation::advance(double t, const Vector6<double>& tau,
                                            const Vector9<double>& qdd_now) noexcept {
  const double t_next = times_[k_];
  double a = t;
  std::size_t seg_index = segment_;
  while (true) {
    const bool boundary = seg_index + 1 < schedule_.size() && schedule_[seg_index + 1].begin < t_next - 1e-9 * period_;
    const double b = boundary ? schedule_[seg_index + 1].begin : t_next;
    if (!detail::integrate_held(truth_, schedule_[seg_index].contacts, tau, a, b, h_, a == t ? &qdd_now : nullptr, q_,
                                qd_, work_))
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

// The contact plant over one control period from t; a fall ends the run at the next row.
inline SimulationStatus Simulation::advance_contact(double t, const Vector6<double>& tau,
                                                    const ContactSolution& settled) noexcept {
  const PlantStatus ps = plant_.advance(t, times_[k_] - t, options_.substeps, tau, &settled);
  contact_events();
  q_ = plant_.q();
  qd_ = plant_.qd();
  if (ps == PlantStatus::dynamics_failed) return SimulationStatus::dynamics_failed;
  if (ps == PlantStatus::fell) {
    fallen_ = true;
    result_.fall = plant_.fall();
    result_.fall_time = plant_.fall_time();
    std::size_t seg = segment_;
    while (seg + 1 < schedule_.size() && schedule_[seg + 1].begin <= result_.fall_time) ++seg;
    result_.fall_step = schedule_[seg].step;
    result_.steps[static_cast<std::size_t>(result_.fall_step)].fell = true;
    return SimulationStatus::ok;
  }
  if (!q_.allFinite() || !qd_.allFinite() || qd_.cwiseAbs().maxCoeff() > 1e3) return SimulationStatus::diverged;
  return SimulationStatus::ok;
}

// The contact plant's events since its last clear_events(), against the plan's changes of
// contact: each is matched to the nearest unmatched planned change of the same point (made or
// lost) within half a step's time and its offset goes to that step's summary; any other is
// unplanned and counted in the current step. Touchdowns add their impact to the summary.
inline void Simulation::contact_events() noexcept {
  const double window = 0.5 * plan_.params().cycle_time;
  for (std::size_t i = 0; i < plant_.event_count(); ++i) {
    const ContactEvent& e = plant_.events()[i];
    std::size_t best = planned_changes_.size();
    for (std::size_t j = 0; j < planned_changes_.size(); ++j) {
      const PlannedContactChange& p = planned_changes_[j];
      if (matched_[j] || p.side != e.side || p.point != e.point || p.made != e.made ||
          std::abs(p.time - e.time) > window)
        continue;
      if (best == planned_changes_.size() ||
          std::abs(p.time - e.time) < std::abs(planned_changes_[best].time - e.time))
        best = j;
    }
    StepSummary* s = &result_.steps[static_cast<std::size_t>(schedule_[segment_].step)];
    if (best < planned_changes_.size()) {
      matched_[best] = true;
      const PlannedContactChange& p = planned_changes_[best];
      s = &result_.steps[static_cast<std::size_t>(p.step)];
      const PlannedContact kind = p.made ? (p.point == FootPoint::heel ? PlannedContact::heel_strike : PlannedContact::foot_flat)
                                         : (p.point == FootPoint::heel ? PlannedContact::heel_lift : PlannedContact::toe_off);
      s->contact_offset[static_cast<std::size_t>(kind)] = e.time - p.time;
    } else {
      ++s->unplanned_contacts;
    }
    if (e.made && e.point == FootPoint::heel) {
      s->struck = true;
      s->striking = e.side;
      s->heel_speed = e.speed;
      s->strike_energy_lost += e.energy_lost;
    } else if (e.made) {
      s->flat_energy_lost += e.energy_lost;
    }
  }
  plant_.clear_events();
}

// The event that begins segment_: the drift of the segment that ends now is recorded, the
// impact applied (control/plant.hpp), and the new segment's contacts held where they are.
inline void Simulation::apply_event() noexcept {
  record_drift(segment_ - 1);
  const ScheduleSegment& seg = schedule_[segment_];
  detail::apply_impact(truth_, plan_.terrain(), seg, q_, qd_, result_.steps[static_cast<std::size_t>(seg.step)],
                       result_.impact_energy_lost);
  anchor();
}

// Adds the state errors due at t (the first control instant at or after their time).
// On the contact plant the feet are kept where its contacts are now.
inline void Simulation::apply_state_errors(double t, const ScheduleSegment& seg) noexcept {
  for (StateError& e : errors_) {
    if (e.time > t + 0.5 * period_ || e.time < -1) continue;
    e.time = -2;  // applied
    if (uses_contact_plant()) {
      const ContactState held = plant_.mode().state();
      detail::held_contact_positions(truth_, held, q_, anchor_);
      if (!detail::add_state_error(truth_, held, anchor_, e, q_, qd_)) return;
      plant_.set_state(q_, qd_);
    } else if (!detail::add_state_error(truth_, seg.contacts, anchor_, e, q_, qd_)) {
      return;
    }
  }
}

// The drift of the held contacts of `segment` (which ends now) from where they were held; it
// grows with time, so its value at the segment's end is its largest.
inline void Simulation::record_drift(std::size_t segment) noexcept {
  const ScheduleSegment& seg = schedule_[segment];
  Eigen::Matrix<double, 6, 1> now;
  detail::held_contact_positions(truth_, seg.contacts, q_, now);
  StepSummary& s = result_.steps[static_cast<std::size_t>(seg.step)];
  s.max_constraint_drift = std::max(s.max_constraint_drift, (now - anchor_).cwiseAbs().maxCoeff());
}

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
      const std::string when = "t = " + format_value(row.time) + " s";
      throw InfeasibleError("controller", to_string(options.controller),
                            std::string("simulate: ") + to_string(st) + " at " + when + " under the " +
                                to_string(options.controller) + " controller; check its gains");
    }
    sink(static_cast<const SimulationRow&>(row));
  }
  sim.finish();
  return sim.result();
}

}  // namespace biped7
