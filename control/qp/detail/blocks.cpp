#include "control/qp/detail/blocks.hpp"

#include <algorithm>
#include <cmath>

#include "control/qp/detail/cholesky.hpp"

namespace corniche::qp::detail {

Blocks::Blocks(int max_n) {
  segs_.reserve(static_cast<size_t>(std::max(max_n, 1)));
  end_.assign(static_cast<size_t>(max_n), 0);
  seg_of_.assign(static_cast<size_t>(max_n), 0);
}

void Blocks::find(const Eigen::Ref<const Eigen::MatrixXd>& S) {
  const int n = static_cast<int>(S.rows());
  segs_.clear();
  // reach = the last row coupled (through the lower triangle) to any column so far; a block
  // closes at column c when no row below c is coupled to columns ≤ c. Each column is scanned
  // from the bottom only down to the current reach, so a dense matrix costs n comparisons.
  int reach = -1, start = 0;
  for (int c = 0; c < n; ++c) {
    const double* col = S.col(c).data();
    for (int r = n - 1; r > std::max(reach, c); --r)
      if (col[r] != 0.0) {
        reach = r;
        break;
      }
    reach = std::max(reach, c);
    if (reach != c) continue;
    const bool single = c == start;
    if (single && !segs_.empty() && segs_.back().diagonal && segs_.back().end == start)
      segs_.back().end = c + 1;
    else
      segs_.push_back(Segment{start, c + 1, single});
    start = c + 1;
  }
  for (int k = 0; k < static_cast<int>(segs_.size()); ++k)
    for (int j = segs_[k].begin; j < segs_[k].end; ++j) {
      end_[j] = segs_[k].diagonal ? j + 1 : segs_[k].end;
      seg_of_[j] = k;
    }
}

void Blocks::set_dense(int n) {
  segs_.clear();
  if (n > 0) segs_.push_back(Segment{0, n, false});
  for (int j = 0; j < n; ++j) {
    end_[j] = n;
    seg_of_[j] = 0;
  }
}

int Blocks::cholesky(Eigen::Ref<Eigen::MatrixXd> A) const {
  for (const Segment& s : segs_) {
    const int len = s.end - s.begin;
    if (!s.diagonal) {
      const int fail = cholesky_lower_inplace(A.block(s.begin, s.begin, len, len));
      if (fail >= 0) return s.begin + fail;
      continue;
    }
    for (int i = s.begin; i < s.end; ++i) {
      const double d = A(i, i);
      if (!(d > 0.0) || !std::isfinite(d)) return i;
      A(i, i) = std::sqrt(d);
    }
  }
  return -1;
}

void Blocks::forward(const Eigen::Ref<const Eigen::MatrixXd>& L, double* y, int lo, int hi) const {
  if (hi <= lo) return;
  for (int k = seg_of_[lo]; k < static_cast<int>(segs_.size()) && segs_[k].begin < hi; ++k) {
    const Segment& s = segs_[k];
    const int a = std::max(lo, s.begin), e = std::min(s.end, hi);
    if (s.diagonal) {
      for (int i = a; i < e; ++i) y[i] /= L(i, i);
    } else {
      Eigen::Map<Eigen::VectorXd> ys(y + a, e - a);
      L.block(a, a, e - a, e - a).triangularView<Eigen::Lower>().solveInPlace(ys);
    }
  }
}

void Blocks::backward(const Eigen::Ref<const Eigen::MatrixXd>& L,
                      Eigen::Ref<Eigen::VectorXd> y) const {
  for (const Segment& s : segs_) {
    const int len = s.end - s.begin;
    if (s.diagonal)
      y.segment(s.begin, len).array() /= L.diagonal().segment(s.begin, len).array();
    else
      L.block(s.begin, s.begin, len, len)
          .triangularView<Eigen::Lower>()
          .adjoint()
          .solveInPlace(y.segment(s.begin, len));
  }
}

}  // namespace corniche::qp::detail
