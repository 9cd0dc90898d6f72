#include "arc_shape.hpp"

#include <BulletCollision/BroadphaseCollision/btBroadphaseProxy.h>

#include <cmath>

namespace legwheel::sim {

ArcShape::ArcShape(const btVector3& centre_L, double radius, double start_angle, double span,
                   double half_width, double tyre)
    : centre_(centre_L.x(), 0.0, centre_L.z()),
      radius_(radius),
      start_(start_angle),
      span_(span),
      half_width_(half_width) {
  m_shapeType = CUSTOM_CONVEX_SHAPE_TYPE;
  setMargin(tyre);
  end0_ = centre_ + btVector3(radius * std::cos(start_), 0.0, radius * std::sin(start_));
  end1_ = centre_ +
          btVector3(radius * std::cos(start_ + span_), 0.0, radius * std::sin(start_ + span_));
  u0x_ = std::cos(start_);
  u0z_ = std::sin(start_);
  u1x_ = std::cos(start_ + span_);
  u1z_ = std::sin(start_ + span_);
}

double ArcShape::RelativeAngle(const btVector3& p_L) const {
  const double a = std::atan2(p_L.z() - centre_.z(), p_L.x() - centre_.x()) - start_;
  return a - 2.0 * M_PI * std::floor((a + M_PI) / (2.0 * M_PI));
}

btVector3 ArcShape::localGetSupportingVertexWithoutMargin(const btVector3& d) const {
  const double y = d.y() > 1e-12 ? half_width_ : (d.y() < -1e-12 ? -half_width_ : 0.0);
  const double dx = d.x(), dz = d.z();
  const double n2 = dx * dx + dz * dz;
  btVector3 p;
  // Inside the span (< pi) iff d lies counter-clockwise of the start direction and clockwise
  // of the end direction (2-D cross products in (x, z); no trigonometry).
  if (n2 > 1e-24 && u0x_ * dz - u0z_ * dx >= 0.0 && dx * u1z_ - dz * u1x_ >= 0.0) {
    const double k = radius_ / std::sqrt(n2);
    p = centre_ + btVector3(k * dx, 0.0, k * dz);
  } else if (n2 <= 1e-24) {
    p = end0_;
  } else {
    p = (dx * end0_.x() + dz * end0_.z() >= dx * end1_.x() + dz * end1_.z()) ? end0_ : end1_;
  }
  p.setY(y);
  return p;
}

void ArcShape::batchedUnitVectorGetSupportingVertexWithoutMargin(const btVector3* dirs,
                                                                 btVector3* out, int n) const {
  for (int i = 0; i < n; ++i) out[i] = localGetSupportingVertexWithoutMargin(dirs[i]);
}

void ArcShape::calculateLocalInertia(btScalar mass, btVector3& inertia) const {
  // Not used for multibody links (their inertia comes from the mass model); a thin ring.
  const double i = mass * radius_ * radius_;
  inertia.setValue(0.5 * i, i, 0.5 * i);
}

void ArcShape::getAabb(const btTransform& t, btVector3& aabb_min, btVector3& aabb_max) const {
  const btMatrix3x3& b = t.getBasis();
  for (int k = 0; k < 3; ++k) {
    const btVector3 axis_L = b.getRow(k);  // world axis k in local coordinates
    const double hi = t.getOrigin()[k] + axis_L.dot(localGetSupportingVertex(axis_L));
    const double lo = t.getOrigin()[k] + axis_L.dot(localGetSupportingVertex(-axis_L));
    aabb_min[k] = lo;
    aabb_max[k] = hi;
  }
}

}  // namespace legwheel::sim
