// The scene model: terrain, objects, the robot's initial configuration and the stance sequence,
// as plain data. Read by the preview, whole-body, server and render code; no physics here.
//
// Conventions: SI units (m, kg, s, rad), world frame z up (gravity -z). Every pose is the pose of
// a frame in the world ("X_world_frame"). The file format is documented in assets/scenes/README.md.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace corniche::scene {

/// A rigid placement in the world: position of the frame origin and its orientation.
struct Pose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();               // (3) m
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // unit quaternion

  /// The homogeneous transform of this pose.
  Eigen::Isometry3d isometry() const {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = orientation.toRotationMatrix();
    X.translation() = position;
    return X;
  }
};

/// How a terrain element was written in the file. Every kind except Plane is a box in the end.
enum class TerrainKind {
  Plane,  ///< infinite half-space below the local xy plane (its surface is local z = 0)
  Box,    ///< a box given by centre pose and size
  Slope,  ///< a box rotated about its local y axis (pitch) and yaw, written as a ramp
  Step,   ///< an axis-aligned (up to yaw) box written by its top surface height
};

/// One named environment body. Its name is also the name of its contact surface, which a
/// stance contact refers to (`Contact::environment_surface`).
struct Terrain {
  std::string name;
  TerrainKind kind = TerrainKind::Box;
  Pose pose;  ///< box: centre; plane: a point on the surface, local z = outward normal
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< (3) full box extents, m; zero for a plane
  double friction = 1.0;                           ///< Coulomb coefficient, >= 0
};

/// A free rigid box the robot may pick up (held only through contact forces).
struct Object {
  std::string name;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< (3) full box extents, m, > 0
  double mass = 1.0;                               ///< kg, > 0 (uniform density)
  double friction = 1.0;                           ///< Coulomb coefficient, >= 0
  Pose pose;                                       ///< initial pose of the box centre
  bool pickable = true;
};

/// A joint position that replaces the robot description's default (half-sitting) value.
struct JointOverride {
  std::string joint;      ///< joint name in the URDF
  double position = 0.0;  ///< rad (or m for prismatic joints)
};

/// The robot used by the scene and its initial configuration.
struct RobotInit {
  /// Robot description YAML (absolute, resolved against the scene file's folder, then the repo);
  /// default `assets/robots/mistral.yaml`.
  std::filesystem::path description_file;
  /// Initial world pose of the floating base (the URDF root link).
  Pose base;
  /// True when the file gave no base height: the consumer lowers/raises the base so that the
  /// lowest sole touches the terrain below it (needs the robot model, so it is not done here).
  bool base_height_from_ground = true;
  /// Joint positions overriding the description's half-sitting posture.
  std::vector<JointOverride> joints;
};

/// One contact of a stance: a robot surface on an environment surface.
struct Contact {
  std::string robot_surface;        ///< robot surface name from the robot YAML, e.g. left_foot
  std::string environment_surface;  ///< a Terrain or Object name
  /// World pose of the robot surface frame when in contact (z = the contact normal pointing
  /// out of the environment surface into the robot). For a contact on an object: the pose
  /// when the object is at its initial scene pose.
  Pose pose;
  std::optional<double> friction;  ///< overrides min(robot, environment) friction when set
};

/// One stance of the sequence: the set of contacts held simultaneously.
struct Stance {
  std::vector<Contact> contacts;
  std::optional<Eigen::Vector3d> com;  ///< (3) reference CoM of this stance, m (planner output)
  std::optional<double> duration;      ///< s, > 0: overrides the timing heuristic for the
                                       ///< transition *into* this stance
  std::string label;                   ///< free text (or "walk[i]" when generated)
  std::string key;                     ///< key path in the file, for error messages
};

/// A whole scene as read from one YAML file.
struct Scene {
  std::filesystem::path file;  ///< the file it was read from (empty when parsed from a string)
  std::string name;            ///< `name:` in the file, default: the file stem
  Eigen::Vector3d gravity = Eigen::Vector3d(0.0, 0.0, -9.81);  ///< (3) m/s^2
  std::vector<Terrain> terrain;
  std::vector<Object> objects;
  RobotInit robot;
  std::vector<Stance> stances;

  /// The terrain element with this name, or nullptr.
  const Terrain* find_terrain(const std::string& name) const;
  /// The object with this name, or nullptr.
  const Object* find_object(const std::string& name) const;
  /// True if `name` is a terrain element or an object (a valid environment surface).
  bool has_surface(const std::string& name) const {
    return find_terrain(name) != nullptr || find_object(name) != nullptr;
  }
};

}  // namespace corniche::scene
