// Centroidal momentum: h_G = A_G(q) v = [m c_dot; k_G] (world axes, about the CoM), and the
// bias A_G_dot v, so that h_G_dot = A_G a + A_G_dot v (the paper's centroidal dynamics).
#pragma once

#include "control/model/kinematics.hpp"

namespace corniche::model {

/// Centroidal momentum matrix data.Ag (6 x nv); also data.com, data.mass, data.J.
/// Runs forwardKinematics(q).
const Matrix6Xd& computeCentroidalMap(const Model& model, Data& data, const ConstVectorRef& q);

/// data.Ag, data.hg = Ag v (6) and data.dAg_v = Ag_dot v (6). Runs forwardKinematics(q, v).
const Vector6d& computeCentroidalMomentumTimeVariation(const Model& model, Data& data,
                                                       const ConstVectorRef& q,
                                                       const ConstVectorRef& v);

/// The two above from the kinematics in data (forwardKinematics(q) or (q, v) first); with
/// `with_velocity` it also fills hg and dAg_v (needs v, given again here (nv)).
void updateCentroidal(const Model& model, Data& data, const ConstVectorRef* v);

}  // namespace corniche::model
