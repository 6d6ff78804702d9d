// Corniche's dense convex QP solver (dual active set on a Cholesky factor of H, DAQP-like).
//
//   minimise    ½ xᵀ H x + gᵀ x
//   subject to  A_eq x = b_eq,   l ≤ A x ≤ u,   lb ≤ x ≤ ub
//
// H symmetric positive (semi)definite, dense. Infinite l, u, lb, ub are allowed (±inf).
// The Solver is sized once for maximum dimensions; solve() never allocates and never throws.
#pragma once

#include <Eigen/Core>
#include <memory>

namespace corniche::qp {

/// What a solve ended with. Success is Optimal only.
enum class Status {
  Optimal,           ///< KKT conditions hold to the tolerances of Settings.
  PrimalInfeasible,  ///< The constraints admit no point (a certificate was found).
  NonConvex,         ///< H is not positive semidefinite (negative curvature found).
  Unbounded,         ///< Convex but unbounded below (H singular along a free direction).
  IterationLimit,    ///< Settings::max_iterations reached; x is the last dual-feasible iterate.
  InvalidInput,      ///< NaN/Inf in the data, size mismatch, l > u, lb > ub, dims > max.
};

/// Lower-case name of a status ("optimal", "primal_infeasible", ...), as the JSON output uses.
const char* to_string(Status status);

/// Problem sizes. Simple bounds lb ≤ x ≤ ub always have n rows.
struct Dimensions {
  int n = 0;       ///< number of variables
  int n_eq = 0;    ///< number of equality rows
  int n_ineq = 0;  ///< number of two-sided inequality rows
};

/// A QP, owned by the caller and sized once by its Dimensions (fill the entries, keep the sizes).
struct Problem {
  explicit Problem(const Dimensions& dims);
  Dimensions dimensions() const;  ///< read back from the matrix sizes

  Eigen::MatrixXd H;     ///< (n x n) symmetric PSD; only the lower triangle is read
  Eigen::VectorXd g;     ///< (n)
  Eigen::MatrixXd A_eq;  ///< (n_eq x n)
  Eigen::VectorXd b_eq;  ///< (n_eq)
  Eigen::MatrixXd A;     ///< (n_ineq x n)
  Eigen::VectorXd l, u;  ///< (n_ineq) each, -inf / +inf allowed; l ≤ u
  Eigen::VectorXd lb;    ///< (n) lower bounds, -inf allowed (default -inf)
  Eigen::VectorXd ub;    ///< (n) upper bounds, +inf allowed (default +inf)
  /// Structure hint, not data: the last `dense_tail` variables may be coupled in H to all the
  /// others, the first n − dense_tail only in blocks among themselves (an arrowhead, e.g. the
  /// contact forces first and the accelerations last). The factor then keeps the leading
  /// blocks free of fill (detail/blocks). Any value gives the same solution; 0: H's own
  /// block-diagonal partition.
  int dense_tail = 0;
};

/// Every tuning constant of the solver with its default.
struct Settings {
  int max_iterations = 2000;       ///< working-set changes per solve (all proximal rounds)
  double primal_tolerance = 1e-9;  ///< a row is violated if its residual exceeds this (scaled)
  double dual_tolerance = 1e-12;   ///< a multiplier below -this is negative
  double zero_tolerance = 1e-11;   ///< pivot below this (relative) means linear dependence
  double proximal_epsilon = 1e-6;  ///< H + εI regularisation when H is only semidefinite
  double proximal_tolerance = 1e-10;  ///< proximal rounds stop when ‖Δx‖∞ ≤ this·(1+‖x‖∞)
  int max_proximal_rounds = 1000;     ///< proximal outer iterations
  double nonconvex_tolerance = 1e-8;  ///< curvature below -this·max|H_ii| means NonConvex
  bool warm_start = true;             ///< start from the previous solve's working set
  /// Rebuild a working set (after H or A changed) all at once: one blocked triangular solve,
  /// Gram product and LDLᵀ for its rows instead of row-by-row appends (same rows kept). Off by
  /// default: on this build (SSE2, Eigen's level-3 kernels on 16-42 row blocks) it costs more
  /// instructions than the appends (qp_profile wholebody100 warm +24 %, preview +1-2 %, the
  /// carry QP +1.6 %) for a few per cent less time on the carry.
  bool blocked_rebuild = false;
};

/// What changed since the previous solve; unchanged parts keep their factorisations.
enum Update : unsigned {
  UpdateHessian = 1u << 0,      ///< H changed (re-factorise)
  UpdateConstraints = 1u << 1,  ///< A_eq or A changed (rebuild row structure)
  UpdateVectors = 1u << 2,      ///< g, b_eq, l, u, lb, ub changed (always cheap)
  UpdateAll = UpdateHessian | UpdateConstraints | UpdateVectors,
};

/// The outcome of one solve. `message` names the cause; it lives until the next solve.
struct Result {
  Status status = Status::InvalidInput;
  int iterations = 0;      ///< working-set changes (summed over proximal rounds)
  double objective = 0.0;  ///< ½ xᵀHx + gᵀx at x (no constant term)
  double solve_ms = 0.0;   ///< wall time of solve()
  const char* message = "";
};

/// Which triangle of a caller-supplied Hessian factor F (H = F Fᵀ) holds it.
enum class Triangle { Lower, Upper };

/// Where a constraint row stands in the working set.
enum class RowState : signed char { Inactive = 0, Lower = -1, Upper = 1 };

/// Dense dual active-set QP solver with a workspace sized once.
class Solver {
 public:
  /// Allocates every buffer for problems up to `max` (the only allocation the solver makes).
  explicit Solver(const Dimensions& max, const Settings& settings = {});
  ~Solver();
  Solver(Solver&&) noexcept;
  Solver& operator=(Solver&&) noexcept;
  Solver(const Solver&) = delete;
  Solver& operator=(const Solver&) = delete;

