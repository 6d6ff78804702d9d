// The simulated world the controllers act on: the robot as a Bullet btMultiBody (double
// precision) built from the controllers' own Model, the scene's terrain and objects, joint
// actuation (PD at the physics rate with torque limits, or direct torque), and sensing in the
// controllers' terms. Bullet stays behind this header (pimpl), so consumers need no Bullet.
//
// State conventions are the model's (control/model/model.hpp): q = [p, quat xyzw, joints],
// v = [base linear, base angular in the base frame, joint rates]. Deterministic: the same
// robot, scene, options and commands give bit-identical trajectories (single thread, fixed
// step, a rebuilt Bullet world on reset()).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "control/model/robot_description.hpp"
#include "control/scene/scene.hpp"

namespace corniche::sim {

/// How joint commands become torques.
enum class JointMode {
  PositionPd,  ///< tau = sat(kp (q_ref - q) + kd (v_ref - v) + tau_ff), at every physics step
  Torque,      ///< tau = sat(tau_cmd): the command is the joint torque
};

/// Fixed options of a World.
struct WorldOptions {
  double dt = 1e-3;                ///< physics step, s
  int solver_iterations = 30;      ///< sequential-impulse iterations per step (at most)
  double solver_residual = 1e-10;  ///< stop early once the squared impulse change is below
  bool self_collision = false;     ///< collide non-adjacent robot links
  bool joint_limits = true;        ///< Bullet joint-limit constraints on bounded joints
  /// Limits as one-solve rows (joint_limits.hpp); false = Bullet's per-joint constraints.
  bool limit_rows = true;
  double contact_threshold = 1.0;  ///< N: a surface is "in contact" above this normal force
  double contact_erp = 0.2;        ///< contact penetration correction per step (Bullet erp2)
  /// Normal and limit rows start from this fraction of last step's impulse (Bullet's
  /// articulated warm starting; 0 = from zero). The solve still runs to solver_residual.
  double warm_start = 0.0;
  /// Contact rows of a robot link with several points share one six-column M^-1 J^T basis
  /// (contact_solver.hpp: same rows as Bullet's, fewer articulated-body solves); false = the
  /// stock btMultiBodyConstraintSolver (kept as the reference in tests and benchmarks).
  bool shared_contact_basis = true;
  /// With shared_contact_basis: the sequential-impulse iterations in link space (contact_solver
  /// .hpp: k numbers per row update instead of 3 (ndof + 6), the same rows, order and
  /// projections, so Bullet's impulses up to rounding; lean contact rows); false = Bullet's
  /// loop over du (kept as the reference in tests and benchmarks).
  bool link_space_iterations = true;
  /// Skip the narrow phase of bodies far above a plane (near_phase.hpp: same contacts).
  bool skip_far_plane_pairs = true;
  /// Skip Bullet's prediction of the robot links' interpolation transforms before each step
  /// (predictMultiBodyTransforms: a position step and a forward kinematics pass whose result
  /// only continuous collision detection of rigid bodies reads; same trajectories bit for bit).
  bool skip_link_prediction = true;
};

/// Measured contact at one robot contact surface (from Bullet's contact manifolds).
struct SurfaceContact {
  std::string name;         ///< the robot description's contact-surface name (e.g. left_sole)
  int frame = -1;           ///< its frame index in the model
  bool in_contact = false;  ///< normal force above WorldOptions::contact_threshold
  int points = 0;           ///< contact points with non-zero impulse this step
  Eigen::Matrix<double, 6, 1> wrench = Eigen::Matrix<double, 6, 1>::Zero();
  ///< (6) [force (3); moment about the surface origin (3)] applied by the environment on the
  ///< robot, expressed in the surface frame (z = the surface normal)
  Eigen::Vector3d cop = Eigen::Vector3d::Zero();  ///< (3) centre of pressure in the surface
                                                  ///< frame (z = 0); zero when not in contact
  std::string touching;  ///< name of the terrain or object carrying most of the force
  Eigen::Matrix<double, 6, 1> object_wrench = Eigen::Matrix<double, 6, 1>::Zero();
  ///< (6) the part of `wrench` applied by scene objects (same frame and point); the rest,
  ///< wrench - object_wrench, is the terrain's
  int object = -1;  ///< scene object pushing hardest on this surface (objects() index), or -1
};

/// Pose and velocity of one scene object.
struct ObjectState {
  std::string name;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();      ///< world pose of the box centre
  Eigen::Vector3d linear_velocity = Eigen::Vector3d::Zero();   ///< (3) world, m/s
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  ///< (3) world, rad/s
  Eigen::Matrix<double, 6, 1> robot_wrench = Eigen::Matrix<double, 6, 1>::Zero();
  ///< (6) [force; moment about the box centre] the robot applied on the object at the last
  ///< step, world axes (the reaction of the object_wrench of the robot's surfaces, and of
  ///< contacts on robot parts without a surface)
  Eigen::Matrix<double, 6, 1> environment_wrench = Eigen::Matrix<double, 6, 1>::Zero();
  ///< (6) the same from the terrain and the other objects
};

/// A robot link pressed by the terrain or a scene object at the last step (World::link_touches).
struct LinkTouch {
  int body = -1;              ///< model body index (model.bodies order)
  std::string touching;       ///< name of the terrain element or scene object
  double normal_force = 0.0;  ///< N, normal force summed over the pair's points (impulse / dt)
  int points = 0;             ///< contact points of the pair with a non-zero impulse
  /// The robot contact surface mounted on this body (robot.contacts index), -1 if none: a
  /// touch of such a link may be that surface's planned contact, the others never are.
  int surface = -1;
};

/// What the last physics step solved (for benchmarks and tests; computed on request).
struct StepStats {
  int manifolds = 0;          ///< contact manifolds (overlapping collider pairs)
  int contact_points = 0;     ///< points in them
  int constraint_rows = 0;    ///< joint-limit rows (-1: stock solver, not known)
  int contact_solves = -1;    ///< articulated-body solves for contact rows (-1: stock solver)
  int solver_iterations = 0;  ///< sequential-impulse iterations used
  int link_space = -1;        ///< link-space size of the iterations (0: Bullet's loop; -1 stock)
};

class World {
 public:
  /// Builds the Bullet world from a robot description (its Model is used as is) and a
  /// scene, and puts the robot in the scene's initial configuration. `robot` must outlive
  /// the World. Throws std::runtime_error (naming the file) if a mesh cannot be read or a
  /// scene joint override names no joint.
  World(const model::RobotDescription& robot, const scene::Scene& scene,
        const WorldOptions& options = {});
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// Back to the scene's initial state (the Bullet world is rebuilt, so runs replay exactly).
  void reset();
  /// Advances one physics step of options().dt with the current commands; no allocation.
  void step();

