#include "control/wholebody/wholebody_qp.hpp"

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
  dyn_ = Eigen::MatrixXd::Zero(nv, max_dimensions(sizes).n);
  const int ny_max = max_dimensions(sizes).n;
  reg_cols_.assign(static_cast<std::size_t>(ny_max), 0);
  reg_rows_ = Eigen::MatrixXd::Zero(nv, ny_max);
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
  int r = 0;
  while (r < na) {
    int np = 0;
    for (int c = 0; c < ny; ++c)
      if (Da(r, c) != 0.0) cols[static_cast<std::size_t>(np++)] = c;
    // extend the run while the next row has exactly that set (a subset would do, but would
    // let an arm's rows join the torso's larger set)
    int e = r + 1;
    for (; e < na; ++e) {
      int inside = 0;
      for (int k = 0; k < np; ++k) inside += Da(e, cols[static_cast<std::size_t>(k)]) != 0.0;
      if (inside != np) break;
      int total = 0;
      for (int c = 0; c < ny; ++c) total += Da(e, c) != 0.0;
      if (total != np) break;
    }
    // this run's rows on its columns, gathered (m x np, m ≤ a branch's joints), their Gram
    // block added at cols × cols by plain loops (Eigen's set-up costs more than these sums)
    const int m = e - r;
    double* G = reg_rows_.data();  // column k of the run at G + k m
    for (int k = 0; k < np; ++k)
      for (int i = 0; i < m; ++i) G[k * m + i] = Da(r + i, cols[static_cast<std::size_t>(k)]);
    for (int b = 0; b < np; ++b) {
      const double* gb = G + b * m;
      const int cb = cols[static_cast<std::size_t>(b)];
      double gh = 0.0;
      for (int i = 0; i < m; ++i) gh += gb[i] * ha(r + i);
      p.g(cb) += rho * gh;
      for (int a = b; a < np; ++a) {
        const double* ga = G + a * m;
        double sum = 0.0;
        for (int i = 0; i < m; ++i) sum += ga[i] * gb[i];
        p.H(cols[static_cast<std::size_t>(a)], cb) += rho * sum;
      }
    }
    r = e;
  }
}

void WholeBodyQp::assemble_reduced(const VariableLayout& L, qp::Problem& p) {
  const int nv = L.nv, na = L.n_tau, ny = L.tau();
  p.dense_tail = L.lambda_first ? L.n_accel() : 0;
  p.H.setZero();
  p.g.setZero();
  p.A_eq.setZero();
  p.b_eq.setZero();
  p.A.setZero();

  // The robot dynamics M q̈ − Σ Jᵀ W λ + h = Sᵀ τ, rows [base; joints]: the 6 base rows are the
  // equalities (no actuation there), the joint rows *define* τ = D_a y + h_a.
  auto D = dyn_.leftCols(ny);
  D.setZero();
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
  if (in_.tau_reg > 0.0 && na > 0) {
    torque_regularisation(Da, ha, p);
    p.H.triangularView<Eigen::StrictlyUpper>() = p.H.transpose();
  }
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
  if (changed) solver_.reset_working_set();
  problem_ = p;
  problem_layout_ = L;
  problem_reduced_ = reduced;
  if (reduced)
    assemble_reduced(L, *p);
  else
    assemble(L, *p);
  const qp::Result r = solver_.solve(*p);
  if (r.status == qp::Status::Optimal) {
    layout_ = make_layout(false);  // x_ is in eq. (18)'s order
    if (reduced) {
      const int na = L.n_tau, nacc = L.n_accel();
      const auto y = solver_.x();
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
