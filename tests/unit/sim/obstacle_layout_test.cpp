// The obstacle course drawn from the run's seed (DrawObstacles, obstacle_layout.hpp).
#include "legwheel/sim/obstacle_layout.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace legwheel::sim {
namespace {

// The tuning seeds cross other courses than the evaluation seeds, not only other noise.
TEST(DrawObstacles, TuningAndEvaluationSeedsCrossDifferentCourses) {
  const ObstaclesConfig nominal;
  for (uint64_t tuning : {11u, 12u}) {
    const ObstaclesConfig a = DrawObstacles(nominal, tuning);
    for (uint64_t evaluation : {1u, 2u, 3u}) {
      const ObstaclesConfig b = DrawObstacles(nominal, evaluation);
      EXPECT_GT(
          std::abs(a.start_x_m - b.start_x_m) + std::abs(a.bumps_spacing_m - b.bumps_spacing_m),
          1e-3)
          << tuning << " vs " << evaluation;
    }
  }
}

// The draw stays around the nominal course: every bump within 4 mm of its height, one-track
// bumps stay one-track, positions and the gap within their ranges.
TEST(DrawObstacles, StaysAroundTheNominalCourse) {
  const ObstaclesConfig nominal;
  for (uint64_t seed = 0; seed < 50; ++seed) {
    const ObstaclesConfig o = DrawObstacles(nominal, seed);
    for (size_t k = 0; k < o.bump_heights_m.size(); ++k) {
      EXPECT_NEAR(o.bump_heights_m[k], nominal.bump_heights_m[k], 0.004 + 1e-12);
      EXPECT_EQ(std::abs(o.bump_sides[k]), std::abs(nominal.bump_sides[k]));
    }
    EXPECT_NEAR(o.start_x_m, nominal.start_x_m, 0.1 + 1e-12);
    EXPECT_NEAR(o.bumps_spacing_m, nominal.bumps_spacing_m, 0.05 + 1e-12);
    EXPECT_NEAR(o.gap_m, nominal.gap_m, 0.02 + 1e-12);
  }
}

}  // namespace
}  // namespace legwheel::sim
