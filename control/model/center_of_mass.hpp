// Centre of mass, its Jacobian and its acceleration bias.
#pragma once

#include "control/model/kinematics.hpp"

namespace corniche::model {

/// CoM position in the world (data.com, data.mass). Runs forwardKinematics(q).
const Eigen::Vector3d& centerOfMass(const Model& model, Data& data, const ConstVectorRef& q);

/// Also the CoM velocity data.com_vel and J_com_dot v = data.com_acc_bias (the CoM
/// acceleration for a = 0). Runs forwardKinematics(q, v).
const Eigen::Vector3d& centerOfMass(const Model& model, Data& data, const ConstVectorRef& q,
                                    const ConstVectorRef& v);

/// CoM Jacobian data.Jcom (3 x nv, world axes): c_dot = Jcom v. Also data.com. Runs
/// forwardKinematics(q).
const Matrix3Xd& jacobianCenterOfMass(const Model& model, Data& data, const ConstVectorRef& q);

/// The three functions above from the kinematics in data (forwardKinematics(q, v) first):
/// com, com_vel, com_acc_bias, and Jcom when `jacobian` is true.
void updateCenterOfMass(const Model& model, Data& data, bool with_velocity, bool jacobian);

}  // namespace corniche::model
