#include "control/wholebody/posture.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include "control/model/center_of_mass.hpp"
#include "control/model/configuration.hpp"
#include "control/model/jacobian.hpp"
#include "control/model/rnea.hpp"
#include "control/qp/solver.hpp"
#include "control/wholebody/generators.hpp"

namespace corniche::wholebody {

namespace {

Eigen::Vector3d rotation_log(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

double yaw_of(const Eigen::Matrix3d& R) {
  return std::atan2(R(1, 0), R(0, 0));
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

bool is_foot(const model::RobotDescription& robot, const model::ContactSurface& s) {
  for (const char* role : {"left_foot", "right_foot"}) {
    const auto it = robot.end_effectors.find(role);
    if (it != robot.end_effectors.end() && it->second == s.frame) return true;
  }
  return false;
}

// The quantities every iteration needs, fixed for a call.
struct Problem {
  const model::RobotDescription& robot;
  const std::vector<PostureContact>& contacts;
  const std::vector<PostureTarget>& targets;
  const Eigen::VectorXd& q_ref;
  const PostureSettings& st;
  std::vector<Eigen::Matrix<double, 6, Eigen::Dynamic>> G;  // supporting contacts' generators
  int n_lambda = 0;
  Eigen::Matrix3d R_base_target;  // upright, the feet's yaw
  Eigen::Vector3d com_target;     // xy used
  double com_weight = 0.0;
  std::vector<bool> foot;    // per contact: a sole of the description's feet
  std::vector<int> support;  // per contact: its index in G, -1 if it carries no force
  bool torque_rows = false;  // static torque limits as inequality rows (nj)
  Eigen::VectorXd lambda;    // the generator coefficients the torque rows are linearised at
};

// Joint rows of g(q) − Σ_c J_c(q)ᵀ (G_c λ_c + load wrench_c) (nv; the base rows are the
// equilibrium residual), with the Jacobians at the world origin (spatial, world axes) that the
// origin wrenches G λ pair with. d's kinematics are recomputed at q.
void static_tau(const Problem& pb, model::Data& d, const Eigen::VectorXd& q,
                const Eigen::VectorXd& lambda, Eigen::VectorXd& tau, model::Matrix6Xd& J) {
  const model::Model& m = pb.robot.model;
  tau = model::generalizedGravity(m, d, q);
  model::computeJointJacobians(m, d, q);
  int off = 0;
  for (std::size_t c = 0; c < pb.contacts.size(); ++c) {
    const auto& pc = pb.contacts[c];
    model::Vector6d w = model::Vector6d::Zero();
    w.head<3>() = pc.load;
    w.tail<3>() = pc.X_world_contact.p.cross(pc.load);
    const int k = pb.support[c];
    if (k >= 0) {
      const auto& Gc = pb.G[static_cast<std::size_t>(k)];
      w.noalias() += Gc * lambda.segment(off, Gc.cols());
      off += static_cast<int>(Gc.cols());
    }
    if (w.isZero(0.0)) continue;
    const int f = pb.robot.contacts[static_cast<std::size_t>(pc.surface)].frame_id;
    model::frameJacobian(m, d, f, model::ReferenceFrame::World, J);
    tau.noalias() -= J.transpose() * w;
  }
}

// The torque rows at q: τ(q + Δq, λ) ≈ τ(q, λ̄) + D_q Δq + D_λ (λ − λ̄) within ±ratio τ_max,
// D_q by forward differences, D_λ = −Jᵀ G exact (τ is affine in λ).
void torque_rows(const Problem& pb, model::Data& d, const Eigen::VectorXd& q, qp::Problem& p,
                 model::Matrix6Xd& J) {
  const model::Model& m = pb.robot.model;
  const int nv = m.nv, nj = m.nj;
  Eigen::VectorXd tau0(nv), tau1(nv), qe(m.nq), e = Eigen::VectorXd::Zero(nv);
  static_tau(pb, d, q, pb.lambda, tau0, J);
  constexpr double h = 1e-6;
  for (int k = 0; k < nv; ++k) {
    e.setZero();
    e(k) = h;
    model::integrate(m, q, e, 1.0, qe);
    static_tau(pb, d, qe, pb.lambda, tau1, J);
    p.A.col(k) = (tau1.tail(nj) - tau0.tail(nj)) / h;
  }
  // D_λ: the torque of each generator alone (τ at λ = e_i minus τ at λ = 0, exact).
  model::computeJointJacobians(m, d, q);
  int off = nv;
  for (std::size_t c = 0; c < pb.contacts.size(); ++c) {
    const int k = pb.support[c];
    if (k < 0) continue;
    const auto& Gc = pb.G[static_cast<std::size_t>(k)];
    const int f = pb.robot.contacts[static_cast<std::size_t>(pb.contacts[c].surface)].frame_id;
    model::frameJacobian(m, d, f, model::ReferenceFrame::World, J);
    p.A.block(0, off, nj, Gc.cols()) = -(J.transpose() * Gc).bottomRows(nj);
    off += static_cast<int>(Gc.cols());
  }
  // Rows in (Δq, λ): τ0 − D_λ λ̄ + D_q Δq + D_λ λ.
  const Eigen::VectorXd c0 = tau0.tail(nj) - p.A.rightCols(pb.n_lambda) * pb.lambda;
  const Eigen::VectorXd lim = pb.st.torque_ratio * m.tau_max;
  p.l = -lim - c0;
  p.u = lim - c0;
}

// One sequential-QP iteration at q: fills the QP (contacts soft when `exact` is false, else as
// equalities), returns the largest contact/target pose error at q.
double build(const Problem& pb, model::Data& d, const Eigen::VectorXd& q, bool exact,
             qp::Problem& p, model::Matrix6Xd& J) {
  const model::Model& m = pb.robot.model;
  const int nv = m.nv, nj = m.nj;
  const int n_place = static_cast<int>(pb.contacts.size());
  const PostureSettings& st = pb.st;
  model::computeJointJacobians(m, d, q);
  model::updateFramePlacements(m, d);
  model::updateCenterOfMass(m, d, false, true);
  p.H.setZero();
  p.g.setZero();
  p.A_eq.setZero();
  p.b_eq.setZero();
  double err = 0.0;
  // Contact placements, the correction capped per iteration (the linearisation's trust region).
  for (int c = 0; c < n_place; ++c) {
    const auto& pc = pb.contacts[static_cast<std::size_t>(c)];
    const int f = pb.robot.contacts[static_cast<std::size_t>(pc.surface)].frame_id;
    const model::SE3& X = d.X_world_frame[static_cast<std::size_t>(f)];
    model::Vector6d e = model::log6(X.inverse() * pc.X_world_contact);
    const double n = e.norm();
    err = std::max(err, n);
    if (n > 0.1) e *= 0.1 / n;
    model::frameJacobian(m, d, f, model::ReferenceFrame::Local, J);
    if (exact) {
      p.A_eq.block(6 * c, 0, 6, nv) = J;
      p.b_eq.segment<6>(6 * c) = e;
    } else {
      // Feet first: an unreachable hand must not drag the feet off their targets (the closest
      // reach is then reported with the feet in place).
      const double w = st.contact_weight * (pb.foot[static_cast<std::size_t>(c)] ? 100.0 : 1.0);
      p.H.topLeftCorner(nv, nv).noalias() += w * J.transpose() * J;
      p.g.head(nv).noalias() -= w * J.transpose() * e;
    }
  }
  // Static equilibrium with the CoM linearised: Σ G λ − [mg]x J_com Δq = −[m g; c × m g].
  if (pb.n_lambda > 0) {
    const int r = exact ? 6 * n_place : 0;
    const Eigen::Vector3d mg = m.total_mass * m.gravity;
    int off = nv;
    for (const auto& Gc : pb.G) {
      p.A_eq.block(r, off, 6, Gc.cols()) = Gc;
      off += static_cast<int>(Gc.cols());
    }
    p.A_eq.block(r + 3, 0, 3, nv) = -model::skew(mg) * d.Jcom;
    p.b_eq.segment<3>(r) = -mg;
    p.b_eq.segment<3>(r + 3) = -d.com.cross(mg);
    for (const auto& pc : pb.contacts) {
      p.b_eq.segment<3>(r) -= pc.load;
      p.b_eq.segment<3>(r + 3) -= pc.X_world_contact.p.cross(pc.load);
    }
  }
  // Free targets (pre-grasp hands) as weighted costs.
  for (const auto& t : pb.targets) {
    const model::SE3& X = d.X_world_frame[static_cast<std::size_t>(t.frame)];
    // Soft: its error is not in the returned one, which decides convergence and the step size
    // (a target the contacts and equilibrium keep it from kept the exact phase from converging).
    model::Vector6d e = model::log6(X.inverse() * t.X_world_frame);
    if (e.norm() > 0.1) e *= 0.1 / e.norm();
    model::frameJacobian(m, d, t.frame, model::ReferenceFrame::Local, J);
    const double w = st.contact_weight * t.weight;
    p.H.topLeftCorner(nv, nv).noalias() += w * J.transpose() * J;
    p.g.head(nv).noalias() -= w * J.transpose() * e;
  }
  // Posture towards the reference, base orientation, CoM, damping, force spreading.
  p.H.diagonal().head(nv).array() += st.step_weight;
  p.H.diagonal().segment(6, nj).array() += st.posture_weight;
  p.g.segment(6, nj) -= st.posture_weight * (pb.q_ref.tail(nj) - q.tail(nj));
  {
    const Eigen::Quaterniond qb(q(6), q(3), q(4), q(5));
    const Eigen::Vector3d e = rotation_log(qb.toRotationMatrix().transpose() * pb.R_base_target);
    p.H.diagonal().segment<3>(3).array() += st.base_orientation_weight;
    p.g.segment<3>(3) -= st.base_orientation_weight * e;
  }
  if (pb.com_weight > 0.0) {
    const auto Jxy = d.Jcom.topRows<2>();
    p.H.topLeftCorner(nv, nv).noalias() += pb.com_weight * Jxy.transpose() * Jxy;
    p.g.head(nv).noalias() -=
        pb.com_weight * Jxy.transpose() * (pb.com_target.head<2>() - d.com.head<2>());
  }
  p.H.diagonal().tail(pb.n_lambda).array() += st.force_weight;
  // Bounds: step size, joint limits with margin, λ ≥ 0.
  p.lb.head(nv).setConstant(-st.max_step);
  p.ub.head(nv).setConstant(st.max_step);
  for (int j = 0; j < nj; ++j) {
    const double qj = q(7 + j);
    double lo = std::max(-st.max_step, m.q_lower(j) + st.joint_margin - qj);
    double hi = std::min(st.max_step, m.q_upper(j) - st.joint_margin - qj);
    if (lo > hi) lo = hi = 0.5 * (m.q_lower(j) + m.q_upper(j)) - qj;
    p.lb(6 + j) = lo;
    p.ub(6 + j) = hi;
  }
  p.lb.tail(pb.n_lambda).setZero();
  p.ub.tail(pb.n_lambda).setConstant(std::numeric_limits<double>::infinity());
  if (pb.torque_rows) torque_rows(pb, d, q, p, J);
  return err;
}

// Residual of every contact at q (forward kinematics); returns the index of the worst.
int residuals(const Problem& pb, model::Data& d, const Eigen::VectorXd& q,
              std::vector<ContactResidual>& out, double& worst) {
  const model::Model& m = pb.robot.model;
  model::forwardKinematics(m, d, q);
  model::updateFramePlacements(m, d);
  out.assign(pb.contacts.size(), {});
  int w = -1;
  worst = 0.0;
  for (std::size_t c = 0; c < pb.contacts.size(); ++c) {
    const auto& pc = pb.contacts[c];
    const int f = pb.robot.contacts[static_cast<std::size_t>(pc.surface)].frame_id;
    const model::SE3& X = d.X_world_frame[static_cast<std::size_t>(f)];
    out[c].position = (X.p - pc.X_world_contact.p).norm();
    out[c].orientation = Eigen::AngleAxisd(X.R.transpose() * pc.X_world_contact.R).angle();
    const double e = model::log6(X.inverse() * pc.X_world_contact).norm();
    if (e > worst) worst = e, w = static_cast<int>(c);
  }
  return w;
}

std::string describe(const Problem& pb, int c, const ContactResidual& r, const char* what) {
  char buf[256];
  const auto& pc = pb.contacts[static_cast<std::size_t>(c)];
  std::snprintf(buf, sizeof buf,
                "contact %d (%s at [%.3f, %.3f, %.3f]) %s: closest reach %.3f m, %.3f rad off", c,
                pb.robot.contacts[static_cast<std::size_t>(pc.surface)].name.c_str(),
                pc.X_world_contact.p.x(), pc.X_world_contact.p.y(), pc.X_world_contact.p.z(), what,
                r.position, r.orientation);
  return buf;
}

}  // namespace

PostureResult generate_posture(const model::RobotDescription& robot,
                               const std::vector<PostureContact>& contacts,
                               const std::vector<PostureTarget>& targets,
                               const Eigen::VectorXd& q_start, const Eigen::VectorXd& q_ref,
                               const PostureSettings& st, const Eigen::Vector3d& com_target) {
  const model::Model& m = robot.model;
  const int nv = m.nv;
  PostureResult res;
  res.q = q_start;
  model::Data d(m);

  Problem pb{robot,      contacts,      targets, q_ref, st,    {}, 0, Eigen::Matrix3d::Identity(),
             com_target, st.com_weight, {},      {},    false, {}};
  double sin_yaw = 0.0, cos_yaw = 0.0;
  Eigen::Vector3d feet_centre = Eigen::Vector3d::Zero(), all_centre = Eigen::Vector3d::Zero();
  int n_feet = 0, n_support = 0;
  for (const auto& c : contacts) {
    if (c.surface < 0 || c.surface >= static_cast<int>(robot.contacts.size())) {
      res.message = "posture contact with an unknown robot surface";
      return res;
    }
    const auto& s = robot.contacts[static_cast<std::size_t>(c.surface)];
    pb.foot.push_back(is_foot(robot, s));
    pb.support.push_back(c.supports ? static_cast<int>(pb.G.size()) : -1);
    if (!c.supports) continue;
    pb.G.push_back(world_generators(s, c, st.polygon_shrink));
    pb.n_lambda += static_cast<int>(pb.G.back().cols());
    all_centre += c.X_world_contact.p;
    ++n_support;
    if (pb.foot.back()) {
      const double yaw = yaw_of(c.X_world_contact.R);
      sin_yaw += std::sin(yaw);
      cos_yaw += std::cos(yaw);
      feet_centre += c.X_world_contact.p;
      ++n_feet;
    }
  }
  // Upright pelvis facing the feet's mean heading (the reference's roll and pitch kept).
  {
    const Eigen::Quaterniond qr(q_ref(6), q_ref(3), q_ref(4), q_ref(5));
    const Eigen::Matrix3d R_ref = qr.toRotationMatrix();
    const double yaw = n_feet > 0 ? std::atan2(sin_yaw, cos_yaw) : yaw_of(R_ref);
    pb.R_base_target =
        Eigen::AngleAxisd(yaw - yaw_of(R_ref), Eigen::Vector3d::UnitZ()).toRotationMatrix() * R_ref;
  }
  if (pb.com_weight <= 0.0 && n_support > 0) {
    pb.com_weight = st.support_centre_weight;
    pb.com_target = n_feet > 0 ? Eigen::Vector3d(feet_centre / n_feet)
                               : Eigen::Vector3d(all_centre / n_support);
  }

  const int n_place = static_cast<int>(contacts.size());
  const int n_eq_static = pb.n_lambda > 0 ? 6 : 0;
  qp::Settings qs;
  qs.warm_start = false;
  model::Matrix6Xd J(6, nv);
  Eigen::VectorXd dq(nv);

  // Phase 1: reach (soft contacts).
  {
    const qp::Dimensions dims{nv + pb.n_lambda, n_eq_static, 0};
    qp::Problem p(dims);
    qp::Solver solver(dims, qs);
    for (int it = 0; it < st.reach_iterations; ++it) {
      ++res.iterations;
      build(pb, d, res.q, false, p, J);
      const qp::Result r = solver.solve(p);
      if (r.status != qp::Status::Optimal) {
        res.message = std::string("posture QP (reach phase) failed at iteration ") +
                      std::to_string(it) + ": " + qp::to_string(r.status) +
                      " (the CoM cannot be brought over the support)";
        model::centerOfMass(m, d, res.q);
        res.com = d.com;
        return res;
      }
      dq = solver.x().head(nv);
      model::integrate(m, res.q, dq, 1.0, res.q);
      if (dq.lpNorm<Eigen::Infinity>() < 1e-6) break;
    }
  }
  double worst = 0.0;
  residuals(pb, d, res.q, res.residuals, worst);
  const Eigen::VectorXd q_reach = res.q;
  const std::vector<ContactResidual> reach_residuals = res.residuals;
  const double reach_worst = worst;

  // Phase 2: exact (contacts as equalities); with the static torque rows when needed. Returns
  // the generator coefficients of the last solve ("" message when every QP solved).
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(pb.n_lambda);
  auto exact_phase = [&](Eigen::VectorXd& q, std::string& message) {
    const int n_ineq = pb.torque_rows ? m.nj : 0;
    const qp::Dimensions dims{nv + pb.n_lambda, 6 * n_place + n_eq_static, n_ineq};
    qp::Problem p(dims);
    qp::Solver solver(dims, qs);
    double alpha = 1.0, prev_err = std::numeric_limits<double>::infinity();
    for (int it = 0; it < st.max_iterations; ++it) {
      ++res.iterations;
      pb.lambda = lambda;
      const double err = build(pb, d, q, true, p, J);
      const qp::Result r = solver.solve(p);
      if (r.status != qp::Status::Optimal) {
        message = std::string("posture QP (exact phase) failed at iteration ") +
                  std::to_string(it) + ": " + qp::to_string(r.status);
        break;
      }
      // Full steps can cycle between two linearisations (seen with one support and both hands
      // placed): shrink the step while the error does not decrease, grow it back when it does.
      if (it > 0)
        alpha = err < 0.9 * prev_err ? std::min(1.0, 2.0 * alpha) : std::max(0.05, 0.5 * alpha);
      prev_err = err;
      dq = solver.x().head(nv);
      lambda = solver.x().tail(pb.n_lambda);
      model::integrate(m, q, dq, alpha, q);
      if (err < st.tolerance && dq.lpNorm<Eigen::Infinity>() < st.tolerance) break;
    }
  };
  // The static torques' share of τ_max at q with the coefficients λ.
  const bool limited =
      m.tau_max.size() == m.nj && (m.tau_max.array() > 0.0).all() && m.tau_max.allFinite();
  auto torque_share = [&](const Eigen::VectorXd& q, const Eigen::VectorXd& lam) {
    if (!limited) return 0.0;
    Eigen::VectorXd tau(nv);
    static_tau(pb, d, q, lam, tau, J);
    return (tau.tail(m.nj).cwiseAbs().array() / m.tau_max.array()).maxCoeff();
  };
  exact_phase(res.q, res.message);
  res.torque_ratio = torque_share(res.q, lambda);
  if (res.message.empty() && st.torque_ratio > 0.0 && res.torque_ratio > st.torque_ratio) {
    // Over the limits: again from there with the torque rows; kept if it converges within them.
    pb.torque_rows = true;
    Eigen::VectorXd q = res.q;
    const Eigen::VectorXd lambda_free = lambda;
    std::string why;
    exact_phase(q, why);
    double w2 = 0.0;
    std::vector<ContactResidual> r2;
    residuals(pb, d, q, r2, w2);
    const double share = torque_share(q, lambda);
    if (why.empty() && w2 < 1e-5 && share <= st.torque_ratio + 1e-3) {
      res.q = q;
      res.torque_ratio = share;
      res.torque_limited = true;
    } else {
      lambda = lambda_free;
    }
    pb.torque_rows = false;
  }
  res.worst_contact = residuals(pb, d, res.q, res.residuals, worst);
  res.contact_error = worst;
  res.ok = worst < 1e-5 && res.message.empty();
  if (res.ok) {
    res.worst_contact = -1;
  } else if (reach_worst > st.reach_tolerance || res.worst_contact < 0) {
    // The reach phase's posture is the closest placement found: report it, naming the contact.
    const std::string why = res.message;
    res.q = q_reach;
    res.residuals = reach_residuals;
    res.worst_contact = residuals(pb, d, res.q, res.residuals, worst);
    res.contact_error = worst;
    res.message =
        res.worst_contact < 0
            ? "posture not found" + (why.empty() ? "" : " (" + why + ")")
            : describe(pb, res.worst_contact,
                       res.residuals[static_cast<std::size_t>(res.worst_contact)], "unreachable") +
                  (why.empty() ? "" : " (" + why + ")");
  } else {
    // Reachable, but the exact phase did not converge (stuck against the equilibrium or limits).
    const std::string why = res.message;
    res.message =
        describe(pb, res.worst_contact, res.residuals[static_cast<std::size_t>(res.worst_contact)],
                 "not met exactly") +
        (why.empty() ? "" : " (" + why + ")");
  }
  model::centerOfMass(m, d, res.q);
  res.com = d.com;
  return res;
}

Eigen::VectorXd static_torques(const model::RobotDescription& robot, const Eigen::VectorXd& q,
                               const std::vector<PostureContact>& contacts,
                               const std::vector<Eigen::Matrix<double, 6, 1>>& wrenches) {
  const model::Model& m = robot.model;
  model::Data d(m);
  Eigen::VectorXd tau = model::generalizedGravity(m, d, q);
  model::computeJointJacobians(m, d, q);
  model::Matrix6Xd J(6, m.nv);
  for (std::size_t c = 0; c < contacts.size(); ++c) {
    const auto& pc = contacts[c];
    model::Vector6d w = model::Vector6d::Zero();
    if (c < wrenches.size()) w = wrenches[c];
    w.head<3>() += pc.load;
    // At the world origin: the moment about the target point carried over.
    w.tail<3>() += pc.X_world_contact.p.cross(w.head<3>());
    const int f = robot.contacts[static_cast<std::size_t>(pc.surface)].frame_id;
    model::frameJacobian(m, d, f, model::ReferenceFrame::World, J);
    tau.noalias() -= J.transpose() * w;
  }
  return tau.tail(m.nj);
}

}  // namespace corniche::wholebody
