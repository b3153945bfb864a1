// Tests of sample_times.hpp against a brute-force list: i · period for every i whose instant lies
// before the end by more than the header's 1e-9 of a period, then the duration. Durations that
// are a multiple of the period, within 1e-9 of a period of one (either side), just beyond that,
// one period or less, and walks' lengths (one whose quotient rounds below its whole number); the
// range-for against operator[].
#include "biped7/motion/sample_times.hpp"

#include <cstddef>
#include <vector>

#include <gtest/gtest.h>

namespace {

using biped7::SampleTimes;

std::vector<double> brute_force(double period, double duration) {
  std::vector<double> t;
  for (std::size_t i = 0; static_cast<double>(i) * period < duration - 1e-9 * period; ++i)
    t.push_back(static_cast<double>(i) * period);
  t.push_back(duration);
  return t;
}

std::vector<double> indexed(const SampleTimes& times) {
  std::vector<double> t;
  for (std::size_t i = 0; i < times.size(); ++i) t.push_back(times[i]);
  return t;
}

void expect_instants(double period, double duration, const std::vector<double>& expected) {
  SCOPED_TRACE(::testing::Message() << "period " << period << ", duration " << duration);
  const SampleTimes times(period, duration);
  EXPECT_EQ(times.period(), period);
  EXPECT_EQ(times.duration(), duration);
  EXPECT_EQ(indexed(times), expected);
  EXPECT_EQ(indexed(times), brute_force(period, duration));
}

TEST(SampleTimes, ADurationBetweenMultiplesEndsWithAnInstantOfItsOwn) {
  expect_instants(0.25, 1.1, {0.0, 0.25, 0.5, 0.75, 1.0, 1.1});
}

TEST(SampleTimes, ADurationThatIsAMultipleEndsOnTheLastPeriod) {
  expect_instants(0.25, 1.0, {0.0, 0.25, 0.5, 0.75, 1.0});
  expect_instants(0.5, 0.5, {0.0, 0.5});
}

TEST(SampleTimes, ADurationWithin1e9OfAPeriodOfAMultipleIsThatMultiple) {
  // Half the tolerance either side: the last instant is the duration, not a second one beside it.
  expect_instants(0.25, 1.0 + 0.5e-9 * 0.25, {0.0, 0.25, 0.5, 0.75, 1.0 + 0.5e-9 * 0.25});
  expect_instants(0.25, 1.0 - 0.5e-9 * 0.25, {0.0, 0.25, 0.5, 0.75, 1.0 - 0.5e-9 * 0.25});
  // Twice the tolerance beyond: an instant of its own.
  expect_instants(0.25, 1.0 + 2e-9 * 0.25, {0.0, 0.25, 0.5, 0.75, 1.0, 1.0 + 2e-9 * 0.25});
}

TEST(SampleTimes, ADurationShorterThanOnePeriodHasItsStartAndItsEnd) {
  expect_instants(0.25, 0.1, {0.0, 0.1});
  expect_instants(0.005, 1e-6, {0.0, 1e-6});
}

TEST(SampleTimes, AWalksLengthAtEverySamplePeriodOfTheScenarios) {
  // 11.7 / 0.001 is 11699.999… in double: the end still counts as the 11700th period.
  for (double period : {0.001, 0.005, 0.01, 0.04})
    for (double duration : {2.7, 4.86, 6.3, 11.7}) {
      SCOPED_TRACE(::testing::Message() << "period " << period << ", duration " << duration);
      const SampleTimes times(period, duration);
      EXPECT_EQ(indexed(times), brute_force(period, duration));
    }
  EXPECT_EQ(SampleTimes(0.001, 11.7).size(), 11701u);
  EXPECT_EQ(SampleTimes(0.001, 11.7)[11699], 11699 * 0.001);
}

TEST(SampleTimes, RangeForGivesOperatorBracketsInOrder) {
  for (const SampleTimes times : {SampleTimes(0.25, 1.1), SampleTimes(0.25, 1.0), SampleTimes(0.005, 0.0031),
                                  SampleTimes(0.001, 4.86)}) {
    std::vector<double> ranged;
    for (double t : times) ranged.push_back(t);
    EXPECT_EQ(ranged.size(), times.size());
    EXPECT_EQ(ranged, indexed(times));
  }
}

}  // namespace
