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
  double force_weight = 1e-6;             ///< on ‖λ‖² (spreads the load: CoM away from edges)
  double max_step = 0.3;                  ///< rad or m per iteration
  double joint_margin = 0.05;             ///< rad kept from joint limits
  double polygon_shrink = 0.6;            ///< support polygons scaled about their centroid
  double com_weight = 0.0;                ///< > 0: pull the CoM xy towards `com_target`
  double base_orientation_weight = 10.0;  ///< keep the base orientation of the reference
};

/// What the generator returns.
struct PostureResult {
  bool ok = false;
  std::string message;         ///< why it failed ("" when ok)
  Eigen::VectorXd q;           ///< (nq) the posture
  double contact_error = 0.0;  ///< largest ‖e_c‖ at the end
  int iterations = 0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();  ///< (3) CoM of the posture
};

/// Computes a statically stable posture realising `contacts` (and `targets`), starting from
/// `q_start` (nq) and regularised towards `q_ref` (nq). `com_target` is used when
/// settings.com_weight > 0.
PostureResult generate_posture(const model::RobotDescription& robot,
                               const std::vector<PostureContact>& contacts,
                               const std::vector<PostureTarget>& targets,
                               const Eigen::VectorXd& q_start, const Eigen::VectorXd& q_ref,
                               const PostureSettings& settings = {},
                               const Eigen::Vector3d& com_target = Eigen::Vector3d::Zero());

}  // namespace corniche::wholebody
