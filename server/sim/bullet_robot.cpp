#include "server/sim/bullet_robot.hpp"

#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <LinearMath/btAabbUtil2.h>

#include <Eigen/Eigenvalues>

namespace corniche::sim {

btTransform to_bt(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d R = X.linear();
  btMatrix3x3 B(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2));
  return btTransform(B, to_bt(Eigen::Vector3d(X.translation())));
}

Eigen::Isometry3d to_eigen(const btTransform& X) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  const btMatrix3x3& B = X.getBasis();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out.linear()(r, c) = B[r][c];
  out.translation() = to_eigen(X.getOrigin());
  return out;
}

btQuaternion to_bt(const Eigen::Quaterniond& q) {
  return btQuaternion(q.x(), q.y(), q.z(), q.w());
}

namespace {

Eigen::Isometry3d iso(const model::SE3& X) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = X.R;
  out.translation() = X.p;
  return out;
}

// The COM principal frame of a body (in its body frame) and its principal moments.
// A rotor inertia (armature) I_a on the joint axis a is folded into the body's rotational
// inertia as I_a a a^T: it adds exactly I_a to the joint's mass-matrix diagonal, as in the
// model; the model has no off-diagonal rotor terms, Bullet gets small ones (documented).
void principal_frame(const model::Body& body, const RobotBuildOptions& o, Eigen::Isometry3d& X,
                     double& mass, Eigen::Vector3d& moments) {
  const model::Inertia& I = body.inertia;
  X = Eigen::Isometry3d::Identity();
  Eigen::Matrix3d I_c = I.m > 0.0 ? I.inertiaAboutCom() : Eigen::Matrix3d::Zero();
  if (body.joint_type != model::JointType::FreeFlyer &&
      body.joint_type != model::JointType::Prismatic)
    I_c += body.armature * body.axis * body.axis.transpose();
  mass = std::max(I.m, o.min_mass);
  if (I.m > 0.0) X.translation() = I.com();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(I_c);
  Eigen::Matrix3d R = eig.eigenvectors();
  if (R.determinant() < 0.0) R.col(2) = -R.col(2);
  X.linear() = R;
  moments = eig.eigenvalues().cwiseMax(o.min_inertia);
}

}  // namespace

