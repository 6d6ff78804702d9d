// The joint-space inertia matrix M of a btMultiBody in Bullet's velocity coordinates and its
// branch-sparse factor M = L^T L, for cheap unit responses M^-1 J^T of constraint rows.
//
// Why: Bullet gets every response M^-1 J^T of a row from a full articulated-body pass
// (calcAccelerationDeltasMultiDof: backward and forward over all links, ~20k instructions for
// the 31-link robot), and the contact and limit rows of a standing step need a dozen of them.
// M is the same matrix the articulated-body algorithm inverts implicitly; built once per step
// by the composite-rigid-body algorithm and factored with the tree's branch-induced sparsity
// (Featherstone, "Rigid Body Dynamics Algorithms", 6.2 and 6.5: L_ij != 0 only when dof j is
// an ancestor of dof i), a response costs one sparse back-substitution along the row's chain
// and one forward pass of ~n * depth multiply-adds.
//
// Coordinates (Bullet's): u = [base angular velocity (world, 3); velocity of the base centre of
// mass (world, 3); joint rates (ndof)], the layout of getVelocityVector(), of the Jacobians of
// fillConstraintJacobianMultiDof and of calcAccelerationDeltasMultiDof. The algorithm runs in
// world axes about the base centre of mass, where these base coordinates are the identity
// motion subspace and a subtree's inertia is a plain sum (no transforms between links).
#pragma once

#include <BulletDynamics/Featherstone/btMultiBody.h>

#include <Eigen/Core>
#include <vector>

namespace corniche::sim {

class JointSpaceInertia {
 public:
  using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

  /// `keep_matrix`: also keep M itself (for tests; the step needs only the factor).
  explicit JointSpaceInertia(bool keep_matrix = false) : keep_(keep_matrix) {}

  /// Builds M (6 + ndof square) at the multibody's current configuration (its cached link
  /// transforms) and factors it; sized on the first call for this multibody, no allocation on
  /// later calls. Returns false (and leaves the factor unusable) if M is not positive definite.
  bool factorize(const btMultiBody& mb);
  /// x = M^-1 b, both (6 + ndof), Bullet's layout (b a generalised impulse, e.g. J^T); a fixed
  /// base gets a zero base part. b and x may be the same array.
  void solve(const double* b, double* x) const;
  /// X = M^-1 X for `count` (<= 6) right-hand sides stored one after the other in X (each
  /// 6 + ndof), in one pass over the factor.
  void solve_columns(double* X, int count) const;
  /// The dofs of the path from the root to `link`'s last dof (-1: the base's 6), ascending:
  /// each is the parent of the next, so row t of L has its off-diagonal entries on the path
  /// at positions < t (valid after factorize()). Clears `out` first.
  void chain(int link, std::vector<int>& out) const;
  /// Z = L^-T B for B zero off one root path (M^-1 = L^-1 L^-T, so B^T M^-1 B' = Z^T Z' over
  /// the paths' common part): `path` (m dofs, as chain() gives, or a prefix of it) and Z
  /// (m x width, row t = dof path[t], columns interleaved) holding B's entries on the path,
  /// overwritten; L^-T B is zero off the path too (the elimination only reaches ancestors).
  void chain_half_solve(const int* path, int m, double* Z, int width) const;
  /// x = L^-1 x (6 + ndof): the second half of solve(), so solve(b) = forward(L^-T b).
  void forward_solve(double* x) const;
  /// The 6 x (6 + ndof) Jacobian (row-major, rows 6 + ndof apart) of the world velocity of
  /// point `p` (world) moving with `link` (-1: the base), rows 0-2, and of the link's angular
  /// velocity, rows 3-4-5, in Bullet's coordinates (as fillConstraintJacobianMultiDof along
  /// the world axes); valid after a successful factorize() at the current configuration.
  void link_jacobian(const btMultiBody& mb, int link, const btVector3& p, double* J) const;
  /// The last matrix M (6 + ndof square) if kept (constructor), else empty.
  const RowMatrix& mass_matrix() const { return M_; }
  /// Size 6 + ndof.
  int size() const { return n_; }
  /// Whether the last factorize() succeeded.
  bool valid() const { return valid_; }

 private:
  /// A rigid body's (or a subtree's) inertia about the base centre of mass, world axes.
  struct Inertia {
    double m = 0;                                 // mass
    Eigen::Vector3d h = Eigen::Vector3d::Zero();  // first moment m c
    Eigen::Matrix3d I = Eigen::Matrix3d::Zero();  // rotational inertia about the point
  };
  void resize(const btMultiBody& mb);
  void body_inertias(const btMultiBody& mb);
  void fill_mass_matrix(const btMultiBody& mb);

  bool keep_ = false;
  int n_ = 0;
  bool fixed_base_ = false;
  bool valid_ = false;
  std::vector<int> parent_;         // (n) parent dof of each dof, -1 for the first base dof
  std::vector<int> last_dof_;       // (links + 1) last dof of each body (base: 5)
  std::vector<Eigen::Matrix3d> E_;  // (links + 1) rotation local -> world of each body
  std::vector<Eigen::Vector3d> c_;  // (links + 1) COM - base COM, world
  std::vector<Inertia> Ic_;         // (links + 1) inertia of each body's subtree
  std::vector<Eigen::Matrix<double, 6, 1>> S_;  // (ndof) motion subspaces, world, about base COM
  RowMatrix M_;                                 // (n x n) M if kept
  RowMatrix L_;                                 // (n x n) lower triangle: M, then L with M = L^T L
  std::vector<double> dinv_;                    // (n) 1 / L_ii
  mutable std::vector<double> W_;  // (n x 6) right-hand sides interleaved, solve_columns
};

}  // namespace corniche::sim
