#pragma once
// Random states for the dynamics tests (test_dynamics, test_dynamics_parameters, test_rnea):
// vectors drawn from a caller-seeded generator, so that every run draws the same states.
#include <random>

#include <Eigen/Core>

namespace biped7::testing {

/// N values drawn uniformly from [lo, hi), in Scalar.
template <class Scalar, int N>
Eigen::Matrix<Scalar, N, 1> random_vector(std::mt19937& rng, double lo, double hi) {
  std::uniform_real_distribution<double> d(lo, hi);
  Eigen::Matrix<Scalar, N, 1> v;
  for (int i = 0; i < N; ++i) v(i) = Scalar(d(rng));
  return v;
}

}  // namespace biped7::testing
