#include "control/wholebody/wholebody_qp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace corniche::wholebody {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
WholeBodyQp::SolveObserver g_observer = nullptr;
void* g_observer_user = nullptr;
}  // namespace

void WholeBodyQp::set_solve_observer(SolveObserver observer, void* user) {
  g_observer = observer;
  g_observer_user = user;
}

// One Problem per contact configuration, allocated the first time that configuration is met.
struct WholeBodyQp::Cache {
  struct Entry {
    qp::Dimensions dims;
    std::unique_ptr<qp::Problem> problem;
  };
  std::vector<Entry> entries;
  qp::Problem* get(const qp::Dimensions& d) {
    for (auto& e : entries)
      if (e.dims.n == d.n && e.dims.n_eq == d.n_eq && e.dims.n_ineq == d.n_ineq)
        return e.problem.get();
    entries.push_back({d, std::make_unique<qp::Problem>(d)});
    return entries.back().problem.get();
  }
};

namespace {

qp::Dimensions max_dimensions(const WholeBodySizes& s) {
  // The larger of the two formulations in each dimension: the full QP's variables and
  // equalities, the reduced QP's torque-limit rows.
  qp::Dimensions d;
  d.n = s.nv + 6 + s.max_contacts * s.max_generators + (s.nv - 6);
  d.n_eq = s.nv + 6 + 6 * s.max_contacts;
  d.n_ineq = (s.nv - 6) + s.max_dampers;
  return d;
}

}  // namespace

WholeBodyQp::WholeBodyQp(const WholeBodySizes& sizes, const qp::Settings& settings)
    : sizes_(sizes), solver_(max_dimensions(sizes), settings), cache_(std::make_unique<Cache>()) {
  const int nv = sizes.nv;
  in_.M = Eigen::MatrixXd::Zero(nv, nv);
  in_.h = Eigen::VectorXd::Zero(nv);
  in_.qdd_lo = Eigen::VectorXd::Constant(nv, -kInf);
  in_.qdd_hi = Eigen::VectorXd::Constant(nv, kInf);
  in_.tau_max = Eigen::VectorXd::Constant(nv - 6, kInf);
  in_.contacts.resize(static_cast<std::size_t>(sizes.max_contacts));
  for (auto& c : in_.contacts) {
    c.J = Matrix6Xd::Zero(6, nv);
    c.W = Matrix6Xd::Zero(6, sizes.max_generators);
    c.Jdot_v.setZero();
    c.twist.setZero();
  }
  in_.tasks.resize(static_cast<std::size_t>(sizes.max_tasks));
  for (auto& t : in_.tasks) t.J = Matrix6Xd::Zero(6, nv + 6);
  in_.posture_rhs = Eigen::VectorXd::Zero(nv);
  in_.posture_weight = Eigen::VectorXd::Zero(nv);
  in_.dampers.resize(static_cast<std::size_t>(sizes.max_dampers));
  for (auto& d : in_.dampers) d.J = Eigen::RowVectorXd::Zero(nv);
  x_ = Eigen::VectorXd::Zero(max_dimensions(sizes).n);
  y_ = Eigen::VectorXd::Zero(max_dimensions(sizes).n);
  dyn_ = Eigen::MatrixXd::Zero(nv, max_dimensions(sizes).n);
  const int ny_max = max_dimensions(sizes).n;
  reg_cols_.assign(static_cast<std::size_t>(ny_max), 0);
  reg_rows_ = Eigen::MatrixXd::Zero(nv, ny_max);
  reg_acc_ = Eigen::VectorXd::Zero(ny_max);
  reg_in_set_.assign(static_cast<std::size_t>(ny_max), 0);
  free_cache_ = std::make_unique<Cache>();
  fixed_.assign(static_cast<std::size_t>(ny_max), 0);
  keep_.assign(static_cast<std::size_t>(ny_max), 0);
  bound_states_.assign(static_cast<std::size_t>(ny_max), 0);
  ineq_states_.assign(static_cast<std::size_t>(max_dimensions(sizes).n_ineq), 0);
}

WholeBodyQp::~WholeBodyQp() = default;

