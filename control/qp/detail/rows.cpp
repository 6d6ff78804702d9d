#include "control/qp/detail/rows.hpp"

#include <cmath>

namespace corniche::qp::detail {

RowTable::RowTable(const Dimensions& max) {
  const int general = max.n_ineq + max.n_eq;
  const int rows = max.n + general;
  start_.assign(general + 1, 0);
  col_.assign(static_cast<size_t>(general) * max.n, 0);
  val_.assign(static_cast<size_t>(general) * max.n, 0.0);
  first_.assign(rows, 0);
  last_.assign(rows, 0);
  norm_ = Eigen::VectorXd::Ones(rows);
  lo_ = Eigen::VectorXd::Zero(rows);
  hi_ = Eigen::VectorXd::Zero(rows);
}

void RowTable::set_matrices(const Problem& p) {
  const Dimensions d = p.dimensions();
  n_ = d.n;
  n_ineq_ = d.n_ineq;
  n_eq_ = d.n_eq;
  for (int r = 0; r < n_; ++r) {
    first_[r] = r;
    last_[r] = r;
    norm_[r] = 1.0;
  }
  // Two sweeps down the columns (A and A_eq are column-major: a row-wise scan would stride
  // through memory): count the non-zeros of every row, then fill the rows in column order, so
  // that each row's columns come out sorted.
  const int general = n_ineq_ + n_eq_;
  for (int g = 0; g <= general; ++g) start_[g] = 0;
  for (int c = 0; c < n_; ++c) {
    for (int i = 0; i < n_ineq_; ++i) start_[i + 1] += p.A(i, c) != 0.0;
    for (int i = 0; i < n_eq_; ++i) start_[n_ineq_ + i + 1] += p.A_eq(i, c) != 0.0;
  }
  for (int g = 0; g < general; ++g) start_[g + 1] += start_[g];
  // fill, using first_ of the general rows as the running insertion point
  int* next = first_.data() + n_;
  for (int g = 0; g < general; ++g) next[g] = start_[g];
  auto put = [&](int g, int c, double a) {
    col_[next[g]] = c;
    val_[next[g]] = a;
    ++next[g];
  };
  for (int c = 0; c < n_; ++c) {
    const double* a = p.A.col(c).data();
    for (int i = 0; i < n_ineq_; ++i)
      if (a[i] != 0.0) put(i, c, a[i]);
    const double* e = p.A_eq.col(c).data();
    for (int i = 0; i < n_eq_; ++i)
      if (e[i] != 0.0) put(n_ineq_ + i, c, e[i]);
  }
  for (int g = 0; g < general; ++g) {
    const int b = start_[g], e = start_[g + 1];
    double sq = 0.0;
    for (int k = b; k < e; ++k) sq += val_[k] * val_[k];
    first_[n_ + g] = e > b ? col_[b] : n_;
    last_[n_ + g] = e > b ? col_[e - 1] : -1;
    norm_[n_ + g] = std::sqrt(sq);
  }
}

void RowTable::set_vectors(const Problem& p) {
  lo_.head(n_) = p.lb;
  hi_.head(n_) = p.ub;
  lo_.segment(n_, n_ineq_) = p.l;
  hi_.segment(n_, n_ineq_) = p.u;
  lo_.segment(n_ + n_ineq_, n_eq_) = p.b_eq;
  hi_.segment(n_ + n_ineq_, n_eq_) = p.b_eq;
}

}  // namespace corniche::qp::detail
