// RNEA in body frames: forward pass for accelerations, backward pass for forces.
#include "control/model/rnea.hpp"

#include <cassert>

namespace corniche::model {

namespace {
// Backward pass: accumulates f_body into the parents and projects on the joint axes.
void backward(const Model& model, Data& data, Eigen::VectorXd& tau) {
  for (int i = data.nb - 1; i > 0; --i) {
    const Body& b = model.bodies[i];
    const Force& f = data.f_body[i];
    tau(b.idx_v) = b.joint_type == JointType::Prismatic ? b.axis.dot(f.f) : b.axis.dot(f.n);
    data.f_body[b.parent] += data.X_parent_body[i].act(f);
  }
  tau.head<6>() = data.f_body[0].toVector();
}
}  // namespace

namespace {
const Eigen::VectorXd& rneaImpl(const Model& model, Data& data, const ConstVectorRef& q,
                                const ConstVectorRef& v, const ConstVectorRef& a,
                                const std::vector<Force>* fext) {
  forwardKinematics(model, data, q);
  // Gravity as a fictitious upward acceleration of the base.
  const SE3& X0 = data.X_world_body[0];
  data.v_body[0] = Motion::fromVector(v.head<6>());
  data.a_body[0] = Motion::fromVector(a.head<6>());
  data.a_body[0].v.noalias() -= X0.R.transpose() * model.gravity;
  for (int i = 0; i < data.nb; ++i) {
    const Body& b = model.bodies[i];
    if (i > 0) {
      const SE3& X = data.X_parent_body[i];
      const Motion vj = b.S() * v(b.idx_v);
      data.v_body[i] = X.actInv(data.v_body[b.parent]) + vj;
      data.a_body[i] =
          X.actInv(data.a_body[b.parent]) + b.S() * a(b.idx_v) + data.v_body[i].cross(vj);
    }
    data.f_body[i] =
        b.inertia * data.a_body[i] + crossForce(data.v_body[i], b.inertia * data.v_body[i]);
    if (fext) data.f_body[i] = data.f_body[i] - (*fext)[i];
  }
  backward(model, data, data.tau);
  for (int i = 1; i < data.nb; ++i)
    data.tau(model.bodies[i].idx_v) += model.bodies[i].armature * a(model.bodies[i].idx_v);
  return data.tau;
}
}  // namespace

const Eigen::VectorXd& rnea(const Model& model, Data& data, const ConstVectorRef& q,
                            const ConstVectorRef& v, const ConstVectorRef& a) {
  return rneaImpl(model, data, q, v, a, nullptr);
}

const Eigen::VectorXd& rnea(const Model& model, Data& data, const ConstVectorRef& q,
                            const ConstVectorRef& v, const ConstVectorRef& a,
                            const std::vector<Force>& fext) {
  assert(static_cast<int>(fext.size()) == data.nb);
  return rneaImpl(model, data, q, v, a, &fext);
}

const Eigen::VectorXd& updateNonLinearEffects(const Model& model, Data& data) {
  // f_i = I (a_bias - g_i) + v x* I v, g_i the gravity in body i's axes (a pure translation field).
  for (int i = 0; i < data.nb; ++i) {
    const Body& b = model.bodies[i];
    Motion a = data.a_bias_body[i];
    a.v.noalias() -= data.X_world_body[i].R.transpose() * model.gravity;
    data.f_body[i] = b.inertia * a + crossForce(data.v_body[i], b.inertia * data.v_body[i]);
  }
  backward(model, data, data.nle);
  return data.nle;
}

const Eigen::VectorXd& nonLinearEffects(const Model& model, Data& data, const ConstVectorRef& q,
                                        const ConstVectorRef& v) {
  forwardKinematics(model, data, q, v);
  return updateNonLinearEffects(model, data);
}

const Eigen::VectorXd& generalizedGravity(const Model& model, Data& data, const ConstVectorRef& q) {
  forwardKinematics(model, data, q);
  const SE3& X0 = data.X_world_body[0];
  data.a_body[0] = Motion{-(X0.R.transpose() * model.gravity), Eigen::Vector3d::Zero()};
  data.f_body[0] = model.bodies[0].inertia * data.a_body[0];
  for (int i = 1; i < data.nb; ++i) {
    data.a_body[i] = data.X_parent_body[i].actInv(data.a_body[model.bodies[i].parent]);
    data.f_body[i] = model.bodies[i].inertia * data.a_body[i];
  }
  backward(model, data, data.g);
  return data.g;
}

}  // namespace corniche::model
