#include "control/wholebody/wholebody_controller.hpp"

#include <cmath>
#include <limits>

#include "control/model/all_terms.hpp"
#include "control/model/jacobian.hpp"
#include "control/model/kinematics.hpp"
#include "control/wholebody/generators.hpp"

namespace corniche::wholebody {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

WholeBodySizes sizes_for(const model::Model& m, const model::RobotDescription& r) {
  WholeBodySizes s;
  s.nv = m.nv;
  s.max_contacts = std::min<int>(kMaxContacts, static_cast<int>(r.contacts.size()) + 2);
  std::size_t max_vertices = 1;
  for (const auto& c : r.contacts) max_vertices = std::max(max_vertices, c.vertices.size());
  s.max_generators = kConeEdges * static_cast<int>(max_vertices);
  s.max_tasks = 2 + kMaxFrameTargets;
  s.max_dampers =
      r.collisions.self.empty() && r.collisions.environment.empty() ? 0 : kMaxCollisionRows;
  return s;
}

// Rotation vector e with exp([e]x) = R (angle in [0, pi]).
Eigen::Vector3d rotation_log(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

}  // namespace

WholeBodyController::WholeBodyController(const model::Model& model,
                                         const model::RobotDescription& robot,
                                         const ControllerConfig& config)
    : model_(model),
      robot_(robot),
      config_(config),
      data_(model),
      qp_(sizes_for(model, robot)),
      J6_(model::Matrix6Xd::Zero(6, model.nv)),
      collision_(model, robot, config.dampers),
      damping_lo_(Eigen::VectorXd::Constant(model.nj, -1.0)),
      damping_hi_(Eigen::VectorXd::Constant(model.nj, -1.0)),
      children_(model.bodies.size(), 0) {
  for (const model::Body& b : model.bodies)
    if (b.parent >= 0) ++children_[static_cast<std::size_t>(b.parent)];
}

void WholeBodyController::free_limb(int frame) {
  // From the frame's body up the tree while the chain is unbranched: a foot's leg up to the
  // pelvis, a palm's arm up to the chest (which the other arm and the head share: kept).
  int b = model_.frames[static_cast<std::size_t>(frame)].body;
  while (b > 0) {
    const model::Body& body = model_.bodies[static_cast<std::size_t>(b)];
    if (body.joint_type != model::JointType::FreeFlyer)
      qp_.input().posture_weight(body.idx_v) = 0.0;
    if (body.parent <= 0 || children_[static_cast<std::size_t>(body.parent)] > 1) break;
    b = body.parent;
  }
}

void WholeBodyController::fill_dynamics() {
  WholeBodyInput& in = qp_.input();
  in.M = data_.M;
  in.h = data_.nle;
  in.lambda_reg = config_.weights.force_regularisation;
  in.tau_reg = config_.weights.torque_regularisation;
  in.qdd_reg = config_.weights.acceleration_regularisation;
  in.contact_damping = config_.gains.contact_kd;
  in.eliminate_torques = config_.eliminate_torques;
}

void WholeBodyController::fill_contacts(const WholeBodyReference& ref) {
  WholeBodyInput& in = qp_.input();
  const int max_c = static_cast<int>(in.contacts.size());
  in.n_contacts = std::min(ref.n_contacts, max_c);
  in.has_object = ref.has_object;
  const HeldObject& o = ref.object;
  if (ref.has_object) {
    // Object dynamics in world axes at its CoM: M_o = diag(m I, R I Rᵀ), h_o = (−m g, ω × I ω).
    const Eigen::Matrix3d Iw = o.rotation * o.inertia * o.rotation.transpose();
    in.M_object.setZero();
    in.M_object.topLeftCorner<3, 3>().diagonal().setConstant(o.mass);
    in.M_object.bottomRightCorner<3, 3>() = Iw;
    in.h_object.head<3>() = -o.mass * model_.gravity;
    in.h_object.tail<3>() = o.angular_velocity.cross(Iw * o.angular_velocity);
  }
  for (int i = 0; i < in.n_contacts; ++i) {
    const ActiveContact& a = ref.contacts[static_cast<std::size_t>(i)];
    ContactInput& c = in.contacts[static_cast<std::size_t>(i)];
    const model::ContactSurface& s = robot_.contacts[static_cast<std::size_t>(a.surface)];
    model::frameJacobian(model_, data_, s.frame_id, model::ReferenceFrame::Local, c.J);
    c.Jdot_v =
        model::frameAccelerationBias(model_, data_, s.frame_id, model::ReferenceFrame::Local);
    c.twist =
        model::frameVelocity(model_, data_, s.frame_id, model::ReferenceFrame::Local).toVector();
    const int nvert = static_cast<int>(s.vertices.size());
    Eigen::Matrix<double, 2, 8> verts;
    for (int k = 0; k < nvert && k < 8; ++k)
      verts.col(k) = s.vertices[static_cast<std::size_t>(k)].head<2>();
    c.n_gen = kConeEdges * std::min(nvert, 8);
    contact_generators(verts.leftCols(std::min(nvert, 8)), a.friction, c.W.leftCols(c.n_gen));
    c.on_object = a.on_object && ref.has_object;
    c.normal_force_target = a.normal_force_target;
    c.normal_force_weight = a.normal_force_weight;
    c.force_weight = a.unload_weight;
    if (c.on_object) {
      // The object's material frame at the grasp: twist in that frame from (v_com, ω) world.
      const Eigen::Matrix3d R = o.rotation * a.X_object_contact.R;
      const Eigen::Vector3d r = o.rotation * a.X_object_contact.p;
      c.J_object.setZero();
      c.J_object.topLeftCorner<3, 3>() = R.transpose();
      c.J_object.topRightCorner<3, 3>() = -R.transpose() * model::skew(r);
      c.J_object.bottomRightCorner<3, 3>() = R.transpose();
      Vector6d vo;
      vo << o.velocity, o.angular_velocity;
      c.twist_object = c.J_object * vo;
      const Eigen::Vector3d wl = c.twist_object.tail<3>(), vl = c.twist_object.head<3>();
      c.Jdot_v_object.head<3>() =
          R.transpose() * o.angular_velocity.cross(o.angular_velocity.cross(r)) - wl.cross(vl);
      c.Jdot_v_object.tail<3>().setZero();
    }
  }
}

void WholeBodyController::fill_tasks(const Eigen::Ref<const Eigen::VectorXd>& q,
                                     const Eigen::Ref<const Eigen::VectorXd>& v,
                                     const WholeBodyReference& ref) {
  WholeBodyInput& in = qp_.input();
  const TaskWeights& w = config_.weights;
  const TaskGains& k = config_.gains;
  const int nv = model_.nv;
  for (auto& t : in.tasks) t.active = false;

  // CoM of robot (+ held object): Section IV-A tracks the CoM of the ensemble.
  TaskInput& com = in.tasks[0];
  com.active = true;
  com.rows = 3;
  com.J.setZero();
  const double mr = data_.mass;
  const double mo = ref.has_object ? ref.object.mass : 0.0;
  const double mt = mr + mo;
  com.J.topLeftCorner(3, nv) = (mr / mt) * data_.Jcom;
  Eigen::Vector3d c = data_.com, cd = data_.com_vel;
  if (ref.has_object) {
    com.J.block(0, nv, 3, 3).diagonal().setConstant(mo / mt);
    c = (mr * c + mo * ref.object.position) / mt;
    cd = (mr * cd + mo * ref.object.velocity) / mt;
  }
  const Eigen::Vector3d a_com =
      ref.com_acceleration + k.com_kd * (ref.com_velocity - cd) + k.com_kp * (ref.com - c);
  com.rhs.head<3>() = a_com - (mr / mt) * data_.com_acc_bias;
  com.weight.head<3>() << w.com_xy, w.com_xy, w.com_z;

  // Angular momentum about the CoM (x, y) and optionally L̇z (Section VI's suggestion): rows of
  // the centroidal momentum matrix, kg m²/s² as tasks::MomentumTask (see TaskWeights).
  TaskInput& mom = in.tasks[1];
  const double wxy = ref.momentum_task ? w.momentum_xy : 0.0;
  mom.active = wxy > 0.0 || w.lz_dot > 0.0;
  mom.rows = 3;
  mom.J.setZero();
  mom.J.topLeftCorner(3, nv) = data_.Ag.bottomRows<3>();
  const Eigen::Vector3d L = data_.hg.tail<3>();
  Eigen::Vector3d Ld = ref.angular_momentum_rate + k.momentum_kd * (ref.angular_momentum - L);
  Ld.z() = ref.angular_momentum_rate.z();
  mom.rhs.head<3>() = Ld - data_.dAg_v.tail<3>();
  mom.weight.head<3>() << wxy, wxy, w.lz_dot;

  // Contact targets (swing, approach, pre-grasp) in world-aligned axes at the frame origin.
  for (int i = 0; i < ref.n_targets && i < kMaxFrameTargets; ++i) {
    const FrameTarget& ft = ref.targets[static_cast<std::size_t>(i)];
    TaskInput& t = in.tasks[static_cast<std::size_t>(2 + i)];
    t.active = true;
    t.rows = 6;
    t.J.setZero();
    model::frameJacobian(model_, data_, ft.frame, model::ReferenceFrame::LocalWorldAligned, J6_);
    t.J.leftCols(nv) = J6_;
    const model::SE3& X = data_.X_world_frame[static_cast<std::size_t>(ft.frame)];
    const model::Motion vel =
        model::frameVelocity(model_, data_, ft.frame, model::ReferenceFrame::LocalWorldAligned);
    const Vector6d bias = model::frameAccelerationBias(model_, data_, ft.frame,
                                                       model::ReferenceFrame::LocalWorldAligned);
    Vector6d a;
    a.head<3>() =
        ft.acceleration + k.target_kd * (ft.velocity - vel.v) + k.target_kp * (ft.position - X.p);
    a.tail<3>() = -k.target_kd * vel.w + k.target_kp * rotation_log(ft.rotation * X.R.transpose());
    t.rhs = a - bias;
    t.weight << Eigen::Vector3d::Constant(ft.position_weight),
        Eigen::Vector3d::Constant(ft.orientation_weight);
  }

  // Posture (mc_rtc's PostureTask: the joints to the stance configuration, rad/s²) and the base
  // orientation task (the free-flyer's rotation to the stance's, own weight and gains; see
  // TaskWeights::base_orientation). The base translation is left to the CoM task.
  in.posture_weight.setZero();
  in.posture_rhs.setZero();
  if (ref.posture.size() == model_.nq && (w.posture > 0.0 || w.base_orientation > 0.0)) {
    const int nj = model_.nj;
    in.posture_rhs.tail(nj) =
        k.posture_kp * (ref.posture.tail(nj) - q.tail(nj)) - k.posture_kd * v.tail(nj);
    in.posture_weight.tail(nj).setConstant(w.posture);
    if (!k.posture_on_contact_limbs) {
      for (int i = 0; i < in.n_contacts; ++i) {
        const int surface = ref.contacts[static_cast<std::size_t>(i)].surface;
        free_limb(robot_.contacts[static_cast<std::size_t>(surface)].frame_id);
      }
      for (int i = 0; i < ref.n_targets && i < kMaxFrameTargets; ++i)
        free_limb(ref.targets[static_cast<std::size_t>(i)].frame);
    }
    const Eigen::Quaterniond qb(q(6), q(3), q(4), q(5));
    const Eigen::Quaterniond qr(ref.posture(6), ref.posture(3), ref.posture(4), ref.posture(5));
    const Eigen::Vector3d e =
        rotation_log(qb.toRotationMatrix().transpose() * qr.toRotationMatrix());
    in.posture_rhs.segment<3>(3) = k.base_kp * e - k.base_kd * v.segment<3>(3);
    in.posture_weight.segment<3>(3).setConstant(w.base_orientation);
  }
  in.object_acc_weight = ref.has_object ? w.object_com_penalty : 0.0;
}

double WholeBodyController::damper_bound(double distance, double speed, double dt,
                                         double& xi) const {
  // `speed` is the velocity towards the limit, `distance` the distance to it (< interval).
  // The gain ξ is chosen when the joint enters the interval, raised so that its current speed
  // is exactly the bound if it enters faster than the nominal damper allows (as Tasks/mc_rtc's
  // DamperJointLimitsConstr does). The bound then shrinks with the distance, which brakes the
  // joint by about ξ·speed/(interval − safety) per second, instead of asking for
  // (bound − speed)/dt in one cycle (hundreds of rad/s², beyond the torque limits: this made the
  // QP infeasible in flat_long). If the joint is later found faster than its bound by more than
  // that braking allows in a cycle (a disturbance, a measured state), ξ is raised again.
  const DamperSettings& d = config_.dampers;
  const double span = d.joint_interval - d.joint_safety;
  const double room = distance - d.joint_safety;
  // Inside the safety margin: no speed towards the limit, but a joint still moving towards it
  // is only asked not to accelerate (never jerked back in one cycle).
  if (room <= 0.0) return std::max(0.0, speed);
  if (xi < 0.0) xi = d.joint_damping;
  double bound = xi * room / span;
  if (speed > bound && (speed - bound) / dt > 2.0 * xi * speed / span) {
    xi = speed * span / room;
    bound = speed;
  }
  return bound;
}

void WholeBodyController::fill_limits(const Eigen::Ref<const Eigen::VectorXd>& q,
                                      const Eigen::Ref<const Eigen::VectorXd>& v, double dt) {
  WholeBodyInput& in = qp_.input();
  const DamperSettings& d = config_.dampers;
  in.qdd_lo.head<6>().setConstant(-kInf);
  in.qdd_hi.head<6>().setConstant(kInf);
  for (int j = 0; j < model_.nj; ++j) {
    const double qj = q(7 + j), vj = v(6 + j);
    const double vlim = d.velocity_limit_scale * model_.v_max(j);
    // Velocity limits; a joint already faster keeps its speed as the bound (it may only slow).
    double vmin = std::min(-vlim, vj), vmax = std::max(vlim, vj);
    // Velocity dampers (Kanoun et al.): within `joint_interval` of a limit, the speed towards it
    // is bounded by ξ (distance − safety) / (interval − safety); see damper_bound().
    const double dl = qj - model_.q_lower(j), du = model_.q_upper(j) - qj;
    if (std::isfinite(dl) && dl < d.joint_interval)
      vmin = std::max(vmin, -damper_bound(dl, -vj, dt, damping_lo_(j)));
    else
      damping_lo_(j) = -1.0;
    if (std::isfinite(du) && du < d.joint_interval)
      vmax = std::min(vmax, damper_bound(du, vj, dt, damping_hi_(j)));
    else
      damping_hi_(j) = -1.0;
    in.qdd_lo(6 + j) = (vmin - vj) / dt;
    in.qdd_hi(6 + j) = (vmax - vj) / dt;
    in.tau_max(j) = std::isfinite(model_.tau_max(j)) ? model_.tau_max(j) : kInf;
  }
}

void WholeBodyController::update_model(const Eigen::Ref<const Eigen::VectorXd>& q,
                                       const Eigen::Ref<const Eigen::VectorXd>& v) {
  model::computeAllTerms(model_, data_, q, v);
}

qp::Result WholeBodyController::step(const Eigen::Ref<const Eigen::VectorXd>& q,
                                     const Eigen::Ref<const Eigen::VectorXd>& v,
                                     const WholeBodyReference& ref, double dt) {
  model::computeAllTerms(model_, data_, q, v);
  fill_dynamics();
  fill_contacts(ref);
  fill_tasks(q, v, ref);
  fill_limits(q, v, dt);
  // Collision velocity dampers (collision.hpp): rows J_d q̈ ≥ b of the pairs within the interval.
  WholeBodyInput& in = qp_.input();
  in.n_dampers = std::min(collision_.update(data_, v, dt), static_cast<int>(in.dampers.size()));
  for (int k = 0; k < in.n_dampers; ++k) {
    in.dampers[static_cast<std::size_t>(k)].J = collision_.J().row(k);
    in.dampers[static_cast<std::size_t>(k)].lower = collision_.lower()(k);
  }
  return qp_.solve();
}

}  // namespace corniche::wholebody
