// The robot as a Bullet btMultiBody, built from control/model's parsed Model (one parse, two
// consumers), and the conversion between the model's state convention and Bullet's.
//
// Frames: Bullet places every link frame at the link's centre of mass, along its principal
// axes (its inertia must be diagonal). Our body frame i is the URDF joint frame; X_body_com[i]
// is the Bullet link frame in our body frame. Bullet link k is our body k + 1; the base is
// body 0. Base velocity: Bullet stores the world angular velocity and the world velocity of
// the base centre of mass; the model uses the base twist in the base frame at its origin.
#pragma once

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "control/model/model.hpp"
#include "server/sim/joint_limits.hpp"
#include "server/sim/shapes.hpp"

namespace corniche::sim {

/// Collision groups of the world's bodies.
enum CollisionGroup : int { kRobotGroup = 1 << 6, kTerrainGroup = 1 << 7, kObjectGroup = 1 << 8 };

/// Options of the robot's construction.
struct RobotBuildOptions {
  bool self_collision = false;  ///< collide non-adjacent robot links with each other
  bool joint_limits = true;     ///< add joint-limit constraints for bounded joints
  /// Limits as one JointLimitRows (one articulated-body solve per violated side) rather than
  /// Bullet's btMultiBodyJointLimitConstraint per joint (two solves per row; kept for tests).
  bool limit_rows = true;
  double min_mass = 1e-3;      ///< kg given to massless moving bodies (Bullet needs mass > 0)
  double min_inertia = 1e-6;   ///< kg m^2 floor on every principal moment
  double link_friction = 1.0;  ///< friction of robot colliders (combined with min())
};

/// The robot's btMultiBody, its colliders and joint-limit constraints, owned together.
class BulletRobot {
 public:
  /// Builds the multibody and its colliders (not yet added to any world).
  BulletRobot(const model::Model& model, ShapeStore& shapes, const RobotBuildOptions& options);
  ~BulletRobot();
  BulletRobot(const BulletRobot&) = delete;
  BulletRobot& operator=(const BulletRobot&) = delete;

  /// Adds the multibody, colliders and constraints to `world`.
  void add_to(btMultiBodyDynamicsWorld& world);
  /// Removes everything added by add_to().
  void remove_from(btMultiBodyDynamicsWorld& world);
  /// Keeps in `world` only Bullet's joint-limit constraints of joints within `margin` (rad or
  /// m) of a limit (with limit_rows off; JointLimitRows needs none of it).
  void update_limits(btMultiBodyDynamicsWorld& world, double margin);

  /// Sets Bullet's state from q (nq) and v (nv) in the model's convention, and updates the
  /// link transforms and collider poses.
  void set_state(const Eigen::VectorXd& q, const Eigen::VectorXd& v);
  /// Reads Bullet's state into q (nq) and v (nv) in the model's convention (no allocation).
  void get_state(Eigen::VectorXd& q, Eigen::VectorXd& v) const;
  /// World pose of body i's frame (the model's body frame, not Bullet's COM frame).
  Eigen::Isometry3d body_pose(int i) const;

  btMultiBody& multibody() { return *mb_; }
  const btMultiBody& multibody() const { return *mb_; }
  /// The collider of body i (body 0 is the base), never null.
  btMultiBodyLinkCollider* collider(int i) const { return colliders_[i].get(); }
  /// With self-collision on: excludes the pairs of bodies at most two joints apart and the
  /// pairs whose colliders' boxes already overlap in configuration q (nq) (a robot's links
  /// overlap by design at the joints). Call before stepping.
  void exclude_self_collisions(const Eigen::VectorXd& q);
  /// Whether robot bodies a and b may collide with each other.
  bool may_collide(int a, int b) const { return !excluded_[a * colliders_.size() + b]; }
  /// Body index of a collision object, or -1 if it is not one of this robot's colliders.
  int body_of(const btCollisionObject* obj) const;
  /// Placement of the Bullet (COM, principal) frame in our body frame, per body.
  const std::vector<Eigen::Isometry3d>& X_body_com() const { return X_body_com_; }
  const model::Model& model() const { return model_; }

 private:
  const model::Model& model_;
  std::unique_ptr<btMultiBody> mb_;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders_;
  std::unique_ptr<JointLimitRows> limit_rows_;
  std::vector<std::unique_ptr<btMultiBodyJointLimitConstraint>> limits_;
  std::vector<int> limit_joint_;      // joint index of each limit constraint
  std::vector<char> limit_in_world_;  // whether it is currently in the world
  std::vector<Eigen::Isometry3d> X_body_com_;
  std::vector<char> excluded_;  // (nb x nb) self-collision pairs filtered out
  mutable btAlignedObjectArray<btQuaternion> scratch_q_;
  mutable btAlignedObjectArray<btVector3> scratch_p_;
  bool self_collision_ = false;
};

/// Eigen <-> Bullet conversions.
inline btVector3 to_bt(const Eigen::Vector3d& v) {
  return btVector3(v.x(), v.y(), v.z());
}
inline Eigen::Vector3d to_eigen(const btVector3& v) {
  return Eigen::Vector3d(v.x(), v.y(), v.z());
}
btTransform to_bt(const Eigen::Isometry3d& X);
Eigen::Isometry3d to_eigen(const btTransform& X);
btQuaternion to_bt(const Eigen::Quaterniond& q);

}  // namespace corniche::sim
