// Forward dynamics a = M^-1 (tau - h), by two independent methods.
#pragma once

#include "control/model/kinematics.hpp"

namespace corniche::model {

/// Joint accelerations for torques tau (nv; the first 6 are a wrench on the base in the base
/// frame, usually zero) by CRBA + RNEA + Cholesky. Returns data.ddq (nv).
const Eigen::VectorXd& forwardDynamics(const Model& model, Data& data, const ConstVectorRef& q,
                                       const ConstVectorRef& v, const ConstVectorRef& tau);

/// The same by Featherstone's articulated-body algorithm (O(n), a second method). data.ddq.
const Eigen::VectorXd& aba(const Model& model, Data& data, const ConstVectorRef& q,
                           const ConstVectorRef& v, const ConstVectorRef& tau);

}  // namespace corniche::model
