// The per-sample path of dynamics.hpp allocates nothing: Eigen's malloc guard
// (EIGEN_RUNTIME_NO_MALLOC) is switched off around each hot call, so any heap allocation inside
// Eigen aborts the test. The results are also checked, so that the calls are not optimized away.
#define EIGEN_RUNTIME_NO_MALLOC
#include <biped7/dynamics/dynamics.hpp>
#include <biped7/io/urdf_loader.hpp>

#include <gtest/gtest.h>

namespace {

using biped7::FootContact;
using biped7::Side;

TEST(DynamicsNoMalloc, HotPathDoesNotAllocate) {
  const biped7::Model m = biped7::load_model(BIPED7_TEST_URDF);
  const auto fb = biped7::FloatingBaseParameters<double>::from_model(m);
  const auto ch = biped7::StanceChainParameters<double>::from_model(m, Side::left, biped7::FootPoint::toe, 0.1);
  biped7::Vector9<double> q, qd;
  q << 0.1, 0.7, 0.05, -0.3, 0.5, -0.2, 0.2, 0.3, -0.1;
  qd << 0.2, -0.1, 0.3, 1.0, -0.5, 0.2, -0.7, 0.4, 0.1;
  const biped7::Vector6<double> tau = biped7::Vector6<double>::Constant(5.0);
  const biped7::Vector7<double> qc = (biped7::Vector7<double>() << 0.1, -0.2, 0.3, -0.1, 0.2, 0.4, 0.1).finished();
  const biped7::Vector7<double> vc = biped7::Vector7<double>::Constant(0.5);

  biped7::DynamicsTerms<double> terms;
  biped7::Matrix9<double> C;
  biped7::ForwardDynamicsResult<double> fd[4];
  biped7::Vector6<double> tau_out;
  Eigen::Matrix<double, 3, 1> wrench;
  biped7::Vector7<double> qdd_c, tau_c;
  Eigen::Matrix<double, 9, biped7::generated::floating_base::base_param_count> Y;
  biped7::DynamicsStatus st[5];
  const biped7::ContactState states[4] = {{FootContact::free, FootContact::free},
                                          {FootContact::flat, FootContact::free},
                                          {FootContact::flat, FootContact::flat},
                                          {FootContact::toe, FootContact::heel}};

  Eigen::internal::set_is_malloc_allowed(false);
  biped7::dynamics_terms(fb, q, qd, terms);
  biped7::coriolis_matrix(fb, q, qd, C);
  for (int i = 0; i < 4; ++i) st[i] = biped7::forward_dynamics(fb, states[i], q, qd, tau, fd[i]);
  biped7::inverse_dynamics_single_support(fb, Side::right, q, qd, fd[0].qdd, tau_out, wrench);
  biped7::regressor(fb, q, qd, qd, fd[0].qdd, Y);
  st[4] = biped7::forward_dynamics(ch, qc, vc, biped7::Vector7<double>::Zero(), qdd_c);
  biped7::inverse_dynamics(ch, qc, vc, qdd_c, tau_c);
  Eigen::internal::set_is_malloc_allowed(true);

  for (biped7::DynamicsStatus s : st) EXPECT_EQ(s, biped7::DynamicsStatus::ok);
  EXPECT_GT(terms.H(0, 0), 0.0);
  EXPECT_EQ(fd[2].lambda.size(), 6);
  EXPECT_LT(tau_c.norm(), 1e-9 * (1 + qdd_c.norm()));  // τ = 0 round trip
}

}  // namespace