  /// Solves `problem` (dims ≤ max). Never allocates, never throws. `changed` may skip work:
  /// pass e.g. UpdateVectors when only g/bounds changed (H, A identical to the last solve).
  /// H or A flagged as changed but bitwise equal to the last solve's are detected (one
  /// comparison) and keep the factor and the working set.
  Result solve(const Problem& problem, unsigned changed = UpdateAll);

  /// Solves `problem` with its Hessian given as a triangular factor, H = F Fᵀ (F n x n, only
  /// its `triangle` read, positive diagonal), for callers that know H's structure and factor
  /// it faster than a dense Cholesky (qp::CondensedFactor gives F upper for a condensed MPC in
  /// O(K² nu² nx) instead of O(K³ nu³)). problem.H is not read (objective = ½‖Fᵀx‖² + gᵀx).
  /// UpdateHessian in `changed` means F changed; it is taken as said (no comparison). F must
  /// be invertible: semidefinite problems need solve(). Never allocates, never throws.
  Result solve_factored(const Problem& problem, const Eigen::Ref<const Eigen::MatrixXd>& factor,
                        Triangle triangle, unsigned changed = UpdateAll);

  /// The solver's own factor storage (n x n, n ≤ max n): a caller may write its factor there
  /// (e.g. CondensedFactor::compute(solver.factor_storage(n))) and call solve_factored_in_place,
  /// which saves the copy of solve_factored. Invalidates the current factor.
  Eigen::Ref<Eigen::MatrixXd> factor_storage(int n);
  /// solve_factored with the factor already in factor_storage(n). Only its diagonal is checked;
  /// a non-finite entry elsewhere ends with a failure status and a finite x, never garbage.
  Result solve_factored_in_place(const Problem& problem, Triangle triangle,
                                 unsigned changed = UpdateAll);

  /// Solution (n of the last problem). After a failure: the last iterate, finite.
  Eigen::Map<const Eigen::VectorXd> x() const;
  /// Equality multipliers (n_eq). Lagrangian ½xᵀHx+gᵀx + y_eqᵀ(A_eq x-b_eq) + y_ineqᵀAx + y_bᵀx.
  Eigen::Map<const Eigen::VectorXd> y_eq() const;
  /// Inequality multipliers (n_ineq): > 0 where the upper side is active, < 0 for the lower.
  Eigen::Map<const Eigen::VectorXd> y_ineq() const;
  /// Bound multipliers (n): > 0 where ub is active, < 0 where lb is active.
  Eigen::Map<const Eigen::VectorXd> y_bounds() const;

  /// Working-set state of inequality row i after the last solve (also the next warm start).
  RowState ineq_state(int i) const;
  /// Working-set state of bound i after the last solve.
  RowState bound_state(int i) const;
  /// Sets the warm start by hand (e.g. from a plan); rows of the wrong side are ignored if
  /// their bound is infinite. Used by the next solve when Settings::warm_start is true, also
  /// if that problem's dimensions differ from the last one's (indices are the new problem's).
  void set_ineq_state(int i, RowState s);
  void set_bound_state(int i, RowState s);
  /// Number of active inequality rows and bounds after the last solve.
  int active_count() const;
  /// Forgets the working set: the next solve starts cold.
  void reset_working_set();

  const Settings& settings() const;
  Settings& settings();  ///< may be changed between solves
  const Dimensions& max_dimensions() const;

 private:
  struct Workspace;
  std::unique_ptr<Workspace> w_;
  Result solve_impl(const Problem& problem, const Eigen::Ref<const Eigen::MatrixXd>* factor,
                    bool in_place, Triangle triangle, unsigned changed);
};

/// KKT residuals of a candidate solution, each relative (divided by the scale of its terms).
struct KktResiduals {
  double stationarity = 0.0;        ///< ‖Hx+g+A_eqᵀy_eq+Aᵀy+y_b‖∞ / scale
  double primal_feasibility = 0.0;  ///< largest constraint violation / scale
  double dual_feasibility = 0.0;    ///< largest multiplier of the wrong sign (or on an inf side)
  double complementarity = 0.0;     ///< largest |y_i|·slack on its side / scale
  double max() const;               ///< the largest of the four
};

/// Computes the KKT residuals of (x, y_eq, y_ineq, y_bounds) for `problem` with the sign
/// convention of Solver (sizes n, n_eq, n_ineq, n). Independent of the solver's internals.
KktResiduals kkt_residuals(const Problem& problem, const Eigen::Ref<const Eigen::VectorXd>& x,
                           const Eigen::Ref<const Eigen::VectorXd>& y_eq,
                           const Eigen::Ref<const Eigen::VectorXd>& y_ineq,
                           const Eigen::Ref<const Eigen::VectorXd>& y_bounds);

/// out = H x with H read from its lower triangle (n x n, x and out of size n). No allocation.
void symmetric_product(const Eigen::Ref<const Eigen::MatrixXd>& H,
                       const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> out);

/// ½ xᵀHx + gᵀx (H read from its lower triangle), for any caller.
double objective(const Problem& problem, const Eigen::Ref<const Eigen::VectorXd>& x);

}  // namespace corniche::qp
