// Joint and frame Jacobians, and the acceleration bias J_dot v of a frame.
#pragma once

#include "control/model/kinematics.hpp"

namespace corniche::model {

/// Runs forwardKinematics(q) and fills data.J (6 x nv): column k is the world twist at the
/// world origin produced by a unit rate of dof k. Returns data.J.
const Matrix6Xd& computeJointJacobians(const Model& model, Data& data, const ConstVectorRef& q);

/// Fills data.J from data.X_world_body. @warning forwardKinematics() first.
const Matrix6Xd& updateJointJacobians(const Model& model, Data& data);

/// Jacobian J (6 x nv, sized by the caller) of `frame` in `ref`: J v is frameVelocity(ref).
/// Columns of dofs that do not move the frame are zero. @warning computeJointJacobians() first.
void frameJacobian(const Model& model, const Data& data, int frame, ReferenceFrame ref,
                   Eigen::Ref<Matrix6Xd> J);

/// J_dot v of `frame` in `ref`, so that d/dt(J(q) v) = J a + J_dot v (6, [linear; angular]).
/// In LocalWorldAligned this is the classical acceleration [p_ddot; w_dot] of the frame origin
/// for a = 0; in Local it is the body spatial acceleration for a = 0.
/// @warning forwardKinematics(q, v) first.
Vector6d frameAccelerationBias(const Model& model, const Data& data, int frame, ReferenceFrame ref);

/// Classical acceleration of the frame origin for a = 0 ([p_ddot; w_dot], in the frame's axes
/// for Local, in world axes otherwise). @warning forwardKinematics(q, v) first.
Vector6d frameClassicalAccelerationBias(const Model& model, const Data& data, int frame,
                                        ReferenceFrame ref);

}  // namespace corniche::model
