// CoM: mass-weighted body CoMs; Jacobian from subtree masses and first moments.
#include "control/model/center_of_mass.hpp"

namespace corniche::model {

void updateCenterOfMass(const Model& model, Data& data, bool with_velocity, bool jacobian) {
  Eigen::Vector3d moment = Eigen::Vector3d::Zero(), vel = Eigen::Vector3d::Zero(),
                  acc = Eigen::Vector3d::Zero();
  for (int i = data.nb - 1; i >= 0; --i) {
    const Body& b = model.bodies[i];
    const SE3& X = data.X_world_body[i];
    const Eigen::Vector3d h_w = X.R * b.inertia.h + b.inertia.m * X.p;  // m c in the world
    data.subtree_mass[i] = b.inertia.m;
    data.subtree_moment[i] = h_w;
    if (with_velocity && b.inertia.m > 0.0) {
      // Velocity and a = 0 acceleration of the body CoM, classical, from the body twist.
      const Eigen::Vector3d c = b.inertia.com();
      const Motion& t = data.v_body[i];
      const Motion& a = data.a_bias_body[i];
      const Eigen::Vector3d vc = t.v + t.w.cross(c);
      vel += b.inertia.m * (X.R * vc);
      acc += b.inertia.m * (X.R * (a.v + a.w.cross(c) + t.w.cross(vc)));
    }
  }
  for (int i = data.nb - 1; i > 0; --i) {
    const int p = model.bodies[i].parent;
    data.subtree_mass[p] += data.subtree_mass[i];
    data.subtree_moment[p] += data.subtree_moment[i];
  }
  moment = data.subtree_moment[0];
  data.mass = data.subtree_mass[0];
  data.com = moment / data.mass;
  if (with_velocity) {
    data.com_vel = vel / data.mass;
    data.com_acc_bias = acc / data.mass;
  }
  if (!jacobian) return;
  // Column k: (m_sub v0 + w x sum(m c)) / m for dof k's world twist (v0, w) at the origin.
  const SE3& X0 = data.X_world_body[0];
  for (int k = 0; k < 3; ++k) {
    data.Jcom.col(k) = X0.R.col(k);
    data.Jcom.col(3 + k) = X0.R.col(k).cross(data.com - X0.p);
  }
  for (int i = 1; i < data.nb; ++i) {
    const Body& b = model.bodies[i];
    const SE3& X = data.X_world_body[i];
    const Eigen::Vector3d a = X.R * b.axis;
    const double r = data.subtree_mass[i] / data.mass;
    if (b.joint_type == JointType::Prismatic)
      data.Jcom.col(b.idx_v) = r * a;
    else
      data.Jcom.col(b.idx_v) = a.cross(data.subtree_moment[i] / data.mass - r * X.p);
  }
}

const Eigen::Vector3d& centerOfMass(const Model& model, Data& data, const ConstVectorRef& q) {
  forwardKinematics(model, data, q);
  updateCenterOfMass(model, data, false, false);
  return data.com;
}

const Eigen::Vector3d& centerOfMass(const Model& model, Data& data, const ConstVectorRef& q,
                                    const ConstVectorRef& v) {
  forwardKinematics(model, data, q, v);
  updateCenterOfMass(model, data, true, false);
  return data.com;
}

const Matrix3Xd& jacobianCenterOfMass(const Model& model, Data& data, const ConstVectorRef& q) {
  forwardKinematics(model, data, q);
  updateCenterOfMass(model, data, false, true);
  return data.Jcom;
}

}  // namespace corniche::model