VariableLayout WholeBodyQp::make_layout(bool lambda_first) const {
  VariableLayout L;
  L.nv = sizes_.nv;
  L.n_object = in_.has_object ? 6 : 0;
  L.n_tau = sizes_.nv - 6;
  L.n_contacts = std::min(in_.n_contacts, sizes_.max_contacts);
  L.n_lambda = 0;
  for (int c = 0; c < L.n_contacts; ++c) {
    const int ng = in_.contacts[static_cast<std::size_t>(c)].n_gen;
    L.lambda_size[static_cast<std::size_t>(c)] = ng;
    L.n_lambda += ng;
  }
  L.lambda_first = lambda_first;
  int off = L.lambda();
  for (int c = 0; c < L.n_contacts; ++c) {
    L.lambda_offset[static_cast<std::size_t>(c)] = off;
    off += L.lambda_size[static_cast<std::size_t>(c)];
  }
  return L;
}

void WholeBodyQp::contact_force_columns(const VariableLayout& L,
                                        Eigen::Ref<Eigen::MatrixXd> dyn) const {
  // The robot dynamics' λ columns: M q̈ + h = Sᵀτ + Σ Jᵀ W λ, so −Jᵀ W on the left.
  for (int c = 0; c < L.n_contacts; ++c) {
    const ContactInput& ci = in_.contacts[static_cast<std::size_t>(c)];
    const int off = L.lambda_offset[static_cast<std::size_t>(c)];
    const int ng = L.lambda_size[static_cast<std::size_t>(c)];
    dyn.middleCols(off, ng).noalias() = -ci.J.transpose() * ci.W.leftCols(ng);
  }
}

void WholeBodyQp::assemble_shared(const VariableLayout& L, qp::Problem& p, int row0,
                                  int object_row) const {
  const int nv = L.nv, no = L.n_object, nacc = L.n_accel();
  const int a0 = L.qdd(), o0 = L.qdd_object();
  // Object dynamics (eq. 19, second block row): M_o q̈_o + Σ J_oᵀ W λ = −h_o (reaction forces).
  if (no > 0) {
    p.A_eq.block(object_row, o0, 6, 6) = in_.M_object;
    p.b_eq.segment(object_row, 6) = -in_.h_object;
  }
  const double kd = in_.contact_damping;
  for (int c = 0; c < L.n_contacts; ++c) {
    const ContactInput& ci = in_.contacts[static_cast<std::size_t>(c)];
    const int off = L.lambda_offset[static_cast<std::size_t>(c)];
    const int ng = L.lambda_size[static_cast<std::size_t>(c)];
    const auto W = ci.W.leftCols(ng);
    // Non-sliding contact acceleration (eqs. 20–21), 6 rows per contact.
    const int r = row0 + 6 * c;
    p.A_eq.block(r, a0, 6, nv) = ci.J;
    p.b_eq.segment(r, 6) = -ci.Jdot_v - kd * ci.twist;
    if (ci.on_object && no > 0) {
      p.A_eq.block(object_row, off, 6, ng).noalias() = ci.J_object.transpose() * W;
      p.A_eq.block(r, o0, 6, 6) = -ci.J_object;
      p.b_eq.segment(r, 6) += ci.Jdot_v_object + kd * ci.twist_object;
    }
    // Force task on the contact's total normal force, and per-contact force weight.
    if (ci.normal_force_weight > 0.0) {
      const auto nrow = W.row(2);
      p.H.block(off, off, ng, ng).noalias() += ci.normal_force_weight * nrow.transpose() * nrow;
      p.g.segment(off, ng).noalias() -=
          ci.normal_force_weight * ci.normal_force_target * nrow.transpose();
    }
    if (ci.force_weight > 0.0) p.H.block(off, off, ng, ng).diagonal().array() += ci.force_weight;
  }

  // Acceleration tasks: Σ w (J ẍ − rhs)².
  for (const TaskInput& t : in_.tasks) {
    if (!t.active || t.rows <= 0) continue;
    const auto J = t.J.topLeftCorner(t.rows, nacc);
    const auto w = t.weight.head(t.rows).asDiagonal();
    p.H.block(a0, a0, nacc, nacc).noalias() += J.transpose() * w * J;
    p.g.segment(a0, nacc).noalias() -= J.transpose() * (w * t.rhs.head(t.rows));
  }
  // Posture (diagonal on q̈_r), object-acceleration penalty (V-C) and regularisation.
  p.H.diagonal().segment(a0, nv) += in_.posture_weight;
  p.H.diagonal().segment(a0, nv).array() += in_.qdd_reg;
  p.g.segment(a0, nv) -= in_.posture_weight.cwiseProduct(in_.posture_rhs);
  if (no > 0) p.H.diagonal().segment(o0, 6).array() += in_.object_acc_weight + in_.qdd_reg;
  p.H.diagonal().segment(L.lambda(), L.n_lambda).array() += in_.lambda_reg;

  // Bounds: joint-limit dampers on q̈, free object, λ ≥ 0.
  p.lb.segment(a0, nv) = in_.qdd_lo;
  p.ub.segment(a0, nv) = in_.qdd_hi;
  if (no > 0) {
    p.lb.segment(o0, 6).setConstant(-kInf);
    p.ub.segment(o0, 6).setConstant(kInf);
  }
  p.lb.segment(L.lambda(), L.n_lambda).setZero();
  p.ub.segment(L.lambda(), L.n_lambda).setConstant(kInf);
}

