// The immutable rigid-body model of a floating-base robot (Pinocchio-style Model; the mutable
// workspace is control/model/data.hpp).
//
// Conventions (fixed for all of Corniche):
// - Configuration q (nq = 7 + nj): [p_world_base (3) | quaternion of the base x y z w (4) |
//   joint positions (nj)]. The quaternion is the orientation of the base in the world.
// - Velocity v (nv = 6 + nj): [base linear velocity (3) | base angular velocity (3) | joint
//   rates (nj)], the base twist expressed in the *base (local)* frame, as in Pinocchio. The
//   base acceleration a[0:6] is the base spatial acceleration in the base frame.
// - q (+) v dt (integrate()) composes the base pose on the right with exp(v_base dt), so it is
//   consistent with the local twist; joint coordinates add.
// - Body 0 is the floating base. Body i >= 1 is moved by joint i-1 (one degree of freedom) at
//   q index 7 + (i-1) and v index 6 + (i-1). Parents always have a smaller index.
// - A body's frame is the URDF frame of its first link (the joint frame of its joint). Links
//   joined by fixed joints are merged into their parent body (inertias summed) and remain
//   available as operational frames.
// - Contact frames: z is the contact normal pointing from the environment into the robot (a
//   sole frame's z points up into the foot when standing; a palm frame's z points into the hand).
// - Spatial vectors are [linear; angular] (see spatial.hpp). Gravity is -9.81 m/s^2 along world z.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "control/model/spatial.hpp"

namespace corniche::model {

/// Type of the joint that moves a body.
enum class JointType {
  FreeFlyer,   ///< the floating base (nq 7, nv 6)
  Revolute,    ///< rotation about an axis, bounded
  Continuous,  ///< rotation about an axis, unbounded; one coordinate (the angle), not cos/sin
  Prismatic,   ///< translation along an axis
};

/// The frame in which Jacobians, velocities and accelerations are expressed.
enum class ReferenceFrame {
  Local,              ///< in the frame itself, at its origin (body twist)
  World,              ///< in world axes, at the world origin (spatial twist)
  LocalWorldAligned,  ///< in world axes, at the frame origin ([p_dot; omega] in the world)
};

/// Primitive or mesh geometry attached to a body (visual or collision).
struct Geometry {
  enum class Type { Box, Cylinder, Sphere, Mesh };
  Type type = Type::Box;
  std::string name;     ///< the URDF element name, or "<link>/visual<k>" / "<link>/collision<k>"
  std::string link;     ///< the URDF link it was declared in (may be merged into the body)
  int body = 0;         ///< the body that carries it
  SE3 X_body_geometry;  ///< placement of the geometry in the body frame
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< Box: full extents along x, y, z (m)
  double radius = 0.0;    ///< Cylinder (axis along local z) and Sphere radius (m)
  double length = 0.0;    ///< Cylinder length along local z (m)
  std::string mesh_uri;   ///< Mesh: the filename as written in the URDF
  std::string mesh_path;  ///< Mesh: absolute path after package:// / relative resolution
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();  ///< Mesh scale
  bool has_color = false;                           ///< whether rgba comes from the URDF material
  Eigen::Vector4d rgba = Eigen::Vector4d(0.7, 0.7, 0.7, 1.0);  ///< colour (visual only)
};

/// Position, velocity and effort limits of a joint (infinite when unbounded).
struct JointLimits {
  double lower = -std::numeric_limits<double>::infinity();    ///< rad or m
  double upper = std::numeric_limits<double>::infinity();     ///< rad or m
  double velocity = std::numeric_limits<double>::infinity();  ///< rad/s or m/s
  double effort = std::numeric_limits<double>::infinity();    ///< N m or N
};

/// A rigid body after fixed-joint merging, together with the joint that moves it.
struct Body {
  std::string name;  ///< URDF name of the body's first link
  int parent = -1;   ///< parent body index (-1 for the floating base)
  JointType joint_type = JointType::FreeFlyer;
  std::string joint_name;                           ///< URDF joint name ("" for the floating base)
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit joint axis in the body frame
  SE3 X_parent_joint;             ///< the body frame in the parent body frame at joint position 0
  int idx_q = 0;                  ///< first index in q
  int idx_v = 0;                  ///< first index in v
  JointLimits limits;             ///< limits of the joint (unbounded for the floating base)
  double armature = 0.0;          ///< rotor inertia reflected on the joint, added to M's diagonal
  double damping = 0.0;           ///< URDF <dynamics damping> (N m s/rad), for the simulator
  double friction = 0.0;          ///< URDF <dynamics friction> (N m), for the simulator
  Inertia inertia;                ///< merged inertia of all links of the body, in the body frame
  std::vector<int> support;       ///< v indices of this body and all its ancestors, ascending
  std::vector<Geometry> visuals;  ///< visual geometry, placed in the body frame
  std::vector<Geometry> collisions;  ///< collision geometry, placed in the body frame
  /// Motion subspace S in the body frame ([v; w] of a unit joint rate); unused for the base.
  Motion S() const {
    return joint_type == JointType::Prismatic ? Motion{axis, Eigen::Vector3d::Zero()}
                                              : Motion{Eigen::Vector3d::Zero(), axis};
  }
};

/// An operational frame rigidly attached to a body.
struct Frame {
  enum class Type {
    Body,   ///< the frame of a body (its first link)
    Link,   ///< a URDF link merged into a body by a fixed (or locked) joint
    Extra,  ///< added by the loader options / robot description (e.g. contact surfaces)
  };
  std::string name;
  Type type = Type::Body;
  int body = 0;      ///< the body that carries it
  SE3 X_body_frame;  ///< its placement in the body frame
};

/// The immutable robot model. Build it with loadUrdf() (urdf.hpp) or loadRobotDescription()
/// (robot_description.hpp); algorithms never modify it.
struct Model {
  std::string name;                        ///< URDF robot name
  std::string urdf_path;                   ///< absolute path of the source URDF
  int nq = 7;                              ///< configuration size, 7 + nj
  int nv = 6;                              ///< velocity size, 6 + nj
  int nj = 0;                              ///< number of actuated (independent) joints
  std::vector<Body> bodies;                ///< nj + 1 bodies, body 0 the floating base
  std::vector<Frame> frames;               ///< one per URDF link, then the extra frames
  std::vector<std::string> joint_names;    ///< nj names, in v order
  std::vector<std::string> locked_joints;  ///< joints frozen (mimic or requested) and merged
  std::vector<std::string> warnings;  ///< documented handling applied at load (mimic locked...)
  Eigen::Vector3d gravity = Eigen::Vector3d(0.0, 0.0, -9.81);  ///< world gravity (m/s^2)
  double total_mass = 0.0;                                     ///< sum of all link masses (kg)
  Eigen::VectorXd q_lower, q_upper;                            ///< (nj) joint position limits
  Eigen::VectorXd v_max, tau_max;  ///< (nj) joint velocity and effort limits

  /// Index of the body whose first link is `name`, or -1.
  int bodyId(const std::string& name) const;
  /// Index of the frame called `name` (a URDF link or an extra frame), or -1.
  int frameId(const std::string& name) const;
  /// Index in [0, nj) of the joint called `name`, or -1 (its v index is 6 + it, q index 7 + it).
  int jointId(const std::string& name) const;
  /// The neutral configuration (nq): base at the origin, identity orientation, joints at 0
  /// (or the middle of their range when 0 is outside it).
  Eigen::VectorXd neutralConfiguration() const;
  /// The body moved by joint `j` (in [0, nj)): always j + 1.
  static int jointBody(int j) { return j + 1; }
};

}  // namespace corniche::model
