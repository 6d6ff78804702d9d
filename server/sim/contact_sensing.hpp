// Measured wrenches at the robot's contact surfaces, from the impulses Bullet's solver left in
// the contact manifolds of the last step.
#pragma once

#include <BulletCollision/BroadphaseCollision/btDispatcher.h>

#include <string>
#include <vector>

#include "server/sim/bullet_robot.hpp"
#include "server/sim/world.hpp"

namespace corniche::sim {

/// Where a robot contact surface sits on the robot.
struct SurfaceMount {
  int body = 0;                                                      ///< model body carrying it
  Eigen::Isometry3d X_body_surface = Eigen::Isometry3d::Identity();  ///< its frame on the body
};

/// Scratch of measure_contacts(), sized once.
struct ContactScratch {
  std::vector<double> env_force;     ///< (surfaces x environment bodies) normal force per pair
  std::vector<double> object_force;  ///< (surfaces x objects) force magnitude per pair
};

/// Fills `out` (one entry per surface, preallocated) from the manifolds of `dispatcher`:
/// each contact point on a robot body is given to the nearest surface mounted on that body,
/// its force (impulse / dt) is summed as a wrench about the surface origin in the surface
/// frame, and its part from scene objects into object_wrench. Fills the robot and
/// environment wrenches of `objects` (poses read from it). `env_names` names environment
/// bodies by their userIndex2; ids from `first_object` on are objects[id - first_object].
/// No allocation.
void measure_contacts(const btDispatcher& dispatcher, const BulletRobot& robot,
                      const std::vector<SurfaceMount>& mounts,
                      const std::vector<std::string>& env_names, int first_object, double dt,
                      double threshold, ContactScratch& scratch, std::vector<SurfaceContact>& out,
                      std::vector<ObjectState>& objects);

/// Fills `out` with one entry per (robot body, environment body) pair of `dispatcher`'s
/// manifolds whose points carry a non-zero impulse (normal force = normal impulse / dt, summed
/// over the pair's manifolds and points), in first-met order; robot-robot and environment-only
/// manifolds are skipped. `surface_of_body` (one per model body) gives the LinkTouch::surface
/// flag. Reuses `out`'s entries (no allocation once it is large enough).
void collect_link_touches(const btDispatcher& dispatcher, const BulletRobot& robot,
                          const std::vector<int>& surface_of_body,
                          const std::vector<std::string>& env_names, double dt,
                          std::vector<LinkTouch>& out);

}  // namespace corniche::sim
