#include "control/qp/detail/rows.hpp"

#include <cmath>

namespace corniche::qp::detail {

RowTable::RowTable(const Dimensions& max) {
  const int general = max.n_ineq + max.n_eq;
  const int rows = max.n + general;
  start_.assign(general, 0);
  stop_.assign(general, 0);
  stop_old_.assign(general, -1);
  constraining_.reserve(static_cast<size_t>(max.n + max.n_ineq));
  col_.assign(static_cast<size_t>(general) * max.n, 0);
  val_.assign(static_cast<size_t>(general) * max.n, 0.0);
  first_.assign(rows, 0);
  last_.assign(rows, 0);
  norm_ = Eigen::VectorXd::Ones(rows);
  lo_ = Eigen::VectorXd::Zero(rows);
  hi_ = Eigen::VectorXd::Zero(rows);
}

RowTable::Sweep RowTable::set_matrices(const Problem& p) {
  const Dimensions d = p.dimensions();
  Sweep sweep;
  sweep.same = d.n == n_ && d.n_ineq == n_ineq_ && d.n_eq == n_eq_;
  n_ = d.n;
  n_ineq_ = d.n_ineq;
  n_eq_ = d.n_eq;
  for (int r = 0; r < n_; ++r) {
    first_[r] = r;
    last_[r] = r;
    norm_[r] = 1.0;
  }
  // One sweep down the columns (A and A_eq are column-major: a row-wise scan would stride
  // through memory) appends each non-zero to its row, so every row comes out sorted and the
  // compressed arrays are canonical: the matrices are unchanged iff every stored entry and
  // row length is. x·0 is 0 for finite x and NaN otherwise, so one sum checks finiteness.
  const int general = n_ineq_ + n_eq_;
  for (int g = 0; g < general; ++g) {
    stop_old_[g] = stop_[g];
    start_[g] = stop_[g] = g * n_;
  }
  bool same = sweep.same;
  double zero = 0.0;
  auto put = [&](int g, int c, double a) {
    const int k = stop_[g]++;
    same = same && col_[k] == c && val_[k] == a;
    col_[k] = c;
    val_[k] = a;
    zero += a * 0.0;
  };
  for (int c = 0; c < n_; ++c) {
    const double* a = p.A.col(c).data();
    for (int i = 0; i < n_ineq_; ++i)
      if (a[i] != 0.0) put(i, c, a[i]);
    const double* e = p.A_eq.col(c).data();
    for (int i = 0; i < n_eq_; ++i)
      if (e[i] != 0.0) put(n_ineq_ + i, c, e[i]);
  }
  for (int g = 0; g < general && same; ++g) same = stop_[g] == stop_old_[g];
  sweep.same = same;
  if (!(zero == 0.0)) {  // locate one non-finite entry (NaN and ±inf are all stored)
    sweep.finite = false;
    for (int g = 0; g < general && sweep.bad_row < 0; ++g)
      for (int k = start_[g]; k < stop_[g]; ++k)
        if (!std::isfinite(val_[k])) {
          sweep.bad_row = g;
          sweep.bad_col = col_[k];
          break;
        }
  }
  for (int g = 0; g < general; ++g) {
    const int b = start_[g], e = stop_[g];
    double sq = 0.0;
    for (int k = b; k < e; ++k) sq += val_[k] * val_[k];
    first_[n_ + g] = e > b ? col_[b] : n_;
    last_[n_ + g] = e > b ? col_[e - 1] : -1;
    norm_[n_ + g] = std::sqrt(sq);
  }
  return sweep;
}

void RowTable::set_vectors(const Problem& p) {
  lo_.head(n_) = p.lb;
  hi_.head(n_) = p.ub;
  lo_.segment(n_, n_ineq_) = p.l;
  hi_.segment(n_, n_ineq_) = p.u;
  lo_.segment(n_ + n_ineq_, n_eq_) = p.b_eq;
  hi_.segment(n_ + n_ineq_, n_eq_) = p.b_eq;
  constraining_.clear();
  for (int r = 0; r < n_ + n_ineq_; ++r)
    if (norm_[r] != 0.0 && (std::isfinite(lo_[r]) || std::isfinite(hi_[r])))
      constraining_.push_back(r);
}

}  // namespace corniche::qp::detail
