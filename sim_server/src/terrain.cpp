// The terrain as static collision objects: the ground plane and the pieces of each terrain
// type (see terrain.hpp): the level, sloped or rough ground, stairs, the wheel-mode obstacle
// course.
#include "terrain.hpp"

#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletCollision/CollisionShapes/btHeightfieldTerrainShape.h>
#include <BulletCollision/CollisionShapes/btStaticPlaneShape.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <vector>

#include "legwheel/sim/obstacle_layout.hpp"
#include "legwheel/units.hpp"

namespace legwheel::sim {
namespace {

// The heights a heightfield shape reads live as long as the shape (Bullet keeps a pointer).
struct HeightData {
  std::vector<double> heights;
};

// Bullet's heightfield (z up, double heights) owning its grid.
class RoughGroundShape final : private HeightData, public btHeightfieldTerrainShape {
 public:
  RoughGroundShape(const GroundHeight& g, double min_h, double max_h)
      : HeightData{g.heights()},
        btHeightfieldTerrainShape(g.nx(), g.ny(), heights.data(), min_h, max_h, 2, false) {
    setLocalScaling(btVector3(g.grid(), g.grid(), 1.0));
  }
};

// One static piece of terrain at X_W (its shape's frame in the world).
void AddTerrainPiece(const TerrainConfig& t, std::unique_ptr<btCollisionShape> shape,
                     const btTransform& X_W, BulletWorld* w) {
  auto obj = std::make_unique<btCollisionObject>();
  obj->setCollisionShape(shape.get());
  obj->setWorldTransform(X_W);
  obj->setFriction(t.friction);
  obj->setRestitution(t.restitution);
  obj->setRollingFriction(0.0);
  obj->setUserIndex(kTagTerrain);
  w->world->addCollisionObject(obj.get(), kGroupTerrain, kGroupBody | kGroupRim);
  w->shapes.push_back(std::move(shape));
  w->objects.push_back(std::move(obj));
}

// The ground plane through the origin, z = tan(slope) x (level at slope 0).
void AddGroundPlane(const TerrainConfig& t, BulletWorld* w) {
  btTransform X;
  X.setIdentity();
  const btVector3 n_W = t.slope_rad == 0.0
                            ? btVector3(0, 0, 1)
                            : btVector3(-std::sin(t.slope_rad), 0.0, std::cos(t.slope_rad));
  AddTerrainPiece(t, std::make_unique<btStaticPlaneShape>(n_W, 0.0), X, w);
}

// The rough ground: the heightfield of `g`, and a level backstop plane 5 cm below its lowest
// point (beyond the grid's edges).
void AddRoughGround(const TerrainConfig& t, const GroundHeight& g, BulletWorld* w) {
  const auto [lo, hi] = std::minmax_element(g.heights().begin(), g.heights().end());
  const double min_h = *lo, max_h = *hi;
  // Bullet centres the grid on its bounding box: the shape's origin is at the box's centre.
  btTransform X;
  X.setIdentity();
  X.setOrigin(btVector3(g.x0() + 0.5 * (g.nx() - 1) * g.grid(),
                        g.y0() + 0.5 * (g.ny() - 1) * g.grid(), 0.5 * (min_h + max_h)));
  AddTerrainPiece(t, std::make_unique<RoughGroundShape>(g, min_h, max_h), X, w);
  X.setIdentity();
  AddTerrainPiece(t, std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), min_h - 0.05), X, w);
}

// s.count steps up along +x from s.start_x_m, each a box from its front edge to the end of the
// top landing, with edges rounded by s.edge_radius_m.
void AddStairs(const TerrainConfig& t, BulletWorld* w) {
  const StairsConfig& s = t.stairs;
  const double landing = 1.5;  // length of the top landing, m
  btTransform X;
  X.setIdentity();
  for (int k = 1; k <= s.count; ++k) {
    const double x0 = s.start_x_m + (k - 1) * s.depth_m;
    const double x1 = s.start_x_m + s.count * s.depth_m + landing;
    const double h = k * s.height_m;
    auto box = std::make_unique<btBoxShape>(btVector3(0.5 * (x1 - x0), 2.0, 0.5 * h));
    box->setMargin(s.edge_radius_m);  // btBoxShape keeps its size: margin rounds the edges
    X.setOrigin(btVector3(0.5 * (x0 + x1), 0.0, 0.5 * h));
    AddTerrainPiece(t, std::move(box), X, w);
  }
}