void WholeBodyQp::assemble(const VariableLayout& L, qp::Problem& p) const {
  const int nv = L.nv, na = L.n_tau, nacc = L.n_accel();
  p.dense_tail = 0;
  p.H.setZero();
  p.g.setZero();
  p.A_eq.setZero();
  p.b_eq.setZero();

  // Robot dynamics (eq. 19, first block row): M q̈ − Σ Jᵀ W λ − Sᵀ τ = −h.
  p.A_eq.topLeftCorner(nv, nv) = in_.M;
  contact_force_columns(L, p.A_eq.topRows(nv));
  p.A_eq.block(6, L.tau(), na, na).diagonal().setConstant(-1.0);
  p.b_eq.head(nv) = -in_.h;
  assemble_shared(L, p, nacc, nv);
  // τ: regularisation and limits as simple bounds.
  p.H.diagonal().segment(L.tau(), na).array() += in_.tau_reg;
  p.lb.segment(L.tau(), na) = -in_.tau_max;
  p.ub.segment(L.tau(), na) = in_.tau_max;

  // Collision velocity dampers as general rows (inactive rows left free).
  p.A.setZero();
  for (int k = 0; k < static_cast<int>(p.A.rows()); ++k) {
    if (k < in_.n_dampers) {
      p.A.row(k).head(nv) = in_.dampers[static_cast<std::size_t>(k)].J;
      p.l(k) = in_.dampers[static_cast<std::size_t>(k)].lower;
    } else {
      p.l(k) = -kInf;
    }
    p.u(k) = kInf;
  }
}

void WholeBodyQp::torque_regularisation(const Eigen::Ref<const Eigen::MatrixXd>& Da,
                                        const Eigen::Ref<const Eigen::VectorXd>& ha,
                                        qp::Problem& p) {
  // Row j of D_a (joint j's torque) is non-zero only on the base, the joints of its branch
  // (CRBA couples a joint to its ancestors and descendants only) and the λ of the contacts
  // whose chain holds it: a leg joint touches ~28 of the ~106 columns, and no leg row touches
  // the other foot or the palms. The dense ρ D_aᵀ D_a (na · ny² / 2) is mostly products of
  // zeros; instead the rows are taken in runs whose non-zeros lie in one column set P (a
  // branch) and each run's small Gram block G_Pᵀ G_P is added at P × P. (This saves little
  // time by itself; what matters is the pattern it leaves, see solve().)
  const int na = static_cast<int>(Da.rows()), ny = static_cast<int>(Da.cols());
  const double rho = in_.tau_reg;
  auto& cols = reg_cols_;
  auto& in_set = reg_in_set_;
  int r = 0;
  while (r < na) {
    int np = 0;
    for (int c = 0; c < ny; ++c) {
      const bool nz = Da(r, c) != 0.0;
      in_set[static_cast<std::size_t>(c)] = nz;
      if (nz) cols[static_cast<std::size_t>(np++)] = c;
    }
    // extend the run while the next row has exactly that set (a subset would do, but would
    // let an arm's rows join the torso's larger set): one pass over the row
    int e = r + 1;
    for (; e < na; ++e) {
      int total = 0;
      bool inside = true;
      for (int c = 0; c < ny && inside; ++c)
        if (Da(e, c) != 0.0) {
          ++total;
          inside = in_set[static_cast<std::size_t>(c)] != 0;
        }
      if (!inside || total != np) break;
    }
    // this run's rows on its columns, gathered row-major (m x np, m ≤ a branch's joints);
    // for each column b its Gram column Σ_i G_ib G_i,[b, np) as axpys along the rows (the
    // compiler vectorises them), then added at cols × cols
    const int m = e - r;
    double* G = reg_rows_.data();  // row i of the run at G + i np
    double* acc = reg_acc_.data();
    for (int i = 0; i < m; ++i)
      for (int k = 0; k < np; ++k) G[i * np + k] = Da(r + i, cols[static_cast<std::size_t>(k)]);
    for (int b = 0; b < np; ++b) {
      const int cb = cols[static_cast<std::size_t>(b)];
      double gh = 0.0;
      for (int a = b; a < np; ++a) acc[a] = 0.0;
      for (int i = 0; i < m; ++i) {
        const double* gi = G + i * np;
        const double gib = gi[b];
        gh += gib * ha(r + i);
        for (int a = b; a < np; ++a) acc[a] += gib * gi[a];
      }
      p.g(cb) += rho * gh;
      double* Hb = p.H.col(cb).data();
      for (int a = b; a < np; ++a) Hb[cols[static_cast<std::size_t>(a)]] += rho * acc[a];
    }
    r = e;
  }
}

