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
#include "biped7/contact_state.hpp"
#include "biped7/dynamics.hpp"
#include "biped7/rnea.hpp"
