#include "control/preview/controller.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "control/preview/condense.hpp"
#include "control/preview/flywheel.hpp"
#include "control/preview/grid.hpp"
#include "control/preview/rows.hpp"
#include "control/preview/static_check.hpp"
#include "control/qp/condensed_factor.hpp"

namespace corniche::preview {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEventTol = 1e-6;  // s, same as the grid's merge tolerance

double ms_since(Clock::time_point a) {
  return std::chrono::duration<double, std::milli>(Clock::now() - a).count();
}

qp::Dimensions qp_dimensions(const Settings& s) {
  const int K = s.samples, S = s.max_contacts;
  return {6 * K * S, K, K * S * (4 + s.max_edges)};
}

}  // namespace

struct PreviewController::Workspace {
  explicit Workspace(const Settings& s)
      : settings(s),
        K(s.samples),
        S(s.max_contacts),
        E(s.max_edges),
        nu(6 * s.max_contacts),
        grid(s.samples),
        problem(qp_dimensions(s)),
        solver(qp_dimensions(s), s.qp),
        condensed(s.samples, 6 * s.max_contacts),
        factor(s.samples, 6, 6 * s.max_contacts),
        statics(s.max_contacts, s.max_edges, s.qp) {
    times.reserve(K + 1);
    knowns.resize(K);
    jump.resize(K);
    slot_ids.assign(K * S, -1);
    previous_ids.assign(K * S, -2);
    written_ids.assign(K * S, -1);
    col_of.assign(K * S, 0);
    solved_cols.assign(K * S, 0);
    written_cols.assign(K * S, 0);
    for (int i = 0; i < K * S; ++i) col_of[i] = solved_cols[i] = 6 * i;
    g_uniform = Eigen::VectorXd::Zero(6 * K * S);
    solved_ids.assign(K * S, -2);
    solved_times.assign(K + 1, 0.0);
    old_rows.assign(K * S * (4 + E), qp::RowState::Inactive);
    old_bounds.assign(6 * K * S, qp::RowState::Inactive);
    counts.resize(K);
    A.resize(K);
    B.assign(K, Eigen::MatrixXd::Zero(6, nu));
    C.resize(K);
    free.resize(K + 1);
    ref.resize(K + 1);
    x.resize(K + 1);
    Fz.resize(K);
    r3.resize(K + 1);
    v3.resize(K + 1);
    U = Eigen::VectorXd::Zero(6 * K * S);
    wu = Eigen::VectorXd::Zero(nu);
    yaw_row = Eigen::VectorXd::Zero(nu);
  }

  void write_plan(const Schedule& sch, const Eigen::Vector3d& L0, PreviewPlan& plan) const;

  Settings settings;
  int K, S, E, nu;
  GridWorkspace grid;
  std::vector<double> times;         // K+1
  std::vector<SampleKnowns> knowns;  // K
  std::vector<Vector6d> jump;        // K: state jump at t_k (mass change)
  std::vector<int> slot_ids;         // K*S: contact of each slot, −1 if unused
  std::vector<int> previous_ids;     // K*S: of the previous replan (constraint rows reuse)
  std::vector<int> written_ids;      // K*S: contact whose rows are in problem.A, −1 if none
  // First QP column of each slot's wrench. Structured path: packed, the active slots of every
  // sample first (in time order), then the padded ones, so that the Riccati factor's active
  // part is a prefix and padding costs nothing (qp::CondensedFactor::active). Dense path: 6 i.
  std::vector<int> col_of, solved_cols, written_cols;  // K*S: now, at the last solve, in A
  Eigen::VectorXd g_uniform;                           // K*nu: gradient in slot order
  // The last successful solve's slots and grid, to carry its working set over by time.
  std::vector<int> solved_ids;       // K*S
  std::vector<double> solved_times;  // K+1
  std::vector<qp::RowState> old_rows, old_bounds;
  bool has_solution = false;

