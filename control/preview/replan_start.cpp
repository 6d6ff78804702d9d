#include "control/preview/replan_start.hpp"

namespace corniche::preview {

namespace {

// d scaled down to norm `bound` if longer (bound may be +inf).
template <typename V>
V saturate(const V& d, double bound) {
  const double n = d.norm();
  return n > bound ? V(d * (bound / n)) : d;
}

// measured + sat(previous − measured), horizontal (w1, w2) and axis (w3) parts bounded apart.
Eigen::Vector3d toward(const Eigen::Vector3d& measured, const Eigen::Vector3d& previous,
                       const Eigen::Matrix3d& R, double horizontal, double axis) {
  Eigen::Vector3d d = R * (previous - measured);
  d.head<2>() = saturate(Eigen::Vector2d(d.head<2>()), horizontal);
  d.z() = saturate(Eigen::Matrix<double, 1, 1>(d.z()), axis)(0);
  return measured + R.transpose() * d;
}

}  // namespace

MeasuredState replan_start(const MeasuredState& measured, const PlanPoint& previous,
                           const Eigen::Matrix3d& frame, const StartBounds& bounds) {
  MeasuredState s;
  s.com = toward(measured.com, previous.com, frame, bounds.com_horizontal, bounds.com_axis);
  s.com_velocity = toward(measured.com_velocity, previous.com_velocity, frame,
                          bounds.velocity_horizontal, bounds.velocity_axis);
  s.angular_momentum =
      measured.angular_momentum +
      saturate(Eigen::Vector3d(previous.angular_momentum - measured.angular_momentum),
               bounds.angular_momentum);
  return s;
}

}  // namespace corniche::preview
