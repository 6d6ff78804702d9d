// integrate / difference on the floating-base manifold, with small-angle series.
#include "control/model/configuration.hpp"

#include <cmath>

namespace corniche::model {

namespace {
// Coefficients of the SE(3) left Jacobian V = I + b [w] + c [w]^2.
void vCoefficients(double theta, double& a, double& b, double& c) {
  const double t2 = theta * theta;
  if (theta < 1e-4) {
    a = 1.0 - t2 / 6.0;
    b = 0.5 - t2 / 24.0;
    c = 1.0 / 6.0 - t2 / 120.0;
  } else {
    a = std::sin(theta) / theta;
    b = (1.0 - std::cos(theta)) / t2;
    c = (theta - std::sin(theta)) / (t2 * theta);
  }
}
}  // namespace

SE3 exp6(const Vector6d& nu) {
  const Eigen::Vector3d v = nu.head<3>(), w = nu.tail<3>();
  const double theta = w.norm();
  double a, b, c;
  vCoefficients(theta, a, b, c);
  const Eigen::Matrix3d W = skew(w), W2 = W * W;
  SE3 X;
  X.R = Eigen::Matrix3d::Identity() + a * W + b * W2;
  X.p = (Eigen::Matrix3d::Identity() + b * W + c * W2) * v;
  return X;
}

Vector6d log6(const SE3& X) {
  const Eigen::AngleAxisd aa(X.R);
  const Eigen::Vector3d w = aa.axis() * aa.angle();
  const double theta = std::abs(aa.angle());
  double a, b, c;
  vCoefficients(theta, a, b, c);
  const Eigen::Matrix3d W = skew(w);
  // V^-1 = I - 1/2 [w] + (1/theta^2)(1 - a / (2 b)) [w]^2.
  const double k =
      theta < 1e-4 ? 1.0 / 12.0 + theta * theta / 720.0 : (1.0 - a / (2.0 * b)) / (theta * theta);
  Vector6d nu;
  nu.head<3>() = (Eigen::Matrix3d::Identity() - 0.5 * W + k * W * W) * X.p;
  nu.tail<3>() = w;
  return nu;
}

void integrate(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
               const Eigen::Ref<const Eigen::VectorXd>& v, double dt,
               Eigen::Ref<Eigen::VectorXd> q_out) {
  const Eigen::Quaterniond quat(q(6), q(3), q(4), q(5));
  const Eigen::Vector3d p = q.head<3>();
  const SE3 d = exp6(v.head<6>() * dt);
  const Eigen::Quaterniond qn = (quat * Eigen::Quaterniond(d.R)).normalized();
  q_out.head<3>() = p + quat.normalized().toRotationMatrix() * d.p;
  q_out(3) = qn.x();
  q_out(4) = qn.y();
  q_out(5) = qn.z();
  q_out(6) = qn.w();
  q_out.tail(model.nj) = q.tail(model.nj) + v.tail(model.nj) * dt;
}

void difference(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q0,
                const Eigen::Ref<const Eigen::VectorXd>& q1, Eigen::Ref<Eigen::VectorXd> d) {
  auto pose = [](const Eigen::Ref<const Eigen::VectorXd>& q) {
    SE3 X;
    X.p = q.head<3>();
    X.R = Eigen::Quaterniond(q(6), q(3), q(4), q(5)).normalized().toRotationMatrix();
    return X;
  };
  d.head<6>() = log6(pose(q0).inverse() * pose(q1));
  d.tail(model.nj) = q1.tail(model.nj) - q0.tail(model.nj);
}

Eigen::VectorXd randomConfiguration(const Model& model, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::VectorXd q(model.nq);
  for (int k = 0; k < 3; ++k) q(k) = u(rng);
  Eigen::Vector4d quat(n(rng), n(rng), n(rng), n(rng));
  q.segment<4>(3) = quat.normalized();
  for (int j = 0; j < model.nj; ++j) {
    double lo = model.q_lower(j), hi = model.q_upper(j);
    if (!std::isfinite(lo) || !std::isfinite(hi)) lo = -M_PI, hi = M_PI;
    q(7 + j) = lo + (hi - lo) * 0.5 * (u(rng) + 1.0);
  }
  return q;
}

}  // namespace corniche::model
