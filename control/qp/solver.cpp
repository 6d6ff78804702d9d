// Dual active-set method on the least-distance form of the QP (Arnström, Bemporad, Axehill,
// "A dual active-set solver for embedded quadratic programming using recursive LDLᵀ updates",
// IEEE TAC 2022; the method DAQP implements).
//
// With H = LLᵀ and the unconstrained minimiser x_u = -H⁻¹g, the substitution v = Lᵀ(x - x_u)
// turns the QP into   min ½‖v‖²  s.t.  m_kᵀ v ≤ d_k,   m_k = L⁻¹ σ a_kᵀ,  d_k = σ(b_k - a_k x_u)
// (σ = +1 for an upper side or an equality, -1 for a lower side). Its dual is a non-negative
// least-squares problem in μ on the Gram matrix M Mᵀ, solved over a working set W whose Gram
// factor is updated row by row (detail/gram_ldl). μ stays dual feasible throughout; x follows
// from x = x_u + L⁻ᵀ v, v = -M_Wᵀ μ. A semidefinite H is handled by proximal-point rounds on
// H + εI (warm-started from the previous round's working set).
#include "control/qp/solver.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <limits>
#include <vector>

#include "control/qp/detail/blocks.hpp"
#include "control/qp/detail/cholesky.hpp"
#include "control/qp/detail/gram_ldl.hpp"
#include "control/qp/detail/rows.hpp"

namespace corniche::qp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Relative pivot of H below which the factor is too ill-conditioned to use without ε.
constexpr double kSingularPivot = 1e-10;

struct Entry {
  int row = 0;
  signed char side = 1;  // +1 upper side or equality, -1 lower side
  int slot = 0;          // column of M holding m = L⁻¹ σ aᵀ
  int lo = 0, hi = 0;    // support [lo, hi) of m
};

// a[lo, hi) · b[lo, hi): a plain loop for the short supports of contact rows, Eigen's
// vectorised dot for long ones
double support_dot(const double* a, const double* b, int lo, int hi) {
  if (hi - lo <= 8) {
    double s = 0.0;
    for (int i = lo; i < hi; ++i) s += a[i] * b[i];
    return s;
  }
  using CMap = Eigen::Map<const Eigen::VectorXd>;
  return CMap(a + lo, hi - lo).dot(CMap(b + lo, hi - lo));
}

}  // namespace

struct Solver::Workspace {
  Workspace(const Dimensions& mx, const Settings& s)
      : max(mx),
        settings(s),
        rows(mx),
        L(Eigen::MatrixXd::Zero(mx.n, mx.n)),
        H_last(Eigen::MatrixXd::Zero(mx.n, mx.n)),
        blocks(mx.n),
        M(Eigen::MatrixXd::Zero(mx.n, mx.n + 1)),
        gram(mx.n + 1),
        gram_block(Eigen::MatrixXd::Zero(mx.n + 1, mx.n + 1)),
        scratch(Eigen::VectorXd::Zero(mx.n + 1)) {
    const int rows_max = mx.n + mx.n_ineq + mx.n_eq;
    W.resize(mx.n + 1);
    free_slots.reserve(mx.n + 1);
    pos.assign(rows_max, -1);
    row_end.assign(mx.n_ineq + mx.n_eq, 0);
    bound_state.assign(mx.n, 0);
    ineq_state.assign(mx.n_ineq, 0);
    dropped.assign(rows_max, 0);
    cand_row.assign(mx.n + 1, 0);
    cand_lo.assign(mx.n + 1, 0);
    cand_side.assign(mx.n + 1, 0);
    keep.assign(mx.n + 1, 0);
    touch.assign(static_cast<size_t>(std::max(mx.n, 1)) * (mx.n + 1), 0);
    for (auto* v : {&dW, &mu, &mustar, &coef, &r}) *v = Eigen::VectorXd::Zero(mx.n + 1);
    for (auto* v : {&g_eff, &xu, &x, &v, &xk, &hx, &dir}) *v = Eigen::VectorXd::Zero(mx.n);
    x_out = Eigen::VectorXd::Zero(mx.n);
    y_eq = Eigen::VectorXd::Zero(mx.n_eq);
    y_ineq = Eigen::VectorXd::Zero(mx.n_ineq);
    y_bounds = Eigen::VectorXd::Zero(mx.n);
    msg[0] = '\0';
  }

  Dimensions max, dims;
  Settings settings;
  detail::RowTable rows;

  // factor of H (+ εI in proximal mode), (n x n) lower
  Eigen::MatrixXd L;
  // copies of the data last factorised / compressed: an Update flag with identical data is free
  // (A and A_eq are compared by the compression sweep itself: RowTable::set_matrices)
  Eigen::MatrixXd H_last;
  bool factor_valid = false;
  bool structure_valid = false;
  // Where L comes from: the Cholesky of problem.H, or a caller's factor (solve_factored). With
  // an upper factor F (H = F Fᵀ), m_k = F⁻¹a_k is supported on the columns up to a_k's last
  // non-zero, with a lower one from its first: the triangular solves and the Gram products
  // only run over that support.
  enum class Source { Own, GivenLower, GivenUpper } source = Source::Own;
  bool upper() const { return source == Source::GivenUpper; }
  // An upper factor whose columns [tri, n) are zero above the diagonal (decoupled variables,
  // such as padded contact slots): the triangular solves only run over [0, tri).
  int tri = 0;
  // With a lower factor, m_k runs from a_k's first non-zero to the largest block end of its
  // non-zeros (detail/blocks: L has H's block-diagonal structure): the end of the block holding
  // the last one, or n if an earlier one lies in a leading block coupled to the border (L⁻¹
  // carries that block's part into the border although the last non-zero's block does not).
  // The general rows' ends are computed once per rebuild (set_supports).
  int sup_lo(int row) const { return upper() ? 0 : rows.first(row); }
  int sup_hi(int row) const {
    if (row >= dims.n) return row_end[row - dims.n];
    return upper() ? row + 1 : blocks.block_end(row);
  }
  int support_end(int row) const {
    const int last = rows.last(row);
    if (last < 0) return 0;
    if (upper()) return last + 1;
    const int end = blocks.block_end(last);
    // without a border the block ends grow with the column; with one, a row reaching back
    // before its last non-zero's block may touch a coupled block
    if (end == dims.n || blocks.border() == dims.n ||
        rows.first(row) >= blocks.segment(blocks.segment_of(last)).begin)
      return end;
    return rows.max_over_columns(row, [this](int c) { return blocks.block_end(c); });
  }
  // Every general row's support end, for the rows and the factor of this solve: called where
  // the working set is rebuilt, which every change of either forces.
  void set_supports() {
    for (int row = dims.n; row < rows.size(); ++row) row_end[row - dims.n] = support_end(row);
  }
  std::vector<int> row_end;  // (n_ineq + n_eq) support ends of the general rows
  // block-diagonal structure of H (Own) or one dense block (GivenLower)
  detail::Blocks blocks;
  bool proximal = false;
  double eps = 0.0;
  double h_scale = 1.0;

