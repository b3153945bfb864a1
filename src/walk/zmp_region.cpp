/// \file zmp_region.cpp
/// The ZMP's target region of one sample.
#include "biped7/walk/zmp_region.hpp"

#include <algorithm>
#include <cstddef>
#include <string>

#include "biped7/core/error.hpp"

namespace biped7 {

std::string zmp_region_text(const ZmpRegion& region) {
  if (region.automatic)
    return "auto (the central " + format_value(100 * (1 - 2 * auto_region_inset)) + " % of the stance sole)";
  return "{min: " + format_value(region.min) + ", max: " + format_value(region.max) + "} m";
}

ZmpTarget zmp_target(const WalkEvaluator<double>& walk, const WalkSample<double>& s) {
  const GaitParams& p = walk.params();
  const ZmpRegion& want = p.zmp_region;
  const RobotKinematics<double>& kin = s.kinematics;
  const double length = s.polygon.length();
  const double t = s.plan.time;
  ZmpTarget target;
  if (s.plan.phase == Phase::single_support) {
    const double sole = along_polygon(s.polygon, kin.sole[static_cast<std::size_t>(s.plan.support)]);
    const double lo = want.automatic ? auto_region_inset * length : std::max(0.0, sole + want.min);
    const double hi = want.automatic ? (1 - auto_region_inset) * length : std::min(length, sole + want.max);
    if (!(lo < hi)) {
      const Leg& leg = walk.model().leg(s.plan.support);
      const std::string region = zmp_region_text(want);
      throw InfeasibleError("zmp_region", region,
                            "zmp_region = " + region + " lies outside the stance foot at t = " + format_value(t) +
                                " s (step " + std::to_string(s.plan.step) + ", single support): the sole spans " +
                                format_value(leg.heel.x() - leg.sole.x()) + " m to " +
                                format_value(leg.toe.x() - leg.sole.x()) + " m from the ankle");
    }
    // The hand-overs: the region's ends reach the heel as single support begins and the toe as
    // it ends (handover_time 0: no widening).
    const GaitBreakpoints<double>& bp = walk.plan().breakpoints();
    const double t_single = t - bp.lift_off(s.plan.step);
    const double t_left = bp.step_begin(s.plan.step + 1) - t;
    const double h = p.handover_time;
    target.lo = h > 0 ? lo * std::clamp(t_single / h, 0.0, 1.0) : lo;
    target.hi = h > 0 ? length - (length - hi) * std::clamp(t_left / h, 0.0, 1.0) : hi;
  } else if (want.automatic) {
    target.lo = 0;
    target.hi = length;
  } else {
    double foot_rear[2] = {0, 0};
    for (std::size_t k = 0; k < 2; ++k)
      foot_rear[k] = std::min(along_polygon(s.polygon, kin.heel[k]), along_polygon(s.polygon, kin.toe[k]));
    const bool contact[2] = {s.feet[0].in_contact, s.feet[1].in_contact};
    const bool both = contact[0] && contact[1];
    const std::size_t rear = both ? (foot_rear[0] <= foot_rear[1] ? 0 : 1) : (contact[0] ? 0 : 1);
    const std::size_t front = both ? 1 - rear : rear;
    // The rear foot's region is at the end of its hand-over (it reaches that foot's toe), the
    // front foot's at the start of its own (from its heel). An instant of double support on one
    // foot alone (the other's heel not yet down) is the one foot's hand-over: the region reaches
    // its toe if it is the rear foot, its heel if it is the front one.
    const bool alone_rear = !both && static_cast<Side>(rear) != s.plan.support;
    const bool alone_front = !both && !alone_rear;
    target.lo = alone_front ? 0.0 : std::max(0.0, along_polygon(s.polygon, kin.sole[rear]) + want.min);
    target.hi = alone_rear ? length : std::min(length, along_polygon(s.polygon, kin.sole[front]) + want.max);
    if (!(target.lo <= target.hi))
      throw InfeasibleError("zmp_region", zmp_region_text(want),
                            "zmp_region = " + zmp_region_text(want) + " lies outside the support polygon at t = " +
                                format_value(t) + " s (step " + std::to_string(s.plan.step) + ", double support)");
  }
  return target;
}

}  // namespace biped7