  // ---- commands (kept until changed) ----
  void set_mode(JointMode mode);
  JointMode mode() const;
  /// PD targets: q_ref (nj) rad, v_ref (nj) rad/s.
  void set_position_targets(const Eigen::VectorXd& q_ref, const Eigen::VectorXd& v_ref);
  /// Feed-forward torque added to the PD law (nj), N m.
  void set_feedforward(const Eigen::VectorXd& tau_ff);
  /// Joint torques used in Torque mode (nj), N m.
  void set_torques(const Eigen::VectorXd& tau);
  /// PD gains (nj each); defaults come from the robot description.
  void set_gains(const Eigen::VectorXd& kp, const Eigen::VectorXd& kd);

  // ---- sensing (valid after construction, reset() and every step()) ----
  /// Configuration (nq), model convention.
  const Eigen::VectorXd& q() const;
  /// Velocity (nv), model convention (base twist in the base frame).
  const Eigen::VectorXd& v() const;
  /// World pose of the floating base.
  Eigen::Isometry3d base_pose() const;
  /// Base twist [linear (3); angular (3)] in the base frame (as an IMU + estimator give it).
  Eigen::Matrix<double, 6, 1> base_twist() const { return v().head<6>(); }
  /// Torques applied at the last step (nj), after saturation.
  const Eigen::VectorXd& applied_torques() const;
  /// One entry per robot contact surface, in the robot description's order.
  const std::vector<SurfaceContact>& contacts() const;
  /// One entry per scene object, in the scene's order.
  const std::vector<ObjectState>& objects() const;
  /// World pose of every model body frame (model.bodies order), for rendering.
  const std::vector<Eigen::Isometry3d>& body_poses() const;
  /// Simulated time since the last reset, s (= steps() * dt).
  double time() const;
  long steps() const;

  /// Every (robot link, terrain element or object) pair whose contact points carried a
  /// non-zero impulse at the last step, links with a contact surface included (flagged by
  /// LinkTouch::surface); robot-robot pairs are left out. Computed on request from the contact
  /// manifolds; clears `out` first (allocates only when `out` grows).
  void link_touches(std::vector<LinkTouch>& out) const;
  /// Counts of the last step's contacts, rows and solver iterations.
  StepStats last_step_stats() const;
  const WorldOptions& options() const;
  const model::RobotDescription& robot() const;
  const scene::Scene& scene() const;
  /// Total mass of the robot in the simulation, kg.
  double robot_mass() const;
  /// The initial configuration (nq) used by reset().
  const Eigen::VectorXd& initial_q() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The scene's initial robot configuration (nq): half-sitting, scene joint overrides, base
/// placed per scene.robot (soles lowered onto the terrain when no base height is given).
/// Throws std::runtime_error if an override names no joint.
Eigen::VectorXd initial_configuration(const model::RobotDescription& robot,
                                      const scene::Scene& scene);

}  // namespace corniche::sim
