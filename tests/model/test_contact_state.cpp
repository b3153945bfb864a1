// The contact state (contact_state.hpp): the number of scalar constraints of each foot contact
// against its physical witness, the rank of the Jacobian of the foot points that the contact
// fixes (a flat foot fixes heel, toe and sole: a rigid body in the plane, 3 degrees of freedom; a
// heel or toe contact fixes one point: 2), by central differences of the recursive witness's
// forward kinematics (witness/rnea.hpp) at a generic posture.
#include <vector>

#include <gtest/gtest.h>

#include <Eigen/SVD>

#include "biped7/model/contact_state.hpp"
#include "support/motion_fixtures.hpp"
#include "witness/rnea.hpp"

namespace biped7 {
namespace {

// A constant expression (the fixed maximum sizes of the constraint matrices rest on it) that
// cannot throw.
static_assert(noexcept(constraint_count(FootContact::flat)));
static_assert(constraint_count(FootContact::flat) + constraint_count(FootContact::flat) <= 6);

// The points of a foot that `contact` holds still.
std::vector<FootPoint> fixed_points(FootContact contact) {
  switch (contact) {
    case FootContact::free: return {};
    case FootContact::flat: return {FootPoint::heel, FootPoint::toe, FootPoint::sole};
    case FootContact::heel: return {FootPoint::heel};
    case FootContact::toe: return {FootPoint::toe};
  }
  return {};
}

// Rank of ∂(fixed points)/∂q, the points' world positions differentiated centrally.
int fixed_point_rank(const Model& model, Side side, FootContact contact, const Eigen::Matrix<double, 9, 1>& q) {
  const std::vector<FootPoint> points = fixed_points(contact);
  if (points.empty()) return 0;
  const PlanarTree<9> tree = make_floating_base_tree(model);
  const int foot = floating_base_foot_body(side);
  Eigen::MatrixXd J(2 * static_cast<Eigen::Index>(points.size()), 9);
  const double h = 1e-6;
  for (Eigen::Index i = 0; i < 9; ++i) {
    Eigen::Matrix<double, 9, 1> qp = q, qm = q;
    qp(i) += h;
    qm(i) -= h;
    for (std::size_t k = 0; k < points.size(); ++k) {
      const Vector2d r = foot_point(model.leg(side), points[k]);
      J.block<2, 1>(2 * static_cast<Eigen::Index>(k), i) =
          (body_point<double, 9>(tree, qp, foot, r) - body_point<double, 9>(tree, qm, foot, r)) / (2 * h);
    }
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J);
  const auto& sv = svd.singularValues();
  int rank = 0;
  for (Eigen::Index i = 0; i < sv.size(); ++i) rank += sv(i) > 1e-6 * sv(0) ? 1 : 0;
  return rank;
}

TEST(ContactState, ConstraintCountIsTheRankOfTheFixedPoints) {
  const Model& model = testing::table1_model();
  Eigen::Matrix<double, 9, 1> q;
  q << 0.1, 0.6, 0.07, -0.3, 0.5, -0.2, 0.25, 0.35, -0.15;
  for (FootContact c : {FootContact::free, FootContact::flat, FootContact::heel, FootContact::toe})
    for (Side side : {Side::left, Side::right})
      EXPECT_EQ(constraint_count(c), fixed_point_rank(model, side, c, q))
          << "contact " << static_cast<int>(c) << ", " << side_name(side) << " foot";
}

TEST(ContactState, BothFeetStartInTheAir) {
  const ContactState c;
  EXPECT_EQ(c.left, FootContact::free);
  EXPECT_EQ(c.right, FootContact::free);
  EXPECT_EQ(constraint_count(c.left) + constraint_count(c.right), 0);
}

}  // namespace
}  // namespace biped7
