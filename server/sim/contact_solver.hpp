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
//
// The iterations (contact_iterations.cpp) run in link space: every robot row reads the robot's
// velocity change only through J_L du of its own link L (6 numbers; a joint-limit row through
// one joint rate), so the solver keeps those k = 6 (contact links) + (limit joints) numbers
// instead of du (ndof + 6), updated by the row's column of G = C M^-1 C^T (C: the k x (ndof + 6)
// link Jacobians and joint selectors, G built once per step from the factor of M). With
// M = L^T L, G = Z^T Z for Z = L^-T C^T, and a block's Z is zero off its link's root path (the
// elimination only reaches ancestors), so Z costs one half solve along that path and a block of
// G a sum over the two paths' common ancestors (the base, the waist): limb-chain sparsity. A row
// update costs k multiply-adds instead of 3 (ndof + 6), in Bullet's order (rigid rows, limit rows
// alternating direction, normal rows, friction pairs with the implicit cone), with Bullet's
// projections and friction limits, so it converges to the same impulses up to rounding.
// When every multibody row of the step is of those forms (the scenes' steps), the contact rows
// are also built lean: no Jacobian and unit response per row in m_data (12 (ndof + 6)
// multiply-adds each), the effective mass w^T G_LL w and the velocity w . J_L u from the
// link's 6 x 6 block and velocity instead.
#pragma once

#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>

#include <vector>

#include "server/sim/joint_space_inertia.hpp"

namespace corniche::sim {

class RobotContactSolver : public btMultiBodyConstraintSolver {
 public:
  /// `min_points`: contact points on one link from which its rows use the shared six-column
  /// basis (below it, each row gets its own solve as in Bullet; 3 points = 9 rows > 6 solves).
  /// `link_space`: run the iterations in link space (above); false = Bullet's loop over du.
  explicit RobotContactSolver(int min_points = 3, bool link_space = true)
      : min_points_(min_points), link_space_(link_space) {}

  /// Links whose rows used the shared basis in the last step (for benchmarks and tests).
  int basis_links() const { return basis_links_; }
  /// Rows of multibody constraints (joint limits) in the last step.
  int constraint_rows() const { return m_multiBodyNonContactConstraints.size(); }
  /// Articulated-body solves done for contact rows in the last step.
  int contact_solves() const { return solves_; }
  /// Whether the last step's iterations ran in link space (false: Bullet's loop, e.g. for a
  /// row this class did not build, or with link_space off).
  bool link_space_used() const { return link_space_used_; }
  /// Link-space size k of the last step (0 when not used).
  int link_space_size() const { return link_space_used_ ? k_ : 0; }

 protected:
  void convertContacts(btPersistentManifold** manifolds, int count,
                       const btContactSolverInfo& info) override;
  /// Bullet's iteration in link space when every multibody row is one this class knows the
  /// structure of (prepared at iteration 0), else Bullet's own.
  btScalar solveSingleIteration(int iteration, btCollisionObject** bodies, int numBodies,
                                btPersistentManifold** manifolds, int numManifolds,
                                btTypedConstraint** constraints, int numConstraints,
                                const btContactSolverInfo& info, btIDebugDraw* debug) override;
  /// After link-space iterations, the robot's velocity change they made (Bullet 3.24 adds each
  /// row update to btMultiBody's deltaV, DIRECTLY_UPDATE_VELOCITY_DURING_SOLVER_ITERATIONS),
  /// then Bullet's finish.
  btScalar solveGroupCacheFriendlyFinish(btCollisionObject** bodies, int numBodies,
                                         const btContactSolverInfo& info) override;

