// All joint limits of the robot as one Bullet multibody constraint, one row per violated side.
//
// Why: Bullet's btMultiBodyJointLimitConstraint puts the joint's parent link on its B side
// (the same multibody), so each of its rows costs two articulated-body solves M^-1 J^T, one of
// them for a zero Jacobian. Here the row has no B side (the fixed solver body), so one solve:
// the same row (J = +-e_joint, right-hand side, limits, error reduction as in Bullet 3.24,
// which creates a row only for a side at or past its bound). With the step's factored M
// (set_inertia) that solve is a sparse back-substitution instead of an articulated-body pass.
#pragma once

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraint.h>

#include <vector>

#include "server/sim/joint_space_inertia.hpp"

namespace corniche::sim {

/// A bound on one joint's position.
struct JointBound {
  int link = 0;        ///< Bullet link index (joint j of the model is link j)
  double lower = 0.0;  ///< rad or m
  double upper = 0.0;  ///< rad or m
};

class JointLimitRows : public btMultiBodyConstraint {
 public:
  /// Limits of `bounds` on `body`'s revolute or prismatic links.
  JointLimitRows(btMultiBody* body, std::vector<JointBound> bounds);

  void finalizeMultiDof() override;
  int getIslandIdA() const override;
  int getIslandIdB() const override;
  /// Appends one row per side at or past its bound (none for the others).
  void createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                            const btContactSolverInfo& info) override;
  void debugDraw(class btIDebugDraw*) override {}
  /// The body's factored M for this step's rows (M^-1 J^T = M^-1 e_joint by one sparse solve
  /// instead of an articulated-body pass), or null for Bullet's pass; not owned.
  void set_inertia(const JointSpaceInertia* inertia) { inertia_ = inertia; }

 private:
  std::vector<JointBound> bounds_;
  /// fillMultiBodyConstraint's work for the row J = direction e_dof with no B side (the
  /// response from inertia_); returns the row's velocity J u.
  btScalar fill_row(btMultiBodySolverConstraint& c, btMultiBodyJacobianData& data, int link,
                    std::size_t dof, btScalar direction);

  std::vector<btScalar> jac_;  // (ndof + 6) Jacobian of the current row, zero elsewhere
  const JointSpaceInertia* inertia_ = nullptr;
};

}  // namespace corniche::sim
