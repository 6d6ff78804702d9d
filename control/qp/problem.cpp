#include <limits>

#include "control/qp/solver.hpp"

namespace corniche::qp {

const char* to_string(Status status) {
  switch (status) {
    case Status::Optimal:
      return "optimal";
    case Status::PrimalInfeasible:
      return "primal_infeasible";
    case Status::NonConvex:
      return "non_convex";
    case Status::Unbounded:
      return "unbounded";
    case Status::IterationLimit:
      return "iteration_limit";
    case Status::InvalidInput:
      return "invalid_input";
  }
  return "unknown";
}

Problem::Problem(const Dimensions& d)
    : H(Eigen::MatrixXd::Zero(d.n, d.n)),
      g(Eigen::VectorXd::Zero(d.n)),
      A_eq(Eigen::MatrixXd::Zero(d.n_eq, d.n)),
      b_eq(Eigen::VectorXd::Zero(d.n_eq)),
      A(Eigen::MatrixXd::Zero(d.n_ineq, d.n)),
      l(Eigen::VectorXd::Constant(d.n_ineq, -std::numeric_limits<double>::infinity())),
      u(Eigen::VectorXd::Constant(d.n_ineq, std::numeric_limits<double>::infinity())),
      lb(Eigen::VectorXd::Constant(d.n, -std::numeric_limits<double>::infinity())),
      ub(Eigen::VectorXd::Constant(d.n, std::numeric_limits<double>::infinity())) {}

Dimensions Problem::dimensions() const {
  return {static_cast<int>(g.size()), static_cast<int>(b_eq.size()), static_cast<int>(l.size())};
}

double objective(const Problem& p, const Eigen::Ref<const Eigen::VectorXd>& x) {
  const Eigen::VectorXd hx = p.H.selfadjointView<Eigen::Lower>() * x;
  return 0.5 * x.dot(hx) + p.g.dot(x);
}

}  // namespace corniche::qp
