#include "control/qp/reference/ipopt_reference.hpp"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace corniche::qp::reference {
namespace {

using Ipopt::Index;
using Ipopt::Number;

// The QP as an IPOPT TNLP: constraints are the n_eq equality rows then the n_ineq rows of A.
class QpNlp : public Ipopt::TNLP {
 public:
  explicit QpNlp(const Problem& p) : p_(p) {
    const Dimensions d = p.dimensions();
    for (int c = 0; c < d.n; ++c)
      for (int r = c; r < d.n; ++r)
        if (p.H(r, c) != 0.0) h_.push_back({r, c});
    for (int r = 0; r < d.n_eq; ++r)
      for (int c = 0; c < d.n; ++c)
        if (p.A_eq(r, c) != 0.0) j_.push_back({r, c});
    for (int r = 0; r < d.n_ineq; ++r)
      for (int c = 0; c < d.n; ++c)
        if (p.A(r, c) != 0.0) j_.push_back({d.n_eq + r, c});
    x_.setZero(d.n);
  }

  const Eigen::VectorXd& x() const { return x_; }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h,
                    IndexStyleEnum& style) override {
    const Dimensions d = p_.dimensions();
    n = d.n;
    m = d.n_eq + d.n_ineq;
    nnz_jac = static_cast<Index>(j_.size());
    nnz_h = static_cast<Index>(h_.size());
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    const Dimensions d = p_.dimensions();
    auto clip = [](double v) { return std::isinf(v) ? (v > 0 ? 2e19 : -2e19) : v; };
    for (Index i = 0; i < n; ++i) x_l[i] = clip(p_.lb[i]), x_u[i] = clip(p_.ub[i]);
    for (int i = 0; i < d.n_eq; ++i) g_l[i] = g_u[i] = p_.b_eq[i];
    for (int i = 0; i < d.n_ineq; ++i)
      g_l[d.n_eq + i] = clip(p_.l[i]), g_u[d.n_eq + i] = clip(p_.u[i]);
    (void)m;
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool, Number*, Number*, Index, bool,
                          Number*) override {
    if (init_x)
      for (Index i = 0; i < n; ++i) x[i] = 0.0;
    return true;
  }

  bool eval_f(Index n, const Number* x, bool, Number& f) override {
    const Eigen::Map<const Eigen::VectorXd> xv(x, n);
    f = objective(p_, xv);
    return true;
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* grad) override {
    const Eigen::Map<const Eigen::VectorXd> xv(x, n);
    Eigen::Map<Eigen::VectorXd> gv(grad, n);
    symmetric_product(p_.H, xv, gv);
    gv += p_.g;
    return true;
  }

  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    const Eigen::Map<const Eigen::VectorXd> xv(x, n);
    const Dimensions d = p_.dimensions();
    Eigen::Map<Eigen::VectorXd> gv(g, m);
    gv.head(d.n_eq).noalias() = p_.A_eq * xv;
    gv.tail(d.n_ineq).noalias() = p_.A * xv;
    return true;
  }

  bool eval_jac_g(Index, const Number*, bool, Index, Index, Index* rows, Index* cols,
                  Number* values) override {
    const int n_eq = p_.dimensions().n_eq;
    for (size_t k = 0; k < j_.size(); ++k) {
      const auto [r, c] = j_[k];
      if (values == nullptr)
        rows[k] = r, cols[k] = c;
      else
        values[k] = r < n_eq ? p_.A_eq(r, c) : p_.A(r - n_eq, c);
    }
    return true;
  }

  bool eval_h(Index, const Number*, bool, Number obj_factor, Index, const Number*, bool, Index,
              Index* rows, Index* cols, Number* values) override {
    for (size_t k = 0; k < h_.size(); ++k) {
      const auto [r, c] = h_[k];
      if (values == nullptr)
        rows[k] = r, cols[k] = c;
      else
        values[k] = obj_factor * p_.H(r, c);
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    x_ = Eigen::Map<const Eigen::VectorXd>(x, n);
  }

 private:
  const Problem& p_;
  std::vector<std::pair<int, int>> h_, j_;
  Eigen::VectorXd x_;
};

}  // namespace

struct IpoptQp::Impl {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
};

IpoptQp::IpoptQp(double tolerance) : impl_(std::make_unique<Impl>()) {
  impl_->app = IpoptApplicationFactory();
  auto& o = *impl_->app->Options();
  o.SetIntegerValue("print_level", 0);
  o.SetStringValue("sb", "yes");
  o.SetNumericValue("tol", tolerance);
  o.SetNumericValue("constr_viol_tol", tolerance);
  o.SetStringValue("hessian_constant", "yes");
  o.SetStringValue("jac_c_constant", "yes");
  o.SetStringValue("jac_d_constant", "yes");
  o.SetStringValue("mu_strategy", "adaptive");
  o.SetIntegerValue("max_iter", 3000);
  o.SetNumericValue("bound_relax_factor", 0.0);  // IPOPT relaxes bounds by 1e-8 by default
  if (impl_->app->Initialize() != Ipopt::Solve_Succeeded)
    throw std::runtime_error("IPOPT failed to initialise");
}

IpoptQp::~IpoptQp() = default;

IpoptResult IpoptQp::solve(const Problem& problem) {
  Ipopt::SmartPtr<QpNlp> nlp = new QpNlp(problem);
  const auto t0 = std::chrono::steady_clock::now();
  const Ipopt::ApplicationReturnStatus s = impl_->app->OptimizeTNLP(nlp);
  const auto t1 = std::chrono::steady_clock::now();
  IpoptResult r;
  r.status = static_cast<int>(s);
  r.optimal = s == Ipopt::Solve_Succeeded || s == Ipopt::Solved_To_Acceptable_Level;
  r.x = nlp->x();
  r.objective = objective(problem, r.x);
  r.solve_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  const auto stats = impl_->app->Statistics();
  r.iterations = IsValid(stats) ? stats->IterationCount() : 0;
  return r;
}

}  // namespace corniche::qp::reference
