#include "control/wholebody/posture.hpp"

#include <cmath>
#include <limits>

#include "control/model/center_of_mass.hpp"
#include "control/model/configuration.hpp"
#include "control/model/jacobian.hpp"
#include "control/qp/solver.hpp"
#include "control/wholebody/generators.hpp"

namespace corniche::wholebody {

namespace {

Eigen::Vector3d rotation_log(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

// Generators of one contact's wrench at the world origin (world axes): [R W_f; p × R W_f + R W_m],
// on the polygon shrunk about its centroid.
Eigen::Matrix<double, 6, Eigen::Dynamic> world_generators(const model::ContactSurface& s,
                                                          const PostureContact& c, double shrink) {
  const int nv = static_cast<int>(s.vertices.size());
  Eigen::Matrix2Xd verts(2, nv);
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (int k = 0; k < nv; ++k) centre += s.vertices[static_cast<std::size_t>(k)].head<2>() / nv;
  for (int k = 0; k < nv; ++k)
    verts.col(k) = centre + shrink * (s.vertices[static_cast<std::size_t>(k)].head<2>() - centre);
  Eigen::Matrix<double, 6, Eigen::Dynamic> W(6, kConeEdges * nv), G(6, kConeEdges * nv);
  contact_generators(verts, c.friction, W);
  const Eigen::Matrix3d& R = c.X_world_contact.R;
  G.topRows<3>() = R * W.topRows<3>();
  G.bottomRows<3>() = model::skew(c.X_world_contact.p) * G.topRows<3>() + R * W.bottomRows<3>();
  return G;
}

}  // namespace

PostureResult generate_posture(const model::RobotDescription& robot,
                               const std::vector<PostureContact>& contacts,
                               const std::vector<PostureTarget>& targets,
                               const Eigen::VectorXd& q_start, const Eigen::VectorXd& q_ref,
                               const PostureSettings& st, const Eigen::Vector3d& com_target) {
  const model::Model& m = robot.model;
  const int nv = m.nv, nj = m.nj;
  PostureResult res;
  res.q = q_start;
  model::Data d(m);

  std::vector<Eigen::Matrix<double, 6, Eigen::Dynamic>> G;
  int n_lambda = 0;
  for (const auto& c : contacts) {
    if (c.surface < 0 || c.surface >= static_cast<int>(robot.contacts.size())) {
      res.message = "posture contact with an unknown robot surface";
      return res;
    }
    if (!c.supports) continue;
    G.push_back(world_generators(robot.contacts[static_cast<std::size_t>(c.surface)], c,
                                 st.polygon_shrink));
    n_lambda += static_cast<int>(G.back().cols());
  }
  const int n_place = static_cast<int>(contacts.size());
  qp::Dimensions dims{nv + n_lambda, 6 * n_place + (n_lambda > 0 ? 6 : 0), 0};
  qp::Problem p(dims);
  qp::Settings qs;
  qs.warm_start = false;
  qp::Solver solver(dims, qs);
  model::Matrix6Xd J(6, nv);
  const double inf = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d mg = m.total_mass * m.gravity;
  Eigen::VectorXd dq(nv);

  for (int it = 0; it < st.max_iterations; ++it) {
    res.iterations = it + 1;
    model::computeJointJacobians(m, d, res.q);
    model::updateFramePlacements(m, d);
    model::updateCenterOfMass(m, d, false, true);
    p.H.setZero();
    p.g.setZero();
    p.A_eq.setZero();
    p.b_eq.setZero();
    // Contact placements as equalities, the correction capped per iteration.
    double err = 0.0;
    for (int c = 0; c < n_place; ++c) {
      const auto& pc = contacts[static_cast<std::size_t>(c)];
      const int f = robot.contacts[static_cast<std::size_t>(pc.surface)].frame_id;
      const model::SE3& X = d.X_world_frame[static_cast<std::size_t>(f)];
      model::Vector6d e = model::log6(X.inverse() * pc.X_world_contact);
      err = std::max(err, e.norm());
      const double n = e.norm();
      if (n > 0.1) e *= 0.1 / n;
      model::frameJacobian(m, d, f, model::ReferenceFrame::Local, J);
      p.A_eq.block(6 * c, 0, 6, nv) = J;
      p.b_eq.segment<6>(6 * c) = e;
    }
    // Static equilibrium with the CoM linearised: Σ G λ − [mg]x J_com Δq = −[m g; c × m g].
    if (n_lambda > 0) {
      const int r = 6 * n_place;
      int off = nv;
      for (const auto& Gc : G) {
        p.A_eq.block(r, off, 6, Gc.cols()) = Gc;
        off += static_cast<int>(Gc.cols());
      }
      p.A_eq.block(r + 3, 0, 3, nv) = -model::skew(mg) * d.Jcom;
      p.b_eq.segment<3>(r) = -mg;
      p.b_eq.segment<3>(r + 3) = -d.com.cross(mg);
    }
    // Free targets (pre-grasp hands) as weighted costs.
    for (const auto& t : targets) {
      const model::SE3& X = d.X_world_frame[static_cast<std::size_t>(t.frame)];
      model::Vector6d e = model::log6(X.inverse() * t.X_world_frame);
      err = std::max(err, e.norm());
      if (e.norm() > 0.1) e *= 0.1 / e.norm();
      model::frameJacobian(m, d, t.frame, model::ReferenceFrame::Local, J);
      const double w = st.contact_weight * t.weight;
      p.H.topLeftCorner(nv, nv).noalias() += w * J.transpose() * J;
      p.g.head(nv).noalias() -= w * J.transpose() * e;
    }
    // Posture towards the reference, base orientation, CoM target, damping, force spreading.
    p.H.diagonal().head(nv).array() += st.step_weight;
    p.H.diagonal().segment(6, nj).array() += st.posture_weight;
    p.g.segment(6, nj) -= st.posture_weight * (q_ref.tail(nj) - res.q.tail(nj));
    {
      const Eigen::Quaterniond qb(res.q(6), res.q(3), res.q(4), res.q(5));
      const Eigen::Quaterniond qr(q_ref(6), q_ref(3), q_ref(4), q_ref(5));
      const Eigen::Vector3d e =
          rotation_log(qb.toRotationMatrix().transpose() * qr.toRotationMatrix());
      p.H.diagonal().segment<3>(3).array() += st.base_orientation_weight;
      p.g.segment<3>(3) -= st.base_orientation_weight * e;
    }
    if (st.com_weight > 0.0) {
      const auto Jxy = d.Jcom.topRows<2>();
      p.H.topLeftCorner(nv, nv).noalias() += st.com_weight * Jxy.transpose() * Jxy;
      p.g.head(nv).noalias() -=
          st.com_weight * Jxy.transpose() * (com_target.head<2>() - d.com.head<2>());
    }
    p.H.diagonal().tail(n_lambda).array() += st.force_weight;
    // Bounds: step size, joint limits with margin, λ ≥ 0.
    p.lb.head(nv).setConstant(-st.max_step);
    p.ub.head(nv).setConstant(st.max_step);
    for (int j = 0; j < nj; ++j) {
      const double qj = res.q(7 + j);
      double lo = std::max(-st.max_step, m.q_lower(j) + st.joint_margin - qj);
      double hi = std::min(st.max_step, m.q_upper(j) - st.joint_margin - qj);
      if (lo > hi) lo = hi = 0.5 * (m.q_lower(j) + m.q_upper(j)) - qj;
      p.lb(6 + j) = lo;
      p.ub(6 + j) = hi;
    }
    p.lb.tail(n_lambda).setZero();
    p.ub.tail(n_lambda).setConstant(inf);

    const qp::Result r = solver.solve(p);
    if (r.status != qp::Status::Optimal) {
      res.message = std::string("posture QP failed at iteration ") + std::to_string(it) + ": " +
                    qp::to_string(r.status);
      res.contact_error = err;
      return res;
    }
    dq = solver.x().head(nv);
    model::integrate(m, res.q, dq, 1.0, res.q);
    res.contact_error = err;
    if (err < st.tolerance && dq.lpNorm<Eigen::Infinity>() < st.tolerance) break;
  }
  model::centerOfMass(m, d, res.q);
  res.com = d.com;
  // Final contact error at the returned posture.
  model::forwardKinematics(m, d, res.q);
  model::updateFramePlacements(m, d);
  double err = 0.0;
  for (const auto& pc : contacts) {
    const int f = robot.contacts[static_cast<std::size_t>(pc.surface)].frame_id;
    err = std::max(err, model::log6(d.X_world_frame[static_cast<std::size_t>(f)].inverse() *
                                    pc.X_world_contact)
                            .norm());
  }
  res.contact_error = err;
  res.ok = err < 1e-5;
  if (!res.ok) res.message = "contacts not reached (error " + std::to_string(err) + ")";
  return res;
}

}  // namespace corniche::wholebody