  // working set
  Eigen::MatrixXd M;  // (n x n+1) one column per slot
  std::vector<int> free_slots;
  std::vector<Entry> W;  // (n+1), first nw used
  int nw = 0;
  // W[0, np) are equalities in slots 0 … np-1 (the rebuild adds them first, into the first
  // free slots, and they are never removed): runs of them are blocks of adjacent columns
  int np = 0;
  bool ws_valid = false;                 // W, M and gram agree with the current L and rows
  std::vector<int> pos;                  // (rows) position in W or -1
  std::vector<signed char> bound_state;  // (n) warm-start side per bound
  std::vector<signed char> ineq_state;   // (n_ineq) warm-start side per inequality row
  std::vector<char> dropped;             // (rows) equality dropped as linearly dependent
  detail::GramLdl gram;
  // the blocked rebuild's workspace: its rows (candidates), their Gram matrix, which segments
  // of H each row's m touches
  Eigen::MatrixXd gram_block;  // (n+1 x n+1)
  std::vector<int> cand_row, cand_lo;
  std::vector<signed char> cand_side;
  std::vector<char> keep;                   // (n+1)
  std::vector<char> touch;                  // (segments x (n+1))
  Eigen::VectorXd dW, mu, mustar, coef, r;  // (n+1)
  Eigen::VectorXd scratch;                  // (n+1)

  Eigen::VectorXd g_eff, xu, x, v, xk, hx, dir;  // (n)
  Eigen::VectorXd x_out, y_eq, y_ineq, y_bounds;
  int iterations = 0;
  bool solved_once = false;
  bool hand_states = false;  // states set by hand since the last solve: kept over a size change
  std::array<char, 200> msg{};

  const char* say(const char* fmt, ...) {
    va_list args;
    va_start(args, fmt);
    std::vsnprintf(msg.data(), msg.size(), fmt, args);
    va_end(args);
    return msg.data();
  }

  const char* row_name(int row, char* buf, size_t size) const {
    const int n = dims.n, ni = dims.n_ineq;
    if (row < n)
      std::snprintf(buf, size, "bound %d", row);
    else if (row < n + ni)
      std::snprintf(buf, size, "inequality row %d", row - n);
    else
      std::snprintf(buf, size, "equality row %d", row - n - ni);
    return buf;
  }

  // ---- validation -------------------------------------------------------------------------
  const char* validate(const Problem& p, unsigned changed, bool check_h) {
    const Dimensions d = p.dimensions();
    if (d.n > max.n || d.n_eq > max.n_eq || d.n_ineq > max.n_ineq)
      return say("dimensions (n %d, n_eq %d, n_ineq %d) exceed the solver's maximum (%d, %d, %d)",
                 d.n, d.n_eq, d.n_ineq, max.n, max.n_eq, max.n_ineq);
    if (check_h && (p.H.rows() != d.n || p.H.cols() != d.n))
      return say("H is not n x n (n = %d)", d.n);
    if (p.A_eq.rows() != d.n_eq || p.A_eq.cols() != d.n)
      return say("A_eq is not n_eq x n (%d x %d)", d.n_eq, d.n);
    if (p.A.rows() != d.n_ineq || p.A.cols() != d.n)
      return say("A is not n_ineq x n (%d x %d)", d.n_ineq, d.n);
    if (p.u.size() != d.n_ineq) return say("u has size %d, l has %d", int(p.u.size()), d.n_ineq);
    if (p.lb.size() != d.n || p.ub.size() != d.n) return say("lb or ub is not of size n = %d", d.n);
    if (check_h && (changed & UpdateHessian)) {
      for (int c = 0; c < d.n; ++c) {
        if (p.H.col(c).segment(c, d.n - c).allFinite()) continue;
        for (int r2 = c; r2 < d.n; ++r2)
          if (!std::isfinite(p.H(r2, c))) return say("H(%d, %d) is not finite", r2, c);
      }
    }
    // A and A_eq are checked for finite entries by RowTable::set_matrices
    for (int i = 0; i < d.n; ++i)
      if (!std::isfinite(p.g[i])) return say("g[%d] is not finite", i);
    for (int i = 0; i < d.n_eq; ++i)
      if (!std::isfinite(p.b_eq[i])) return say("b_eq[%d] is not finite", i);
    for (int i = 0; i < d.n_ineq; ++i) {
      if (std::isnan(p.l[i]) || std::isnan(p.u[i])) return say("l[%d] or u[%d] is NaN", i, i);
      if (p.l[i] > p.u[i]) return say("l[%d] = %g > u[%d] = %g", i, p.l[i], i, p.u[i]);
      if (p.l[i] == kInf || p.u[i] == -kInf)
        return say(
            "inequality row %d has an infinite "
            "bound on the wrong side",
            i);
    }
    for (int i = 0; i < d.n; ++i) {
      if (std::isnan(p.lb[i]) || std::isnan(p.ub[i])) return say("lb[%d] or ub[%d] is NaN", i, i);
      if (p.lb[i] > p.ub[i]) return say("lb[%d] = %g > ub[%d] = %g", i, p.lb[i], i, p.ub[i]);
      if (p.lb[i] == kInf || p.ub[i] == -kInf)
        return say(
            "bound %d is infinite on the wrong "
            "side",
            i);
    }
    return nullptr;
  }

