// Contact rows as btMultiBodyConstraintSolver builds them (same order, pairing, right-hand
// sides, limits and warm start), with the multibody side's Jacobian and unit response taken
// from a per-link six-column basis when the link has several contact points.
#include "server/sim/contact_solver.hpp"

#include "server/sim/joint_limits.hpp"

#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>
#include <BulletDynamics/Dynamics/btRigidBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <algorithm>

namespace corniche::sim {
namespace {

btMultiBody* multibody_of(const btCollisionObject* obj, int& link) {
  const btMultiBodyLinkCollider* c = btMultiBodyLinkCollider::upcast(obj);
  if (c == nullptr) return nullptr;
  link = c->m_link;
  return c->m_multiBody;
}

btVector3 link_origin(const btMultiBody& mb, int link) {
  return link < 0 ? mb.getBasePos() : mb.getLink(link).m_cachedWorldTransform.getOrigin();
}

}  // namespace

bool RobotContactSolver::handled_here(const btPersistentManifold& m) const {
  int la = -1, lb = -1;
  const btMultiBody* a = multibody_of(m.getBody0(), la);
  const btMultiBody* b = multibody_of(m.getBody1(), lb);
  if ((a != nullptr) == (b != nullptr)) return false;  // none, or two multibody sides
  if ((a != nullptr ? a : b) != robot_) return false;
  const int aniso = btCollisionObject::CF_ANISOTROPIC_FRICTION |
                    btCollisionObject::CF_ANISOTROPIC_ROLLING_FRICTION;
  if (m.getBody0()->hasAnisotropicFriction(aniso) || m.getBody1()->hasAnisotropicFriction(aniso))
    return false;
  for (int j = 0; j < m.getNumContacts(); ++j) {
    const btManifoldPoint& cp = m.getContactPoint(j);
    if (cp.m_combinedRollingFriction > 0 || cp.m_combinedSpinningFriction > 0) return false;
  }
  return true;
}

void RobotContactSolver::count_points(btPersistentManifold** manifolds, int count) {
  // the robot: the first multibody met on a one-sided manifold (our worlds hold one)
  for (int i = 0; i < count && robot_ == nullptr; ++i) {
    int la = -1, lb = -1;
    btMultiBody* a = multibody_of(manifolds[i]->getBody0(), la);
    btMultiBody* b = multibody_of(manifolds[i]->getBody1(), lb);
    if ((a != nullptr) != (b != nullptr)) robot_ = a != nullptr ? a : b;
  }
  if (robot_ == nullptr) return;
  const std::size_t bodies = static_cast<std::size_t>(robot_->getNumLinks()) + 1;
  const std::size_t n = static_cast<std::size_t>(robot_->getNumDofs()) + 6;
  if (points_.size() != bodies) {  // first step only
    points_.assign(bodies, 0);
    basis_stamp_.assign(bodies, -1);
    basis_.assign(bodies * 12 * n, 0.0);
  }
  std::fill(points_.begin(), points_.end(), 0);
  for (int i = 0; i < count; ++i) {
    const btPersistentManifold& m = *manifolds[i];
    if (!handled_here(m)) continue;
    int la = -1, lb = -1;
    const bool on_a = multibody_of(m.getBody0(), la) != nullptr;
    multibody_of(m.getBody1(), lb);
    const int link = on_a ? la : lb;
    for (int j = 0; j < m.getNumContacts(); ++j)
      if (m.getContactPoint(j).getDistance() <= m.getContactProcessingThreshold())
        ++points_[link + 1];
  }
}

const btScalar* RobotContactSolver::basis(btMultiBody& mb, int link) {
  const int n = mb.getNumDofs() + 6;
  btScalar* B = &basis_[static_cast<std::size_t>(link + 1) * 12 * n];
  if (basis_stamp_[link + 1] == stamp_) return B;
  basis_stamp_[link + 1] = stamp_;
  ++basis_links_;
  const btVector3 o = link_origin(mb, link);
  if (&mb == robot_ && ensure_inertia(mb)) {
    // J and M^-1 J^T of the six directions from the step's factor, in one pass
    inertia_.link_jacobian(mb, link, o, B);
    std::copy(B, B + 6 * n, B + 6 * n);
    inertia_.solve_columns(B + 6 * n, 6);
    solves_ += 6;
    return B;
  }
  const btVector3 zero(0, 0, 0);
  for (int i = 0; i < 3; ++i) {
    btVector3 e(0, 0, 0);
    e[i] = 1.0;
    // linear velocity of the link origin along e, then angular velocity about e
    mb.fillConstraintJacobianMultiDof(link, o, zero, e, B + i * n, m_data.scratch_r,
                                      m_data.scratch_v, m_data.scratch_m);
    mb.fillConstraintJacobianMultiDof(link, o, e, zero, B + (3 + i) * n, m_data.scratch_r,
                                      m_data.scratch_v, m_data.scratch_m);
  }
  for (int k = 0; k < 6; ++k) response(mb, B + k * n, B + (6 + k) * n);
  return B;
}

bool RobotContactSolver::ensure_inertia(btMultiBody& mb) {
  if (inertia_stamp_ != stamp_) {
    inertia_stamp_ = stamp_;
    inertia_ok_ = inertia_.factorize(mb);
  }
  return inertia_ok_;
}

void RobotContactSolver::response(btMultiBody& mb, const btScalar* jac, btScalar* delta) {
  ++solves_;
  if (&mb == robot_ && ensure_inertia(mb)) {
    inertia_.solve(jac, delta);
    return;
  }
  mb.calcAccelerationDeltasMultiDof(jac, delta, m_data.scratch_r, m_data.scratch_v);
}

void RobotContactSolver::fill_side(btMultiBody& mb, int link, const btVector3& point,
                                   const btVector3& dir, btScalar* jac, btScalar* delta) {
  if (&mb != robot_ || points_[link + 1] < min_points_) {
    mb.fillContactJacobianMultiDof(link, point, dir, jac, m_data.scratch_r, m_data.scratch_v,
                                   m_data.scratch_m);
    response(mb, jac, delta);
    return;
  }
  const int n = mb.getNumDofs() + 6;
  const btScalar* B = basis(mb, link);
  // d . v_p = d . v_o + ((p - o) x d) . w
  const btVector3 a = (point - link_origin(mb, link)).cross(dir);
  const btScalar w[6] = {dir.x(), dir.y(), dir.z(), a.x(), a.y(), a.z()};
  for (int i = 0; i < n; ++i) {
    btScalar j = 0, d = 0;
    for (int k = 0; k < 6; ++k) {
      j += w[k] * B[k * n + i];
      d += w[k] * B[(6 + k) * n + i];
    }
    jac[i] = j;
    delta[i] = d;
  }
}

int RobotContactSolver::add_side(btMultiBody& mb, int link, const btVector3& point,
                                 const btVector3& dir, int& delta_velocity_index) {
  const int n = mb.getNumDofs() + 6;
  // the multibody's accumulated velocity change, shared by all its rows
  delta_velocity_index = mb.getCompanionId();
  if (delta_velocity_index < 0) {
    delta_velocity_index = m_data.m_deltaVelocities.size();
    mb.setCompanionId(delta_velocity_index);
    m_data.m_deltaVelocities.resize(m_data.m_deltaVelocities.size() + n);
  }
  if (lean_) return -1;  // setup_row records the side; no Jacobian or response in m_data
  const int jac_index = m_data.m_jacobians.size();
  m_data.m_jacobians.resize(jac_index + n);
  m_data.m_deltaVelocitiesUnitImpulse.resize(jac_index + n);
  fill_side(mb, link, point, dir, &m_data.m_jacobians[jac_index],
            &m_data.m_deltaVelocitiesUnitImpulse[jac_index]);
  if (&mb == robot_) {
    // J = J_link^T w, with w as fill_side forms it (for the link-space iterations)
    const std::size_t slot = static_cast<std::size_t>(jac_index / n);
    if (records_.size() <= slot) records_.resize(slot + 1);
    SideRecord& r = records_[slot];
    const btVector3 a = (point - link_origin(mb, link)).cross(dir);
    r.link = link;
    const btScalar w[6] = {dir.x(), dir.y(), dir.z(), a.x(), a.y(), a.z()};
    std::copy(w, w + 6, r.w);
  }
  return jac_index;
}

void RobotContactSolver::setup_row(btMultiBodySolverConstraint& c, const btVector3& normal,
                                   btManifoldPoint& cp, const btContactSolverInfo& info,
                                   bool friction) {
  btMultiBody* mbA = c.m_multiBodyA;
  btMultiBody* mbB = c.m_multiBodyB;
  const btVector3& pos1 = cp.getPositionWorldOnA();
  const btVector3& pos2 = cp.getPositionWorldOnB();
  btSolverBody* bodyA = mbA != nullptr ? nullptr : &m_tmpSolverBodyPool[c.m_solverBodyIdA];
  btSolverBody* bodyB = mbB != nullptr ? nullptr : &m_tmpSolverBodyPool[c.m_solverBodyIdB];
  btRigidBody* rb0 = bodyA != nullptr ? bodyA->m_originalBody : nullptr;
  btRigidBody* rb1 = bodyB != nullptr ? bodyB->m_originalBody : nullptr;
  btVector3 rel_pos1(0, 0, 0), rel_pos2(0, 0, 0);
  if (bodyA != nullptr) rel_pos1 = pos1 - bodyA->getWorldTransform().getOrigin();
  if (bodyB != nullptr) rel_pos2 = pos2 - bodyB->getWorldTransform().getOrigin();
  const btScalar relaxation = info.m_sor;
  const btScalar dt = info.m_timeStep;

  // constraint force mixing and error reduction: cfm = 1 / (dt kp + kd), erp = dt kp / (dt kp + kd)
  btScalar cfm = friction ? info.m_frictionCFM : info.m_globalCfm;
  btScalar erp = friction ? info.m_frictionERP : info.m_erp2;
  if (!friction) {
    const int f = cp.m_contactPointFlags;
    if ((f & BT_CONTACT_FLAG_HAS_CONTACT_CFM) || (f & BT_CONTACT_FLAG_HAS_CONTACT_ERP)) {
      if (f & BT_CONTACT_FLAG_HAS_CONTACT_CFM) cfm = cp.m_contactCFM;
      if (f & BT_CONTACT_FLAG_HAS_CONTACT_ERP) erp = cp.m_contactERP;
    } else if (f & BT_CONTACT_FLAG_CONTACT_STIFFNESS_DAMPING) {
      const btScalar denom =
          std::max(dt * cp.m_combinedContactStiffness1 + cp.m_combinedContactDamping1,
                   btScalar(SIMD_EPSILON));
      cfm = btScalar(1) / denom;
      erp = dt * cp.m_combinedContactStiffness1 / denom;
    }
  }
  cfm *= btScalar(1) / dt;

  int ndofA = 0, ndofB = 0;
  if (mbA != nullptr) {
    rel_pos1 = pos1 - link_origin(*mbA, c.m_linkA);
    ndofA = mbA->getNumDofs() + 6;
    c.m_jacAindex = add_side(*mbA, c.m_linkA, pos1, normal, c.m_deltaVelAindex);
    c.m_relpos1CrossNormal = rel_pos1.cross(normal);
    c.m_contactNormal1 = normal;
  } else {
    const btVector3 torque_axis = rel_pos1.cross(normal);
    c.m_relpos1CrossNormal = torque_axis;
    c.m_contactNormal1 = normal;
    c.m_angularComponentA =
        rb0 != nullptr ? rb0->getInvInertiaTensorWorld() * torque_axis * rb0->getAngularFactor()
                       : btVector3(0, 0, 0);
  }
  if (mbB != nullptr) {
    rel_pos2 = pos2 - link_origin(*mbB, c.m_linkB);
    ndofB = mbB->getNumDofs() + 6;
    c.m_jacBindex = add_side(*mbB, c.m_linkB, pos2, -normal, c.m_deltaVelBindex);
    c.m_relpos2CrossNormal = -rel_pos2.cross(normal);
    c.m_contactNormal2 = -normal;
  } else {
    const btVector3 torque_axis = rel_pos2.cross(normal);
    c.m_relpos2CrossNormal = -torque_axis;
    c.m_contactNormal2 = -normal;
    c.m_angularComponentB =
        rb1 != nullptr ? rb1->getInvInertiaTensorWorld() * -torque_axis * rb1->getAngularFactor()
                       : btVector3(0, 0, 0);
  }

  // a lean robot side: w, and its link's block for the effective mass and the velocity
  const bool lean_a = lean_ && mbA != nullptr, lean_b = lean_ && mbB != nullptr;
  double lean_mass = 0, lean_vel = 0;
  if (lean_a || lean_b) {
    const int link = lean_a ? c.m_linkA : c.m_linkB;
    btMultiBody& mb = lean_a ? *mbA : *mbB;
    const btVector3 dir = lean_a ? normal : -normal;
    const btVector3 point = lean_a ? pos1 : pos2;
    const btVector3 arm = (point - link_origin(mb, link)).cross(dir);
    SideRecord r;
    r.link = link;
    const btScalar w[6] = {dir.x(), dir.y(), dir.z(), arm.x(), arm.y(), arm.z()};
    std::copy(w, w + 6, r.w);
    lean_records_[friction ? 1 : 0].push_back(r);
    const double* blk = link_block(mb, link);
    for (int i = 0; i < 6; ++i) {
      double gw = 0;
      for (int j = 0; j < 6; ++j) gw += blk[i * 6 + j] * w[j];
      lean_mass += w[i] * gw;
      lean_vel += w[i] * blk[36 + i];
    }
  }

  // effective mass along the row: J M^-1 J^T on each side (+ cfm)
  btScalar denom0 = 0, denom1 = 0;
  if (lean_a) {
    denom0 = lean_mass;
  } else if (mbA != nullptr) {
    const btScalar* j = &m_data.m_jacobians[c.m_jacAindex];
    const btScalar* l = &m_data.m_deltaVelocitiesUnitImpulse[c.m_jacAindex];
    for (int i = 0; i < ndofA; ++i) denom0 += j[i] * l[i];
  } else if (rb0 != nullptr) {
    denom0 = rb0->getInvMass() + normal.dot(c.m_angularComponentA.cross(rel_pos1));
  }
  if (lean_b) {
    denom1 = lean_mass;
  } else if (mbB != nullptr) {
    const btScalar* j = &m_data.m_jacobians[c.m_jacBindex];
    const btScalar* l = &m_data.m_deltaVelocitiesUnitImpulse[c.m_jacBindex];
    for (int i = 0; i < ndofB; ++i) denom1 += j[i] * l[i];
  } else if (rb1 != nullptr) {
    denom1 = rb1->getInvMass() + normal.dot((-c.m_angularComponentB).cross(rel_pos2));
  }
  const btScalar d = denom0 + denom1 + cfm;
  c.m_jacDiagABInv = d > SIMD_EPSILON ? relaxation / d : btScalar(0);  // 0: redundant row off

  btScalar distance = 0;
  if (!friction)
    distance = cp.getDistance() + info.m_linearSlop;
  else if (cp.m_contactPointFlags & BT_CONTACT_FLAG_FRICTION_ANCHOR)
    distance = (pos1 - pos2).dot(normal);

  // relative velocity along the row before the solve (rigid sides include this step's forces)
  btScalar rel_vel = 0;
  if (lean_a) {
    rel_vel += lean_vel;
  } else if (mbA != nullptr) {
    const btScalar* j = &m_data.m_jacobians[c.m_jacAindex];
    for (int i = 0; i < ndofA; ++i) rel_vel += mbA->getVelocityVector()[i] * j[i];
  } else if (rb0 != nullptr) {
    rel_vel += (rb0->getVelocityInLocalPoint(rel_pos1) +
                (rb0->getTotalTorque() * rb0->getInvInertiaTensorWorld() * dt).cross(rel_pos1) +
                rb0->getTotalForce() * rb0->getInvMass() * dt)
                   .dot(c.m_contactNormal1);
  }
  if (lean_b) {
    rel_vel += lean_vel;
  } else if (mbB != nullptr) {
    const btScalar* j = &m_data.m_jacobians[c.m_jacBindex];
    for (int i = 0; i < ndofB; ++i) rel_vel += mbB->getVelocityVector()[i] * j[i];
  } else if (rb1 != nullptr) {
    rel_vel += (rb1->getVelocityInLocalPoint(rel_pos2) +
                (rb1->getTotalTorque() * rb1->getInvInertiaTensorWorld() * dt).cross(rel_pos2) +
                rb1->getTotalForce() * rb1->getInvMass() * dt)
                   .dot(c.m_contactNormal2);
  }
  c.m_friction = cp.m_combinedFriction;
  btScalar restitution = 0;
  if (!friction)
    restitution = std::max(btScalar(0), restitutionCurve(rel_vel, cp.m_combinedRestitution,
                                                         info.m_restitutionVelocityThreshold));

  btScalar positional = 0;
  btScalar velocity = restitution - rel_vel;
  if (friction || distance <= 0)
    positional = -distance * erp / dt;
  else
    velocity -= distance / dt;  // separated: may close the gap within this step, no more
  c.m_rhs = (positional + velocity) * c.m_jacDiagABInv;
  c.m_rhsPenetration = 0;
  c.m_lowerLimit = friction ? -c.m_friction : btScalar(0);
  c.m_upperLimit = friction ? c.m_friction : btScalar(1e10);
  c.m_cfm = cfm * c.m_jacDiagABInv;
  c.m_appliedPushImpulse = 0;
  c.m_appliedImpulse = 0;

  if ((info.m_solverMode & SOLVER_USE_ARTICULATED_WARMSTARTING) && !friction &&
      btFabs(cp.m_prevRHS) > 1e-5 && cp.m_prevRHS < 2 * c.m_rhs && c.m_rhs < 2 * cp.m_prevRHS) {
    // last step's impulse, scaled by the change of the right-hand side
    const btScalar impulse = std::max(btScalar(0), cp.m_appliedImpulse / cp.m_prevRHS * c.m_rhs *
                                                       info.m_articulatedWarmstartingFactor);
    c.m_appliedImpulse = impulse;
    if (impulse != 0) {
      // a lean side's share reaches s and deltaV from the link-space iterations
      if (lean_a) {
      } else if (mbA != nullptr) {
        btScalar* dv = &m_data.m_deltaVelocitiesUnitImpulse[c.m_jacAindex];
        mbA->applyDeltaVeeMultiDof2(dv, impulse);
        applyDeltaVee(dv, impulse, c.m_deltaVelAindex, ndofA);
      } else if (rb0 != nullptr) {
        bodyA->internalApplyImpulse(
            c.m_contactNormal1 * bodyA->internalGetInvMass() * rb0->getLinearFactor(),
            c.m_angularComponentA, impulse);
      }
      if (lean_b) {
      } else if (mbB != nullptr) {
        btScalar* dv = &m_data.m_deltaVelocitiesUnitImpulse[c.m_jacBindex];
        mbB->applyDeltaVeeMultiDof2(dv, impulse);
        applyDeltaVee(dv, impulse, c.m_deltaVelBindex, ndofB);
      } else if (rb1 != nullptr) {
        bodyB->internalApplyImpulse(
            -c.m_contactNormal2 * bodyB->internalGetInvMass() * rb1->getLinearFactor(),
            -c.m_angularComponentB, -impulse);
      }
    }
  }
}

void RobotContactSolver::convert_manifold(btPersistentManifold& m,
                                          const btContactSolverInfo& info) {
  int la = -1, lb = -1;
  btMultiBody* mbA = multibody_of(m.getBody0(), la);
  btMultiBody* mbB = multibody_of(m.getBody1(), lb);
  btCollisionObject* obj0 = const_cast<btCollisionObject*>(m.getBody0());
  btCollisionObject* obj1 = const_cast<btCollisionObject*>(m.getBody1());
  const int idA = mbA != nullptr ? -1 : getOrInitSolverBody(*obj0, info.m_timeStep);
  const int idB = mbB != nullptr ? -1 : getOrInitSolverBody(*obj1, info.m_timeStep);
  const bool two_directions = (info.m_solverMode & SOLVER_USE_2_FRICTION_DIRECTIONS) != 0;

  auto init = [&](btMultiBodySolverConstraint& c, btManifoldPoint& cp) {
    c.m_orgConstraint = nullptr;
    c.m_orgDofIndex = -1;
    c.m_solverBodyIdA = idA;
    c.m_solverBodyIdB = idB;
    c.m_multiBodyA = mbA;
    c.m_linkA = mbA != nullptr ? la : -1;
    c.m_multiBodyB = mbB;
    c.m_linkB = mbB != nullptr ? lb : -1;
    c.m_originalContactPoint = &cp;
  };

  for (int j = 0; j < m.getNumContacts(); ++j) {
    btManifoldPoint& cp = m.getContactPoint(j);
    if (cp.getDistance() > m.getContactProcessingThreshold()) {
      cp.m_appliedImpulse = 0;  // no warm start from a point that was not solved
      cp.m_prevRHS = 0;
      continue;
    }
    const int normal_index = m_multiBodyNormalContactConstraints.size();
    {
      btMultiBodySolverConstraint& c = m_multiBodyNormalContactConstraints.expandNonInitializing();
      init(c, cp);
      setup_row(c, cp.m_normalWorldOnB, cp, info, false);
      c.m_frictionIndex = m_multiBodyFrictionContactConstraints.size();
    }
    // Bullet recomputes the friction directions from the normal every step
    btPlaneSpace1(cp.m_normalWorldOnB, cp.m_lateralFrictionDir1, cp.m_lateralFrictionDir2);
    cp.m_lateralFrictionDir1.normalize();
    cp.m_lateralFrictionDir2.normalize();
    const bool cached = (info.m_solverMode & SOLVER_ENABLE_FRICTION_DIRECTION_CACHING) &&
                        (cp.m_contactPointFlags & BT_CONTACT_FLAG_LATERAL_FRICTION_INITIALIZED);
    for (int k = 0; k < (two_directions ? 2 : 1); ++k) {
      btMultiBodySolverConstraint& f =
          m_multiBodyFrictionContactConstraints.expandNonInitializing();
      init(f, cp);
      f.m_frictionIndex = normal_index;
      setup_row(f, k == 0 ? cp.m_lateralFrictionDir1 : cp.m_lateralFrictionDir2, cp, info, true);
    }
    if (cached) {
      btMultiBodySolverConstraint& c = m_multiBodyNormalContactConstraints[normal_index];
      c.m_appliedImpulse = 0;
      c.m_appliedPushImpulse = 0;
    } else if (two_directions &&
               (info.m_solverMode & SOLVER_DISABLE_VELOCITY_DEPENDENT_FRICTION_DIRECTION)) {
      cp.m_contactPointFlags |= BT_CONTACT_FLAG_LATERAL_FRICTION_INITIALIZED;
    }
  }
}

void RobotContactSolver::convert_multibody_constraints(const btContactSolverInfo& info) {
  for (int i = 0; i < m_tmpNumMultiBodyConstraints; ++i) {
    m_data.m_solverBodyPool = &m_tmpSolverBodyPool;
    m_data.m_fixedBodyId = m_fixedBodyId;
    btMultiBodyConstraint* con = m_tmpMultiBodyConstraints[i];
    auto* limits = dynamic_cast<JointLimitRows*>(con);
    if (limits != nullptr) {
      limits_ = limits;
      btMultiBody& mb = *con->getMultiBodyA();
      if (robot_ == nullptr) robot_ = &mb;  // no contact yet: the limits' body is the robot
      limits->set_inertia(&mb == robot_ && ensure_inertia(mb) ? &inertia_ : nullptr);
    }
    con->createConstraintRows(m_multiBodyNonContactConstraints, m_data, info);
  }
  const bool warm = (info.m_solverMode & SOLVER_USE_ARTICULATED_WARMSTARTING) != 0;
  for (int i = 0; i < m_multiBodyNonContactConstraints.size(); ++i) {
    btMultiBodySolverConstraint& c = m_multiBodyNonContactConstraints[i];
    if (!warm) {
      c.m_appliedImpulse = 0;
      continue;
    }
    const btScalar impulse = c.m_orgConstraint->getAppliedImpulse(c.m_orgDofIndex) *
                             info.m_articulatedWarmstartingFactor;
    c.m_appliedImpulse = impulse;
    if (impulse == 0) continue;
    if (c.m_multiBodyA != nullptr) {
      btScalar* dv = &m_data.m_deltaVelocitiesUnitImpulse[c.m_jacAindex];
      c.m_multiBodyA->applyDeltaVeeMultiDof2(dv, impulse);
      applyDeltaVee(dv, impulse, c.m_deltaVelAindex, c.m_multiBodyA->getNumDofs() + 6);
    }
    if (c.m_multiBodyB != nullptr) {
      btScalar* dv = &m_data.m_deltaVelocitiesUnitImpulse[c.m_jacBindex];
      c.m_multiBodyB->applyDeltaVeeMultiDof2(dv, impulse);
      applyDeltaVee(dv, impulse, c.m_deltaVelBindex, c.m_multiBodyB->getNumDofs() + 6);
    }
  }
}

bool RobotContactSolver::lean_step(btPersistentManifold** manifolds, int count) {
  if (!link_space_ || robot_ == nullptr) return false;
  for (int i = 0; i < count; ++i) {
    int la = -1, lb = -1;
    const bool mb = multibody_of(manifolds[i]->getBody0(), la) != nullptr ||
                    multibody_of(manifolds[i]->getBody1(), lb) != nullptr;
    if (mb && !handled_here(*manifolds[i])) return false;
  }
  for (int i = 0; i < m_tmpNumMultiBodyConstraints; ++i) {
    btMultiBodyConstraint* c = m_tmpMultiBodyConstraints[i];
    if (dynamic_cast<const JointLimitRows*>(c) == nullptr || c->getMultiBodyA() != robot_ ||
        c->getMultiBodyB() != nullptr)
      return false;
  }
  return ensure_inertia(*robot_);
}

const double* RobotContactSolver::chain_block(btMultiBody& mb, int link) {
  const std::size_t bodies = static_cast<std::size_t>(mb.getNumLinks()) + 1;
  const int n = mb.getNumDofs() + 6;
  if (chain_stamp_.size() != bodies) {  // first use: the paths are the tree's, fixed
    chain_stamp_.assign(bodies, -1);
    chain_.assign(bodies * 12 * static_cast<std::size_t>(n), 0.0);
    chains_.resize(bodies);
    for (std::size_t b = 0; b < bodies; ++b) inertia_.chain(static_cast<int>(b) - 1, chains_[b]);
  }
  double* B = &chain_[static_cast<std::size_t>(link + 1) * 12 * static_cast<std::size_t>(n)];
  if (chain_stamp_[link + 1] == stamp_) return B;
  chain_stamp_[link + 1] = stamp_;
  ++basis_links_;
  inertia_.link_jacobian(mb, link, link_origin(mb, link), B);
  // Z = L^-T J^T on the path: J's columns there, transposed (row t = dof path[t])
  const std::vector<int>& path = chains_[static_cast<std::size_t>(link + 1)];
  const int m = static_cast<int>(path.size());
  double* Z = B + 6 * n;
  for (int t = 0; t < m; ++t)
    for (int c = 0; c < 6; ++c) Z[t * 6 + c] = B[c * n + path[static_cast<std::size_t>(t)]];
  inertia_.chain_half_solve(path.data(), m, Z, 6);
  solves_ += 6;
  return B;
}

const double* RobotContactSolver::link_block(btMultiBody& mb, int link) {
  const std::size_t bodies = static_cast<std::size_t>(mb.getNumLinks()) + 1;
  if (link_block_stamp_.size() != bodies) {
    link_block_stamp_.assign(bodies, -1);
    link_blocks_.assign(bodies * 42, 0.0);
  }
  double* out = &link_blocks_[static_cast<std::size_t>(link + 1) * 42];
  if (link_block_stamp_[link + 1] == stamp_) return out;
  link_block_stamp_[link + 1] = stamp_;
  const int n = mb.getNumDofs() + 6;
  const double* J = chain_block(mb, link);  // J_L (6 x n), then Z_L (path x 6)
  const double* Z = J + 6 * n;
  const std::vector<int>& path = chains_[static_cast<std::size_t>(link + 1)];
  const int m = static_cast<int>(path.size());
  const double* u = mb.getVelocityVector();
  // J_L u and J_L M^-1 J_L^T = Z^T Z, both on the link's path only (J_L and Z are zero off it)
  for (int i = 0; i < 6; ++i) {
    double v = 0;
    for (int t = 0; t < m; ++t)
      v += J[i * n + path[static_cast<std::size_t>(t)]] * u[path[static_cast<std::size_t>(t)]];
    out[36 + i] = v;
    for (int j = 0; j <= i; ++j) {
      double g = 0;
      for (int t = 0; t < m; ++t) g += Z[t * 6 + i] * Z[t * 6 + j];
      out[i * 6 + j] = g;
      out[j * 6 + i] = g;
    }
  }
  return out;
}

void RobotContactSolver::convertContacts(btPersistentManifold** manifolds, int count,
                                         const btContactSolverInfo& info) {
  ++stamp_;
  basis_links_ = 0;
  solves_ = 0;
  records_.clear();
  lean_records_[0].clear();
  lean_records_[1].clear();
  count_points(manifolds, count);
  lean_ = lean_step(manifolds, count);
  for (int i = 0; i < count; ++i) {
    btPersistentManifold* m = manifolds[i];
    int la = -1, lb = -1;
    const bool mb =
        multibody_of(m->getBody0(), la) != nullptr || multibody_of(m->getBody1(), lb) != nullptr;
    if (!mb)
      convertContact(m, info);  // rigid bodies only: Bullet's rigid-body path
    else if (handled_here(*m))
      convert_manifold(*m, info);
    else
      convertMultiBodyContact(m, info);
  }
  convert_multibody_constraints(info);
}

}  // namespace corniche::sim