// A full-width box on the ground from x0 to x1, h high, edges rounded by radius e.
void AddBlock(const TerrainConfig& t, double x0, double x1, double h, double e, BulletWorld* w) {
  btTransform X;
  X.setIdentity();
  auto box = std::make_unique<btBoxShape>(btVector3(0.5 * (x1 - x0), 2.0, 0.5 * h));
  box->setMargin(e);  // btBoxShape keeps its size: margin rounds the edges
  X.setOrigin(btVector3(0.5 * (x0 + x1), 0.0, 0.5 * h));
  AddTerrainPiece(t, std::move(box), X, w);
}

// A prism fixed to the ground across y0..y1 whose cross-section is the convex polygon `xz`
// ((x, z) points, m), without collision margin (its faces are where the contacts are).
void AddPrism(const TerrainConfig& t, std::initializer_list<std::array<double, 2>> xz, double y0,
              double y1, BulletWorld* w) {
  auto hull = std::make_unique<btConvexHullShape>();
  for (double y : {y0, y1}) {
    for (const auto& p : xz) hull->addPoint(btVector3(p[0], y, p[1]), false);
  }
  hull->recalcLocalAabb();
  hull->setMargin(0.0);
  btTransform X;
  X.setIdentity();
  AddTerrainPiece(t, std::move(hull), X, w);
}

// A bump on the ground across y0..y1: a ramp up from x0 (slope o.ramp_slope_deg: a wheel in
// wheel mode cannot climb a sharp 4 cm edge with the tyre's friction), a flat top h high up to
// x0 + o.bump_length_m, and a sharp drop there, off which the wheels fall.
void AddBump(const TerrainConfig& t, const ObstaclesConfig& o, double x0, double h, double y0,
             double y1, BulletWorld* w) {
  const double x_top = x0 + h / std::tan(DegToRad(o.ramp_slope_deg));
  const double x1 = x0 + o.bump_length_m;
  AddPrism(t, {{x0, 0.0}, {x_top, h}, {x1, h}, {x1, 0.0}}, y0, y1, w);
}

// The wheel-mode obstacle course o: bumps (full width or one track), then two platforms with a
// gap.
void AddObstacles(const TerrainConfig& t, const ObstaclesConfig& o, BulletWorld* w) {
  constexpr double kHalfWidth = 2.0;  // a full-width piece spans |y| <= this, m
  for (size_t k = 0; k < o.bump_heights_m.size(); ++k) {
    const int side = o.bump_sides[k];
    const double y0 = side > 0 ? o.track_inner_y_m : side < 0 ? -o.track_outer_y_m : -kHalfWidth;
    const double y1 = side > 0 ? o.track_outer_y_m : side < 0 ? -o.track_inner_y_m : kHalfWidth;
    AddBump(t, o, o.BumpX(static_cast<int>(k)), o.bump_heights_m[k], y0, y1, w);
  }
  // Platforms: ramp up onto the first, a gap, the second (its front edge sharp, as the gap's
  // far side), and a ramp down off its end (a full-width drop there would ground the body).
  const double x0 = o.PlatformX();
  AddBump(t, o, x0, o.platform_height_m, -kHalfWidth, kHalfWidth, w);
  const double x1 = x0 + o.bump_length_m + o.gap_m;
  const double x2 = x1 + o.platform_length_m;
  AddBlock(t, x1, x2, o.platform_height_m, o.edge_radius_m, w);
  const double x3 = x2 + o.platform_height_m / std::tan(DegToRad(o.ramp_slope_deg));
  AddPrism(t, {{x2, 0.0}, {x2, o.platform_height_m}, {x3, 0.0}}, -kHalfWidth, kHalfWidth, w);
}

}  // namespace

void BuildTerrain(const TerrainConfig& config, const GroundHeight& ground, uint64_t seed,
                  BulletWorld* world) {
  if (ground.rough()) {
    AddRoughGround(config, ground, world);
  } else {
    AddGroundPlane(config, world);
  }
  switch (config.type) {
    case TerrainType::kFlat:
      break;
    case TerrainType::kStairs:
      AddStairs(config, world);
      break;
    case TerrainType::kObstacles:
      AddObstacles(config, DrawObstacles(config.obstacles, seed), world);
      break;
  }
}

}  // namespace legwheel::sim
