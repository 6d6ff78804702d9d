// Stub: replaced by the dual active-set implementation.
#include "control/qp/solver.hpp"

namespace corniche::qp {

struct Solver::Workspace {
  Dimensions max, dims;
  Settings settings;
  Eigen::VectorXd x, y_eq, y_ineq, y_bounds;
};

Solver::Solver(const Dimensions& max, const Settings& settings)
    : w_(std::make_unique<Workspace>()) {
  w_->max = max;
  w_->settings = settings;
  w_->x = Eigen::VectorXd::Zero(max.n);
  w_->y_eq = Eigen::VectorXd::Zero(max.n_eq);
  w_->y_ineq = Eigen::VectorXd::Zero(max.n_ineq);
  w_->y_bounds = Eigen::VectorXd::Zero(max.n);
}
Solver::~Solver() = default;
Solver::Solver(Solver&&) noexcept = default;
Solver& Solver::operator=(Solver&&) noexcept = default;

Result Solver::solve(const Problem&, unsigned) {
  Result r;
  r.status = Status::InvalidInput;
  r.message = "not implemented yet";
  return r;
}

Eigen::Map<const Eigen::VectorXd> Solver::x() const {
  return {w_->x.data(), w_->dims.n};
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
RowState Solver::ineq_state(int) const {
  return RowState::Inactive;
}
RowState Solver::bound_state(int) const {
  return RowState::Inactive;
}
void Solver::set_ineq_state(int, RowState) {}
void Solver::set_bound_state(int, RowState) {}
int Solver::active_count() const {
  return 0;
}
void Solver::reset_working_set() {}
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
