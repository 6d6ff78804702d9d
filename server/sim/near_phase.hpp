// Narrow phase of the world: Bullet's, minus the pairs "static plane against a body far above
// it" that it runs for nothing.
//
// Why: a plane's bounding box is infinite, so every robot link overlaps the floor in the
// broadphase, and Bullet's plane-convex algorithm with multipoint iterations re-runs four
// support queries per link every step when the link has no contact (31 links, 2 touching).
#pragma once

#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>

namespace corniche::sim {

/// A btNearCallback: for a pair of a static plane and another body whose bounding box lies
/// entirely farther above the plane than the pair's contact breaking threshold, empties the
/// pair's manifolds and skips the narrow phase (Bullet would add no point there and refresh
/// the old ones away, so the result is the same); every other pair goes to Bullet's
/// defaultNearCallback.
void skip_far_plane_pairs(btBroadphasePair& pair, btCollisionDispatcher& dispatcher,
                          const btDispatcherInfo& info);

}  // namespace corniche::sim
