// What the stance sequence needs from the robot: its contact surfaces, its mass, and where its
// CoM and surfaces are in the scene's initial (half-sitting) configuration.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "control/model/robot_description.hpp"
#include "control/scene/scene.hpp"
#include "control/stance/from_scene.hpp"

namespace corniche::stance {

/// The robot's side of a scene's stance sequence.
struct RobotSetup {
  std::vector<RobotSurface> surfaces;
  double mass = 0.0;                                      ///< total mass, kg
  Eigen::VectorXd q_initial;                              ///< (nq) initial configuration
  Eigen::Vector3d initial_com = Eigen::Vector3d::Zero();  ///< (3) world, m
  /// CoM height above the mean of the foot soles in half-sitting, m (estimates stance CoMs).
  double com_height = 0.8;
  std::map<std::string, Eigen::Vector3d> initial_surface_positions;  ///< world, by surface
};

/// Surfaces, mass and the initial configuration (half-sitting with the scene's base pose and
/// joint overrides; with `base_height_from_ground`, lowered so that the lowest surface of the
/// first stance touches its contact). Throws std::runtime_error naming the surface.
RobotSetup robot_setup(const model::RobotDescription& robot, const scene::Scene& scene);

/// Sequence options filled from a robot setup (CoM height, initial surface positions).
SequenceOptions sequence_options(const RobotSetup& setup);

}  // namespace corniche::stance
