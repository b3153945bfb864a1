#pragma once
/// \file fixed_zmp.hpp
/// The fixed ZMP (zmp_mode: fixed), a pass over the walk's evaluator: with the torso at its
/// constant pitch the legs' motion, the contacts and the legs' share of eq. (30) are found
/// sample by sample, and torso_balance.hpp's auto detector solves for the torso pitch profile
/// that holds the ZMP in zmp_region.

#include "biped7/walk/torso_balance.hpp"
#include "biped7/walk/zmp_region.hpp"
#include "biped7/walk/walk_evaluator.hpp"

namespace biped7 {

/// The torso profile and its report for `walk` (zmp_mode fixed, its torso still constant).
/// Throws biped7::Error when the URDF's hips are not at the torso frame's origin and
/// biped7::InfeasibleError when a sample cannot be evaluated, the region lies off the support
/// polygon, the hip limits leave the torso no range, or no torso motion holds the ZMP (naming
/// the step, the time and how far out the ZMP stays).
TorsoBalance fixed_zmp_torso(const WalkEvaluator<double>& walk);

}  // namespace biped7
