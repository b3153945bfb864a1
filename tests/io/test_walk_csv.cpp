// The walk's CSV (walk_csv.hpp): written on several threads it is byte for byte the CSV of the
// sequential run_walk, with the same summary; --detail adds the link quantities consistently
// with the required columns.
#include <cstdio>
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include "biped7/io/gait_config.hpp"
#include "biped7/io/urdf_loader.hpp"
#include "biped7/io/walk_csv.hpp"

namespace biped7 {
namespace {

template <class Write>
std::string to_text(Write&& write) {
  char* data = nullptr;
  std::size_t size = 0;
  std::FILE* memory = open_memstream(&data, &size);
  write(memory);
  std::fclose(memory);
  std::string text(data, size);
  std::free(data);
  return text;
}

TEST(WalkCsv, ParallelEqualsSequential) {
  const Model model = load_model(BIPED7_TEST_URDF);
  const WalkEvaluator<double> walk = make_walk(
      model, load_gait_config(std::string(BIPED7_SOURCE_DIR) + "/scenarios/stairs-up.yaml"));
  for (const bool detail : {false, true}) {
    WalkSummary sequential;
    const std::string expected = to_text([&](std::FILE* f) {
      GaitCsvWriter csv(f, detail ? detail_columns() : std::vector<std::string>{});
      std::vector<double> extra(link_count * detail_columns_per_link);
      sequential = run_walk(walk, [&](const WalkSample<double>& s) {
        if (detail) detail_values(model, s, extra.data());
        csv.write(to_csv_row(s), detail ? extra.data() : nullptr);
      });
    });
    for (unsigned threads : {1u, 2u, 3u}) {
      WalkSummary parallel;
      const std::string text = to_text([&](std::FILE* f) { parallel = write_walk_csv(walk, f, detail, threads); });
      EXPECT_EQ(text, expected) << threads << " threads, detail " << detail;
      EXPECT_EQ(parallel.samples, sequential.samples);
      EXPECT_EQ(parallel.min_margin, sequential.min_margin);
      EXPECT_EQ(parallel.min_margin_time, sequential.min_margin_time);
      EXPECT_EQ(parallel.peak_tau, sequential.peak_tau);
      EXPECT_EQ(parallel.peak_tau_time, sequential.peak_tau_time);
      for (std::size_t j = 0; j < joint_count; ++j)
        EXPECT_NEAR(parallel.rms_tau[j], sequential.rms_tau[j], 1e-12 * sequential.rms_tau[j]);
      EXPECT_EQ(parallel.impacts.size(), sequential.impacts.size());
    }
  }
}

TEST(WalkCsv, DetailInertialForceIsMinusMassTimesAcceleration) {
  const Model model = load_model(BIPED7_TEST_URDF);
  const WalkEvaluator<double> walk = make_walk(model, GaitParams{});
  WalkSample<double> s;
  ASSERT_EQ(walk.evaluate(0.5, s).what, WalkStatus::ok);
  std::vector<double> extra(link_count * detail_columns_per_link);
  detail_values(model, s, extra.data());
  const std::vector<std::string> names = detail_columns();
  ASSERT_EQ(names.size(), extra.size());
  for (std::size_t i = 0; i < link_count; ++i) {
    const double m = link_inertia(model, static_cast<LinkId>(i)).mass;
    const double* o = extra.data() + i * detail_columns_per_link;
    EXPECT_EQ(names[i * detail_columns_per_link + 6], std::string(link_names[i]) + "_inertial_fx");
    EXPECT_DOUBLE_EQ(o[6], -m * o[2]);
    EXPECT_DOUBLE_EQ(o[7], -m * o[3]);
  }
}

}  // namespace
}  // namespace biped7
