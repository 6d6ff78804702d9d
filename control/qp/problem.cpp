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

void symmetric_product(const Eigen::Ref<const Eigen::MatrixXd>& H,
                       const Eigen::Ref<const Eigen::VectorXd>& x,
                       Eigen::Ref<Eigen::VectorXd> out) {
  // column sweep over the lower triangle (Eigen's selfadjoint and triangular product kernels
  // trip GCC 12's -Wmaybe-uninitialized)
  const Eigen::Index n = x.size();
  out.setZero();
  for (Eigen::Index c = 0; c < n; ++c) {
    const Eigen::Index t = n - c - 1;
    out[c] += H(c, c) * x[c] + H.col(c).tail(t).dot(x.tail(t));
    out.tail(t) += x[c] * H.col(c).tail(t);
  }
}

double objective(const Problem& p, const Eigen::Ref<const Eigen::VectorXd>& x) {
  // x'Hx from the lower triangle without a temporary: diagonal plus twice the strict part
  const int n = static_cast<int>(x.size());
  double quad = 0.0;
  for (int c = 0; c < n; ++c) {
    quad += 0.5 * p.H(c, c) * x[c] * x[c];
    if (c + 1 < n)
      quad += x[c] * p.H.col(c).segment(c + 1, n - c - 1).dot(x.segment(c + 1, n - c - 1));
  }
  return quad + p.g.dot(x);
}

}  // namespace corniche::qp
