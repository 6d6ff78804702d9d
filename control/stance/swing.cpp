#include "control/stance/swing.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>

namespace corniche::stance {

Eigen::Vector3d perpendicular(const Eigen::Vector3d& v, const Eigen::Vector3d& up,
                              bool literal_cross_product) {
  const double vv = v.squaredNorm();
  if (vv < 1e-18) return Eigen::Vector3d::Zero();
  // n in plane(v, up), n·v = 0, n·up ≥ 0: the component of up orthogonal to v.
  const Eigen::Vector3d n = up - (up.dot(v) / vv) * v;
  const double nn = n.norm();
  if (nn < 1e-9 * up.norm()) return Eigen::Vector3d::Zero();  // v ∥ up: no lift direction
  const Eigen::Vector3d n_hat = n / nn;
  return literal_cross_product ? Eigen::Vector3d(n_hat.cross(v))
                               : Eigen::Vector3d(std::sqrt(vv) * n_hat);
}

SwingTrajectory::SwingTrajectory(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                                 const Eigen::Vector3d& up, double t0, double t1,
                                 const SwingParameters& params)
    : t0_(t0), t1_(std::max(t1, t0 + 1e-6)), start_(p0), target_(p1), up_(up), params_(params) {
  const Eigen::Vector3d v = p1 - p0;
  waypoint_ = p0 + params.d_parallel * v +
              params.d_perp * perpendicular(v, up, params.literal_cross_product);
  const double a = (waypoint_ - p0).norm(), b = (p1 - waypoint_).norm();
  const double s_wp = (a + b) > 1e-12 ? a / (a + b) : 0.5;
  // Keep the waypoint strictly inside the interval so the interpolation system is regular.
  t_wp_ = t0_ + std::clamp(s_wp, 0.05, 0.95) * (t1_ - t0_);
  fit_through_waypoint(p0, t0_);
}

void SwingTrajectory::fit_through_waypoint(const Eigen::Vector3d& p_start, double t_start) {
  piece_start_ = t_start;
  const double h = t1_ - t_start, hw = t_wp_ - t_start;
  Eigen::Matrix3d M;
  M << hw, hw * hw, hw * hw * hw, h, h * h, h * h * h, 1.0, 2.0 * h, 3.0 * h * h;
  Eigen::Matrix3d rhs;  // rows: conditions, columns: x, y, z
  rhs.row(0) = (waypoint_ - p_start).transpose();
  rhs.row(1) = (target_ - p_start).transpose();
  rhs.row(2).setZero();
  const Eigen::Matrix3d c = M.partialPivLu().solve(rhs);
  c_[0] = p_start;
  for (int i = 0; i < 3; ++i) c_[i + 1] = c.row(i).transpose();
}

void SwingTrajectory::replan(const Eigen::Vector3d& p_actual, double t) {
  if (t >= t1_) {
    piece_start_ = t1_;
    c_[0] = target_;
    c_[1] = c_[2] = c_[3] = Eigen::Vector3d::Zero();
    return;
  }
  if (t < t_wp_ - 1e-3 * (t1_ - t0_)) {
    fit_through_waypoint(p_actual, std::max(t, t0_));
    return;
  }
  // Past the waypoint: Hermite cubic from (p_actual, nominal velocity) to (target, 0).
  const Eigen::Vector3d v_a = velocity(t);
  const double h = t1_ - t;
  piece_start_ = t;
  c_[0] = p_actual;
  c_[1] = v_a;
  const Eigen::Vector3d d = target_ - p_actual - v_a * h;
  // c2 h² + c3 h³ = d ; 2 c2 h + 3 c3 h² = −v_a
  c_[3] = (-2.0 * d - v_a * h) / (h * h * h);
  c_[2] = (d - c_[3] * h * h * h) / (h * h);
}

void SwingTrajectory::restart(const Eigen::Vector3d& p_actual, double t) {
  if (t >= t1_) {
    replan(p_actual, t);
    return;
  }
  *this = SwingTrajectory(p_actual, target_, up_, std::max(t, t0_), t1_, params_);
}

Eigen::Vector3d SwingTrajectory::position(double t) const {
  const double s = std::clamp(t, piece_start_, t1_) - piece_start_;
  return c_[0] + s * (c_[1] + s * (c_[2] + s * c_[3]));
}

Eigen::Vector3d SwingTrajectory::velocity(double t) const {
  if (t < piece_start_ || t > t1_) return Eigen::Vector3d::Zero();
  const double s = t - piece_start_;
  return c_[1] + s * (2.0 * c_[2] + 3.0 * s * c_[3]);
}

Eigen::Vector3d SwingTrajectory::acceleration(double t) const {
  if (t < piece_start_ || t > t1_) return Eigen::Vector3d::Zero();
  const double s = t - piece_start_;
  return 2.0 * c_[2] + 6.0 * s * c_[3];
}

double SwingTrajectory::length() const {
  constexpr int kIntervals = 64;  // even, composite Simpson
  const double h = (t1_ - piece_start_) / kIntervals;
  double sum = 0.0;
  for (int i = 0; i <= kIntervals; ++i) {
    const double w = (i == 0 || i == kIntervals) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    sum += w * velocity(piece_start_ + i * h).norm();
  }
  return sum * h / 3.0;
}

}  // namespace corniche::stance
