// Internal: the terrain, as static collision objects in the Bullet world. Every terrain is the
// ground plus the pieces of its TerrainType (stairs: boxes with rounded edges). The ground is the
// plane z = 0, tilted about y by terrain.slope_deg, or (terrain.rough.rms_m > 0) the seeded
// heightfield of GroundHeight with a backstop plane 5 cm below its lowest point.
// Each piece goes through one function that gives it the terrain's friction and restitution,
// the terrain tag (the truth counts rim contacts with it) and the terrain collision group; a
// new type (slope, heightfield, bumps) is one more piece builder and one more case in
// BuildTerrain, its settings one more struct in TerrainConfig.
#pragma once

#include "bullet_world.hpp"
#include "legwheel/sim/ground_height.hpp"
#include "legwheel/sim/sim_config.hpp"

namespace legwheel::sim {

/// Adds the terrain of `config` to `world` (which owns it); `ground` is the ground's height
/// made from the same config (its grid is copied into the heightfield shape); `seed` (the
/// run's) draws the obstacle course (DrawObstacles).
void BuildTerrain(const TerrainConfig& config, const GroundHeight& ground, uint64_t seed,
                  BulletWorld* world);

}  // namespace legwheel::sim