  // ---- factorisation of H -----------------------------------------------------------------
  void load_h(const Problem& p, double shift) {
    const int n = dims.n;
    for (int c = 0; c < n; ++c) L.col(c).segment(c, n - c) = p.H.col(c).segment(c, n - c);
    L.diagonal().head(n).array() += shift;
  }

  // True if the lower triangle of H equals the one last factorised.
  bool same_hessian(const Problem& p) const {
    const int n = dims.n;
    for (int c = 0; c < n; ++c)
      if (!(H_last.col(c).segment(c, n - c).array() == p.H.col(c).segment(c, n - c).array()).all())
        return false;
    return true;
  }

  // Returns false (message set) if H is not convex.
  bool factor(const Problem& p) {
    const int n = dims.n;
    h_scale = 1.0;
    for (int i = 0; i < n; ++i) h_scale = std::max(h_scale, std::abs(p.H(i, i)));
    proximal = false;
    eps = 0.0;
    load_h(p, 0.0);
    blocks.find(L.topLeftCorner(n, n), p.dense_tail);
    int fail = blocks.cholesky(L.topLeftCorner(n, n));
    if (fail < 0) {
      const double min_pivot = n > 0 ? L.diagonal().head(n).array().square().minCoeff() : 1.0;
      if (min_pivot >= kSingularPivot * h_scale) return true;
    }
    // semidefinite or non-convex: H + τI must be positive definite for H to be convex
    load_h(p, settings.nonconvex_tolerance * h_scale);
    fail = blocks.cholesky(L.topLeftCorner(n, n));
    if (fail >= 0) {
      say("H has negative curvature (Cholesky pivot %d fails even with H + %gI)", fail,
          settings.nonconvex_tolerance * h_scale);
      return false;
    }
    eps = std::max(settings.proximal_epsilon, 10.0 * settings.nonconvex_tolerance) * h_scale;
    load_h(p, eps);
    blocks.cholesky(L.topLeftCorner(n, n));
    proximal = true;
    return true;
  }

  // ---- working-set bookkeeping ------------------------------------------------------------
  double bound_of(int row, int side) const { return side > 0 ? rows.hi(row) : rows.lo(row); }
  signed char& state(int row) { return row < dims.n ? bound_state[row] : ineq_state[row - dims.n]; }
  void clear_states() {
    std::fill(bound_state.begin(), bound_state.end(), 0);
    std::fill(ineq_state.begin(), ineq_state.end(), 0);
  }

  // m = L⁻¹ σ aᵀ into slot column, on its support [sup_lo, sup_hi) only: every reader of M
  // stays inside a row's support, so the rest of the column is never written or read.
  void compute_m(int row, int side, int slot) {
    auto m = M.col(slot);
    const int lo = sup_lo(row), hi = sup_hi(row);
    if (hi <= lo) return;
    m.segment(lo, hi - lo).setZero();
    rows.axpy(row, static_cast<double>(side), m.data());
    if (upper()) {
      const int h = std::min(hi, tri);
      if (hi > h) m.segment(h, hi - h).array() /= L.diagonal().segment(h, hi - h).array();
      L.topLeftCorner(h, h).triangularView<Eigen::Upper>().solveInPlace(m.head(h));
    } else
      blocks.forward(L, m.data(), lo, hi);
  }
  // ‖m‖² of a row computed by compute_m
  double m_norm2(int row, int slot) const {
    const int lo = sup_lo(row), hi = sup_hi(row);
    return hi > lo ? M.col(slot).segment(lo, hi - lo).squaredNorm() : 0.0;
  }

  // y ← F⁻¹ y and y ← F⁻ᵀ y (y of size n) for the factor in L.
  void forward_solve(Eigen::Ref<Eigen::VectorXd> y) const {
    const int n = dims.n;
    if (upper()) {
      y.tail(n - tri).array() /= L.diagonal().segment(tri, n - tri).array();
      L.topLeftCorner(tri, tri).triangularView<Eigen::Upper>().solveInPlace(y.head(tri));
    } else
      blocks.forward(L, y.data(), 0, n);
  }
  void back_solve(Eigen::Ref<Eigen::VectorXd> y) const {
    const int n = dims.n;
    if (upper()) {
      y.tail(n - tri).array() /= L.diagonal().segment(tri, n - tri).array();
      L.topLeftCorner(tri, tri).triangularView<Eigen::Upper>().adjoint().solveInPlace(y.head(tri));
    } else
      blocks.backward(L, y.head(n));
  }

  // ½‖Fᵀx‖² + gᵀx from the caller's factor, column by column (no temporary).
  double factored_objective(const Problem& p) const {
    const int n = dims.n;
    double quad = 0.0;
    for (int j = 0; j < n; ++j) {
      const double fx = upper() ? L.col(j).head(j + 1).dot(x_out.head(j + 1))
                                : L.col(j).segment(j, n - j).dot(x_out.segment(j, n - j));
      quad += fx * fx;
    }
    return 0.5 * quad + p.g.dot(x_out.head(n));
  }

