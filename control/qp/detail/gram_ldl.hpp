// LDLᵀ factor of the working set's Gram matrix G = M_W M_Wᵀ (DAQP's recursive LDLᵀ), updated
// by appending a row and by removing any row, so that no iteration re-factorises.
#pragma once

#include <Eigen/Core>

namespace corniche::qp::detail {

class GramLdl {
 public:
  /// Sizes every buffer for up to `capacity` rows.
  explicit GramLdl(int capacity);

  int size() const { return size_; }
  void clear() {
    size_ = 0;
    fwd_valid_ = 0;
  }

  /// Prepares appending a row m with r = M_W m (size()) and s = ‖m‖². Returns the new pivot
  /// s - rᵀG⁻¹r: the squared distance of m from the span of the rows (≈ 0 if dependent).
  double prepare(const double* r, double s);
  /// Appends the prepared row (its pivot must be positive).
  void append();
  /// c = G⁻¹ r for the prepared r (size()): m ≈ M_Wᵀ c when m is dependent.
  void coefficients(double* c) const;
  /// Factorises an empty factor's rows at once from their Gram matrix G (k x k ≤ capacity,
  /// lower triangle read, overwritten), in order, as k appends would: a row whose pivot is not
  /// above tol·G_jj (dependent on the rows kept before it), or beyond the first `cap` kept
  /// rows, is skipped. keep (k): on entry 1 for the rows to consider, on return 1 for the
  /// rows kept, which become the factor's rows in their order. Returns the number kept.
  int factor(Eigen::Ref<Eigen::MatrixXd> G, double tol, int cap, char* keep);
  /// Removes row k (0 ≤ k < size()) by a rank-one update of the trailing factor.
  void remove(int k);
  /// b ← G⁻¹ b in place (size()).
  void solve(double* b) const;
  /// x = G⁻¹ b (size()) for a right-hand side that changes only where rows are appended or
  /// removed (the dual iterations' -d_W): the forward substitution of the rows kept since the
  /// last call is reused, as DAQP does, so after an append it costs one row. Call reset_rhs()
  /// whenever an entry of b that is kept changes.
  void solve_incremental(const double* b, double* x);
  void reset_rhs() { fwd_valid_ = 0; }

 private:
  int capacity_ = 0;
  int size_ = 0;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> L_;  // unit lower
  Eigen::VectorXd D_;                                                         // (capacity) pivots
  Eigen::VectorXd l_new_;  // (capacity) prepared row of L
  Eigen::VectorXd work_;   // (capacity)
  Eigen::VectorXd fwd_;    // (capacity) L⁻¹b of solve_incremental, valid on [0, fwd_valid_)
  int fwd_valid_ = 0;
  double d_new_ = 0.0;
};

}  // namespace corniche::qp::detail
