// The constraint rows of a Problem in one index space, general rows stored sparse.
//
// Row r: 0 ≤ r < n are the bounds (a_r = e_r), then the n_ineq rows of A, then the n_eq rows of
// A_eq. Every row is two-sided lo_r ≤ a_r x ≤ hi_r (equalities have lo = hi). Storing A's rows
// compressed is what makes contact-wrench problems fast: each friction/CoP row touches 6 columns.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <vector>

#include "control/qp/solver.hpp"

namespace corniche::qp::detail {

class RowTable {
 public:
  /// Sizes every buffer for problems up to `max`.
  explicit RowTable(const Dimensions& max);

  /// What set_matrices found while compressing.
  struct Sweep {
    bool same = false;   ///< rows identical to the previous set_matrices (same dimensions)
    bool finite = true;  ///< every entry of A and A_eq finite
    int bad_row = -1;    ///< if not: general row (A's rows, then A_eq's) and column of one
    int bad_col = -1;
  };
  /// Copies the sparsity and values of A and A_eq (after a structure change), in one sweep
  /// that also compares them with the rows held so far and checks that they are finite.
  Sweep set_matrices(const Problem& p);
  /// Copies l, u, lb, ub, b_eq; lists the bounds and inequality rows that can be violated.
  void set_vectors(const Problem& p);
  /// Bounds and inequality rows with a finite side and a non-zero row, ascending (the rows a
  /// primal iterate may violate; free variables and absent rows are never looked at).
  const std::vector<int>& constraining() const { return constraining_; }

  int n() const { return n_; }
  int n_ineq() const { return n_ineq_; }
  int size() const { return n_ + n_ineq_ + n_eq_; }
  bool is_equality(int r) const { return r >= n_ + n_ineq_; }
  double lo(int r) const { return lo_[r]; }
  double hi(int r) const { return hi_[r]; }
  /// ‖a_r‖₂ (1 for bounds).
  double norm(int r) const { return norm_[r]; }
  /// Index of the first non-zero column of a_r (n if the row is zero).
  int first(int r) const { return first_[r]; }
  /// Index of the last non-zero column of a_r (-1 if the row is zero).
  int last(int r) const { return last_[r]; }

  /// a_r · x (x of size ≥ n).
  double dot(int r, const double* x) const {
    if (r < n_) return x[r];
    double s = 0.0;
    const int g = r - n_;
    for (int k = start_[g]; k < stop_[g]; ++k) s += val_[k] * x[col_[k]];
    return s;
  }
  /// The largest f(c) over the non-zero columns c of a_r (-1 if the row is zero).
  template <class F>
  int max_over_columns(int r, F f) const {
    if (r < n_) return f(r);
    int m = -1;
    const int g = r - n_;
    for (int k = start_[g]; k < stop_[g]; ++k) m = std::max(m, f(col_[k]));
    return m;
  }
  /// y += alpha a_r (y of size ≥ n).
  void axpy(int r, double alpha, double* y) const {
    if (r < n_) {
      y[r] += alpha;
      return;
    }
    const int g = r - n_;
    for (int k = start_[g]; k < stop_[g]; ++k) y[col_[k]] += alpha * val_[k];
  }

 private:
  int n_ = 0, n_ineq_ = 0, n_eq_ = 0;
  // general row g holds its non-zeros at [start_[g], stop_[g]), start_[g] = g·n (room for a
  // dense row), so one sweep down the columns fills every row in column order
  std::vector<int> start_, stop_;  // (n_ineq + n_eq)
  std::vector<int> stop_old_;      // (n_ineq + n_eq) stop_ of the previous sweep
  std::vector<int> constraining_;  // (≤ n + n_ineq)
  std::vector<int> col_;           // (nnz) column indices
  std::vector<double> val_;
  std::vector<int> first_, last_;   // (rows)
  Eigen::VectorXd norm_, lo_, hi_;  // (rows)
};

}  // namespace corniche::qp::detail