  // Copies a caller's factor into L (F null: already there); returns a message if unusable.
  const char* load_factor(const Eigen::Ref<const Eigen::MatrixXd>* F, Triangle triangle) {
    const int n = dims.n;
    if (F && (F->rows() != n || F->cols() != n)) return say("factor is not n x n (n = %d)", n);
    const bool up = triangle == Triangle::Upper;
    if (F)
      for (int c = 0; c < n; ++c) {
        const int lo = up ? 0 : c, len = up ? c + 1 : n - c;
        if (!F->col(c).segment(lo, len).allFinite())
          return say("factor column %d is not finite", c);
        L.col(c).segment(lo, len) = F->col(c).segment(lo, len);
      }
    double dmax = 0.0;
    for (int c = 0; c < n; ++c) dmax = std::max(dmax, std::abs(L(c, c)));
    for (int c = 0; c < n; ++c)
      if (!(L(c, c) > 1e-8 * dmax))
        return say("factor diagonal %d = %g is not positive (relative to %g)", c, L(c, c), dmax);
    source = up ? Source::GivenUpper : Source::GivenLower;
    blocks.set_dense(n);
    tri = n;
    if (up)
      while (tri > 0 && L.col(tri - 1).head(tri - 1).isZero(0.0)) --tri;
    proximal = false;
    eps = 0.0;
    h_scale = 1.0;
    return nullptr;
  }

  double compute_d(const Entry& e) const {
    return e.side * (bound_of(e.row, e.side) - rows.dot(e.row, xu.data()));
  }

  // Gram row of slot against W, then the candidate pivot.
  double prepare(int row, int slot) {
    auto m = M.col(slot);
    const int row_lo = sup_lo(row), row_hi = sup_hi(row);
    for (int k = 0; k < nw; ++k) {
      const int lo = std::max(row_lo, W[k].lo), hi = std::min(row_hi, W[k].hi);
      r[k] = support_dot(M.col(W[k].slot).data(), m.data(), lo, hi);
    }
    return gram.prepare(r.data(), m_norm2(row, slot));
  }

  void append(int row, int side, int slot, double mu_new) {
    gram.append();
    W[nw] = Entry{row, static_cast<signed char>(side), slot, sup_lo(row), sup_hi(row)};
    if (np == nw && slot == nw && rows.is_equality(row)) ++np;
    mu[nw] = mu_new;
    dW[nw] = compute_d(W[nw]);
    pos[row] = nw;
    ++nw;
  }

  void remove(int k) {
    if (k < np) np = k;  // (equalities are never removed; kept correct anyway)
    pos[W[k].row] = -1;
    free_slots.push_back(W[k].slot);
    gram.remove(k);
    for (int i = k + 1; i < nw; ++i) {
      W[i - 1] = W[i];
      mu[i - 1] = mu[i];
      dW[i - 1] = dW[i];
      pos[W[i - 1].row] = i - 1;
    }
    --nw;
  }

  void clear_working_set() {
    for (int k = 0; k < nw; ++k) pos[W[k].row] = -1;
    nw = 0;
    np = 0;
    gram.clear();
    free_slots.clear();
    for (int s = dims.n; s >= 0; --s) free_slots.push_back(s);
  }

  // Adds a row during a rebuild; returns false if it is dependent on W (then it is skipped).
  // W never holds more than n rows: n independent rows span Rⁿ, so a further row is dependent
  // whatever its computed pivot says (on an ill-conditioned Gram factor rounding can leave a
  // pivot far above zero_tolerance). The cap also keeps one of the n+1 slots always free.
  bool try_add(int row, int side) {
    if (nw >= dims.n) return false;
    const int slot = free_slots.back();
    compute_m(row, side, slot);
    const double s = m_norm2(row, slot);
    const double pivot = prepare(row, slot);
    if (!(pivot > settings.zero_tolerance * s)) return false;
    free_slots.pop_back();
    append(row, side, slot, 0.0);
    return true;
  }

  // Rebuilds W from the equalities and the warm-start states: at once (rebuild_blocked) when
  // the factor is H's own or a caller's lower one, else (or if an equality turns out
  // dependent) row by row.
  void rebuild() {
    set_supports();
    clear_working_set();
    if (settings.blocked_rebuild && !upper() && rebuild_blocked()) {
      ws_valid = true;
      return;
    }
    clear_working_set();
    const int n = dims.n, ni = dims.n_ineq, ne = dims.n_eq;
    for (int i = 0; i < ne; ++i) {
      const int row = n + ni + i;
      dropped[row] = (rows.norm(row) > 0.0 && try_add(row, 1)) ? 0 : 1;
    }
    if (settings.warm_start)
      for (int row = 0; row < n + ni; ++row) {
        const int side = state(row);
        if (side == 0) continue;
        if (nw >= n || !std::isfinite(bound_of(row, side)) || rows.norm(row) == 0.0 ||
            !try_add(row, side))
          state(row) = 0;
      }
    ws_valid = true;
  }

