// Centroidal map from world-frame composite inertias; its bias from the body momentum rates.
#include "control/model/centroidal.hpp"

#include "control/model/jacobian.hpp"

namespace corniche::model {

void updateCentroidal(const Model& model, Data& data, const ConstVectorRef* v) {
  for (int i = 0; i < data.nb; ++i)
    data.Ic_world[i] = data.X_world_body[i].act(model.bodies[i].inertia);
  for (int i = data.nb - 1; i > 0; --i) data.Ic_world[model.bodies[i].parent] += data.Ic_world[i];
  data.mass = data.Ic_world[0].m;
  data.com = data.Ic_world[0].h / data.mass;
  updateJointJacobians(model, data);
  // Column k: momentum of the subtree moved by a unit rate of dof k, moment taken about the CoM.
  auto column = [&](int body, int k) {
    const Force F = data.Ic_world[body] * Motion::fromVector(data.J.col(k));
    data.Ag.col(k).head<3>() = F.f;
    data.Ag.col(k).tail<3>() = F.n - data.com.cross(F.f);
  };
  for (int k = 0; k < 6; ++k) column(0, k);
  for (int i = 1; i < data.nb; ++i) column(i, model.bodies[i].idx_v);
  if (!v) return;
  data.hg.noalias() = data.Ag * (*v);
  // Momentum rate for a = 0: sum over bodies of I a_bias + v x* I v, taken to the world.
  Force rate = Force::Zero();
  for (int i = 0; i < data.nb; ++i) {
    const Inertia& I = model.bodies[i].inertia;
    rate += data.X_world_body[i].act(I * data.a_bias_body[i] +
                                     crossForce(data.v_body[i], I * data.v_body[i]));
  }
  // k_G = k_O - c x l, and c_dot x l = 0, so k_G_dot = k_O_dot - c x l_dot.
  data.dAg_v.head<3>() = rate.f;
  data.dAg_v.tail<3>() = rate.n - data.com.cross(rate.f);
}

const Matrix6Xd& computeCentroidalMap(const Model& model, Data& data, const ConstVectorRef& q) {
  forwardKinematics(model, data, q);
  updateCentroidal(model, data, nullptr);
  return data.Ag;
}

const Vector6d& computeCentroidalMomentumTimeVariation(const Model& model, Data& data,
                                                       const ConstVectorRef& q,
                                                       const ConstVectorRef& v) {
  forwardKinematics(model, data, q, v);
  updateCentroidal(model, data, &v);
  return data.dAg_v;
}

}  // namespace corniche::model
