#include "server/sim/joint_limits.hpp"

#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

namespace corniche::sim {

JointLimitRows::JointLimitRows(btMultiBody* body, std::vector<JointBound> bounds)
    : btMultiBodyConstraint(body, nullptr, -1, -1, 2 * static_cast<int>(bounds.size()), true,
                            MULTIBODY_CONSTRAINT_LIMIT),
      bounds_(std::move(bounds)),
      jac_(static_cast<std::size_t>(body->getNumDofs()) + 6, 0.0) {
  finalizeMultiDof();
}

void JointLimitRows::finalizeMultiDof() {
  allocateJacobiansMultiDof();  // only the applied-impulse and position slots are used
  m_numDofsFinalized = m_jacSizeBoth;
}

int JointLimitRows::getIslandIdA() const {
  if (const btMultiBodyLinkCollider* c = m_bodyA->getBaseCollider()) return c->getIslandTag();
  for (int i = 0; i < m_bodyA->getNumLinks(); ++i)
    if (m_bodyA->getLink(i).m_collider != nullptr)
      return m_bodyA->getLink(i).m_collider->getIslandTag();
  return -1;
}

int JointLimitRows::getIslandIdB() const {
  return getIslandIdA();  // no second body: the same island
}

void JointLimitRows::createConstraintRows(btMultiBodyConstraintArray& rows,
                                          btMultiBodyJacobianData& data,
                                          const btContactSolverInfo& info) {
  const btVector3 zero(0, 0, 0);
  for (std::size_t k = 0; k < bounds_.size(); ++k) {
    const JointBound& b = bounds_[k];
    const btMultibodyLink& link = m_bodyA->getLink(b.link);
    const btScalar q = m_bodyA->getJointPos(b.link);
    for (int side = 0; side < 2; ++side) {
      const int row = 2 * static_cast<int>(k) + side;
      // side 0: q - lower >= 0; side 1: upper - q >= 0
      const btScalar penetration = side == 0 ? q - b.lower : b.upper - q;
      setPosition(row, penetration);
      if (penetration > 0) continue;  // inside the bound: no row (as Bullet 3.24)
      const btScalar direction = side == 0 ? 1 : -1;
      const std::size_t dof = 6 + static_cast<std::size_t>(link.m_dofOffset);
      jac_[dof] = direction;

      btMultiBodySolverConstraint& c = rows.expandNonInitializing();
      c.m_orgConstraint = this;
      c.m_orgDofIndex = row;
      c.m_multiBodyA = m_bodyA;
      c.m_linkA = b.link;
      c.m_multiBodyB = nullptr;
      c.m_linkB = -1;
      c.m_solverBodyIdA = data.m_fixedBodyId;
      c.m_solverBodyIdB = data.m_fixedBodyId;  // the world: nothing moves on that side
      btScalar rel_vel = 0;
      if (inertia_ != nullptr && inertia_->valid()) {
        rel_vel = fill_row(c, data, b.link, dof, direction);
      } else {
        rel_vel = fillMultiBodyConstraint(c, data, jac_.data(), nullptr, zero, zero, zero, zero, 0,
                                          info, 0, m_maxAppliedImpulse);
        c.m_linkA = b.link;  // fillMultiBodyConstraint set the constraint's own (-1)
      }
      jac_[dof] = 0;

      // the joint axis in the world, for Bullet's constraint-force bookkeeping
      const btVector3 axis = direction * quatRotate(link.m_cachedWorldTransform.getRotation(),
                                                    link.m_jointType == btMultibodyLink::ePrismatic
                                                        ? link.m_axes[0].m_bottomVec
                                                        : link.m_axes[0].m_topVec);
      if (link.m_jointType == btMultibodyLink::ePrismatic) {
        c.m_contactNormal1 = axis;
        c.m_contactNormal2 = -axis;
        c.m_relpos1CrossNormal.setZero();
        c.m_relpos2CrossNormal.setZero();
      } else {
        c.m_contactNormal1.setZero();
        c.m_contactNormal2.setZero();
        c.m_relpos1CrossNormal = axis;
        c.m_relpos2CrossNormal = -axis;
      }

      // a violated bound is pushed back by erp of the violation per step
      const bool split =
          info.m_splitImpulse && penetration <= info.m_splitImpulsePenetrationThreshold;
      const btScalar erp = split ? info.m_erp2 : info.m_erp;
      const btScalar positional = -penetration * erp / info.m_timeStep;
      const btScalar penetration_impulse = positional * c.m_jacDiagABInv;
      const btScalar velocity_impulse = -rel_vel * c.m_jacDiagABInv;
      c.m_rhs = split ? velocity_impulse : penetration_impulse + velocity_impulse;
      c.m_rhsPenetration = split ? penetration_impulse : 0;
    }
  }
}

btScalar JointLimitRows::fill_row(btMultiBodySolverConstraint& c, btMultiBodyJacobianData& data,
                                  int link, std::size_t dof, btScalar direction) {
  const int n = m_bodyA->getNumDofs() + 6;
  c.m_multiBodyA = m_bodyA;
  c.m_multiBodyB = nullptr;
  c.m_linkA = link;
  c.m_linkB = -1;
  // the multibody's accumulated velocity change, shared by all its rows
  c.m_deltaVelAindex = m_bodyA->getCompanionId();
  if (c.m_deltaVelAindex < 0) {
    c.m_deltaVelAindex = data.m_deltaVelocities.size();
    m_bodyA->setCompanionId(c.m_deltaVelAindex);
    data.m_deltaVelocities.resize(data.m_deltaVelocities.size() + n);
  }
  c.m_jacAindex = data.m_jacobians.size();
  data.m_jacobians.resize(c.m_jacAindex + n);
  data.m_deltaVelocitiesUnitImpulse.resize(c.m_jacAindex + n);
  btScalar* J = &data.m_jacobians[c.m_jacAindex];
  btScalar* D = &data.m_deltaVelocitiesUnitImpulse[c.m_jacAindex];
  for (int i = 0; i < n; ++i) J[i] = jac_[i];
  inertia_->solve(J, D);
  // effective mass J M^-1 J^T (no B side: the fixed solver body)
  const btScalar d = direction * D[dof];
  c.m_jacDiagABInv = d > SIMD_EPSILON ? btScalar(1) / d : btScalar(0);
  c.m_angularComponentB.setZero();
  c.m_friction = 0;
  c.m_appliedImpulse = 0;
  c.m_appliedPushImpulse = 0;
  c.m_cfm = 0;
  c.m_lowerLimit = 0;
  c.m_upperLimit = m_maxAppliedImpulse;
  return direction * m_bodyA->getVelocityVector()[dof];
}

}  // namespace corniche::sim
