// KKT residuals computed from the problem data alone: an independent check of any solution.
#include <algorithm>
#include <cmath>

#include "control/qp/solver.hpp"

namespace corniche::qp {
namespace {

// Accumulates the residuals of one family of two-sided rows (value r = a x, bounds lo..hi,
// multiplier y > 0 on the upper side, y < 0 on the lower side).
void two_sided(double r, double lo, double hi, double y, double& primal, double& dual,
               double& compl_) {
  primal = std::max({primal, lo - r, r - hi});
  if (y > 0) {
    if (std::isinf(hi))
      dual = std::max(dual, y);
    else
      compl_ = std::max(compl_, y * std::abs(hi - r));
  } else if (y < 0) {
    if (std::isinf(lo))
      dual = std::max(dual, -y);
    else
      compl_ = std::max(compl_, -y * std::abs(r - lo));
  }
}

double finite_abs_max(const Eigen::VectorXd& v) {
  double m = 0.0;
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (std::isfinite(v[i])) m = std::max(m, std::abs(v[i]));
  return m;
}

}  // namespace

double KktResiduals::max() const {
  return std::max({stationarity, primal_feasibility, dual_feasibility, complementarity});
}

KktResiduals kkt_residuals(const Problem& p, const Eigen::Ref<const Eigen::VectorXd>& x,
                           const Eigen::Ref<const Eigen::VectorXd>& y_eq,
                           const Eigen::Ref<const Eigen::VectorXd>& y_ineq,
                           const Eigen::Ref<const Eigen::VectorXd>& y_bounds) {
  Eigen::VectorXd hx(x.size());
  symmetric_product(p.H, x, hx);
  const Eigen::VectorXd aeq_y = p.A_eq.transpose() * y_eq;
  const Eigen::VectorXd a_y = p.A.transpose() * y_ineq;
  const Eigen::VectorXd grad = hx + p.g + aeq_y + a_y + y_bounds;
  const double stat_scale =
      std::max({1.0, hx.lpNorm<Eigen::Infinity>(), p.g.lpNorm<Eigen::Infinity>(),
                aeq_y.lpNorm<Eigen::Infinity>(), a_y.lpNorm<Eigen::Infinity>(),
                y_bounds.lpNorm<Eigen::Infinity>()});
  KktResiduals k;
  k.stationarity = grad.lpNorm<Eigen::Infinity>() / stat_scale;

  const Eigen::VectorXd ax = p.A * x;
  const Eigen::VectorXd aeq_x = p.A_eq * x;
  double primal = 0.0, dual = 0.0, compl_ = 0.0;
  for (Eigen::Index i = 0; i < aeq_x.size(); ++i)
    primal = std::max(primal, std::abs(aeq_x[i] - p.b_eq[i]));
  for (Eigen::Index i = 0; i < ax.size(); ++i)
    two_sided(ax[i], p.l[i], p.u[i], y_ineq[i], primal, dual, compl_);
  for (Eigen::Index i = 0; i < x.size(); ++i)
    two_sided(x[i], p.lb[i], p.ub[i], y_bounds[i], primal, dual, compl_);

  const double row_scale =
      std::max({1.0, ax.lpNorm<Eigen::Infinity>(), aeq_x.lpNorm<Eigen::Infinity>(),
                x.lpNorm<Eigen::Infinity>(), finite_abs_max(p.b_eq), finite_abs_max(p.l),
                finite_abs_max(p.u), finite_abs_max(p.lb), finite_abs_max(p.ub)});
  const double y_scale =
      std::max({1.0, y_eq.lpNorm<Eigen::Infinity>(), y_ineq.lpNorm<Eigen::Infinity>(),
                y_bounds.lpNorm<Eigen::Infinity>()});
  k.primal_feasibility = primal / row_scale;
  k.dual_feasibility = dual / y_scale;
  k.complementarity = compl_ / (row_scale * y_scale);
  return k;
}

}  // namespace corniche::qp