void WholeBodyQp::assemble_reduced(const VariableLayout& L, qp::Problem& p) {
  const int nv = L.nv, na = L.n_tau, ny = L.tau();
  p.dense_tail = L.lambda_first ? L.n_accel() : 0;
  // Only what is not overwritten below is zeroed: H's lower triangle (the upper one is its
  // mirror, written last), the equality rows after the base's, the damper rows, D's object
  // columns (its λ columns are all some contact's, its q̈ columns M).
  for (int c = 0; c < ny; ++c) p.H.col(c).segment(c, ny - c).setZero();
  p.g.setZero();
  p.A_eq.bottomRows(p.A_eq.rows() - 6).setZero();
  p.b_eq.setZero();
  p.A.bottomRows(p.A.rows() - na).setZero();

  // The robot dynamics M q̈ − Σ Jᵀ W λ + h = Sᵀ τ, rows [base; joints]: the 6 base rows are the
  // equalities (no actuation there), the joint rows *define* τ = D_a y + h_a.
  auto D = dyn_.leftCols(ny);
  D.middleCols(L.qdd_object(), L.n_object).setZero();
  D.middleCols(L.qdd(), nv) = in_.M;
  contact_force_columns(L, D);
  p.A_eq.topRows(6) = D.topRows(6);
  p.b_eq.head(6) = -in_.h.head(6);
  assemble_shared(L, p, 6 + L.n_object, 6);

  // Torque limits −τ_max ≤ D_a y + h_a ≤ τ_max as general rows 0..na−1.
  const auto Da = D.bottomRows(na);
  const auto ha = in_.h.tail(na);
  p.A.topRows(na) = Da;
  p.l.head(na) = -in_.tau_max - ha;
  p.u.head(na) = in_.tau_max - ha;
  // τ regularisation ½ ρ ‖D_a y + h_a‖²: H += ρ D_aᵀ D_a (lower triangle, mirrored), g += ρ D_aᵀ
  // h_a, on D_a's non-zeros only (torque_regularisation below).
  if (in_.tau_reg > 0.0 && na > 0) torque_regularisation(Da, ha, p);
  p.H.triangularView<Eigen::StrictlyUpper>() = p.H.transpose();
  // Collision velocity dampers after the torque rows (inactive rows left free).
  for (int k = 0; k < static_cast<int>(p.A.rows()) - na; ++k) {
    if (k < in_.n_dampers) {
      p.A.row(na + k).segment(L.qdd(), nv) = in_.dampers[static_cast<std::size_t>(k)].J;
      p.l(na + k) = in_.dampers[static_cast<std::size_t>(k)].lower;
    } else {
      p.l(na + k) = -kInf;
    }
    p.u(na + k) = kInf;
  }
}

