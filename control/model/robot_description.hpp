// The robot description file (assets/robots/<name>.yaml): which URDF, contact surfaces,
// half-sitting posture, joint PD gains, torque-limit overrides, rotor inertias, end effectors.
//
// Schema (paths are relative to the YAML file; unknown top-level keys are errors):
//   name: mistral                         # required
//   urdf: mistral.urdf                    # required, relative to this file (or absolute)
//   package_dirs: [../some/dir]           # optional, search path for package:// meshes
//   frames:                               # optional extra operational frames
//     - {name: LeftSole, parent: L_ANKLE_P_S, xyz: [x, y, z], rpy: [r, p, y]}
//   locked_joints: {joint: position}      # optional, frozen and merged
//   contacts:                             # required, at least one
//     - name: left_foot
//       frame: l_sole                     # an existing frame; its z is the contact normal
//       vertices: [[x, y], ...]           # polygon in the frame's xy-plane, counter-clockwise
//       friction: 0.7                     # Coulomb coefficient > 0
//   end_effectors: {role: frame}          # required: at least left_foot, right_foot
//   half_sitting:
//     base_position: [x, y, z]            # required
//     base_orientation: [x, y, z, w]      # optional, default identity; normalised
//     joints: {joint: position}           # joints not listed are 0; must be within limits
//   gains:
//     default: {kp: 400, kd: 10}          # required
//     joints: {joint: {kp: .., kd: ..}}   # optional per-joint overrides
//   torque_limits: {joint: N m}           # optional effort-limit overrides
//   velocity_limits: {joint: rad/s}       # optional
//   rotor_inertia: {joint: kg m^2}        # optional armature added to the mass matrix
//   collisions:                           # optional, pairs watched by the collision dampers
//     self: [{a: link, b: link}, ...]     # URDF links with primitive collision geometry
//     environment: [link, ...]            # links kept off every scene surface they do not touch
// Errors are RobotDescriptionError "file: key 'a.b.c': reason".
#pragma once

#include <map>
#include <string>
#include <vector>

#include "control/model/model.hpp"
#include "control/model/urdf.hpp"

namespace corniche::model {

/// Raised when a robot description is invalid; the message names the file and the key.
class RobotDescriptionError : public ModelError {
 public:
  using ModelError::ModelError;
};

/// A planar contact surface on the robot (foot sole, palm).
struct ContactSurface {
  std::string name;   ///< e.g. "left_foot"
  std::string frame;  ///< frame name; z is the contact normal (environment -> robot)
  int frame_id = -1;  ///< index in Model::frames
  std::vector<Eigen::Vector3d> vertices;  ///< polygon in the frame (z = 0), counter-clockwise
  double friction = 0.7;                  ///< Coulomb friction coefficient
};

/// Joint-space PD gains of one joint.
struct JointGains {
  double kp = 0.0;  ///< N m / rad
  double kd = 0.0;  ///< N m s / rad
};

/// A pair of robot links kept apart by the collision dampers (URDF link names).
struct SelfCollisionPair {
  std::string a, b;
};

/// The `collisions:` section: which link pairs, and which links against the environment.
struct CollisionSpec {
  std::vector<SelfCollisionPair> self;   ///< link pairs (each link has collision primitives)
  std::vector<std::string> environment;  ///< links kept off unplanned scene surfaces
};

/// Options of loadRobotDescription().
struct DescriptionOptions {
  bool apply_rotor_inertia = true;  ///< false: ignore rotor_inertia (e.g. to compare with Bullet)
  bool check_mesh_files = true;     ///< forwarded to UrdfOptions
};

/// A loaded robot: the Model plus everything the controllers and the simulator need.
struct RobotDescription {
  std::string name;
  std::string yaml_path;                  ///< absolute
  std::string urdf_path;                  ///< absolute
  std::vector<std::string> package_dirs;  ///< absolute
  Model model;
  std::vector<ContactSurface> contacts;
  std::map<std::string, std::string> end_effectors;  ///< role -> frame name
  Eigen::VectorXd q_half_sitting;                    ///< (nq) half-sitting configuration
  std::vector<JointGains> gains;                     ///< (nj) PD gains in joint (v) order
  Eigen::VectorXd rotor_inertia;  ///< (nj) as given (0 when unset), even if not applied
  CollisionSpec collisions;       ///< collision-damper pairs (empty when the section is absent)

  /// The contact surface called `name`, or nullptr.
  const ContactSurface* contact(const std::string& name) const;
  /// The frame index of the end effector `role`, or -1.
  int endEffectorFrame(const std::string& role) const;
};

/// Loads and validates a robot description YAML and its URDF; throws RobotDescriptionError
/// or ModelError naming the file and key.
RobotDescription loadRobotDescription(const std::string& yaml_path,
                                      const DescriptionOptions& options = {});

/// The default robot of every scene: `<source dir>/assets/robots/mistral.yaml`.
std::string defaultRobotPath(const std::string& source_dir);

}  // namespace corniche::model