  // The rebuild's rows all at once, with the result of try_add row by row (same rows kept,
  // same order, same slots; sums in another order): their m = L⁻¹σaᵀ by a blocked forward
  // solve over H's blocks (detail/blocks), their Gram matrix by one product per pair of
  // column runs on each block, and its LDLᵀ in one pass (detail/gram_ldl), instead of a
  // triangular solve, |W| dot products and a forward substitution per row. Returns false,
  // leaving W to be cleared and rebuilt row by row, when an equality is dependent (try_add
  // drops it and the equalities' slots must stay their positions) or there are more than n
  // rows (then some are dependent whatever their pivots say: try_add's cap).
  bool rebuild_blocked() {
    const int n = dims.n, ni = dims.n_ineq, ne = dims.n_eq;
    int k = 0, k_eq = 0;
    for (int i = 0; i < ne; ++i) {
      const int row = n + ni + i;
      dropped[row] = rows.norm(row) > 0.0 ? 0 : 1;
      if (dropped[row]) continue;
      if (k >= n) return false;
      cand_row[k] = row;
      cand_side[k++] = 1;
    }
    k_eq = k;
    if (settings.warm_start)
      for (int row = 0; row < n + ni; ++row) {
        const int side = state(row);
        if (side == 0) continue;
        if (!std::isfinite(bound_of(row, side)) || rows.norm(row) == 0.0) {
          state(row) = 0;
          continue;
        }
        if (k >= n) return false;
        cand_row[k] = row;
        cand_side[k++] = static_cast<signed char>(side);
      }
    if (k == 0) return true;
    // slots 0 … k-1 (clear_working_set left them at the back of free_slots)
    for (int j = 0; j < k; ++j) {
      const int row = cand_row[j];
      const int lo = sup_lo(row);
      const int from = blocks.segment(blocks.segment_of(lo)).begin;
      auto m = M.col(j);
      m.segment(from, n - from).setZero();
      rows.axpy(row, static_cast<double>(cand_side[j]), m.data());
      cand_lo[j] = lo;
    }
    auto Mk = M.topLeftCorner(n, k);
    blocks.forward_columns(L.topLeftCorner(n, n), Mk, cand_lo.data(), touch.data());
    // G = M_kᵀ M_k, block by block over the columns non-zero there (lower triangle)
    auto G = gram_block.topLeftCorner(k, k);
    G.setZero();
    constexpr int kStrip = 32;  // product strips: Eigen's buffers stay on the stack
    for (int q = 0; q < blocks.segment_count(); ++q) {
      const auto& seg = blocks.segment(q);
      const char* t = touch.data() + static_cast<std::ptrdiff_t>(q) * k;
      const int len = seg.end - seg.begin;
      for (int b0 = 0; b0 < k;) {  // run [b0, b1) of touched columns, ≤ kStrip
        if (!t[b0]) {
          ++b0;
          continue;
        }
        int b1 = b0 + 1;
        while (b1 < k && t[b1] && b1 - b0 < kStrip) ++b1;
        auto add = [&](int a0, int a1) {  // G[b0, b1) x [a0, a1) += on this block's rows
          for (int i = 0; i < len; i += kStrip) {
            const int w = std::min(kStrip, len - i);
            G.block(b0, a0, b1 - b0, a1 - a0).noalias() +=
                Mk.block(seg.begin + i, b0, w, b1 - b0).transpose() *
                Mk.block(seg.begin + i, a0, w, a1 - a0);
          }
        };
        for (int a0 = 0; a0 < b0;) {  // the runs before this one, then itself
          if (!t[a0]) {
            ++a0;
            continue;
          }
          int a1 = a0 + 1;
          while (a1 < b0 && t[a1] && a1 - a0 < kStrip) ++a1;
          add(a0, a1);
          a0 = a1;
        }
        add(b0, b1);
        b0 = b1;
      }
    }
    for (int j = 0; j < k; ++j) keep[j] = 1;
    gram.factor(G, settings.zero_tolerance, n, keep.data());
    for (int j = 0; j < k_eq; ++j)
      if (!keep[j]) return false;
    free_slots.clear();
    for (int sl = n; sl >= k; --sl) free_slots.push_back(sl);
    for (int j = 0; j < k; ++j) {
      const int row = cand_row[j];
      if (!keep[j]) {
        state(row) = 0;
        free_slots.push_back(j);
        continue;
      }
      W[nw] = Entry{row, cand_side[j], j, sup_lo(row), sup_hi(row)};
      if (np == nw && j == nw && rows.is_equality(row)) ++np;
      mu[nw] = 0.0;
      dW[nw] = compute_d(W[nw]);
      pos[row] = nw;
      ++nw;
    }
    return true;
  }

  // ---- the dual active-set iterations -----------------------------------------------------
  // out = Σ_k c_k m_k over W (out of size n). Runs of the equality prefix with one support
  // (e.g. all contact rows) are adjacent columns of M: one matrix-vector product each; the
  // other rows (mostly a few entries: friction rows, bounds) by plain loops, where Eigen's
  // set-up would cost more than the arithmetic.
  void combine(const double* c, Eigen::Ref<Eigen::VectorXd> out) const {
    out.setZero();
    double* __restrict o = out.data();
    auto axpy = [&](int k) {
      const double* __restrict m = M.col(W[k].slot).data();
      const double a = c[k];
      for (int i = W[k].lo; i < W[k].hi; ++i) o[i] += a * m[i];
    };
    for (int k = 0; k < np;) {
      int e = k + 1;
      while (e < np && W[e].lo == W[k].lo && W[e].hi == W[k].hi) ++e;
      const int lo = W[k].lo, len = W[k].hi - W[k].lo;
      if (e - k > 1 && len > 0)
        out.segment(lo, len).noalias() +=
            M.block(lo, k, len, e - k) * Eigen::Map<const Eigen::VectorXd>(c + k, e - k);
      else
        for (int j = k; j < e; ++j) axpy(j);
      k = e;
    }
    for (int k = np; k < nw; ++k) axpy(k);
  }

  void compute_x() {  // x = x_u + L⁻ᵀv, v = -M_Wᵀμ
    const int n = dims.n;
    auto vv = v.head(n);
    combine(mu.data(), vv);
    back_solve(vv);
    x.head(n) = xu.head(n) - vv;
  }

  // Most violated row outside W (scaled by its norm); returns -1 if none beyond tolerance.
  int most_violated(int* side_out) const {
    const int n = dims.n;  // equalities are never added: constraining() has none
    const double xn = n > 0 ? x.head(n).lpNorm<Eigen::Infinity>() : 0.0;
    const double tol = settings.primal_tolerance;
    double best = 0.0;
    int best_row = -1;
    for (const int row : rows.constraining()) {
      if (pos[row] >= 0) continue;
      const double nr = rows.norm(row);
      const double ax = rows.dot(row, x.data());
      const double hi = rows.hi(row), lo = rows.lo(row);
      const double vh = ax - hi, vl = lo - ax;
      if (vh > 0.0 && vh > tol * std::max({1.0, std::abs(hi), nr * xn}) && vh / nr > best) {
        best = vh / nr;
        best_row = row;
        *side_out = 1;
      } else if (vl > 0.0 && vl > tol * std::max({1.0, std::abs(lo), nr * xn}) && vl / nr > best) {
        best = vl / nr;
        best_row = row;
        *side_out = -1;
      }
    }
    return best_row;
  }

