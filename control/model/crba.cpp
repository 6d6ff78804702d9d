// CRBA in body frames: composite inertias leaves-to-root, then one force walk per joint.
#include "control/model/crba.hpp"

namespace corniche::model {

const Eigen::MatrixXd& updateCrba(const Model& model, Data& data) {
  for (int i = 0; i < data.nb; ++i) data.Ic[i] = model.bodies[i].inertia;
  for (int i = data.nb - 1; i > 0; --i)
    data.Ic[model.bodies[i].parent] += data.X_parent_body[i].act(data.Ic[i]);
  Eigen::MatrixXd& M = data.M;
  M.topLeftCorner<6, 6>() = data.Ic[0].matrix();
  for (int i = 1; i < data.nb; ++i) {
    const Body& b = model.bodies[i];
    const int k = b.idx_v;
    Force F = data.Ic[i] * b.S();
    M(k, k) =
        (b.joint_type == JointType::Prismatic ? b.axis.dot(F.f) : b.axis.dot(F.n)) + b.armature;
    // F is the force that a unit rate of joint k asks of each ancestor: walk it to the root.
    for (int j = i; model.bodies[j].parent >= 0;) {
      F = data.X_parent_body[j].act(F);
      j = model.bodies[j].parent;
      const Body& bj = model.bodies[j];
      if (j == 0) {
        M.block<6, 1>(0, k) << F.f, F.n;
        M.block<1, 6>(k, 0) = M.block<6, 1>(0, k).transpose();
      } else {
        const double m =
            bj.joint_type == JointType::Prismatic ? bj.axis.dot(F.f) : bj.axis.dot(F.n);
        M(bj.idx_v, k) = m;
        M(k, bj.idx_v) = m;
      }
    }
  }
  // Entries of dofs on different branches are never written: they stay at the zero set by
  // Data's constructor.
  return M;
}

const Eigen::MatrixXd& crba(const Model& model, Data& data, const ConstVectorRef& q) {
  forwardKinematics(model, data, q);
  return updateCrba(model, data);
}

}  // namespace corniche::model
