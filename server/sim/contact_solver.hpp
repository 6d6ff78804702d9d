// Bullet's multibody constraint solver with a cheaper contact-row setup for the robot.
//
// Why: Bullet builds every contact row (one normal and two friction rows per contact point)
// with its own articulated-body solve M^-1 J^T (calcAccelerationDeltasMultiDof, O(links)),
// and these solves were half of a standing step (8 sole points -> 24 solves). Every row on one
// link is J_row = J_link^T w_row with w_row a spatial direction at the link origin
// (w = [(p - o) x d; d] for direction d at point p), so M^-1 J_row^T is the same combination
// of the six responses M^-1 J_link^T e_i. A link with several points therefore costs six solves
// per step instead of three per point; the rows (Jacobian, response, right-hand side, limits,
// warm start, friction pairing and order) are otherwise those Bullet builds, so the solver
// iterations and the impulses written back to the manifolds are unchanged up to rounding.
//
// The responses themselves come from the robot's joint-space inertia matrix, built and factored
// once per step (joint_space_inertia.hpp), instead of one articulated-body pass each; the
// same factor serves the joint-limit rows (joint_limits.hpp).
//
// Manifolds this does not cover (no multibody: rigid-rigid; two multibody sides; rolling,
// spinning or anisotropic friction) go to Bullet's own conversion.
#pragma once

#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>

#include <vector>

#include "server/sim/joint_space_inertia.hpp"

namespace corniche::sim {

class RobotContactSolver : public btMultiBodyConstraintSolver {
 public:
  /// `min_points`: contact points on one link from which its rows use the shared six-column
  /// basis (below it, each row gets its own solve as in Bullet; 3 points = 9 rows > 6 solves).
  explicit RobotContactSolver(int min_points = 3) : min_points_(min_points) {}

  /// Links whose rows used the shared basis in the last step (for benchmarks and tests).
  int basis_links() const { return basis_links_; }
  /// Rows of multibody constraints (joint limits) in the last step.
  int constraint_rows() const { return m_multiBodyNonContactConstraints.size(); }
  /// Articulated-body solves done for contact rows in the last step.
  int contact_solves() const { return solves_; }

 protected:
  void convertContacts(btPersistentManifold** manifolds, int count,
                       const btContactSolverInfo& info) override;

 private:
  bool handled_here(const btPersistentManifold& manifold) const;
  void count_points(btPersistentManifold** manifolds, int count);
  void convert_manifold(btPersistentManifold& manifold, const btContactSolverInfo& info);
  /// One row along `normal` (a normal row, or a friction row when `friction`), as Bullet's
  /// setupMultiBodyContactConstraint builds it.
  void setup_row(btMultiBodySolverConstraint& c, const btVector3& normal, btManifoldPoint& cp,
                 const btContactSolverInfo& info, bool friction);
  /// Appends one row's Jacobian and unit response (ndof + 6 each) for direction `dir` at
  /// `point` on `link`; returns its index in m_data, sets the multibody's delta-v index.
  int add_side(btMultiBody& mb, int link, const btVector3& point, const btVector3& dir,
               int& delta_velocity_index);
  /// Writes the Jacobian (ndof + 6) and unit response of direction `dir` at `point` on `link`.
  void fill_side(btMultiBody& mb, int link, const btVector3& point, const btVector3& dir,
                 btScalar* jac, btScalar* delta);
  /// The 12 x (ndof + 6) block [J_lin (3); J_ang (3); M^-1 J_lin^T (3); M^-1 J_ang^T (3)] of
  /// `link` this step, computed on first use.
  const btScalar* basis(btMultiBody& mb, int link);
  void convert_multibody_constraints(const btContactSolverInfo& info);
  /// delta = M^-1 jac (ndof + 6) for the robot: by the step's factor of M when it could be
  /// built, else by Bullet's articulated-body pass.
  void response(btMultiBody& mb, const btScalar* jac, btScalar* delta);
  /// Factors the robot's M once per step; false if it could not be.
  bool ensure_inertia(btMultiBody& mb);

  int min_points_;
  btMultiBody* robot_ = nullptr;         // the one multibody whose links get bases
  std::vector<int> points_;              // (links + 1) contact points this step, base first
  std::vector<int> basis_stamp_;         // (links + 1) step at which the basis was computed
  std::vector<btScalar> basis_;          // (links + 1) x 12 x (ndof + 6)
  btAlignedObjectArray<btScalar> unit_;  // (ndof + 6) scratch
  JointSpaceInertia inertia_;            // the robot's M, factored once per step on first use
  int inertia_stamp_ = -1;               // step at which inertia_ was factored
  bool inertia_ok_ = false;
  int stamp_ = 0;
  int basis_links_ = 0;
  int solves_ = 0;
};

}  // namespace corniche::sim
