#pragma once
/// \file dynamics.hpp
/// Rigid-body dynamics of the planar seven-link biped, in closed form (generated from the
/// Lagrangian derivation of tools/codegen/derive_dynamics.py, eq. 31 of the chapter derived
/// afresh): H(q) q̈ + C(q, q̇) q̇ + G(q) = S^T τ + J^T λ.
///
/// Two models (floating_base.hpp and stance_chain.hpp; their parameters in
/// dynamics_parameters.hpp, the small factorizations in ldlt.hpp):
/// - the floating-base model, q = [base_x, base_z, base_pitch, the six joints in joint_names
///   order] (9): the torso frame in the world and URDF joint angles; S^T τ puts the six joint
///   torques on the joint rows; contacts enter through the foot constraints below;
/// - the stance-pivot chain (7): q = [q0, stance hip, knee, ankle, swing hip, knee, ankle] with
///   q0 the stance foot's rotation relative to the ground line of slope λ about a pivot point
///   (heel, toe or sole) fixed in the world (q0 = 0: foot flat; q0 > 0 turns the toe down, so
///   q0 > 0 about the toe lifts the heel). The joint angles are URDF angles, only reordered by
///   stance leg (see chain_coordinates).
///
/// Foot constraints (floating base): a flat foot fixes its sole point (x, z) and its pitch
/// (3 rows, multiplier λ = (f_x, f_z, n_y): the ground force at the sole point, world frame, in
/// [N], and the ground moment about +y in [N·m]); a heel or toe contact fixes that point (2 rows,
/// λ = (f_x, f_z)).
///
/// Real-time rules (docs/conventions.md): every function here is noexcept, allocates nothing and
/// reports failure through DynamicsStatus; the parameter structs are built once, from the
/// Model, at configuration time.

#include "biped7/dynamics/floating_base.hpp"
#include "biped7/dynamics/stance_chain.hpp"