  void shift_working_set();
  std::vector<int> counts;             // K
  std::vector<Matrix6d> A;             // K
  std::vector<Eigen::MatrixXd> B;      // K, 6 x nu
  std::vector<Vector6d> C;             // K (mass jump folded in: C_k + A_k j_k)
  std::vector<Vector6d> free, ref, x;  // K+1: free response, reference X̄, planned state
  std::vector<double> Fz;              // K: prescribed contact force sum along w3 (eq. 3)
  std::vector<double> r3, v3;          // K+1: w3 coordinate at t_k (after any mass change)
  qp::Problem problem;
  qp::Solver solver;
  Condensed condensed;
  qp::CondensedFactor factor;  // structured path: Riccati factor of H, computed in the solver
  Eigen::MatrixXd F;           // last_problem() only: the factor again, to form H = F Fᵀ
  bool hessian_stale = false;  // problem.H not formed by the last replan (last_problem forms it)
  StaticCheck statics;
  Eigen::VectorXd U;        // K*nu solution
  Eigen::VectorXd wu;       // nu: W_u of one sample
  Eigen::VectorXd yaw_row;  // nu: linearised L̇3 of one sample (Weights::yaw_rate)
  bool has_plan = false;
  double last_replan = -kInf;
};

PreviewController::PreviewController(const Settings& s) : w_(std::make_unique<Workspace>(s)) {}
PreviewController::~PreviewController() = default;
PreviewController::PreviewController(PreviewController&&) noexcept = default;
PreviewController& PreviewController::operator=(PreviewController&&) noexcept = default;

const Settings& PreviewController::settings() const {
  return w_->settings;
}
void PreviewController::reset_warm_start() {
  w_->solver.reset_working_set();
}
int PreviewController::wrench_column(int sample, int slot) const {
  return w_->col_of[sample * w_->S + slot];
}
const qp::Problem& PreviewController::last_problem() const {
  Workspace& w = *w_;
  if (w.hessian_stale) {  // tests and benchmarks only (allocates): form H = F Fᵀ
    const int n = static_cast<int>(w.problem.g.size());
    w.F.setZero(n, n);
    w.factor.compute(w.F);
    const Eigen::MatrixXd Fu = w.F.triangularView<Eigen::Upper>();
    w.problem.H.noalias() = Fu * Fu.transpose();
    w.hessian_stale = false;
  }
  return w.problem;
}
bool PreviewController::replan_due(double t) const {
  return !w_->has_plan || t - w_->last_replan >= w_->settings.replan_period - 1e-12;
}
PreviewPlan PreviewController::make_plan() const {
  return PreviewPlan(w_->K, w_->S);
}

// The window moved since the last solve: sample k of the new grid is matched with the old
// sample containing its midpoint, and each contact's rows and bounds take the state they had
// there (same contact, any slot); rows of contacts that were not active start inactive.
void PreviewController::Workspace::shift_working_set() {
  const int rows = 4 + E;
  for (std::size_t i = 0; i < old_rows.size(); ++i)
    old_rows[i] = solver.ineq_state(static_cast<int>(i));
  for (std::size_t i = 0; i < old_bounds.size(); ++i)
    old_bounds[i] = solver.bound_state(static_cast<int>(i));
  int j = 0;
  for (int k = 0; k < K; ++k) {
    const double mid = 0.5 * (times[k] + times[k + 1]);
    while (j + 1 < K && solved_times[j + 1] <= mid) ++j;
    const bool inside = mid >= solved_times[0] && mid < solved_times[K];
    for (int s = 0; s < S; ++s) {
      const int slot = k * S + s, id = slot_ids[slot];
      int from = -1;
      for (int o = 0; inside && id >= 0 && o < S; ++o)
        if (solved_ids[j * S + o] == id) from = j * S + o;
      for (int r = 0; r < rows; ++r)
        solver.set_ineq_state(slot * rows + r,
                              from >= 0 ? old_rows[from * rows + r] : qp::RowState::Inactive);
      for (int c = 0; c < 6; ++c)
        solver.set_bound_state(col_of[slot] + c, from >= 0 ? old_bounds[solved_cols[from] + c]
                                                           : qp::RowState::Inactive);
    }
  }
}

