// The wheel-mode obstacle course of a run, drawn from its seed around the nominal course of
// ObstaclesConfig, so that the tuning seeds and the evaluation seeds cross different courses
// (positions, heights, gap, which track the one-track bumps are on), not only with different
// sensor noise.
#pragma once

#include <cstdint>

#include "legwheel/sim/sim_config.hpp"

namespace legwheel::sim {

/// The course of the run with `seed`: start_x_m +- 0.1 m, bumps_spacing_m +- 0.05 m, every bump
/// and the platform +- 4 mm high, gap_m +- 0.02 m (uniform), and the one-track bumps' tracks
/// swapped (left <-> right) on half of the seeds. Same nominal and seed, same course.
ObstaclesConfig DrawObstacles(const ObstaclesConfig& nominal, uint64_t seed);

}  // namespace legwheel::sim
