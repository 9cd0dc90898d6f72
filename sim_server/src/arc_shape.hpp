// Implicit convex collision shape of one tyred rim: the convex hull of a circular arc (radius R
// about a centre, in the link's local x-z plane) swept along y over +-half_width, with the tyre
// radius r as Bullet's collision margin. The contact surface is therefore at R + r from the arc
// centre, smooth everywhere (no vertices): Bullet routes it to the convex-plane algorithm
// against the ground plane and to GJK/EPA against boxes.
#pragma once

#include <BulletCollision/CollisionShapes/btConvexInternalShape.h>

namespace legwheel::sim {

class ArcShape final : public btConvexInternalShape {
 public:
  /// centre_L: arc centre in the link frame (y component ignored), radius: pitch radius R,
  /// start_angle/span: the arc runs counter-clockwise in atan2(z, x) from start over span
  /// (0 < span < pi, required by the support function), half_width >= 0 along y, tyre: margin r >
  /// 0.
  ArcShape(const btVector3& centre_L, double radius, double start_angle, double span,
           double half_width, double tyre);

  btVector3 localGetSupportingVertexWithoutMargin(const btVector3& dir) const override;
  void batchedUnitVectorGetSupportingVertexWithoutMargin(const btVector3* dirs, btVector3* out,
                                                         int n) const override;
  void calculateLocalInertia(btScalar mass, btVector3& inertia) const override;
  void getAabb(const btTransform& t, btVector3& aabb_min, btVector3& aabb_max) const override;
  const char* getName() const override { return "LegwheelArc"; }
  int getNumPreferredPenetrationDirections() const override { return 0; }
  void getPreferredPenetrationDirection(int, btVector3&) const override {}

  /// Angle of a local point about the arc centre relative to the start, wrapped into
  /// [-pi, pi): inside the span iff in [0, span].
  double RelativeAngle(const btVector3& p_L) const;
  double span() const { return span_; }

 private:
  btVector3 centre_;
  double radius_, start_, span_, half_width_;
  btVector3 end0_, end1_;                         // arc end points (start, start + span), local
  double u0x_ = 1, u0z_ = 0, u1x_ = 1, u1z_ = 0;  // unit directions of the two ends (x, z)
};

}  // namespace legwheel::sim