  // Runs the iterations from μ = 0 on the current W. Returns Optimal or a failure status.
  Status iterate() {
    const double dual_tol = settings.dual_tolerance;
    for (;;) {
      if (iterations >= settings.max_iterations) {
        compute_x();
        say("iteration limit (%d) reached", settings.max_iterations);
        return Status::IterationLimit;
      }
      // dual solve on W: G μ* = -d_W (d_W only changes where W does)
      gram.solve_incremental(dW.data(), mustar.data());
      for (int k = 0; k < nw; ++k) mustar[k] = -mustar[k];
      int block = -1;
      double tmin = kInf;
      for (int k = 0; k < nw; ++k) {
        if (rows.is_equality(W[k].row) || mustar[k] >= -dual_tol) continue;
        const double t = mu[k] / (mu[k] - mustar[k]);
        if (t < tmin || (t == tmin && block >= 0 && mustar[k] < mustar[block])) {
          tmin = t;
          block = k;
        }
      }
      if (block >= 0) {  // dual step towards μ*, dropping the first multiplier to reach zero
        for (int k = 0; k < nw; ++k) mu[k] += tmin * (mustar[k] - mu[k]);
        remove(block);
        ++iterations;
        continue;
      }
      for (int k = 0; k < nw; ++k) mu[k] = mustar[k];
      compute_x();
      int side = 0;
      const int row = most_violated(&side);
      if (row < 0) {
        refine();
        return Status::Optimal;
      }
      ++iterations;
      if (!add_violated(row, side)) return Status::PrimalInfeasible;
    }
  }

  // One step of iterative refinement on the working set: the residual σ(b - a x) of the
  // active rows, computed in x, is projected back through G. It recovers the digits lost in
  // x = x_u + L⁻ᵀv when x_u is large (small proximal ε, nearly singular H).
  void refine() {
    const int n = dims.n;
    if (nw == 0) return;
    for (int k = 0; k < nw; ++k) {
      const Entry& e = W[k];
      mustar[k] = e.side * (bound_of(e.row, e.side) - rows.dot(e.row, x.data()));
    }
    gram.solve(mustar.data());  // Δμ = -G⁻¹ρ, Δv = M_Wᵀ G⁻¹ρ
    auto vv = v.head(n);
    combine(mustar.data(), vv);
    for (int k = 0; k < nw; ++k) mu[k] -= mustar[k];
    back_solve(vv);
    x.head(n) += vv;
  }

  // Adds the violated row; if it depends on W, moves μ along the null-space direction until an
  // inequality multiplier of W reaches zero (dropping it), or proves infeasibility.
  bool add_violated(int row, int side) {
    const int slot = free_slots.back();
    free_slots.pop_back();
    compute_m(row, side, slot);
    const double s = m_norm2(row, slot);
    double mu_new = 0.0;
    for (;;) {
      const double pivot = prepare(row, slot);
      // with n rows in W the new row is in their span (see try_add): take the dependent branch
      if (nw < dims.n && pivot > settings.zero_tolerance * s) {
        append(row, side, slot, mu_new);
        return true;
      }
      gram.coefficients(coef.data());  // m ≈ M_Wᵀ c: direction p = (-c, 1)
      double pmax = 1.0;
      for (int k = 0; k < nw; ++k) pmax = std::max(pmax, std::abs(coef[k]));
      int block = -1;
      double tmin = kInf;
      for (int k = 0; k < nw; ++k) {
        if (rows.is_equality(W[k].row) || coef[k] <= settings.zero_tolerance * pmax) continue;
        const double t = mu[k] / coef[k];
        if (t < tmin) {
          tmin = t;
          block = k;
        }
      }
      if (block < 0) {
        free_slots.push_back(slot);
        char name[64];
        say("%s (%s side) cannot be satisfied together with the active constraints",
            row_name(row, name, sizeof name), side > 0 ? "upper" : "lower");
        return false;
      }
      for (int k = 0; k < nw; ++k) mu[k] -= tmin * coef[k];
      mu_new += tmin;
      remove(block);
    }
  }

  // ---- proximal rounds and the unconstrained minimiser ------------------------------------
  void unconstrained_minimiser() {
    const int n = dims.n;
    auto xuu = xu.head(n);
    xuu = -g_eff.head(n);
    forward_solve(xuu);
    back_solve(xuu);
    for (int k = 0; k < nw; ++k) dW[k] = compute_d(W[k]);
    gram.reset_rhs();  // d_W changed: the cached forward substitution is stale
    for (int k = 0; k < nw; ++k) mu[k] = 0.0;
  }

  // True if dir (normalised step of a non-converging proximal round) is a recession direction
  // along which the objective decreases without bound: H d = 0, g·d < 0, all rows allow it.
  bool is_unbounded_direction(const Problem& p) {
    const int n = dims.n;
    auto d = dir.head(n);
    const double dn = d.lpNorm<Eigen::Infinity>();
    if (!(dn > 0.0)) return false;
    d /= dn;
    symmetric_product(p.H, d, hx.head(n));
    if (hx.head(n).lpNorm<Eigen::Infinity>() > 1e-7 * h_scale) return false;
    if (!(p.g.dot(d) < -1e-9 * std::max(1.0, p.g.lpNorm<Eigen::Infinity>()))) return false;
    const double tol = 1e-8;
    for (int row = 0; row < rows.size(); ++row) {
      const double ad = rows.dot(row, d.data()) / std::max(1.0, rows.norm(row));
      if (std::isfinite(rows.hi(row)) && ad > tol) return false;
      if (std::isfinite(rows.lo(row)) && ad < -tol) return false;
    }
    return true;
  }

