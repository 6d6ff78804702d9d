#include "server/sim/near_phase.hpp"

#include <BulletCollision/BroadphaseCollision/btCollisionAlgorithm.h>
#include <BulletCollision/CollisionDispatch/btCollisionObject.h>
#include <BulletCollision/CollisionShapes/btStaticPlaneShape.h>
#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>

#include <algorithm>

namespace corniche::sim {
namespace {

bool is_plane(const btCollisionObject* o) {
  return o->getCollisionShape()->getShapeType() == STATIC_PLANE_PROXYTYPE;
}

// Height of the lowest corner of `other`'s bounding box above `plane`, m.
btScalar clearance(const btCollisionObject& plane, const btCollisionObject& other) {
  const auto* shape = static_cast<const btStaticPlaneShape*>(plane.getCollisionShape());
  const btTransform& X = plane.getWorldTransform();
  const btVector3 n = X.getBasis() * shape->getPlaneNormal();
  const btScalar c = shape->getPlaneConstant() + n.dot(X.getOrigin());
  btVector3 lo, hi;
  other.getCollisionShape()->getAabb(other.getWorldTransform(), lo, hi);
  const btVector3 lowest(n.x() >= 0 ? lo.x() : hi.x(), n.y() >= 0 ? lo.y() : hi.y(),
                         n.z() >= 0 ? lo.z() : hi.z());
  return n.dot(lowest) - c;
}

}  // namespace

void skip_far_plane_pairs(btBroadphasePair& pair, btCollisionDispatcher& dispatcher,
                          const btDispatcherInfo& info) {
  const auto* o0 = static_cast<const btCollisionObject*>(pair.m_pProxy0->m_clientObject);
  const auto* o1 = static_cast<const btCollisionObject*>(pair.m_pProxy1->m_clientObject);
  const bool p0 = is_plane(o0), p1 = is_plane(o1);
  if (pair.m_algorithm != nullptr && p0 != p1) {
    // one thread steps a world; the array grows once to the largest compound
    static thread_local btManifoldArray manifolds;
    manifolds.resize(0);
    pair.m_algorithm->getAllContactManifolds(manifolds);
    btScalar threshold = 0;
    for (int k = 0; k < manifolds.size(); ++k)
      threshold = std::max(threshold, manifolds[k]->getContactBreakingThreshold());
    if (manifolds.size() > 0 && clearance(p0 ? *o0 : *o1, p0 ? *o1 : *o0) > threshold) {
      for (int k = 0; k < manifolds.size(); ++k)
        if (manifolds[k]->getNumContacts() > 0) manifolds[k]->clearManifold();
      return;
    }
  }
  btCollisionDispatcher::defaultNearCallback(pair, dispatcher, info);
}

}  // namespace corniche::sim
