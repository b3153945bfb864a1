#pragma once
/// \file contact_schedule.hpp
/// The plan's contact schedule: which foot the ground holds, and how, between the events of the
/// planned walk. Step k begins at t_k = breakpoints().step_begin(k) (motion/breakpoints.hpp):
/// - double support [t_k, t_k + T_d), k ≥ 1: the rear foot on its toe, the front foot on its
///   heel; it begins with the heel strike of the front foot;
/// - step 0: both feet flat until its rear foot starts to turn (T_d before lift-off), then that
///   foot on its toe and the front foot flat;
/// - single support [t_k + T_d, t_{k+1}): the stance foot flat; for k ≥ 1 it begins when the
///   front foot, on its heel so far, comes down flat;
/// - the final double support after the last step: the rear foot flat.
/// The schedule is the plan's, not the state's: a strike happens at the planned instant wherever
/// the heel then is.

#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include "biped7/core/planar.hpp"
#include "biped7/model/contact_state.hpp"
#include "biped7/model/gait_params.hpp"
#include "biped7/model/model.hpp"
#include "biped7/motion/gait_plan.hpp"
#include "biped7/motion/gait_sample.hpp"

namespace biped7 {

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

/// The plan's contact schedule (see the file comment), in time order from t = 0 to the end of
/// the walk.
template <class Scalar>
std::vector<ScheduleSegment> contact_schedule(const GaitPlan<Scalar>& plan) {
  const int n = plan.step_count();
  const auto begin_of = [&](int k) { return static_cast<double>(plan.breakpoints().step_begin(k)); };
  const auto lift_off = [&](int k) { return static_cast<double>(plan.breakpoints().lift_off(k)); };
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
    ds.end = k < n ? lift_off(k) : static_cast<double>(plan.duration());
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
    ss.begin = lift_off(k);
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

/// A change of contact of the plan: a point of a foot that reaches the ground or leaves it at
/// the start of a segment of the schedule.
struct PlannedContactChange {
  double time = 0;  ///< [s]
  int step = 0;
  Side side = Side::left;
  FootPoint point = FootPoint::heel;  ///< heel or toe
  bool made = true;                   ///< reaches the ground (else leaves it)
};

/// The changes of contact between consecutive segments of a schedule, in time order: a flat
/// foot has its heel and toe on the ground, a foot on its heel or toe that point only.
inline std::vector<PlannedContactChange> contact_changes(const std::vector<ScheduleSegment>& schedule) {
  const auto on = [](FootContact f, FootPoint p) {
    return f == FootContact::flat || (p == FootPoint::heel ? f == FootContact::heel : f == FootContact::toe);
  };
  std::vector<PlannedContactChange> out;
  for (std::size_t i = 1; i < schedule.size(); ++i)
    for (Side side : {Side::left, Side::right})
      for (FootPoint p : {FootPoint::heel, FootPoint::toe}) {
        const bool before = on(side == Side::left ? schedule[i - 1].contacts.left : schedule[i - 1].contacts.right, p);
        const bool after = on(side == Side::left ? schedule[i].contacts.left : schedule[i].contacts.right, p);
        if (before != after) out.push_back({schedule[i].begin, schedule[i].step, side, p, after});
      }
  return out;
}

}  // namespace biped7