  Status run(const Problem& p) {
    const int n = dims.n;
    g_eff.head(n) = p.g;
    if (!proximal) {
      unconstrained_minimiser();
      return iterate();
    }
    // proximal point: x_{k+1} = argmin f(x) + ε/2 ‖x - x_k‖², i.e. g_eff = g - ε x_k
    auto xkk = xk.head(n);
    if (!settings.warm_start)
      xkk.setZero();
    else
      xkk = x_out.head(n);
    double last_step = kInf;
    for (int round = 0; round < settings.max_proximal_rounds; ++round) {
      g_eff.head(n) = p.g - eps * xkk;
      unconstrained_minimiser();
      const Status s = iterate();
      if (s != Status::Optimal) return s;
      dir.head(n) = x.head(n) - xkk;
      const double step = dir.head(n).lpNorm<Eigen::Infinity>();
      if (step <= settings.proximal_tolerance * (1.0 + x.head(n).lpNorm<Eigen::Infinity>()))
        return Status::Optimal;
      if (round >= 3 && step >= 0.999 * last_step && is_unbounded_direction(p)) {
        say("objective unbounded below along a direction of zero curvature");
        return Status::Unbounded;
      }
      last_step = step;
      xkk = x.head(n);
    }
    say("proximal rounds (%d) did not converge", settings.max_proximal_rounds);
    return Status::IterationLimit;
  }

  // ---- outputs ----------------------------------------------------------------------------
  void write_outputs() {
    const int n = dims.n, ni = dims.n_ineq;
    x_out.head(n) = x.head(n);
    y_eq.head(dims.n_eq).setZero();
    y_ineq.head(ni).setZero();
    y_bounds.head(n).setZero();
    clear_states();
    for (int k = 0; k < nw; ++k) {
      const Entry& e = W[k];
      const double y = e.side * mu[k];
      if (e.row < n)
        y_bounds[e.row] = y;
      else if (e.row < n + ni)
        y_ineq[e.row - n] = y;
      else
        y_eq[e.row - n - ni] = y;
      if (e.row < n + ni) state(e.row) = e.side;
    }
  }

  // A dropped (dependent) equality must hold at the solution, else its right side conflicts.
  const char* check_dropped_equalities() {
    const int n = dims.n, ni = dims.n_ineq;
    const double xn = x.head(n).lpNorm<Eigen::Infinity>();
    for (int i = 0; i < dims.n_eq; ++i) {
      const int row = n + ni + i;
      if (!dropped[row]) continue;
      const double viol = std::abs(rows.dot(row, x.data()) - rows.lo(row));
      if (viol >
          settings.primal_tolerance * std::max({1.0, std::abs(rows.lo(row)), rows.norm(row) * xn}))
        return say(
            "equality row %d is linearly dependent on the others with an inconsistent "
            "right-hand side",
            i);
    }
    return nullptr;
  }
};

Solver::Solver(const Dimensions& max, const Settings& settings)
    : w_(std::make_unique<Workspace>(max, settings)) {}
Solver::~Solver() = default;
Solver::Solver(Solver&&) noexcept = default;
Solver& Solver::operator=(Solver&&) noexcept = default;

Result Solver::solve(const Problem& problem, unsigned changed) {
  return solve_impl(problem, nullptr, false, Triangle::Lower, changed);
}

Result Solver::solve_factored(const Problem& problem, const Eigen::Ref<const Eigen::MatrixXd>& F,
                              Triangle triangle, unsigned changed) {
  return solve_impl(problem, &F, false, triangle, changed);
}

Eigen::Ref<Eigen::MatrixXd> Solver::factor_storage(int n) {
  w_->factor_valid = false;
  w_->ws_valid = false;
  return w_->L.topLeftCorner(std::clamp(n, 0, w_->max.n), std::clamp(n, 0, w_->max.n));
}

Result Solver::solve_factored_in_place(const Problem& problem, Triangle triangle,
                                       unsigned changed) {
  return solve_impl(problem, nullptr, true, triangle, changed);
}