 private:
  /// The robot side of one row in link space: its velocity is w . s[offset, offset + size).
  struct RowSide {
    bool on_a = true;  // the robot is the row's A side (else B)
    int other = -1;    // the other side's solver body if it can move (a scene object), else -1
    int offset = 0;    // first entry of its block in s
    int size = 0;      // 6 (a link) or 1 (a joint)
    double w[6] = {0, 0, 0, 0, 0, 0};
    int g = 0;         // its column G_(:, block) w starts at g_[g] (k entries)
    int jac = 0;       // its Jacobian and unit response in m_data
    double start = 0;  // the row's impulse when the iterations started (warm start)
  };
  /// What add_side knows of a robot row: J = J_link(origin)^T w.
  struct SideRecord {
    int link = -2;  // -2: not a row of this class
    double w[6] = {0, 0, 0, 0, 0, 0};
  };
  /// Whether this step's rows can all be built lean: every multibody manifold one this class
  /// converts, every multibody constraint the robot's JointLimitRows, M factored.
  bool lean_step(btPersistentManifold** manifolds, int count);
  /// The link's 6 x 6 block J_L M^-1 J_L^T and velocity J_L u (6) this step, for lean rows.
  const double* link_block(btMultiBody& mb, int link);
  /// Builds the link-space blocks, G, the rows' columns and s = C du for this step; false if
  /// some multibody row is not of the known forms (then Bullet's loop runs).
  bool prepare_link_space(const btContactSolverInfo& info);
  bool add_row_side(const btMultiBodySolverConstraint& c, const SideRecord* lean, RowSide& side);
  int block_of_link(int link);
  int block_of_dof(int dof, int link);
  /// The link's J_L (6 x (ndof + 6), row-major) followed by Z_L = L^-T J_L^T on its root path
  /// (chains_[link + 1].size() x 6, interleaved; M = L^T L the step's factor), this step,
  /// computed on first use. J_L M^-1 J_L'^T = Z_L^T Z_L' summed over the two paths' common
  /// part only (their common ancestors: the base, and the waist for two hands).
  const double* chain_block(btMultiBody& mb, int link);
  /// A row's impulse change before projection, rhs - cfm lambda - (v_A + v_B) / m, with the
  /// rigid solver bodies of its non-robot side (null if none).
  btScalar row_delta(const btMultiBodySolverConstraint& c, const RowSide& side,
                     btSolverBody*& body_a, btSolverBody*& body_b);
  /// Applies a row's impulse change to s and to the rigid solver body of its other side.
  void apply_row(const btMultiBodySolverConstraint& c, const RowSide& side, btScalar delta,
                 btSolverBody* body_a, btSolverBody* body_b);
  /// Bullet's resolveSingleConstraintRowGeneric with the robot side in link space.
  btScalar resolve_row(btMultiBodySolverConstraint& c, const RowSide& s);
  /// Bullet's resolveConeFrictionConstraintRows (two friction rows of one point, implicit
  /// cone) with the robot sides in link space.
  btScalar resolve_cone(btMultiBodySolverConstraint& a, const RowSide& sa,
                        btMultiBodySolverConstraint& b, const RowSide& sb);
  double robot_velocity(const RowSide& s) const;
  void apply_robot(const RowSide& s, double impulse);
  /// apply_robot of two rows, a's then b's change on every entry of s (one pass).
  void apply_robot_pair(const RowSide& a, double impulse_a, const RowSide& b, double impulse_b);
  /// apply_row's update of the row's non-robot side (a moving rigid body) only.
  void apply_row_other(const btMultiBodySolverConstraint& c, const RowSide& side, btScalar delta,
                       btSolverBody* body_a, btSolverBody* body_b);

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
  bool link_space_;
  bool link_space_used_ = false;
  const btMultiBodyConstraint* limits_ = nullptr;  // the robot's JointLimitRows, if any
  std::vector<SideRecord> records_;  // per m_jacobians slot (index / (ndof + 6)) this step
  // Lean rows (link space only, the default): a contact row's robot side gets no Jacobian and
  // unit response in m_data (2 x 6 x (ndof + 6) multiply-adds each); its effective mass is
  // w^T (J_L M^-1 J_L^T) w and its velocity w . J_L u, from its link's block.
  bool lean_ = false;
  std::vector<SideRecord> lean_records_[2];  // normal, friction rows of this step, in order
  std::vector<double> link_blocks_;          // (links + 1) x 42: J_L M^-1 J_L^T (36), J_L u (6)
  std::vector<std::vector<int>> chains_;     // (links + 1) root path of each body (chain())
  std::vector<double> chain_;                // (links + 1) x 12 x (ndof + 6): chain_block()
  std::vector<int> chain_stamp_;             // (links + 1) step at which it was computed
  std::vector<int> link_block_stamp_;        // (links + 1) step at which it was computed
  struct Block {
    int link = -2;        // a link's 6 (linear velocity at its origin, angular; -1 the base), or
    int dof = -1;         // one joint rate (Bullet's index into du)
    int offset = 0;       // first entry in s
    int joint_link = -1;  // a joint block: its link
    const double* J = nullptr;  // its rows of C (6 x (ndof + 6)), links only
    const int* path = nullptr;  // the root path its rows of C are nonzero on (ascending dofs)
    int path_size = 0;
    const double* Z = nullptr;  // L^-T C_b^T on the path (path_size x width, interleaved)
    int width = 0;              // 6 (a link) or 1 (a joint)
  };
  std::vector<Block> blocks_;
  std::vector<int> block_of_link_;       // (links + 1) block index this step, -1 none
  std::vector<int> block_stamp_;         // (links + 1) step at which block_of_link_ was set
  std::vector<RowSide> sides_[3];        // non-contact, normal, friction rows
  int k_ = 0;                            // link-space size
  std::vector<double> G_;                // (k x k) column-major
  std::vector<double> g_;                // (sides x k) each row side's column of G
  std::vector<double> s_;                // (k) C du during the iterations
  std::vector<double> p_;                // (k) impulses of the iterations, per block entry
  std::vector<double> du_;               // (ndof + 6) their velocity change M^-1 C^T p
  std::vector<double> dof_response_;     // (joint blocks x (ndof + 6)) L^-T e_dof on its path
  int du_index_ = 0;                     // the robot's du in m_data.m_deltaVelocities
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
