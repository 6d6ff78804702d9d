// Turning the scene's stance list (plain data) into stances with contact polygons and friction.
#pragma once

#include <string>
#include <vector>

#include "control/scene/scene.hpp"
#include "control/stance/sequence.hpp"

namespace corniche::stance {

/// A contact surface of the robot (from the robot description).
struct RobotSurface {
  std::string name;                      ///< e.g. "left_foot"
  std::string link;                      ///< frame/link carrying it
  std::vector<Eigen::Vector2d> polygon;  ///< (n x 2) in the surface frame, CCW
  double friction = 0.7;                 ///< robot-side Coulomb coefficient
};

/// The stances of `scene` with polygons from `surfaces`. Friction: the contact's own value, else
/// min(robot surface, environment surface). Contacts on a pickable object are marked on_object.
/// Throws SequenceError naming the stance key on an unknown surface.
std::vector<Stance> stances_from_scene(const scene::Scene& scene,
                                       const std::vector<RobotSurface>& surfaces);

/// A known object pickup: the mass joins the reduced model when the grasp is complete.
struct Pickup {
  std::string object;
  double time = 0.0;                                   ///< s, a stance time
  double mass = 0.0;                                   ///< kg
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< (3) object CoM at pickup, world
};

/// Pickups implied by a timed sequence: an object is picked up at the first stance time at
/// which a stance holds contacts on it (Section IV, third approach).
std::vector<Pickup> pickups_from_sequence(const StanceSequence& seq, const scene::Scene& scene);

}  // namespace corniche::stance