Result Solver::solve_impl(const Problem& problem, const Eigen::Ref<const Eigen::MatrixXd>* F,
                          bool in_place, Triangle triangle, unsigned changed) {
  using Source = Workspace::Source;
  const auto t0 = std::chrono::steady_clock::now();
  Workspace& w = *w_;
  Result res;
  auto finish = [&](Status s, const char* message) {
    res.status = s;
    res.message = message ? message : "";
    res.iterations = w.iterations;
    res.solve_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return res;
  };

  const Dimensions d = problem.dimensions();
  const bool given = F != nullptr || in_place;
  const Source source =
      !given ? Source::Own
             : (triangle == Triangle::Upper ? Source::GivenUpper : Source::GivenLower);
  // same sizes and factor source as the last solve: the row structure may be kept; a factor
  // invalidated since (factor_storage) is reloaded
  const bool same_shape = w.structure_valid && d.n == w.dims.n && d.n_eq == w.dims.n_eq &&
                          d.n_ineq == w.dims.n_ineq && w.source == source;
  const bool was_valid = same_shape && w.factor_valid;
  if (!same_shape)
    changed = UpdateAll;
  else if (!w.factor_valid)
    changed |= UpdateHessian;
  w.iterations = 0;
  if (const char* bad = w.validate(problem, changed, !given)) {
    w.factor_valid = w.structure_valid = w.ws_valid = false;
    return finish(Status::InvalidInput, bad);
  }
  if (w.solved_once && (d.n != w.dims.n || d.n_eq != w.dims.n_eq || d.n_ineq != w.dims.n_ineq)) {
    // a working set of other dimensions means nothing here, unless set by hand for this one
    if (!w.hand_states) w.clear_states();
    w.x_out.setZero();
  }
  w.hand_states = false;
  w.dims = d;
  w.solved_once = true;
  const int n = d.n;

  // declared changes whose data are in fact identical keep the factor and the working set
  if ((changed & UpdateHessian) && was_valid && source == Source::Own && w.same_hessian(problem))
    changed &= ~unsigned(UpdateHessian);
  if (changed & UpdateConstraints) {
    const detail::RowTable::Sweep sweep = w.rows.set_matrices(problem);
    if (!sweep.finite) {
      w.factor_valid = w.structure_valid = w.ws_valid = false;
      const bool eq = sweep.bad_row >= d.n_ineq;
      return finish(Status::InvalidInput,
                    w.say("%s(%d, %d) is not finite", eq ? "A_eq" : "A",
                          eq ? sweep.bad_row - d.n_ineq : sweep.bad_row, sweep.bad_col));
    }
    if (sweep.same && same_shape)
      changed &= ~unsigned(UpdateConstraints);
    else
      w.ws_valid = false;
    w.structure_valid = true;
  }
  if ((changed & UpdateHessian) && given) {
    w.ws_valid = false;
    w.factor_valid = false;
    if (const char* bad = w.load_factor(F, triangle)) {
      w.structure_valid = false;
      return finish(Status::InvalidInput, bad);
    }
    w.factor_valid = true;
  } else if (changed & UpdateHessian) {
    w.source = Source::Own;
    for (int c = 0; c < n; ++c)
      w.H_last.col(c).segment(c, n - c) = problem.H.col(c).segment(c, n - c);
    w.ws_valid = false;
    w.factor_valid = false;
    if (!w.factor(problem)) {
      w.x.head(n).setZero();
      w.clear_working_set();  // W may hold rows of the previous problem
      w.ws_valid = false;
      w.write_outputs();
      return finish(Status::NonConvex, w.msg.data());
    }
    w.factor_valid = true;
  }
  w.rows.set_vectors(problem);

  // a zero row constrains nothing but its own bounds
  for (int row = n; row < w.rows.size(); ++row) {
    if (w.rows.norm(row) != 0.0) continue;
    if (w.rows.lo(row) > w.settings.primal_tolerance ||
        w.rows.hi(row) < -w.settings.primal_tolerance) {
      char name[64];
      w.x.head(n).setZero();
      w.clear_working_set();  // W may hold rows of the previous problem
      w.ws_valid = false;
      w.write_outputs();
      return finish(Status::PrimalInfeasible,
                    w.say("%s is zero but excludes 0", w.row_name(row, name, sizeof name)));
    }
  }

  // working set: keep it if nothing structural changed, else rebuild from the states
  if (w.ws_valid && w.settings.warm_start) {
    for (int k = w.nw - 1; k >= 0; --k) {
      const Entry& e = w.W[k];
      if (!std::isfinite(w.bound_of(e.row, e.side))) w.remove(k);
    }
  } else {
    if (!w.settings.warm_start) w.clear_states();
    w.rebuild();
  }

  Status s = w.run(problem);
  if (s == Status::Optimal && w.check_dropped_equalities() != nullptr) s = Status::PrimalInfeasible;
  if (!w.x.head(n).allFinite()) {  // never hand back garbage
    w.x.head(n).setZero();
    w.ws_valid = false;
    w.clear_working_set();
    if (s == Status::Optimal) s = Status::IterationLimit;
    w.say("numerical breakdown: the iterate became non-finite");
  }
  w.write_outputs();
  res.objective =
      source == Source::Own ? objective(problem, w.x_out.head(n)) : w.factored_objective(problem);
  return finish(s, s == Status::Optimal ? "optimal" : w.msg.data());
}

Eigen::Map<const Eigen::VectorXd> Solver::x() const {
  return {w_->x_out.data(), w_->dims.n};
}
Eigen::Map<const Eigen::VectorXd> Solver::y_eq() const {
  return {w_->y_eq.data(), w_->dims.n_eq};
}
Eigen::Map<const Eigen::VectorXd> Solver::y_ineq() const {
  return {w_->y_ineq.data(), w_->dims.n_ineq};
}
Eigen::Map<const Eigen::VectorXd> Solver::y_bounds() const {
  return {w_->y_bounds.data(), w_->dims.n};
}
RowState Solver::ineq_state(int i) const {
  return static_cast<RowState>(w_->ineq_state[i]);
}
RowState Solver::bound_state(int i) const {
  return static_cast<RowState>(w_->bound_state[i]);
}
// A state set to the one it holds changes nothing: after a solve the states are the working
// set's rows (write_outputs), so W stays valid and the next solve keeps it (and, with H and
// the rows unchanged, skips the rebuild: the whole-body QP reloads every state every cycle).
void Solver::set_ineq_state(int i, RowState s) {
  auto& state = w_->ineq_state[i];
  if (state != static_cast<signed char>(s)) w_->ws_valid = false;
  state = static_cast<signed char>(s);
  w_->hand_states = true;
}
void Solver::set_bound_state(int i, RowState s) {
  auto& state = w_->bound_state[i];
  if (state != static_cast<signed char>(s)) w_->ws_valid = false;
  state = static_cast<signed char>(s);
  w_->hand_states = true;
}
int Solver::active_count() const {
  int c = 0;
  for (int i = 0; i < w_->dims.n; ++i) c += w_->bound_state[i] != 0;
  for (int i = 0; i < w_->dims.n_ineq; ++i) c += w_->ineq_state[i] != 0;
  return c;
}
void Solver::reset_working_set() {
  w_->clear_states();
  w_->ws_valid = false;
  w_->hand_states = false;
}
const Settings& Solver::settings() const {
  return w_->settings;
}
Settings& Solver::settings() {
  return w_->settings;
}
const Dimensions& Solver::max_dimensions() const {
  return w_->max;
}

}  // namespace corniche::qp
