// Forward dynamics: Cholesky of the CRBA mass matrix, and the articulated-body algorithm.
#include "control/model/forward_dynamics.hpp"

#include <Eigen/LU>

#include "control/model/crba.hpp"
#include "control/model/rnea.hpp"

namespace corniche::model {

const Eigen::VectorXd& forwardDynamics(const Model& model, Data& data, const ConstVectorRef& q,
                                       const ConstVectorRef& v, const ConstVectorRef& tau) {
  forwardKinematics(model, data, q, v);
  updateCrba(model, data);
  updateNonLinearEffects(model, data);
  data.llt.compute(data.M);
  data.ddq = tau - data.nle;
  data.llt.solveInPlace(data.ddq);
  return data.ddq;
}

const Eigen::VectorXd& aba(const Model& model, Data& data, const ConstVectorRef& q,
                           const ConstVectorRef& v, const ConstVectorRef& tau) {
  forwardKinematics(model, data, q, v);
  // Pass 1: velocity-product accelerations and bias forces, gravity as an external force.
  for (int i = 0; i < data.nb; ++i) {
    const Body& b = model.bodies[i];
    data.IA[i] = b.inertia.matrix();
    const Motion g{data.X_world_body[i].R.transpose() * model.gravity, Eigen::Vector3d::Zero()};
    data.pA[i] =
        (crossForce(data.v_body[i], b.inertia * data.v_body[i]) - b.inertia * g).toVector();
    data.c_body[i] = i == 0 ? Motion::Zero() : data.v_body[i].cross(b.S() * v(b.idx_v));
  }
  // Pass 2: articulated inertias, leaves to root.
  for (int i = data.nb - 1; i > 0; --i) {
    const Body& b = model.bodies[i];
    const Vector6d S = b.S().toVector();
    data.U[i] = data.IA[i] * S;
    data.D[i] = S.dot(data.U[i]) + b.armature;
    data.u[i] = tau(b.idx_v) - S.dot(data.pA[i]);
    const Matrix6d Ia = data.IA[i] - data.U[i] * data.U[i].transpose() / data.D[i];
    const Vector6d pa =
        data.pA[i] + Ia * data.c_body[i].toVector() + data.U[i] * (data.u[i] / data.D[i]);
    const SE3& X = data.X_parent_body[i];
    const Matrix6d Xf = X.forceMatrix();  // child forces -> parent; its transpose maps motions back
    data.IA[b.parent].noalias() += Xf * Ia * Xf.transpose();
    data.pA[b.parent].noalias() += Xf * pa;
  }
  // Pass 3: accelerations, root to leaves.
  const Vector6d a0 = data.IA[0].ldlt().solve(tau.head<6>() - data.pA[0]);
  data.ddq.head<6>() = a0;
  data.a_body[0] = Motion::fromVector(a0);
  for (int i = 1; i < data.nb; ++i) {
    const Body& b = model.bodies[i];
    const Motion ap = data.X_parent_body[i].actInv(data.a_body[b.parent]) + data.c_body[i];
    const double qdd = (data.u[i] - data.U[i].dot(ap.toVector())) / data.D[i];
    data.ddq(b.idx_v) = qdd;
    data.a_body[i] = ap + b.S() * qdd;
  }
  return data.ddq;
}

}  // namespace corniche::model
