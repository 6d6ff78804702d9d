// Composite-rigid-body algorithm: the joint-space inertia matrix M(q).
#pragma once

#include "control/model/kinematics.hpp"

namespace corniche::model {

/// Mass matrix M(q) (nv x nv, full symmetric, rotor inertias on the diagonal): the kinetic
/// energy is 1/2 v^T M v. Runs forwardKinematics(q). Returns data.M.
const Eigen::MatrixXd& crba(const Model& model, Data& data, const ConstVectorRef& q);

/// Same, from data.X_parent_body. @warning forwardKinematics() first.
const Eigen::MatrixXd& updateCrba(const Model& model, Data& data);

}  // namespace corniche::model