void PreviewController::Workspace::write_plan(const Schedule& sch, const Eigen::Vector3d& L0,
                                              PreviewPlan& plan) const {
  const Eigen::Matrix3d& R = sch.frame;
  plan.valid = true;
  plan.num_samples = K;
  plan.frame = R;
  plan.times.assign(times.begin(), times.end());
  plan.states.resize(K + 1);
  plan.mass.resize(K);
  plan.com.resize(K + 1);
  plan.com_velocity.resize(K + 1);
  plan.com_acceleration.resize(K);
  plan.angular_momentum.resize(K + 1);
  plan.momentum_rate_poly.resize(3 * K);
  plan.lz_dot.resize(K);
  plan.prescribed_force.resize(K);
  plan.contact_count.resize(K);
  plan.contact_ids.resize(K * S);
  plan.wrench_local.resize(K * S);
  plan.wrench_world.resize(K * S);
  plan.stance_times.assign(sch.stance_times.begin(), sch.stance_times.end());
  plan.angular_momentum[0] = L0;
  for (int k = 0; k < K; ++k) {
    const SampleKnowns& kn = knowns[k];
    const double m = kn.mass, T = kn.duration;
    const Vector6d xs = x[k] + jump[k];  // state at t_k after any mass change
    plan.states[k] = xs;
    plan.mass[k] = m;
    const Eigen::Vector3d r(xs(0) / m, xs(2) / m, r3[k]), v(xs(1) / m, xs(3) / m, v3[k]);
    plan.com[k] = r;
    plan.com_velocity[k] = v;
    Eigen::Vector3d F = Eigen::Vector3d::Zero(), moment = kn.ext_moment;
    plan.contact_count[k] = counts[k];
    for (int s = 0; s < S; ++s) {
      const int slot = k * S + s;
      plan.contact_ids[slot] = slot_ids[slot];
      plan.wrench_local[slot] = U.segment<6>(k * nu + 6 * s);
      if (s >= counts[k]) {
        plan.wrench_world[slot].setZero();
        continue;
      }
      const ContactModel& c = sch.contacts[slot_ids[slot]];
      const Eigen::Vector3d f = c.rotation * plan.wrench_local[slot].head<3>();
      const Eigen::Vector3d l = c.rotation * plan.wrench_local[slot].tail<3>();
      plan.wrench_world[slot] << f, l;
      const Eigen::Vector3d fw = R * f;
      F += fw;
      moment += (R * c.position).cross(fw) + R * l;
    }
    const Eigen::Vector3d G = m * kn.gravity + kn.ext_force;
    const Eigen::Vector3d a((F.x() + G.x()) / m, (F.y() + G.y()) / m, kn.a3);
    plan.com_acceleration[k] = a;
    // L̇(s) = Σ p × f + l + e − r(s) × F_total, with the w3 force sum as prescribed (eq. 3).
    Eigen::Vector3d Ft = F + kn.ext_force;
    Ft.z() = kn.axis_force();
    Eigen::Vector3d& d0 = plan.momentum_rate_poly[3 * k];
    Eigen::Vector3d& d1 = plan.momentum_rate_poly[3 * k + 1];
    Eigen::Vector3d& d2 = plan.momentum_rate_poly[3 * k + 2];
    d0 = moment - r.cross(Ft);
    d1 = -v.cross(Ft);
    d2 = -0.5 * a.cross(Ft);
    const Eigen::Vector3d dL = T * (d0 + T * (d1 / 2 + T * d2 / 3));
    const Vector6d& x_next = x[k + 1];
    plan.angular_momentum[k + 1] =
        Eigen::Vector3d(x_next(4), x_next(5), plan.angular_momentum[k].z() + dL.z());
    plan.lz_dot[k] = dL.z() / T;
    plan.prescribed_force[k] = Fz[k];
  }
  const double mK = knowns[K - 1].mass;
  plan.states[K] = x[K];
  plan.com[K] = Eigen::Vector3d(x[K](0) / mK, x[K](2) / mK, r3[K]);
  plan.com_velocity[K] = Eigen::Vector3d(x[K](1) / mK, x[K](3) / mK, v3[K]);
}

