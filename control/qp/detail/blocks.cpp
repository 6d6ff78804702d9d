#include "control/qp/detail/blocks.hpp"

#include <algorithm>
#include <cmath>

#include "control/qp/detail/cholesky.hpp"

namespace corniche::qp::detail {
namespace {

// Strip width of the blocked products: Eigen's packing buffers (inner x outer strips of 32 by
// ≤ 500 rows) stay on the stack, so nothing allocates.
constexpr int kStrip = 32;

// Y ← T⁻¹ Y, T lower triangular (m x m), Y (m x c) with c ≤ kStrip: diagonal blocks of kStrip
// solved in place, the rows below updated by one product each.
void lower_solve(const Eigen::Ref<const Eigen::MatrixXd>& T, Eigen::Ref<Eigen::MatrixXd> Y) {
  const int m = static_cast<int>(T.rows());
  for (int i = 0; i < m; i += kStrip) {
    const int w = std::min(kStrip, m - i);
    T.block(i, i, w, w).triangularView<Eigen::Lower>().solveInPlace(Y.middleRows(i, w));
    if (i + w < m)
      Y.middleRows(i + w, m - i - w).noalias() -=
          T.block(i + w, i, m - i - w, w) * Y.middleRows(i, w);
  }
}

}  // namespace

Blocks::Blocks(int max_n) {
  segs_.reserve(static_cast<size_t>(std::max(max_n, 1)));
  end_.assign(static_cast<size_t>(max_n), 0);
  seg_of_.assign(static_cast<size_t>(max_n), 0);
  coupled_.assign(static_cast<size_t>(std::max(max_n, 1)), 0);
}

void Blocks::find(const Eigen::Ref<const Eigen::MatrixXd>& S, int tail) {
  const int n = static_cast<int>(S.rows());
  const int b = n - std::clamp(tail, 0, n);
  n_ = n;
  border_ = b;
  segs_.clear();
  // reach = the last row coupled (through the lower triangle) to any column so far; a block
  // closes at column c when no row below c is coupled to columns ≤ c. Each column is scanned
  // from the bottom only down to the current reach, so a dense matrix costs n comparisons.
  // Rows of the border are left out: they may be coupled to anything.
  int reach = -1, start = 0;
  for (int c = 0; c < b; ++c) {
    const double* col = S.col(c).data();
    for (int r = b - 1; r > std::max(reach, c); --r)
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
  const int leading = static_cast<int>(segs_.size());
  if (b < n) segs_.push_back(Segment{b, n, false});
  for (int k = 0; k < static_cast<int>(segs_.size()); ++k) {
    const Segment& s = segs_[k];
    coupled_[k] = 0;
    if (k < leading && b < n)
      coupled_[k] = !S.block(b, s.begin, n - b, s.end - s.begin).isZero(0.0);
    for (int j = s.begin; j < s.end; ++j) {
      end_[j] = coupled_[k] ? n : (s.diagonal ? j + 1 : s.end);
      seg_of_[j] = k;
    }
  }
}

void Blocks::set_dense(int n) {
  segs_.clear();
  n_ = n;
  border_ = n;
  if (n > 0) segs_.push_back(Segment{0, n, false});
  coupled_[0] = 0;
  for (int j = 0; j < n; ++j) {
    end_[j] = n;
    seg_of_[j] = 0;
  }
}

int Blocks::cholesky(Eigen::Ref<Eigen::MatrixXd> A) const {
  const int b = border_, nb = n_ - border_;
  for (int k = 0; k < static_cast<int>(segs_.size()); ++k) {
    const Segment& s = segs_[k];
    const int len = s.end - s.begin;
    if (s.begin >= b) {  // the border, after every leading block has updated it
      const int fail = cholesky_lower_inplace(A.block(s.begin, s.begin, len, len));
      if (fail >= 0) return s.begin + fail;
      continue;
    }
    if (!s.diagonal) {
      const int fail = cholesky_lower_inplace(A.block(s.begin, s.begin, len, len));
      if (fail >= 0) return s.begin + fail;
    } else {
      for (int i = s.begin; i < s.end; ++i) {
        const double d = A(i, i);
        if (!(d > 0.0) || !std::isfinite(d)) return i;
        A(i, i) = std::sqrt(d);
      }
    }
    if (!coupled_[k]) continue;
    // border rows of this block: L_Bs = S_Bs L_ss⁻ᵀ, then S_BB −= L_Bs L_Bsᵀ (lower part, in
    // strips of kStrip columns and of kStrip inner columns: Eigen's product buffers stay on
    // the stack)
    auto LBs = A.block(b, s.begin, nb, len);
    if (s.diagonal) {
      LBs.array().rowwise() /= A.diagonal().segment(s.begin, len).transpose().array();
    } else {
      // blocked by kStrip columns: X_i = (S_i − Σ_{p<i} X_p L_ipᵀ) L_ii⁻ᵀ
      const auto Lss = A.block(s.begin, s.begin, len, len);
      for (int i = 0; i < len; i += kStrip) {
        const int w = std::min(kStrip, len - i);
        for (int q = 0; q < i; q += kStrip)
          LBs.middleCols(i, w).noalias() -=
              LBs.middleCols(q, kStrip) * Lss.block(i, q, w, kStrip).transpose();
        Lss.block(i, i, w, w)
            .triangularView<Eigen::Lower>()
            .adjoint()
            .template solveInPlace<Eigen::OnTheRight>(LBs.middleCols(i, w));
      }
    }
    for (int i = 0; i < len; i += kStrip) {
      const int w = std::min(kStrip, len - i);
      for (int j = 0; j < nb; j += kStrip) {
        const int c = std::min(kStrip, nb - j);
        A.block(b + j, b + j, nb - j, c).noalias() -=
            LBs.block(j, i, nb - j, w) * LBs.block(j, i, c, w).transpose();
      }
    }
  }
  return -1;
}

void Blocks::forward(const Eigen::Ref<const Eigen::MatrixXd>& L, double* y, int lo, int hi) const {
  if (hi <= lo) return;
  const int b = border_, nb = n_ - border_;
  const bool into_border = hi > b;
  for (int k = seg_of_[lo]; k < static_cast<int>(segs_.size()) && segs_[k].begin < hi; ++k) {
    const Segment& s = segs_[k];
    const int a = std::max(lo, s.begin), e = std::min(s.end, hi);
    Eigen::Map<Eigen::VectorXd> ys(y + a, e - a);
    if (s.diagonal) {
      for (int i = a; i < e; ++i) y[i] /= L(i, i);
    } else {
      L.block(a, a, e - a, e - a).triangularView<Eigen::Lower>().solveInPlace(ys);
    }
    // a leading block passes its part on to the border (skipped where y is zero on it: rows
    // of other blocks, e.g. a contact's force bounds, leave the rest of y at zero)
    if (s.begin < b && into_border && coupled_[k] && !ys.isZero(0.0)) {
      Eigen::Map<Eigen::VectorXd> yb(y + b, nb);
      yb.noalias() -= L.block(b, a, nb, e - a) * ys;
    }
  }
}

void Blocks::forward_columns(const Eigen::Ref<const Eigen::MatrixXd>& L,
                             Eigen::Ref<Eigen::MatrixXd> Y, const int* lo, char* touch) const {
  const int k = static_cast<int>(Y.cols());
  const int b = border_, nb = n_ - border_;
  for (int q = 0; q < static_cast<int>(segs_.size()); ++q) {
    const Segment& s = segs_[q];
    const int len = s.end - s.begin;
    char* t = touch + static_cast<std::ptrdiff_t>(q) * k;
    for (int j = 0; j < k; ++j) t[j] = lo[j] < s.end && !Y.col(j).segment(s.begin, len).isZero(0.0);
    const bool pass_on = s.begin < b && coupled_[q];
    for (int j0 = 0; j0 < k;) {
      if (!t[j0]) {
        ++j0;
        continue;
      }
      int j1 = j0 + 1;
      while (j1 < k && t[j1] && j1 - j0 < kStrip) ++j1;
      auto Ys = Y.block(s.begin, j0, len, j1 - j0);
      if (s.diagonal)
        Ys.array().colwise() /= L.diagonal().segment(s.begin, len).array();
      else
        lower_solve(L.block(s.begin, s.begin, len, len), Ys);
      // a leading block passes its part on to the border, as forward() does
      if (pass_on)
        for (int i = 0; i < len; i += kStrip) {
          const int w = std::min(kStrip, len - i);
          Y.block(b, j0, nb, j1 - j0).noalias() -=
              L.block(b, s.begin + i, nb, w) * Ys.middleRows(i, w);
        }
      j0 = j1;
    }
  }
}

void Blocks::backward(const Eigen::Ref<const Eigen::MatrixXd>& L,
                      Eigen::Ref<Eigen::VectorXd> y) const {
  const int b = border_, nb = n_ - border_;
  // the border first (its rows of L hold the coupling), then each leading block
  for (int k = static_cast<int>(segs_.size()) - 1; k >= 0; --k) {
    const Segment& s = segs_[k];
    const int len = s.end - s.begin;
    if (s.begin < b && coupled_[k])
      y.segment(s.begin, len).noalias() -= L.block(b, s.begin, nb, len).transpose() * y.tail(nb);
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
