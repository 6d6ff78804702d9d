// The posture generator: a statically stable configuration for a stance, computed from its
// contacts only (the paper takes it from its planner, Section III-A). Inverse kinematics by
// sequential QPs on (Δq, λ):
//   min  w_c Σ‖J_c Δq − e_c‖² + w_t Σ‖J_t Δq − e_t‖² + w_p‖Δq_j − (q_ref − q)_j‖² + w_λ‖λ‖²
//   s.t. Σ_c G_c λ_c + [m g; (c + J_com Δq) × m g] = 0     (static equilibrium, world, origin)
//        q_lo + margin ≤ q_j + Δq_j ≤ q_hi − margin,  |Δq| ≤ step,  λ ≥ 0
// where e_c = log6(X_c⁻¹ X_c*) is the contact-frame pose error and G_c the friction-cone
// generators (shrunk polygon, for a stability margin) placed at the target contact pose.
// Setup-time code (allocates); not for the control cycle.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "control/model/robot_description.hpp"

namespace corniche::wholebody {

/// One contact the posture must realise.
struct PostureContact {
  int surface = -1;            ///< index into RobotDescription::contacts
  model::SE3 X_world_contact;  ///< target pose of the surface frame
  double friction = 0.7;
  bool supports = true;  ///< false: placed but carries no force (e.g. a grasp before lift)
  /// (3) a known force on the robot at the contact's target point, world axes, N: a held
  /// object's weight share on a hand (in the equilibrium and the static torques).
  Eigen::Vector3d load = Eigen::Vector3d::Zero();
};

/// A frame to place without contact force (pre-grasp hand poses).
struct PostureTarget {
  int frame = -1;
  model::SE3 X_world_frame;
  double weight = 1.0;  ///< relative to the contacts' weight
};

/// Settings of the posture generator.
struct PostureSettings {
  int max_iterations = 100;
  double tolerance = 1e-7;  ///< stop when the pose errors and the step are below this
  double contact_weight = 1e3;
  double posture_weight = 1.0;            ///< towards the reference (half-sitting) joints
  double step_weight = 1e-3;              ///< on ‖Δq‖² (Levenberg–Marquardt damping)
  double force_weight = 1e-4;             ///< on ‖λ‖² (spreads the load: CoM away from edges)
  double max_step = 0.3;                  ///< rad or m per iteration
  double joint_margin = 0.05;             ///< rad kept from joint limits
  double polygon_shrink = 0.6;            ///< support polygons scaled about their centroid
  double com_weight = 0.0;                ///< > 0: pull the CoM xy towards `com_target`
  double base_orientation_weight = 10.0;  ///< upright pelvis, yaw of the feet (see above)
  /// Used when com_weight is 0: pulls the CoM xy towards the centre of the supporting feet (of
  /// all supporting contacts when no foot supports), for a margin from the support's edges.
  double support_centre_weight = 200.0;
  /// Static joint torques held within this share of the model's τ_max (the posture's weight,
  /// loads included, on its contacts). Enforced (linearised, finite differences in q) only when
  /// the posture found without it exceeds it; ≤ 0: never. JVRC-1 carrying: the support knee
  /// of a crouched single-support posture needed more than its 100 N·m and buckled.
  double torque_ratio = 0.85;
  int reach_iterations = 60;      ///< phase 1 (soft contacts) iterations at most
  double reach_tolerance = 0.01;  ///< phase 1 residual (m / rad) above which a contact is
                                  ///< reported unreachable
};

/// Residual of one contact at the returned posture.
struct ContactResidual {
  double position = 0.0;     ///< ‖p − p*‖ of the surface frame, m
  double orientation = 0.0;  ///< angle of R⁻¹R*, rad
};

/// What the generator returns.
struct PostureResult {
  bool ok = false;
  std::string message;         ///< why it failed ("" when ok)
  Eigen::VectorXd q;           ///< (nq) the posture
  double contact_error = 0.0;  ///< largest ‖e_c‖ at the end
  int iterations = 0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();  ///< (3) CoM of the posture
  /// (n contacts, in the given order) residual of each contact at the returned posture.
  std::vector<ContactResidual> residuals;
  /// When not ok: the contact (index in `contacts`) furthest from its target, else -1.
  int worst_contact = -1;
  /// max_j |τ_j| / τ_max_j of the static torques at the returned posture with the generator's
  /// contact forces (0 when the model has no effort limits).
  double torque_ratio = 0.0;
  bool torque_limited = false;  ///< the torque rows were needed (and met)
};

/// Static joint torques (nj) holding `q` (nq) under gravity with the wrench `wrenches[c]` (6:
/// force; moment about the contact's target point, world axes, on the robot, N and N·m) at each
/// contact, plus each contact's `load`: τ = g(q) − Σ_c J_c(q)ᵀ w_c (joint rows).
Eigen::VectorXd static_torques(const model::RobotDescription& robot, const Eigen::VectorXd& q,
                               const std::vector<PostureContact>& contacts,
                               const std::vector<Eigen::Matrix<double, 6, 1>>& wrenches);

/// Computes a statically stable posture realising `contacts` (and `targets`), starting from
/// `q_start` (nq) and regularised towards `q_ref` (nq). `com_target` is used when
/// settings.com_weight > 0. When not ok, `message` names the unreachable contact (robot surface
/// name) and its residual after the reach phase, and `q` is the closest posture found.
PostureResult generate_posture(const model::RobotDescription& robot,
                               const std::vector<PostureContact>& contacts,
                               const std::vector<PostureTarget>& targets,
                               const Eigen::VectorXd& q_start, const Eigen::VectorXd& q_ref,
                               const PostureSettings& settings = {},
                               const Eigen::Vector3d& com_target = Eigen::Vector3d::Zero());

}  // namespace corniche::wholebody
