#pragma once
/// \file biped7.hpp
/// Umbrella header: every public header of biped7, layer by layer from the bottom
/// (docs/architecture.md). The tests' recursive witness of the dynamics is not part of it.

#include "biped7/version.hpp"
// core: errors, planar geometry, fast math
#include "biped7/core/error.hpp"
#include "biped7/core/planar.hpp"
#include "biped7/core/atan2_pair.hpp"
// model: the robot and the gait's parameters
#include "biped7/model/model.hpp"
#include "biped7/model/gait_params.hpp"
// motion: breakpoints, curves, the gait plan, inverse and forward kinematics
#include "biped7/motion/curve.hpp"
#include "biped7/motion/spline.hpp"
#include "biped7/motion/vandermonde.hpp"
#include "biped7/motion/terrain.hpp"
#include "biped7/motion/breakpoints.hpp"
#include "biped7/motion/gait_sample.hpp"
#include "biped7/motion/gait_plan.hpp"
#include "biped7/motion/ik.hpp"
#include "biped7/motion/kinematics.hpp"
// dynamics: the generated closed forms, contacts, impacts
#include "biped7/model/contact_state.hpp"
#include "biped7/dynamics/dynamics_parameters.hpp"
#include "biped7/dynamics/dynamics.hpp"
#include "biped7/dynamics/impact.hpp"
// walk: the evaluator of the whole walk and its passes
#include "biped7/walk/support_polygon.hpp"
#include "biped7/walk/zmp.hpp"
#include "biped7/walk/walk_evaluator.hpp"
#include "biped7/walk/torso_balance.hpp"
// control: controllers and the closed-loop simulation
#include "biped7/control/control_config.hpp"
#include "biped7/control/controller.hpp"
#include "biped7/control/adaptive_control.hpp"
#include "biped7/control/contact_schedule.hpp"
#include "biped7/control/simulation_result.hpp"
#include "biped7/control/plant.hpp"
#include "biped7/control/model_error.hpp"
#include "biped7/control/simulate.hpp"
// optimize: objectives and the hip optimization
#include "biped7/optimize/gait_objective.hpp"
#include "biped7/optimize/optimize.hpp"
// io: files, URDF, YAML, CSV
#include "biped7/io/atomic_file.hpp"
#include "biped7/io/urdf_loader.hpp"
#include "biped7/io/gait_config.hpp"
#include "biped7/io/gait_csv.hpp"
#include "biped7/io/walk_csv.hpp"
#include "biped7/io/simulate_csv.hpp"
