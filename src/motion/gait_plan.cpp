/// \file gait_plan.cpp
/// The double-precision gait plan, compiled once here rather than in every translation unit
/// that includes trajectory.hpp.
#include "biped7/motion/gait_plan.hpp"

namespace biped7 {

template class GaitPlan<double>;

}  // namespace biped7
