// IPOPT as a reference solver for Corniche's QPs: tests and benchmarks only (the server never
// links IPOPT). The whole IPOPT adapter lives here.
#pragma once

#include <Eigen/Core>
#include <memory>

#include "control/qp/solver.hpp"

namespace corniche::qp::reference {

/// What IPOPT returned for one QP.
struct IpoptResult {
  bool optimal = false;    ///< IPOPT reported Solve_Succeeded (or Solved_To_Acceptable_Level)
  int status = 0;          ///< Ipopt::ApplicationReturnStatus as an int
  Eigen::VectorXd x;       ///< (n) solution
  double objective = 0.0;  ///< ½xᵀHx + gᵀx
  int iterations = 0;      ///< interior-point iterations
  double solve_ms = 0.0;   ///< wall time of OptimizeTNLP
};

/// Solves QPs with IPOPT (MUMPS, exact constant Hessian and Jacobian, sparse structure of H,
/// A and A_eq). Construct once and reuse: the IPOPT application is set up in the constructor.
class IpoptQp {
 public:
  /// `tolerance`: IPOPT's tol (relative KKT error); 1e-10 is close to what Solver achieves.
  explicit IpoptQp(double tolerance = 1e-10);
  ~IpoptQp();
  IpoptQp(const IpoptQp&) = delete;
  IpoptQp& operator=(const IpoptQp&) = delete;

  /// Solves `problem`; throws std::runtime_error only if IPOPT cannot be initialised.
  IpoptResult solve(const Problem& problem);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace corniche::qp::reference