qp::Result WholeBodyQp::solve() {
  const bool reduced = in_.eliminate_torques;
  // The reduced QP is solved on y = [λ, q̈_r, q̈_o]: its τ regularisation ρ‖τ(y)‖² couples the
  // forces of a contact to the accelerations and to the contacts sharing a joint with it (the
  // palms through the torso) but the feet to nothing else, so with λ first H is an arrowhead
  // (force blocks, then the dense acceleration block) whose factor has no fill between the
  // force blocks, and the contact rows J q̈ (on the accelerations only) are solved in the last
  // block alone (qp::Problem::dense_tail).
  const VariableLayout L = make_layout(reduced);
  qp::Dimensions d;
  if (reduced) {
    d.n = L.tau();
    d.n_eq = 6 + L.n_object + 6 * L.n_contacts;
    d.n_ineq = L.n_tau + sizes_.max_dampers;
  } else {
    d.n = L.n();
    d.n_eq = L.nv + L.n_object + 6 * L.n_contacts;
    d.n_ineq = sizes_.max_dampers;
  }
  qp::Problem* p = cache_->get(d);
  const bool changed =
      p != problem_ || reduced != problem_reduced_ || problem_layout_.n_object != L.n_object ||
      problem_layout_.n_contacts != L.n_contacts || problem_layout_.lambda_size != L.lambda_size;
  if (changed) {
    solver_.reset_working_set();
    std::fill(fixed_.begin(), fixed_.end(), 0);
    std::fill(bound_states_.begin(), bound_states_.end(), 0);
    std::fill(ineq_states_.begin(), ineq_states_.end(), 0);
  }
  problem_ = p;
  problem_layout_ = L;
  problem_reduced_ = reduced;
  if (reduced)
    assemble_reduced(L, *p);
  else
    assemble(L, *p);
  auto y = y_.head(d.n);
  fixed_count_ = 0;
  rounds_ = 1;
  const qp::Result r = reduced ? solve_without_fixed_forces(L, *p, y) : solver_.solve(*p);
  if (r.status == qp::Status::Optimal) {
    layout_ = make_layout(false);  // x_ is in eq. (18)'s order
    if (reduced) {
      const int na = L.n_tau, nacc = L.n_accel();
      x_.head(nacc) = y.segment(L.qdd(), nacc);
      x_.segment(layout_.lambda(), L.n_lambda) = y.segment(L.lambda(), L.n_lambda);
      x_.segment(layout_.tau(), na).noalias() = p->A.topRows(na) * y;
      x_.segment(layout_.tau(), na) += in_.h.tail(na);
    } else {
      x_.head(L.n()) = solver_.x();
    }
  }
  if (g_observer != nullptr) g_observer(*this, r, g_observer_user);
  return r;
}

void WholeBodyQp::load_states(int nk, int n_ineq) {
  for (int i = 0; i < n_ineq; ++i)
    solver_.set_ineq_state(i, static_cast<qp::RowState>(ineq_states_[static_cast<std::size_t>(i)]));
  for (int b = 0; b < nk; ++b) {
    const auto j = static_cast<std::size_t>(keep_[static_cast<std::size_t>(b)]);
    solver_.set_bound_state(b, static_cast<qp::RowState>(bound_states_[j]));
  }
}

void WholeBodyQp::store_states(int nk, int n_ineq) {
  for (int i = 0; i < n_ineq; ++i)
    ineq_states_[static_cast<std::size_t>(i)] = static_cast<signed char>(solver_.ineq_state(i));
  for (int b = 0; b < nk; ++b) {
    const auto j = static_cast<std::size_t>(keep_[static_cast<std::size_t>(b)]);
    bound_states_[j] = static_cast<signed char>(solver_.bound_state(b));
  }
}

