// One cycle of the whole-body controller: from the robot state and the references (preview
// plan sample, posture, contact targets, held object) to the QP of wholebody_qp.hpp, solved.
// This is the model-facing adapter: it runs the rigid-body algorithms of control/model and
// fills WholeBodyInput (tasks with the weights of Section V-A, dampers, contacts).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <vector>

#include "control/model/data.hpp"
#include "control/model/robot_description.hpp"
#include "control/wholebody/collision.hpp"
#include "control/wholebody/config.hpp"
#include "control/wholebody/wholebody_qp.hpp"

namespace corniche::wholebody {

/// Largest number of contact-target (swing, reach) tasks at once.
inline constexpr int kMaxFrameTargets = 4;

/// An active contact of the whole-body QP.
struct ActiveContact {
  int surface = -1;             ///< index into RobotDescription::contacts
  double friction = 0.7;        ///< μ of this contact
  bool on_object = false;       ///< a grasp on the held object (reciprocal forces, eqs. 20–21)
  model::SE3 X_object_contact;  ///< grasp: the contact frame in the object frame (fixed at grasp)
  double normal_force_target = 0.0;  ///< force task (wrists holding the object), N
  double normal_force_weight = 0.0;  ///< 0: no force task
  double unload_weight = 0.0;        ///< penalty on this contact's forces (before a release)
};

/// A position/orientation target for a robot frame (contact targets, swing, pre-grasp).
struct FrameTarget {
  int frame = -1;                                          ///< model frame index
  Eigen::Vector3d position = Eigen::Vector3d::Zero();      ///< (3) world, m
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();      ///< (3) world, m/s
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();  ///< (3) world, m/s²
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< R_world_frame target
  double position_weight = 0.0, orientation_weight = 0.0;
};

/// The held object as the QP sees it (a free rigid body, twist world-aligned at its CoM).
struct HeldObject {
  double mass = 0.0;                                           ///< kg
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Identity();       ///< about the CoM, object axes
  Eigen::Vector3d position = Eigen::Vector3d::Zero();          ///< (3) CoM, world
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();      ///< R_world_object
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();          ///< (3) CoM velocity, world
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  ///< (3) world
};

/// Everything the QP tracks in one cycle.
struct WholeBodyReference {
  Eigen::Vector3d com = Eigen::Vector3d::Zero();                    ///< (3) preview CoM, m
  Eigen::Vector3d com_velocity = Eigen::Vector3d::Zero();           ///< (3) m/s
  Eigen::Vector3d com_acceleration = Eigen::Vector3d::Zero();       ///< (3) m/s²
  Eigen::Vector3d angular_momentum = Eigen::Vector3d::Zero();       ///< (3) L at the CoM, world
  Eigen::Vector3d angular_momentum_rate = Eigen::Vector3d::Zero();  ///< (3) L̇ (z: the L̇z task)
  bool momentum_task = true;  ///< off in the corniche scenario (Section V-B)
  Eigen::VectorXd posture;    ///< (nq) the stance's reference configuration
  std::array<FrameTarget, kMaxFrameTargets> targets{};
  int n_targets = 0;
  std::array<ActiveContact, kMaxContacts> contacts{};
  int n_contacts = 0;
  bool has_object = false;
  HeldObject object;
};

/// The whole-body step: model update + QP build + solve, preallocated for one robot.
class WholeBodyController {
 public:
  /// Sizes everything for the robot (references must outlive the controller).
  WholeBodyController(const model::Model& model, const model::RobotDescription& robot,
                      const ControllerConfig& config);

  /// Runs the model algorithms at (q (nq), v (nv)), fills and solves the QP for `ref` with
  /// control period `dt` (s, for the joint-limit dampers). On failure the last successful
  /// solution stays readable. Never allocates (after the first cycle of a contact set).
  qp::Result step(const Eigen::Ref<const Eigen::VectorXd>& q,
                  const Eigen::Ref<const Eigen::VectorXd>& v, const WholeBodyReference& ref,
                  double dt);

  /// Runs the model algorithms only (kinematics, dynamics terms) at (q, v), e.g. before the
  /// first step so that data() holds frame placements.
  void update_model(const Eigen::Ref<const Eigen::VectorXd>& q,
                    const Eigen::Ref<const Eigen::VectorXd>& v);

  /// (nv) accelerations of the last successful solve.
  Eigen::Ref<const Eigen::VectorXd> qdd() const { return qp_.qdd(); }
  /// (nv − 6) torques of the last successful solve.
  Eigen::Ref<const Eigen::VectorXd> tau() const { return qp_.tau(); }
  /// Contact i's wrench on the robot (contact frame) of the last successful solve.
  Vector6d contact_wrench(int i) const { return qp_.contact_wrench(i); }
  /// (6) held-object acceleration of the last successful solve ([a_com; α], world).
  Eigen::Ref<const Eigen::VectorXd> qdd_object() const { return qp_.qdd_object(); }

  const WholeBodyQp& qp() const { return qp_; }
  WholeBodyQp& qp() { return qp_; }
  /// The model workspace after the last step (kinematics, M, h, CoM, centroidal momentum).
  const model::Data& data() const { return data_; }
  /// Environment pairs of the collision dampers: the scene's terrain minus the surfaces
  /// `stances` touch. Setup/command time (allocates).
  void set_collision_environment(const scene::Scene& scene,
                                 const std::vector<scene::Stance>& stances) {
    collision_.set_environment(scene, stances);
  }
  /// The collision dampers (pairs, distances, activity counts of the last step).
  const CollisionDampers& collision() const { return collision_; }
  CollisionDampers& collision() { return collision_; }
  /// Centroidal angular momentum of the robot at the last step (3, world, at the CoM).
  Eigen::Vector3d angular_momentum() const { return data_.hg.tail<3>(); }

 private:
  void fill_dynamics();
  void fill_contacts(const WholeBodyReference& ref);
  void fill_tasks(const Eigen::Ref<const Eigen::VectorXd>& q,
                  const Eigen::Ref<const Eigen::VectorXd>& v, const WholeBodyReference& ref);
  void fill_limits(const Eigen::Ref<const Eigen::VectorXd>& q,
                   const Eigen::Ref<const Eigen::VectorXd>& v, double dt);
  // Largest speed (≥ 0) towards a joint limit `distance` away (rad, within the damper
  // interval) for a joint moving at `speed` towards it; `xi` is that side's adapted gain.
  double damper_bound(double distance, double speed, double dt, double& xi) const;

  // Sets the posture weight of the limb carrying `frame` to 0
  // (TaskGains::posture_on_contact_limbs).
  void free_limb(int frame);

  const model::Model& model_;
  const model::RobotDescription& robot_;
  ControllerConfig config_;
  model::Data data_;
  WholeBodyQp qp_;
  model::Matrix6Xd J6_;  // (6 x nv) scratch
  CollisionDampers collision_;
  // (nj) damper gains ξ of each joint's lower and upper limit, set when the joint enters the
  // damper interval (raised if it enters faster than the nominal damper allows; see
  // fill_limits), −1 while it is outside.
  Eigen::VectorXd damping_lo_, damping_hi_;
  std::vector<int> children_;  // (n bodies) number of child bodies of each body
};

}  // namespace corniche::wholebody
