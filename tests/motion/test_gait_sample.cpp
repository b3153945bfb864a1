// Tests of gait_sample.hpp: FootState::set_pitch keeps pitch_cos and pitch_sin the cosine and
// sine of the pitch (witnessed by std::cos and std::sin, and by atan2 and the unit circle as a
// second check), the defaults (a foot standing level, cos 0 = 1), the phase names of the gait
// CSV, and GaitSample::foot, which indexes the feet by Side (left = 0, right = 1, the order of
// the joint vector). Double, long double and AutoDiff where set_pitch is templated.
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>
#include <unsupported/Eigen/AutoDiff>  // after Eigen/Core, which it needs

#include "biped7/motion/gait_sample.hpp"

namespace {

using biped7::FootState;
using biped7::GaitSample;
using biped7::Phase;
using biped7::Side;

template <class Scalar>
class GaitSampleTyped : public ::testing::Test {};
using Scalars = ::testing::Types<double, long double>;
TYPED_TEST_SUITE(GaitSampleTyped, Scalars);

TYPED_TEST(GaitSampleTyped, SetPitchKeepsCosineAndSineOfThePitch) {
  using S = TypeParam;
  const S pi = S(std::acos(-1.0L));
  const double eps = static_cast<double>(std::numeric_limits<S>::epsilon());
  std::mt19937_64 random(43);
  std::uniform_real_distribution<double> angle(-4.0, 4.0);
  std::vector<S> pitches{S(0), S(-0.0), S(0.2), S(-0.2), pi / S(2), -pi / S(2), S(-3.1), S(1e-9)};
  for (int i = 0; i < 500; ++i) pitches.push_back(S(angle(random)));
  FootState<S> foot;
  for (const S pitch : pitches) {
    foot.set_pitch(pitch);  // one foot set again and again: each call replaces all three
    EXPECT_EQ(foot.pitch, pitch);
    EXPECT_EQ(foot.pitch_cos, std::cos(pitch)) << static_cast<double>(pitch);
    EXPECT_EQ(foot.pitch_sin, std::sin(pitch)) << static_cast<double>(pitch);
    // The second witness: a point of the unit circle at the angle of the pitch.
    EXPECT_NEAR(static_cast<double>(foot.pitch_cos * foot.pitch_cos + foot.pitch_sin * foot.pitch_sin), 1.0, 4 * eps);
    const S wrapped = std::remainder(pitch, S(2) * pi);
    EXPECT_NEAR(static_cast<double>(std::atan2(foot.pitch_sin, foot.pitch_cos)), static_cast<double>(wrapped), 8 * eps)
        << static_cast<double>(pitch);
  }
}

TYPED_TEST(GaitSampleTyped, SetPitchWithGivenCosineAndSineStoresThem) {
  using S = TypeParam;
  // The plan passes the cosine and sine it already has; set_pitch takes them as given.
  FootState<S> foot;
  foot.set_pitch(S(0.3), S(0.25), S(-0.5));
  EXPECT_EQ(foot.pitch, S(0.3));
  EXPECT_EQ(foot.pitch_cos, S(0.25));
  EXPECT_EQ(foot.pitch_sin, S(-0.5));
  // Given the true ones, it is the same foot as the one-argument form.
  FootState<S> computed;
  computed.set_pitch(S(-0.7));
  foot.set_pitch(S(-0.7), std::cos(S(-0.7)), std::sin(S(-0.7)));
  EXPECT_EQ(foot.pitch_cos, computed.pitch_cos);
  EXPECT_EQ(foot.pitch_sin, computed.pitch_sin);
  EXPECT_EQ(foot.pitch, computed.pitch);
}

TYPED_TEST(GaitSampleTyped, DefaultsAreAFootStandingLevelAtRest) {
  using S = TypeParam;
  const FootState<S> foot;
  EXPECT_TRUE(foot.ankle.isZero(0));
  EXPECT_TRUE(foot.ankle_d.isZero(0));
  EXPECT_TRUE(foot.ankle_dd.isZero(0));
  EXPECT_EQ(foot.pitch, S(0));
  EXPECT_EQ(foot.pitch_d, S(0));
  EXPECT_EQ(foot.pitch_dd, S(0));
  // cos and sin of the default pitch 0, as if set_pitch(0) had been called.
  FootState<S> set;
  set.set_pitch(S(0));
  EXPECT_EQ(foot.pitch_cos, set.pitch_cos);
  EXPECT_EQ(foot.pitch_sin, set.pitch_sin);
  EXPECT_EQ(foot.contact, biped7::FootContact::flat);
  EXPECT_TRUE(foot.on_ground());
  const biped7::BaseState<S> base;
  EXPECT_TRUE(base.position.isZero(0));
  EXPECT_TRUE(base.velocity.isZero(0));
  EXPECT_TRUE(base.acceleration.isZero(0));
  EXPECT_EQ(base.pitch, S(0));
  EXPECT_EQ(base.pitch_d, S(0));
  EXPECT_EQ(base.pitch_dd, S(0));
  const GaitSample<S> sample;
  EXPECT_EQ(sample.time, S(0));
  EXPECT_EQ(sample.step, 0);
  EXPECT_EQ(sample.phase, Phase::double_support);  // the walk starts in double support
  EXPECT_EQ(sample.support, Side::right);          // on the right foot, at the origin
  for (const FootState<S>& f : sample.feet) EXPECT_EQ(f.pitch_cos, S(1));
}

TEST(GaitSample, SetPitchInAutomaticDifferentiation) {
  // The templated path: value and derivative of cos and sin along the pitch.
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;
  FootState<AD> foot;
  foot.set_pitch(AD(0.4, 1, 0));
  EXPECT_EQ(foot.pitch.value(), 0.4);
  EXPECT_NEAR(foot.pitch_cos.value(), std::cos(0.4), 1e-16);
  EXPECT_NEAR(foot.pitch_sin.value(), std::sin(0.4), 1e-16);
  EXPECT_NEAR(foot.pitch_cos.derivatives()[0], -std::sin(0.4), 1e-16);
  EXPECT_NEAR(foot.pitch_sin.derivatives()[0], std::cos(0.4), 1e-16);
}

TEST(GaitSample, FootIsIndexedBySide) {
  GaitSample<double> s;
  s.foot(Side::left).ankle = biped7::Vector2<double>(-0.5, 0.1);
  s.foot(Side::right).ankle = biped7::Vector2<double>(0.25, 0.2);
  s.foot(Side::left).contact = biped7::FootContact::free;
  // left is feet[0], right feet[1] (Side's values, the order of Model::legs and of the joints).
  EXPECT_EQ(s.feet[0].ankle, biped7::Vector2<double>(-0.5, 0.1));
  EXPECT_EQ(s.feet[1].ankle, biped7::Vector2<double>(0.25, 0.2));
  EXPECT_FALSE(s.feet[0].on_ground());
  EXPECT_TRUE(s.feet[1].on_ground());
  // The const accessor is the same foot, not a copy.
  const GaitSample<double>& view = s;
  EXPECT_EQ(&view.foot(Side::left), &s.feet[0]);
  EXPECT_EQ(&view.foot(Side::right), &s.feet[1]);
  EXPECT_EQ(&s.foot(biped7::other(s.support)), &s.feet[0]);  // the default support is right
}

TEST(GaitSample, PhaseNamesAreTheGaitCsvWords) {
  EXPECT_STREQ(biped7::phase_name(Phase::double_support), "double");
  EXPECT_STREQ(biped7::phase_name(Phase::single_support), "single");
  // Numbered in the order of a step: its double support first, then its single support.
  EXPECT_EQ(static_cast<int>(Phase::double_support), 0);
  EXPECT_EQ(static_cast<int>(Phase::single_support), 1);
}

}  // namespace
