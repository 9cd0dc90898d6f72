// The obstacle course drawn from the run's seed (obstacle_layout.hpp).
#include "legwheel/sim/obstacle_layout.hpp"

#include <random>

#include "seed_stream.hpp"

namespace legwheel::sim {
namespace {
constexpr uint64_t kObstacleStream = 0x0b57ac1eULL;
}  // namespace

ObstaclesConfig DrawObstacles(const ObstaclesConfig& nominal, uint64_t seed) {
  std::mt19937_64 rng(StreamSeed(seed, kObstacleStream));
  auto uniform = [&rng](double half_width) {
    return std::uniform_real_distribution<double>(-half_width, half_width)(rng);
  };
  ObstaclesConfig o = nominal;
  o.start_x_m += uniform(0.1);
  o.bumps_spacing_m += uniform(0.05);
  for (double& h : o.bump_heights_m) h += uniform(0.004);
  o.platform_height_m += uniform(0.004);
  o.gap_m += uniform(0.02);
  if (std::bernoulli_distribution(0.5)(rng)) {
    for (int& side : o.bump_sides) side = -side;
  }
  return o;
}

}  // namespace legwheel::sim
