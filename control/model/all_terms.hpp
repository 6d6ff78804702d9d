// Everything one whole-body control cycle needs, in one pass over the tree.
#pragma once

#include "control/model/kinematics.hpp"

namespace corniche::model {

/// Runs forwardKinematics(q, v) once and fills: X_world_frame, J (joint Jacobians), M (crba),
/// nle (bias forces), com, com_vel, com_acc_bias, Jcom, Ag, hg, dAg_v. Frame Jacobians and
/// frame acceleration biases can then be read with frameJacobian() / frameAccelerationBias().
/// Ic_world and subtree_mass/subtree_moment are not filled (they are not needed).
void computeAllTerms(const Model& model, Data& data, const ConstVectorRef& q,
                     const ConstVectorRef& v);

}  // namespace corniche::model