qp::Result WholeBodyQp::solve_without_fixed_forces(const VariableLayout& L, const qp::Problem& p,
                                                   Eigen::Ref<Eigen::VectorXd> y) {
  // Most friction-cone generators are unused (at λ_j = 0) in a held stance: 49 of 64 on the
  // carry's four contacts. As rows of the dual working set each costs a solve with the factor
  // of H and a row of the working set's Gram factor over the 42 dense accelerations, more
  // than the equalities together. Fixed at 0 and taken out (their columns dropped: b_eq, l, u
  // need no shift since they are 0), the QP on the free variables has the same optimum iff
  // the fixed ones' bound multipliers have the sign of an active lower bound, −∇_j L ≤ 0,
  // with ∇L = Hx + g + A_eqᵀy_eq + Aᵀy the full problem's Lagrangian gradient; those failing
  // it are freed and the free problem solved again (warm), so the optimum is the full one's.
  const qp::Dimensions d = p.dimensions();
  const int n = d.n, nl = L.n_lambda, lam0 = L.lambda();
  qp::Result total;
  total.status = qp::Status::IterationLimit;
  constexpr int kRounds = 4;
  rounds_ = 0;
  for (int round = 0; round <= kRounds; ++round) {
    ++rounds_;
    int nk = 0;
    const bool last = round == kRounds;  // give up eliminating: the full problem
    for (int j = 0; j < n; ++j)
      if (last || j < lam0 || j >= lam0 + nl || !fixed_[static_cast<std::size_t>(j)])
        keep_[static_cast<std::size_t>(nk++)] = j;
    qp::Result r;
    if (nk == n) {  // nothing fixed: the problem itself
      load_states(nk, d.n_ineq);
      r = solver_.solve(p);
      if (r.status == qp::Status::Optimal) y = solver_.x();
    } else {
      qp::Dimensions dr = d;
      dr.n = nk;
      qp::Problem& q = *free_cache_->get(dr);
      q.dense_tail = p.dense_tail;
      for (int b = 0; b < nk; ++b) {
        const int jb = keep_[static_cast<std::size_t>(b)];
        const double* src = p.H.col(jb).data();
        double* dst = q.H.col(b).data();
        for (int a = b; a < nk; ++a) dst[a] = src[keep_[static_cast<std::size_t>(a)]];
        q.A_eq.col(b) = p.A_eq.col(jb);
        q.A.col(b) = p.A.col(jb);
        q.g[b] = p.g[jb];
        q.lb[b] = p.lb[jb];
        q.ub[b] = p.ub[jb];
      }
      q.b_eq = p.b_eq;
      q.l = p.l;
      q.u = p.u;
      load_states(nk, d.n_ineq);
      r = solver_.solve(q);
      if (r.status == qp::Status::Optimal) {
        y.setZero();
        const auto xr = solver_.x();
        for (int b = 0; b < nk; ++b) y[keep_[static_cast<std::size_t>(b)]] = xr[b];
      }
    }
    total.iterations += r.iterations;
    total.solve_ms += r.solve_ms;
    total.status = r.status;
    total.message = r.message;
    total.objective = r.objective;
    if (r.status != qp::Status::Optimal) {
      if (nk == n) return total;  // the full problem's own failure
      std::fill(fixed_.begin(), fixed_.end(), 0);
      round = kRounds - 1;  // next round: the full problem
      continue;
    }
    store_states(nk, d.n_ineq);
    // the fixed forces' multipliers from the full problem's stationarity
    int freed = 0;
    if (nk < n) {
      const auto y_eq = solver_.y_eq();
      const auto y_in = solver_.y_ineq();
      for (int j = lam0; j < lam0 + nl; ++j) {
        if (!fixed_[static_cast<std::size_t>(j)]) continue;
        const double hx = p.H.col(j).dot(y), ae = p.A_eq.col(j).dot(y_eq),
                     ai = p.A.col(j).dot(y_in);
        const double grad = hx + p.g[j] + ae + ai;
        const double scale =
            std::max({1.0, std::abs(hx), std::abs(p.g[j]), std::abs(ae), std::abs(ai)});
        if (grad < -1e-10 * scale) {  // wants λ_j > 0: free it
          fixed_[static_cast<std::size_t>(j)] = 0;
          bound_states_[static_cast<std::size_t>(j)] = 0;
          ++freed;
        } else {
          bound_states_[static_cast<std::size_t>(j)] =
              static_cast<signed char>(qp::RowState::Lower);
        }
      }
    }
    fixed_count_ = n - nk;
    if (freed > 0) continue;
    // the next cycle fixes every force now at its bound
    for (int j = lam0; j < lam0 + nl; ++j)
      fixed_[static_cast<std::size_t>(j)] = bound_states_[static_cast<std::size_t>(j)] ==
                                            static_cast<signed char>(qp::RowState::Lower);
    return total;
  }
  return total;
}

const qp::Problem& WholeBodyQp::problem() const {
  return *problem_;
}

Vector6d WholeBodyQp::contact_wrench(int i) const {
  const auto& L = layout_;
  const auto off = L.lambda_offset[static_cast<std::size_t>(i)];
  const auto ng = L.lambda_size[static_cast<std::size_t>(i)];
  return in_.contacts[static_cast<std::size_t>(i)].W.leftCols(ng) * x_.segment(off, ng);
}

const char* WholeBodyQp::describe_equality(int r) const {
  const auto& L = problem_layout_;
  if (problem_reduced_) {
    if (r < 6) return "floating-base dynamics (eq. 19)";
    if (r < 6 + L.n_object) return "object dynamics (eq. 19)";
    return "non-sliding contact (eqs. 20-21)";
  }
  if (r < 6) return "floating-base dynamics (eq. 19)";
  if (r < L.nv) return "joint dynamics (eq. 19)";
  if (r < L.n_accel()) return "object dynamics (eq. 19)";
  return "non-sliding contact (eqs. 20-21)";
}

}  // namespace corniche::wholebody
