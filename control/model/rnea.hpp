// Recursive Newton-Euler: inverse dynamics, bias forces and gravity.
//
// The equation of motion is  M(q) a + C(q, v) v + g(q) = tau + sum_c J_c^T f_c,
// with M from crba(), the bias h = C v + g = nonLinearEffects() and g = generalizedGravity().
#pragma once

#include "control/model/kinematics.hpp"

namespace corniche::model {

/// Inverse dynamics tau = M(q) a + C(q, v) v + g(q) (no external forces; rotor inertias
/// included as armature * a). q (nq), v (nv), a (nv). Returns data.tau (nv).
const Eigen::VectorXd& rnea(const Model& model, Data& data, const ConstVectorRef& q,
                            const ConstVectorRef& v, const ConstVectorRef& a);

/// Inverse dynamics with external forces: tau = M a + h - sum_i J_i^T fext_i, where fext (nb)
/// holds the force applied to each body, in its body frame at its origin (Local). data.tau.
const Eigen::VectorXd& rnea(const Model& model, Data& data, const ConstVectorRef& q,
                            const ConstVectorRef& v, const ConstVectorRef& a,
                            const std::vector<Force>& fext);

/// Bias forces h = C(q, v) v + g(q). Returns data.nle (nv).
const Eigen::VectorXd& nonLinearEffects(const Model& model, Data& data, const ConstVectorRef& q,
                                        const ConstVectorRef& v);

/// Gravity torques g(q). Returns data.g (nv).
const Eigen::VectorXd& generalizedGravity(const Model& model, Data& data, const ConstVectorRef& q);

/// Bias forces from the kinematics already in data (forwardKinematics(q, v) first): data.nle.
const Eigen::VectorXd& updateNonLinearEffects(const Model& model, Data& data);

}  // namespace corniche::model
