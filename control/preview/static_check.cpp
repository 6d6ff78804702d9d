#include "control/preview/static_check.hpp"

#include <limits>

#include "control/preview/rows.hpp"

namespace corniche::preview {
namespace {

qp::Dimensions dims(int S, int E) {
  return {6 * S, 6, S * (4 + E)};
}

Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d m;
  m << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return m;
}

}  // namespace

StaticCheck::StaticCheck(int S, int E, const qp::Settings& settings)
    : S_(S), E_(E), problem_(dims(S, E)), solver_(dims(S, E), settings) {
  solver_.settings().warm_start = false;
}

bool StaticCheck::holds(const Schedule& sch, const Phase& phase, double mass) {
  const double inf = std::numeric_limits<double>::infinity();
  const int n = static_cast<int>(phase.contacts.size());
  if (n == 0 || n > S_) return false;
  qp::Problem& p = problem_;
  // Minimum-norm wrenches (forces in kN scale with moments): any feasible point will do.
  p.H.setIdentity();
  p.g.setZero();
  p.A.setZero();
  p.A_eq.setZero();
  p.l.setConstant(-inf);
  p.u.setConstant(inf);
  p.lb.setConstant(-inf);
  for (int s = 0; s < n; ++s) {
    const ContactModel& c = sch.contacts[phase.contacts[s]];
    if (c.num_edges > E_) return false;
    write_contact_rows(c, 6 * s, s * (4 + E_), p.A, p.l, p.u, p.lb);
    // Σ f = −m g and Σ (p − c) × f + l = 0, all in world coordinates.
    p.A_eq.block<3, 3>(0, 6 * s) = c.rotation;
    p.A_eq.block<3, 3>(3, 6 * s) = skew(c.position - phase.com) * c.rotation;
    p.A_eq.block<3, 3>(3, 6 * s + 3) = c.rotation;
  }
  p.b_eq.head<3>() = -mass * sch.gravity;
  p.b_eq.tail<3>().setZero();
  return solver_.solve(p).status == qp::Status::Optimal;
}

}  // namespace corniche::preview
