// The mutable workspace of the rigid-body algorithms (Pinocchio's Data): sized once from a
// Model, then reused every cycle without allocation. Fields are grouped by the stage that fills
// them. One Data per thread; a Data must only be used with the Model it was built from.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <vector>

#include "control/model/model.hpp"

namespace corniche::model {

struct Data {
  /// Sizes every array for `model`.
  explicit Data(const Model& model);

  int nb = 0, nv = 0, nq = 0, nf = 0;  ///< sizes of the model it was built for

  // --- forwardKinematics(q) ---------------------------------------------------------------
  std::vector<SE3> X_parent_body;  ///< (nb) body i in its parent body (identity-placed base)
  std::vector<SE3> X_world_body;   ///< (nb) body i in the world
  std::vector<SE3> X_world_frame;  ///< (nf) filled by updateFramePlacements()

  // --- forwardKinematics(q, v) ------------------------------------------------------------
  std::vector<Motion> v_body;       ///< (nb) body twist, in the body frame
  std::vector<Motion> a_bias_body;  ///< (nb) body spatial acceleration for a = 0, no gravity

  // --- forwardKinematics(q, v, a) ---------------------------------------------------------
  /// (nb) body spatial acceleration, in the body frame. rnea() and generalizedGravity() leave
  /// here the accelerations offset by -g (gravity as a fictitious base acceleration).
  std::vector<Motion> a_body;

  // --- computeJointJacobians(q) -----------------------------------------------------------
  Matrix6Xd J;  ///< (6 x nv) column k: world twist at the world origin of a unit rate of dof k

  // --- rnea / nonLinearEffects / generalizedGravity -----------------------------------------
  std::vector<Force> f_body;  ///< (nb) force transmitted to body i by its joint, body frame
  Eigen::VectorXd tau;        ///< (nv) rnea() result
  Eigen::VectorXd nle;        ///< (nv) nonLinearEffects(): C(q,v) v + g(q)
  Eigen::VectorXd g;          ///< (nv) generalizedGravity()

  // --- crba ------------------------------------------------------------------------------
  std::vector<Inertia> Ic;  ///< (nb) composite inertia of the subtree of body i, body frame
  Eigen::MatrixXd M;        ///< (nv x nv) joint-space inertia matrix, full symmetric

  // --- forwardDynamics / aba --------------------------------------------------------------
  Eigen::VectorXd ddq;              ///< (nv) joint accelerations
  Eigen::LLT<Eigen::MatrixXd> llt;  ///< factor of M used by forwardDynamics()
  std::vector<Matrix6d> IA;         ///< (nb) articulated inertias (aba)
  std::vector<Vector6d> pA;         ///< (nb) articulated bias forces (aba)
  std::vector<Vector6d> U;          ///< (nb) IA S (aba)
  std::vector<double> D, u;         ///< (nb) S^T IA S + armature, tau - S^T pA (aba)
  std::vector<Motion> c_body;       ///< (nb) velocity-product accelerations (aba)

  // --- centerOfMass / jacobianCenterOfMass -------------------------------------------------
  double mass = 0.0;                                       ///< total mass (kg)
  Eigen::Vector3d com = Eigen::Vector3d::Zero();           ///< CoM in the world
  Eigen::Vector3d com_vel = Eigen::Vector3d::Zero();       ///< CoM velocity (needs v)
  Eigen::Vector3d com_acc_bias = Eigen::Vector3d::Zero();  ///< J_com_dot v (needs v)
  Matrix3Xd Jcom;                                          ///< (3 x nv) CoM Jacobian
  std::vector<double> subtree_mass;                        ///< (nb) mass of the subtree of body i
  std::vector<Eigen::Vector3d> subtree_moment;             ///< (nb) sum m c of the subtree, world

  // --- centroidal ------------------------------------------------------------------------
  std::vector<Inertia> Ic_world;      ///< (nb) composite inertias in the world frame
  Matrix6Xd Ag;                       ///< (6 x nv) centroidal momentum matrix, h_G = Ag v
  Vector6d hg = Vector6d::Zero();     ///< centroidal momentum [m c_dot; k_G], world axes at CoM
  Vector6d dAg_v = Vector6d::Zero();  ///< Ag_dot v = d/dt h_G for a = 0
};

}  // namespace corniche::model
