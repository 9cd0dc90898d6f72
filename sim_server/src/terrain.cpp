// The terrain as static collision objects: the ground plane and the pieces of each terrain
// type (see terrain.hpp).
#include "terrain.hpp"

#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btStaticPlaneShape.h>

namespace legwheel::sim {
namespace {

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

// The ground plane z = 0.
void AddGroundPlane(const TerrainConfig& t, BulletWorld* w) {
  btTransform X;
  X.setIdentity();
  AddTerrainPiece(t, std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), 0.0), X, w);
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

}  // namespace

void BuildTerrain(const TerrainConfig& config, BulletWorld* world) {
  AddGroundPlane(config, world);
  switch (config.type) {
    case TerrainType::kFlat:
      break;
    case TerrainType::kStairs:
      AddStairs(config, world);
      break;
  }
}

}  // namespace legwheel::sim
