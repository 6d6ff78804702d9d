// Forward kinematics: body and frame placements, velocities and accelerations.
#pragma once

#include "control/model/data.hpp"

namespace corniche::model {

using ConstVectorRef = Eigen::Ref<const Eigen::VectorXd>;

/// Placement of body `i` in its parent for joint position `qi` (the base: unused).
inline SE3 jointPlacement(const Body& b, double qi) {
  if (b.joint_type == JointType::Prismatic)
    return SE3{b.X_parent_joint.R, b.X_parent_joint.p + b.X_parent_joint.R * (b.axis * qi)};
  return SE3{b.X_parent_joint.R * axisRotation(b.axis, qi), b.X_parent_joint.p};
}

/// Fills data.X_parent_body and data.X_world_body for q (nq).
void forwardKinematics(const Model& model, Data& data, const ConstVectorRef& q);

/// Also fills data.v_body and data.a_bias_body (accelerations for a = 0, no gravity) for v (nv).
void forwardKinematics(const Model& model, Data& data, const ConstVectorRef& q,
                       const ConstVectorRef& v);

/// Also fills data.a_body for a (nv): the body spatial accelerations (no gravity).
void forwardKinematics(const Model& model, Data& data, const ConstVectorRef& q,
                       const ConstVectorRef& v, const ConstVectorRef& a);

/// Fills data.X_world_frame for every frame. @warning forwardKinematics() first.
void updateFramePlacements(const Model& model, Data& data);

/// X_world_frame of one frame. @warning forwardKinematics() first.
SE3 framePlacement(const Model& model, const Data& data, int frame);

/// Twist of a frame in `ref` (Local, World or LocalWorldAligned). @warning forwardKinematics(q, v).
Motion frameVelocity(const Model& model, const Data& data, int frame, ReferenceFrame ref);

/// Spatial acceleration d/dt of frameVelocity(ref), i.e. J a + J_dot v in `ref`.
/// @warning forwardKinematics(q, v, a) first.
Motion frameAcceleration(const Model& model, const Data& data, int frame, ReferenceFrame ref);

}  // namespace corniche::model
