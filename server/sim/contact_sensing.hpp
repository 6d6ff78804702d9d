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
  std::vector<double> env_force;  ///< (surfaces x environment bodies) normal force per pair
};

/// Fills `out` (one entry per surface, preallocated) from the manifolds of `dispatcher`:
/// each contact point on a robot body is given to the nearest surface mounted on that body,
/// its force (impulse / dt) is summed as a wrench about the surface origin in the surface
/// frame. `env_names` names environment bodies by their userIndex2. No allocation.
void measure_contacts(const btDispatcher& dispatcher, const BulletRobot& robot,
                      const std::vector<SurfaceMount>& mounts,
                      const std::vector<std::string>& env_names, double dt, double threshold,
                      ContactScratch& scratch, std::vector<SurfaceContact>& out);

}  // namespace corniche::sim