BulletRobot::BulletRobot(const model::Model& model, ShapeStore& shapes,
                         const RobotBuildOptions& options)
    : model_(model), self_collision_(options.self_collision) {
  const int nb = static_cast<int>(model.bodies.size());
  std::vector<double> mass(nb);
  std::vector<Eigen::Vector3d> moments(nb);
  X_body_com_.resize(nb);
  for (int i = 0; i < nb; ++i)
    principal_frame(model.bodies[i], options, X_body_com_[i], mass[i], moments[i]);

  mb_ = std::make_unique<btMultiBody>(nb - 1, mass[0], to_bt(moments[0]), false, false);
  for (int b = 1; b < nb; ++b) {
    const model::Body& body = model.bodies[b];
    const int p = body.parent;
    const Eigen::Isometry3d X_Cp_J = X_body_com_[p].inverse() * iso(body.X_parent_joint);
    const Eigen::Isometry3d X_C_J = X_body_com_[b].inverse();
    const Eigen::Quaterniond rot_parent_to_this(X_C_J.linear() * X_Cp_J.linear().transpose());
    const Eigen::Vector3d axis = X_C_J.linear() * body.axis;
    const btVector3 pivot_from_parent = to_bt(Eigen::Vector3d(X_Cp_J.translation()));
    const btVector3 com_from_pivot = to_bt(Eigen::Vector3d(-X_C_J.translation()));
    if (body.joint_type == model::JointType::Prismatic)
      mb_->setupPrismatic(b - 1, mass[b], to_bt(moments[b]), p - 1, to_bt(rot_parent_to_this),
                          to_bt(axis), pivot_from_parent, com_from_pivot, true);
    else
      mb_->setupRevolute(b - 1, mass[b], to_bt(moments[b]), p - 1, to_bt(rot_parent_to_this),
                         to_bt(axis), pivot_from_parent, com_from_pivot, true);
    mb_->getLink(b - 1).m_jointDamping = body.damping;
    mb_->getLink(b - 1).m_jointFriction = body.friction;
  }
  mb_->finalizeMultiDof();
  // Physical fidelity: Bullet's defaults damp every body and clamp joint rates.
  mb_->setLinearDamping(0.0);
  mb_->setAngularDamping(0.0);
  mb_->setMaxCoordinateVelocity(1e3);
  mb_->setMaxAppliedImpulse(1e6);
  mb_->setUseGyroTerm(true);
  mb_->setCanSleep(false);
  mb_->setHasSelfCollision(options.self_collision);
  excluded_.assign(static_cast<std::size_t>(nb) * nb, 1);

  // A collider on every body (Bullet ignores motors of links without one); bodies without
  // collision geometry get a tiny sphere that collides with nothing.
  colliders_.resize(nb);
  for (int b = 0; b < nb; ++b) {
    const auto& geoms = model.bodies[b].collisions;
    auto col = std::make_unique<btMultiBodyLinkCollider>(mb_.get(), b - 1);
    if (geoms.empty()) {
      col->setCollisionShape(shapes.keep(std::make_unique<btSphereShape>(1e-3)));
    } else {
      auto compound = std::make_unique<btCompoundShape>(false, static_cast<int>(geoms.size()));
      for (const auto& g : geoms)
        compound->addChildShape(to_bt(X_body_com_[b].inverse() * iso(g.X_body_geometry)),
                                shapes.geometry(g));
      col->setCollisionShape(shapes.keep(std::move(compound)));
    }
    col->setFriction(options.link_friction);
    col->setRestitution(0.0);
    col->setUserIndex(b);
    if (b == 0)
      mb_->setBaseCollider(col.get());
    else
      mb_->getLink(b - 1).m_collider = col.get();
    colliders_[b] = std::move(col);
  }

  if (options.joint_limits) {
    std::vector<JointBound> bounds;
    for (int b = 1; b < nb; ++b) {
      const auto& l = model.bodies[b].limits;
      if (model.bodies[b].joint_type == model::JointType::Continuous) continue;
      if (!std::isfinite(l.lower) || !std::isfinite(l.upper)) continue;
      if (options.limit_rows) {
        bounds.push_back({b - 1, l.lower, l.upper});
        continue;
      }
      limits_.push_back(
          std::make_unique<btMultiBodyJointLimitConstraint>(mb_.get(), b - 1, l.lower, l.upper));
      limit_joint_.push_back(b - 1);
    }
    if (!bounds.empty()) limit_rows_ = std::make_unique<JointLimitRows>(mb_.get(), bounds);
  }
}

BulletRobot::~BulletRobot() = default;

void BulletRobot::add_to(btMultiBodyDynamicsWorld& world) {
  world.addMultiBody(mb_.get());
  const int mask = kTerrainGroup | kObjectGroup | (self_collision_ ? kRobotGroup : 0);
  for (std::size_t b = 0; b < colliders_.size(); ++b) {
    const bool real = !model_.bodies[b].collisions.empty();
    world.addCollisionObject(colliders_[b].get(), real ? kRobotGroup : 0, real ? mask : 0);
  }
  for (auto& l : limits_) world.addMultiBodyConstraint(l.get());
  limit_in_world_.assign(limits_.size(), 1);
  if (limit_rows_) world.addMultiBodyConstraint(limit_rows_.get());
}

void BulletRobot::update_limits(btMultiBodyDynamicsWorld& world, double margin) {
  for (std::size_t k = 0; k < limits_.size(); ++k) {
    const int j = limit_joint_[k];
    const auto& l = model_.bodies[j + 1].limits;
    const double q = mb_->getJointPos(j);
    const double reach = margin + std::abs(mb_->getJointVel(j)) * 0.01;
    const char near = q < l.lower + reach || q > l.upper - reach;
    if (near == limit_in_world_[k]) continue;
    if (near)
      world.addMultiBodyConstraint(limits_[k].get());
    else
      world.removeMultiBodyConstraint(limits_[k].get());
    limit_in_world_[k] = near;
  }
}

void BulletRobot::remove_from(btMultiBodyDynamicsWorld& world) {
  if (limit_rows_) world.removeMultiBodyConstraint(limit_rows_.get());
  for (std::size_t k = 0; k < limits_.size(); ++k)
    if (limit_in_world_[k]) world.removeMultiBodyConstraint(limits_[k].get());
  for (auto& c : colliders_) world.removeCollisionObject(c.get());
  world.removeMultiBody(mb_.get());
}