namespace {

// Fails the replan with a formatted reason.
template <class... Args>
ReplanResult fail(Status status, const char* format, Args... args) {
  ReplanResult r;
  r.status = status;
  std::snprintf(r.reason, sizeof(r.reason), format, args...);
  return r;
}

}  // namespace

ReplanResult PreviewController::replan(const Schedule& sch, double t, const MeasuredState& ms,
                                       PreviewPlan& plan) {
  Workspace& w = *w_;
  const Settings& st = w.settings;
  const auto t_start = Clock::now();
  const int K = w.K, S = w.S, E = w.E, nu = w.nu;
  if (!std::isfinite(t) || !ms.com.allFinite() || !ms.com_velocity.allFinite() ||
      !ms.angular_momentum.allFinite())
    return fail(Status::InvalidInput, "measured state or time is not finite");
  if (plan.max_contacts != S || static_cast<int>(plan.times.capacity()) < K + 1)
    return fail(Status::InvalidInput, "plan not sized for this controller (use make_plan)");
  if (sch.phases.empty() || !(sch.robot_mass > 0.0))
    return fail(Status::InvalidInput, "schedule has no phase or no mass");

  const Eigen::Matrix3d& R = sch.frame;
  const Eigen::Vector3d g_w = R * sch.gravity;

  // --- Stage 1: sample grid aligned on every event of the window.
  build_grid(sch, t, st.horizon, K, w.grid, w.times);

  // --- Stage 2: per-sample knowns (mass, jumps, w3 trajectory, external wrench, contacts).
  double mass = sch.robot_mass;
  for (const MassChange& mc : sch.mass_changes)
    if (mc.time <= t + kEventTol) mass += mc.mass;
  const Eigen::Vector3d r0 = R * ms.com, v0 = R * ms.com_velocity, L0 = R * ms.angular_momentum;
  // Preferred-axis goal (III-C): the last stance's CoM at its time, or (AxisGoal::Window) the
  // CoM reference path where the window ends when the sequence goes on past it.
  double t_goal = sch.final_time, r3_goal = (R * sch.final_com).z();
  if (st.axis_goal == Settings::AxisGoal::Window && t + st.horizon < sch.final_time) {
    Eigen::Vector3d p, v;
    t_goal = t + st.horizon;
    sch.com_reference.at(t_goal, p, v);
    r3_goal = (R * p).z();
  }
  const double t_arrive = std::max(t_goal, t + st.axis_settle_time);
  const double v3_const = (r3_goal - r0.z()) / (t_arrive - t);
  const double tau3 = std::max(st.axis_velocity_time_constant, 1e-6);
  const double m0 = mass;  // mass of the measured state
  int last_checked = -1;
  double r3 = r0.z(), v3 = v0.z();
  for (int k = 0; k < K; ++k) {
    const double tk = w.times[k], T = w.times[k + 1] - tk;
    w.jump[k].setZero();
    for (const MassChange& mc : sch.mass_changes) {
      if (mc.time > t + kEventTol && std::abs(mc.time - tk) <= kEventTol) {
        const Eigen::Vector3d p = R * mc.position;
        const double m_new = mass + mc.mass;
        w.jump[k](0) = mc.mass * p.x();
        w.jump[k](2) = mc.mass * p.y();
        r3 = (mass * r3 + mc.mass * p.z()) / m_new;  // object taken at rest
        v3 = mass * v3 / m_new;
        mass = m_new;
      }
    }
    SampleKnowns& kn = w.knowns[k];
    kn.duration = T;
    kn.mass = mass;
    kn.gravity = g_w;
    // Preferred axis (III-C): constant velocity to the goal, joined smoothly from the measured
    // velocity; zero velocity after the arrival time.
    const double t_next = w.times[k + 1];
    const double v_des = t_next >= t_arrive - kEventTol
                             ? 0.0
                             : v3_const + (v0.z() - v3_const) * std::exp(-(t_next - t) / tau3);
    kn.r3 = r3;
    kn.v3 = v3;
    kn.a3 = (v_des - v3) / T;
    w.r3[k] = r3, w.v3[k] = v3;
    // Known external wrenches, held at their midpoint value (zero-order hold).
    kn.ext_force.setZero();
    kn.ext_moment.setZero();
    const double mid = tk + 0.5 * T;
    for (const ExternalWrench& e : sch.external) {
      Eigen::Vector3d f, l;
      e.at(mid, f, l);
      if (f.isZero() && l.isZero()) continue;
      const Eigen::Vector3d fw = R * f, pw = R * e.point;
      kn.ext_force += fw;
      kn.ext_moment += pw.cross(fw) + R * l;
    }
    w.Fz[k] = kn.prescribed_contact_force();
    r3 += T * v3 + 0.5 * T * T * kn.a3;
    v3 += T * kn.a3;
    // Active contacts: the phase containing the sample (boundaries are aligned).
    const Phase& ph = sch.phases[sch.phase_at(mid)];
    const int n = static_cast<int>(ph.contacts.size());
    if (n == 0)
      return fail(Status::NoSupport, "no support contact during [%.3f, %.3f] s", tk, tk + T);
    if (n > S)
      return fail(Status::InvalidInput, "%d contacts at t = %.3f s, controller sized for %d", n, tk,
                  S);
    w.counts[k] = n;
    // An infeasible stance is reported before any QP (its reference CoM cannot be held).
    const int phase_index = static_cast<int>(&ph - sch.phases.data());
    if (st.check_stances && phase_index != last_checked) {
      last_checked = phase_index;
      if (!w.statics.holds(sch, ph, mass))
        return fail(Status::Infeasible,
                    "%s cannot hold the robot statically at its reference CoM (%.3f, %.3f, %.3f)",
                    ph.label.c_str(), ph.com.x(), ph.com.y(), ph.com.z());
    }
    for (int s = 0; s < S; ++s) {
      const int id = s < n ? ph.contacts[s] : -1;
      if (id >= 0 && sch.contacts[id].num_edges > E)
        return fail(Status::InvalidInput, "contact '%s' has %d edges, controller sized for %d",
                    sch.contacts[id].name.c_str(), sch.contacts[id].num_edges, E);
      w.slot_ids[k * S + s] = id;
    }
  }
  w.r3[K] = r3, w.v3[K] = v3;
  if (st.structured_qp) {
    int col = 0;
    for (int pass = 0; pass < 2; ++pass)
      for (int k = 0; k < K; ++k)
        for (int s = 0; s < S; ++s)
          if ((s < w.counts[k]) == (pass == 0)) w.col_of[k * S + s] = col, col += 6;
  }

  // --- Stage 3: flywheel model per sample, free response and reference.
  const Weights& wt = st.weights;
  Vector6d Wx;
  Wx << wt.position, wt.velocity, wt.position, wt.velocity, wt.angular_momentum,
      wt.angular_momentum;
  Eigen::VectorXd& wu = w.wu;
  for (int s = 0; s < S; ++s)
    wu.segment<6>(6 * s) << wt.force, wt.force, wt.force, wt.moment, wt.moment, wt.moment;
  w.free[0] << m0 * r0.x(), m0 * v0.x(), m0 * r0.y(), m0 * v0.y(), L0.x(), L0.y();
  w.ref[0].setZero();
  for (int k = 0; k < K; ++k) {
    const SampleKnowns& kn = w.knowns[k];
    flywheel_state_matrices(kn, w.A[k], w.C[k]);
    w.C[k] += w.A[k] * w.jump[k];
    w.B[k].setZero();
    for (int s = 0; s < w.counts[k]; ++s)
      flywheel_contact_block(kn, sch.contacts[w.slot_ids[k * S + s]], R,
                             w.B[k].middleCols<6>(6 * s));
    w.free[k + 1].noalias() = w.A[k] * w.free[k];
    w.free[k + 1] += w.C[k];
    Eigen::Vector3d p, v;
    sch.com_reference.at(w.times[k + 1], p, v);
    const Eigen::Vector3d pw = R * p, vw = R * v;
    w.ref[k + 1] << kn.mass * pw.x(), kn.mass * vw.x(), kn.mass * pw.y(), kn.mass * vw.y(), 0, 0;
  }

  // --- Stage 4: condensed cost (eqs. 8, 15).
  qp::Problem& qp = w.problem;
  if (st.structured_qp) {
    condense_gradient(w.A, w.B, w.free, w.ref, Wx, w.g_uniform);
    for (int k = 0; k < K; ++k) {
      w.factor.A[k] = w.A[k];
      w.factor.B[k] = w.B[k];
      w.factor.W[k] = Wx.asDiagonal();
      w.factor.R[k] = wu.asDiagonal();
      w.factor.active[k] = 6 * w.counts[k];
    }
  } else {
    condense(w.A, w.B, w.free, w.ref, Wx, wu, w.condensed, qp.H, w.g_uniform);
  }
  if (wt.yaw_rate > 0.0) {
    // (L̇3)² ≈ (c u + d)² with r from the reference at the sample midpoint (linear in u).
    for (int k = 0; k < K; ++k) {
      const SampleKnowns& kn = w.knowns[k];
      Eigen::Vector3d rr, vr;
      sch.com_reference.at(0.5 * (w.times[k] + w.times[k + 1]), rr, vr);
      const Eigen::Vector3d r_ref = R * rr;
      w.yaw_row.setZero();
      for (int s = 0; s < w.counts[k]; ++s) {
        const ContactModel& c = sch.contacts[w.slot_ids[k * S + s]];
        const Eigen::Matrix3d M = R * c.rotation;
        const Eigen::Vector3d p = R * c.position - r_ref;
        w.yaw_row.segment<3>(6 * s) = p.x() * M.row(1) - p.y() * M.row(0);
        w.yaw_row.segment<3>(6 * s + 3) = M.row(2);
      }
      const double d =
          kn.ext_moment.z() - r_ref.x() * kn.ext_force.y() + r_ref.y() * kn.ext_force.x();
      const double wk = wt.yaw_rate * kn.duration;
      if (st.structured_qp)
        w.factor.R[k].noalias() += wk * w.yaw_row * w.yaw_row.transpose();
      else
        qp.H.block(k * nu, k * nu, nu, nu).noalias() += wk * w.yaw_row * w.yaw_row.transpose();
      w.g_uniform.segment(k * nu, nu) += wk * d * w.yaw_row;
    }
  }
  for (int i = 0; i < K * S; ++i) qp.g.segment<6>(w.col_of[i]) = w.g_uniform.segment<6>(6 * i);
  if (st.structured_qp) {
    const int stage = w.factor.compute(w.solver.factor_storage(K * nu));
    if (stage >= 0)
      return fail(Status::SolverFailure, "preview cost not positive definite at sample %d", stage);
    w.hessian_stale = true;
  }

  // --- Stage 5: constraints (3), (9)–(11) in local contact frames. Rows only change with the
  // slot → contact assignment; the right-hand side of (3) changes every replan.
  bool rows_changed = false;
  for (int i = 0; i < K * S; ++i) rows_changed |= w.slot_ids[i] != w.previous_ids[i];
  const int rows_per_slot = 4 + E;
  if (rows_changed) {
    // clear only the blocks written before (A is large and almost all zero)
    for (int k = 0; k < K; ++k)
      for (int s = 0; s < S; ++s) {
        const int slot = k * S + s;
        if (w.written_ids[slot] < 0) continue;
        const int col = w.written_cols[slot];
        qp.A.block(slot * rows_per_slot, col, rows_per_slot, 6).setZero();
        qp.A_eq.block<1, 3>(k, col).setZero();
        w.written_ids[slot] = -1;
      }
    qp.l.setConstant(-kInf);
    qp.u.setConstant(kInf);
    qp.lb.setConstant(-kInf);
    for (int k = 0; k < K; ++k) {
      for (int s = 0; s < w.counts[k]; ++s) {
        const ContactModel& c = sch.contacts[w.slot_ids[k * S + s]];
        const int col = w.col_of[k * S + s], row = (k * S + s) * rows_per_slot;
        write_contact_rows(c, col, row, qp.A, qp.l, qp.u, qp.lb);
        w.written_ids[k * S + s] = w.slot_ids[k * S + s];
        w.written_cols[k * S + s] = col;
        // (3) Σ_i w3 · (R_i f̃_i) = F3_k
        qp.A_eq.block<1, 3>(k, col) = (R * c.rotation).row(2);
      }
    }
    w.previous_ids = w.slot_ids;  // same size: no allocation
  }
  for (int k = 0; k < K; ++k) qp.b_eq(k) = w.Fz[k];
  const double build_ms = ms_since(t_start);

  // --- Stage 6: solve (warm-started from the previous working set).
  unsigned changed = qp::UpdateHessian | qp::UpdateVectors;
  if (rows_changed) changed |= qp::UpdateConstraints;
  if (st.qp.warm_start && st.shift_warm_start && w.has_solution) w.shift_working_set();
  const qp::Result res = st.structured_qp
                             ? w.solver.solve_factored_in_place(qp, qp::Triangle::Upper, changed)
                             : w.solver.solve(qp, changed);
  ReplanResult out;
  out.build_ms = build_ms;
  out.solve_ms = ms_since(t_start) - build_ms;
  out.qp_iterations = res.iterations;
  if (res.status != qp::Status::Optimal) {
    out.status =
        res.status == qp::Status::PrimalInfeasible ? Status::Infeasible : Status::SolverFailure;
    std::snprintf(out.reason, sizeof(out.reason), "QP %s at t = %.3f s: %s",
                  qp::to_string(res.status), t, res.message);
    w.previous_ids.assign(K * S, -2);  // force a full rebuild after a failure
    w.has_solution = false;
    w.solver.reset_working_set();
    return out;
  }
  for (int i = 0; i < K * S; ++i) w.U.segment<6>(6 * i) = w.solver.x().segment<6>(w.col_of[i]);
  w.solved_cols = w.col_of;
  w.solved_ids = w.slot_ids;
  w.solved_times = w.times;
  w.has_solution = true;

  // --- Stage 7: roll the model forward with the solution and check the tracking.
  w.x[0] = w.free[0];
  for (int k = 0; k < K; ++k) {
    w.x[k + 1].noalias() = w.A[k] * w.x[k];
    w.x[k + 1].noalias() += w.B[k] * w.U.segment(k * nu, nu);
    w.x[k + 1] += w.C[k];
  }
  {
    const double m = w.knowns[K - 1].mass;
    const Eigen::Vector2d err(w.x[K](0) - w.ref[K](0), w.x[K](2) - w.ref[K](2));
    if (err.norm() / m > st.max_tracking_error) {
      out.status = Status::ReferenceUnreachable;
      std::snprintf(out.reason, sizeof(out.reason),
                    "CoM ends %.3f m from its reference at t = %.3f s (limit %.3f m)",
                    err.norm() / m, w.times[K], st.max_tracking_error);
      return out;
    }
  }
  w.write_plan(sch, L0, plan);
  plan.build_ms = out.build_ms;
  plan.solve_ms = out.solve_ms;
  plan.qp_iterations = res.iterations;
  plan.cost = res.objective;
  w.has_plan = true;
  w.last_replan = t;
  out.status = Status::Ok;
  return out;
}

}  // namespace corniche::preview
