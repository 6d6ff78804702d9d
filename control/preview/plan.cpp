#include "control/preview/plan.hpp"

#include <algorithm>

namespace corniche::preview {

const char* to_string(Status s) {
  switch (s) {
    case Status::Ok:
      return "ok";
    case Status::InvalidInput:
      return "invalid_input";
    case Status::NoSupport:
      return "no_support";
    case Status::Infeasible:
      return "infeasible";
    case Status::SolverFailure:
      return "solver_failure";
    case Status::ReferenceUnreachable:
      return "reference_unreachable";
  }
  return "unknown";
}

PreviewPlan::PreviewPlan(int K, int S) : max_contacts(S) {
  times.reserve(K + 1);
  states.reserve(K + 1);
  mass.reserve(K);
  com.reserve(K + 1);
  com_velocity.reserve(K + 1);
  com_acceleration.reserve(K);
  angular_momentum.reserve(K + 1);
  momentum_rate_poly.reserve(3 * K);
  lz_dot.reserve(K);
  prescribed_force.reserve(K);
  contact_count.reserve(K);
  contact_ids.reserve(K * S);
  wrench_local.reserve(K * S);
  wrench_world.reserve(K * S);
  stance_times.reserve(256);
}

int PreviewPlan::sample_index(double t) const {
  if (num_samples <= 0) return 0;
  // upper_bound on the boundaries: first t_k > t, minus one.
  const auto it = std::upper_bound(times.begin(), times.begin() + num_samples, t);
  return std::clamp(static_cast<int>(it - times.begin()) - 1, 0, num_samples - 1);
}

PlanPoint PreviewPlan::sample(double t) const {
  PlanPoint p;
  p.t = t;
  if (!valid || num_samples <= 0) return p;
  const Eigen::Matrix3d Rt = frame.transpose();
  const int K = num_samples;
  if (t >= times[K]) {  // after the window: the end state, held
    p.mass = mass[K - 1];
    p.com = Rt * com[K];
    p.com_velocity = Rt * com_velocity[K];
    p.linear_momentum = p.mass * p.com_velocity;
    p.angular_momentum = Rt * angular_momentum[K];
    return p;
  }
  const int k = sample_index(t);
  const double s = std::max(0.0, t - times[k]);
  const Eigen::Vector3d& a = com_acceleration[k];
  const Eigen::Vector3d r = com[k] + s * com_velocity[k] + 0.5 * s * s * a;
  const Eigen::Vector3d v = com_velocity[k] + s * a;
  const Eigen::Vector3d& d0 = momentum_rate_poly[3 * k];
  const Eigen::Vector3d& d1 = momentum_rate_poly[3 * k + 1];
  const Eigen::Vector3d& d2 = momentum_rate_poly[3 * k + 2];
  const Eigen::Vector3d L = angular_momentum[k] + s * (d0 + s * (d1 / 2 + s * d2 / 3));
  const Eigen::Vector3d Ld = d0 + s * (d1 + s * d2);
  p.mass = mass[k];
  p.com = Rt * r;
  p.com_velocity = Rt * v;
  p.com_acceleration = Rt * a;
  p.linear_momentum = p.mass * p.com_velocity;
  p.linear_momentum_rate = p.mass * p.com_acceleration;
  p.angular_momentum = Rt * L;
  p.angular_momentum_rate = Rt * Ld;
  p.lz_dot = Ld.z();
  return p;
}

}  // namespace corniche::preview
