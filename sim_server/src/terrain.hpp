// Internal: the terrain, as static collision objects in the Bullet world. Every terrain is the
// ground plane z = 0 plus the pieces of its TerrainType (stairs: boxes with rounded edges).
// Each piece goes through one function that gives it the terrain's friction and restitution,
// the terrain tag (the truth counts rim contacts with it) and the terrain collision group; a
// new type (slope, heightfield, bumps) is one more piece builder and one more case in
// BuildTerrain, its settings one more struct in TerrainConfig.
#pragma once

#include "bullet_world.hpp"
#include "legwheel/sim/sim_config.hpp"

namespace legwheel::sim {

/// Adds the terrain of `config` to `world` (which owns it).
void BuildTerrain(const TerrainConfig& config, BulletWorld* world);

}  // namespace legwheel::sim
