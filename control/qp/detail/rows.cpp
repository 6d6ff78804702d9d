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
  int nnz = 0;
  for (int g = 0; g < n_ineq_ + n_eq_; ++g) {
    start_[g] = nnz;
    const bool eq = g >= n_ineq_;
    const int i = eq ? g - n_ineq_ : g;
    double sq = 0.0;
    int first = n_, last = -1;
    for (int c = 0; c < n_; ++c) {
      const double a = eq ? p.A_eq(i, c) : p.A(i, c);
      if (a == 0.0) continue;
      if (first == n_) first = c;
      last = c;
      col_[nnz] = c;
      val_[nnz] = a;
      ++nnz;
      sq += a * a;
    }
    first_[n_ + g] = first;
    last_[n_ + g] = last;
    norm_[n_ + g] = std::sqrt(sq);
  }
  start_[n_ineq_ + n_eq_] = nnz;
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
