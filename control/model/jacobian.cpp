// Jacobians from the world twists of the joint axes.
#include "control/model/jacobian.hpp"

namespace corniche::model {

const Matrix6Xd& updateJointJacobians(const Model& model, Data& data) {
  // Base: the local twist [v; w] mapped to the world origin, column by column.
  const SE3& X0 = data.X_world_body[0];
  for (int k = 0; k < 3; ++k) {
    data.J.col(k).head<3>() = X0.R.col(k);
    data.J.col(k).tail<3>().setZero();
    data.J.col(3 + k).tail<3>() = X0.R.col(k);
    data.J.col(3 + k).head<3>() = X0.p.cross(X0.R.col(k));
  }
  for (int i = 1; i < data.nb; ++i) {
    const Body& b = model.bodies[i];
    const SE3& X = data.X_world_body[i];
    const Eigen::Vector3d a = X.R * b.axis;
    if (b.joint_type == JointType::Prismatic) {
      data.J.col(b.idx_v).head<3>() = a;
      data.J.col(b.idx_v).tail<3>().setZero();
    } else {
      data.J.col(b.idx_v).head<3>() = X.p.cross(a);
      data.J.col(b.idx_v).tail<3>() = a;
    }
  }
  return data.J;
}

const Matrix6Xd& computeJointJacobians(const Model& model, Data& data, const ConstVectorRef& q) {
  forwardKinematics(model, data, q);
  return updateJointJacobians(model, data);
}

void frameJacobian(const Model& model, const Data& data, int frame, ReferenceFrame ref,
                   Eigen::Ref<Matrix6Xd> J) {
  const Frame& f = model.frames[frame];
  const SE3 X = data.X_world_body[f.body] * f.X_body_frame;
  J.setZero();
  for (int k : model.bodies[f.body].support) {
    const auto v0 = data.J.col(k).head<3>();
    const auto w = data.J.col(k).tail<3>();
    switch (ref) {
      case ReferenceFrame::World:
        J.col(k) = data.J.col(k);
        break;
      case ReferenceFrame::LocalWorldAligned:
        J.col(k).head<3>() = v0 + w.cross(X.p);
        J.col(k).tail<3>() = w;
        break;
      case ReferenceFrame::Local:
        J.col(k).head<3>().noalias() = X.R.transpose() * (v0 + w.cross(X.p));
        J.col(k).tail<3>().noalias() = X.R.transpose() * w;
        break;
    }
  }
}

Vector6d frameAccelerationBias(const Model& model, const Data& data, int frame,
                               ReferenceFrame ref) {
  const Frame& f = model.frames[frame];
  const Motion a = f.X_body_frame.actInv(data.a_bias_body[f.body]);
  Vector6d out;
  if (ref == ReferenceFrame::Local) return a.toVector();
  const SE3 X = data.X_world_body[f.body] * f.X_body_frame;
  if (ref == ReferenceFrame::World) return X.act(a).toVector();
  const Motion v = f.X_body_frame.actInv(data.v_body[f.body]);
  out << X.R * (a.v + v.w.cross(v.v)), X.R * a.w;
  return out;
}

Vector6d frameClassicalAccelerationBias(const Model& model, const Data& data, int frame,
                                        ReferenceFrame ref) {
  const Frame& f = model.frames[frame];
  const Motion a = f.X_body_frame.actInv(data.a_bias_body[f.body]);
  const Motion v = f.X_body_frame.actInv(data.v_body[f.body]);
  Vector6d out;
  out << a.v + v.w.cross(v.v), a.w;
  if (ref == ReferenceFrame::Local) return out;
  const Eigen::Matrix3d R = data.X_world_body[f.body].R * f.X_body_frame.R;
  out.head<3>() = R * out.head<3>().eval();
  out.tail<3>() = R * out.tail<3>().eval();
  return out;
}

}  // namespace corniche::model