void BulletRobot::exclude_self_collisions(const Eigen::VectorXd& q) {
  const int nb = static_cast<int>(colliders_.size());
  excluded_.assign(static_cast<std::size_t>(nb) * nb, 0);
  auto depth_apart = [&](int a, int b) {
    // number of joints between a and b if one is an ancestor of the other within 2, else 3
    for (int k = 0, x = a; k <= 2 && x >= 0; ++k, x = model_.bodies[x].parent)
      if (x == b) return k;
    for (int k = 0, x = b; k <= 2 && x >= 0; ++k, x = model_.bodies[x].parent)
      if (x == a) return k;
    const int pa = model_.bodies[a].parent, pb = model_.bodies[b].parent;
    return (pa >= 0 && pa == pb) ? 2 : 3;  // siblings
  };
  set_state(q, Eigen::VectorXd::Zero(model_.nv));
  for (int a = 0; a < nb; ++a)
    for (int b = 0; b < nb; ++b) {
      btVector3 amin, amax, bmin, bmax;
      colliders_[a]->getCollisionShape()->getAabb(colliders_[a]->getWorldTransform(), amin, amax);
      colliders_[b]->getCollisionShape()->getAabb(colliders_[b]->getWorldTransform(), bmin, bmax);
      const btVector3 pad(0.005, 0.005, 0.005);
      const bool overlap = TestAabbAgainstAabb2(amin - pad, amax + pad, bmin - pad, bmax + pad);
      excluded_[a * nb + b] = a == b || depth_apart(a, b) <= 2 || overlap;
    }
}

int BulletRobot::body_of(const btCollisionObject* obj) const {
  const int b = obj->getUserIndex();
  if (b >= 0 && b < static_cast<int>(colliders_.size()) && colliders_[b].get() == obj) return b;
  return -1;
}

void BulletRobot::set_state(const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  // base: q = [p (3), quaternion x y z w (4)], v = [v_local (3), w_local (3)] at the origin
  const Eigen::Quaterniond quat(q[6], q[3], q[4], q[5]);
  Eigen::Isometry3d X_w_base = Eigen::Isometry3d::Identity();
  X_w_base.linear() = quat.normalized().toRotationMatrix();
  X_w_base.translation() = q.head<3>();
  const Eigen::Isometry3d X_w_com = X_w_base * X_body_com_[0];
  mb_->setBaseWorldTransform(to_bt(X_w_com));
  const Eigen::Matrix3d R = X_w_base.linear();
  const Eigen::Vector3d c = X_body_com_[0].translation();
  const Eigen::Vector3d w_local = v.segment<3>(3);
  mb_->setBaseOmega(to_bt(Eigen::Vector3d(R * w_local)));
  mb_->setBaseVel(to_bt(Eigen::Vector3d(R * (v.head<3>() + w_local.cross(c)))));
  for (int j = 0; j < model_.nj; ++j) {
    mb_->setJointPos(j, q[7 + j]);
    mb_->setJointVel(j, v[6 + j]);
  }
  mb_->forwardKinematics(scratch_q_, scratch_p_);
  mb_->updateCollisionObjectWorldTransforms(scratch_q_, scratch_p_);
}

void BulletRobot::get_state(Eigen::VectorXd& q, Eigen::VectorXd& v) const {
  const btTransform X_w_com = mb_->getBaseWorldTransform();
  const Eigen::Isometry3d X_w_base = to_eigen(X_w_com) * X_body_com_[0].inverse();
  const Eigen::Matrix3d R = X_w_base.linear();
  const Eigen::Quaterniond quat(R);
  q.head<3>() = X_w_base.translation();
  q[3] = quat.x();
  q[4] = quat.y();
  q[5] = quat.z();
  q[6] = quat.w();
  const Eigen::Vector3d w_local = R.transpose() * to_eigen(mb_->getBaseOmega());
  const Eigen::Vector3d c = X_body_com_[0].translation();
  v.head<3>() = R.transpose() * to_eigen(mb_->getBaseVel()) - w_local.cross(c);
  v.segment<3>(3) = w_local;
  for (int j = 0; j < model_.nj; ++j) {
    q[7 + j] = mb_->getJointPos(j);
    v[6 + j] = mb_->getJointVel(j);
  }
}

Eigen::Isometry3d BulletRobot::body_pose(int i) const {
  return to_eigen(colliders_[i]->getWorldTransform()) * X_body_com_[i].inverse();
}

}  // namespace corniche::sim
