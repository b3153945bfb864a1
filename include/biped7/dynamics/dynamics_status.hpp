#pragma once
/// \file dynamics_status.hpp
/// The result of a dynamics computation that can fail (the real-time path returns it rather
/// than throwing).

namespace biped7 {

/// Result of a dynamics computation that can fail.
enum class DynamicsStatus : int {
  ok = 0,
  singular_mass_matrix = 1,  ///< H not positive definite (non-physical parameters)
  singular_constraints = 2,  ///< J H⁻¹ J^T not positive definite (redundant contacts)
};

}  // namespace biped7
