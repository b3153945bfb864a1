#pragma once
/// \file biped7.hpp
/// Umbrella header: everything of biped7.

#include "biped7/version.hpp"
#include "biped7/error.hpp"
#include "biped7/model.hpp"
#include "biped7/urdf_loader.hpp"
#include "biped7/gait_params.hpp"
#include "biped7/gait_config.hpp"
#include "biped7/atomic_file.hpp"
// Motion (issue 3)
#include "biped7/planar.hpp"
#include "biped7/curve.hpp"
#include "biped7/spline.hpp"
#include "biped7/vandermonde.hpp"
#include "biped7/terrain.hpp"
#include "biped7/breakpoints.hpp"
#include "biped7/gait_sample.hpp"
#include "biped7/trajectory.hpp"
#include "biped7/ik.hpp"
#include "biped7/kinematics.hpp"
#include "biped7/contact_state.hpp"
#include "biped7/dynamics.hpp"
#include "biped7/rnea.hpp"
