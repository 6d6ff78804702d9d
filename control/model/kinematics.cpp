// Forward kinematics passes (root to leaves).
#include "control/model/kinematics.hpp"

#include <cassert>

namespace corniche::model {

namespace {
SE3 basePlacement(const ConstVectorRef& q) {
  SE3 X;
  X.p = q.head<3>();
  // Normalised here so that a slightly drifted quaternion still gives a rotation.
  X.R = Eigen::Quaterniond(q(6), q(3), q(4), q(5)).normalized().toRotationMatrix();
  return X;
}
}  // namespace

void forwardKinematics(const Model& model, Data& data, const ConstVectorRef& q) {
  assert(q.size() == model.nq && data.nb == static_cast<int>(model.bodies.size()));
  data.X_parent_body[0] = basePlacement(q);
  data.X_world_body[0] = data.X_parent_body[0];
  for (int i = 1; i < data.nb; ++i) {
    const Body& b = model.bodies[i];
    data.X_parent_body[i] = jointPlacement(b, q(b.idx_q));
    data.X_world_body[i] = data.X_world_body[b.parent] * data.X_parent_body[i];
  }
}

void forwardKinematics(const Model& model, Data& data, const ConstVectorRef& q,
                       const ConstVectorRef& v) {
  assert(v.size() == model.nv);
  forwardKinematics(model, data, q);
  data.v_body[0] = Motion::fromVector(v.head<6>());
  data.a_bias_body[0] = Motion::Zero();
  for (int i = 1; i < data.nb; ++i) {
    const Body& b = model.bodies[i];
    const Motion vj = b.S() * v(b.idx_v);
    data.v_body[i] = data.X_parent_body[i].actInv(data.v_body[b.parent]) + vj;
    data.a_bias_body[i] =
        data.X_parent_body[i].actInv(data.a_bias_body[b.parent]) + data.v_body[i].cross(vj);
  }
}

void forwardKinematics(const Model& model, Data& data, const ConstVectorRef& q,
                       const ConstVectorRef& v, const ConstVectorRef& a) {
  assert(a.size() == model.nv);
  forwardKinematics(model, data, q, v);
  data.a_body[0] = Motion::fromVector(a.head<6>());
  for (int i = 1; i < data.nb; ++i) {
    const Body& b = model.bodies[i];
    data.a_body[i] = data.X_parent_body[i].actInv(data.a_body[b.parent]) + b.S() * a(b.idx_v) +
                     data.v_body[i].cross(b.S() * v(b.idx_v));
  }
}

void updateFramePlacements(const Model& model, Data& data) {
  for (int f = 0; f < data.nf; ++f)
    data.X_world_frame[f] = data.X_world_body[model.frames[f].body] * model.frames[f].X_body_frame;
}

SE3 framePlacement(const Model& model, const Data& data, int frame) {
  const Frame& f = model.frames[frame];
  return data.X_world_body[f.body] * f.X_body_frame;
}

namespace {
Motion express(const Model& model, const Data& data, int frame, ReferenceFrame ref,
               const Motion& m_body) {
  const Frame& f = model.frames[frame];
  const Motion local = f.X_body_frame.actInv(m_body);
  if (ref == ReferenceFrame::Local) return local;
  const SE3 X = data.X_world_body[f.body] * f.X_body_frame;
  if (ref == ReferenceFrame::World) return X.act(local);
  return Motion{X.R * local.v, X.R * local.w};
}
}  // namespace

Motion frameVelocity(const Model& model, const Data& data, int frame, ReferenceFrame ref) {
  return express(model, data, frame, ref, data.v_body[model.frames[frame].body]);
}

Motion frameAcceleration(const Model& model, const Data& data, int frame, ReferenceFrame ref) {
  const int b = model.frames[frame].body;
  const Motion local = model.frames[frame].X_body_frame.actInv(data.a_body[b]);
  if (ref != ReferenceFrame::LocalWorldAligned)
    return express(model, data, frame, ref, data.a_body[b]);
  // d/dt [R v_local; R w_local] = R [a_v + w x v; a_w]: the classical linear acceleration.
  const Motion vel = model.frames[frame].X_body_frame.actInv(data.v_body[b]);
  const SE3 X = data.X_world_body[b] * model.frames[frame].X_body_frame;
  return Motion{X.R * (local.v + vel.w.cross(vel.v)), X.R * local.w};
}

}  // namespace corniche::model
