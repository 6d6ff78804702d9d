// 6D spatial algebra on fixed-size Eigen types (Featherstone's notation, Pinocchio's ordering).
//
// Conventions (used by every file of control/model):
// - A spatial motion (twist, acceleration) is m = [v; w]: linear part first, then angular,
//   expressed in some frame and taken at that frame's origin.
// - A spatial force (wrench, momentum) is f = [f; n]: force first, then moment about the origin.
// - X_a_b is the placement of frame b in frame a: p_a = X_a_b.R * p_b + X_a_b.p.
//   X_a_b.act(m_b) expresses in a a motion given in b; X_a_b.actInv(m_a) goes the other way.
// - A spatial inertia is stored with its *linear* parameters (mass m, first moment h = m c,
//   rotational inertia I about the frame origin), so composite inertias are plain sums.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace corniche::model {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Matrix6Xd = Eigen::Matrix<double, 6, Eigen::Dynamic>;
using Matrix3Xd = Eigen::Matrix<double, 3, Eigen::Dynamic>;

/// The skew-symmetric matrix [a]x with [a]x b = a x b.
inline Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d S;
  S << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return S;
}

/// A spatial motion [v; w] (twist or spatial acceleration).
struct Motion {
  Eigen::Vector3d v = Eigen::Vector3d::Zero();  ///< linear part (3)
  Eigen::Vector3d w = Eigen::Vector3d::Zero();  ///< angular part (3)

  static Motion Zero() { return Motion{}; }
  /// Builds from a 6-vector [v; w].
  static Motion fromVector(const Eigen::Ref<const Vector6d>& x) {
    return Motion{x.head<3>(), x.tail<3>()};
  }
  /// The 6-vector [v; w].
  Vector6d toVector() const {
    Vector6d x;
    x << v, w;
    return x;
  }
  Motion operator+(const Motion& o) const { return Motion{v + o.v, w + o.w}; }
  Motion operator-(const Motion& o) const { return Motion{v - o.v, w - o.w}; }
  Motion operator*(double s) const { return Motion{v * s, w * s}; }
  Motion& operator+=(const Motion& o) {
    v += o.v;
    w += o.w;
    return *this;
  }
  /// Motion cross product (this x m), the derivative of m moving with this twist.
  Motion cross(const Motion& m) const { return Motion{w.cross(m.v) + v.cross(m.w), w.cross(m.w)}; }
};

/// A spatial force [f; n] (wrench or momentum), moment about the frame origin.
struct Force {
  Eigen::Vector3d f = Eigen::Vector3d::Zero();  ///< linear part (3)
  Eigen::Vector3d n = Eigen::Vector3d::Zero();  ///< moment about the origin (3)

  static Force Zero() { return Force{}; }
  /// The 6-vector [f; n].
  Vector6d toVector() const {
    Vector6d x;
    x << f, n;
    return x;
  }
  Force operator+(const Force& o) const { return Force{f + o.f, n + o.n}; }
  Force operator-(const Force& o) const { return Force{f - o.f, n - o.n}; }
  Force& operator+=(const Force& o) {
    f += o.f;
    n += o.n;
    return *this;
  }
  /// The moment about point c (same frame) instead of the origin: n_c = n - c x f.
  Force shiftedTo(const Eigen::Vector3d& c) const { return Force{f, n - c.cross(f)}; }
};

/// Dual cross product m x* f (rate of change of a force carried by a moving frame).
inline Force crossForce(const Motion& m, const Force& f) {
  return Force{m.w.cross(f.f), m.w.cross(f.n) + m.v.cross(f.f)};
}

/// A spatial inertia in linear parameters: mass, first moment h = m c, rotational inertia about
/// the frame origin (not about the CoM).
struct Inertia {
  double m = 0.0;                               ///< mass (kg)
  Eigen::Vector3d h = Eigen::Vector3d::Zero();  ///< first moment m c (kg m)
  Eigen::Matrix3d I = Eigen::Matrix3d::Zero();  ///< rotational inertia about the origin

  static Inertia Zero() { return Inertia{}; }
  /// From mass, CoM position c and rotational inertia I_c about the CoM (same axes).
  static Inertia fromMassComInertia(double mass, const Eigen::Vector3d& c,
                                    const Eigen::Matrix3d& I_c) {
    Inertia r;
    r.m = mass;
    r.h = mass * c;
    r.I = I_c + mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
    return r;
  }
  /// Centre of mass (zero when massless).
  Eigen::Vector3d com() const { return m > 0.0 ? Eigen::Vector3d(h / m) : Eigen::Vector3d::Zero(); }
  /// Rotational inertia about the centre of mass.
  Eigen::Matrix3d inertiaAboutCom() const {
    const Eigen::Vector3d c = com();
    return I - m * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
  }
  Inertia& operator+=(const Inertia& o) {
    m += o.m;
    h += o.h;
    I += o.I;
    return *this;
  }
  /// Momentum I * v of a body moving with twist v: [m v + w x h; I w + h x v].
  Force operator*(const Motion& t) const {
    return Force{m * t.v + t.w.cross(h), I * t.w + h.cross(t.v)};
  }
  /// The 6x6 matrix form [[m 1, -[h]x], [[h]x, I]] acting on [v; w].
  Matrix6d matrix() const {
    Matrix6d M;
    const Eigen::Matrix3d H = skew(h);
    M.topLeftCorner<3, 3>() = m * Eigen::Matrix3d::Identity();
    M.topRightCorner<3, 3>() = -H;
    M.bottomLeftCorner<3, 3>() = H;
    M.bottomRightCorner<3, 3>() = I;
    return M;
  }
  /// Kinetic energy 1/2 v^T I v of a body moving with twist v.
  double kineticEnergy(const Motion& t) const {
    const Force p = (*this) * t;
    return 0.5 * (t.v.dot(p.f) + t.w.dot(p.n));
  }
};

/// A rigid transform X_a_b (rotation R and translation p of frame b in frame a).
struct SE3 {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();

  static SE3 Identity() { return SE3{}; }
  SE3 operator*(const SE3& o) const { return SE3{R * o.R, R * o.p + p}; }
  SE3 inverse() const { return SE3{R.transpose(), -(R.transpose() * p)}; }
  /// Transforms a point of b into a.
  Eigen::Vector3d act(const Eigen::Vector3d& x) const { return R * x + p; }
  /// Motion given in b, expressed in a.
  Motion act(const Motion& m) const {
    Motion r;
    r.w.noalias() = R * m.w;
    r.v.noalias() = R * m.v;
    r.v += p.cross(r.w);
    return r;
  }
  /// Motion given in a, expressed in b.
  Motion actInv(const Motion& m) const {
    Motion r;
    r.w.noalias() = R.transpose() * m.w;
    r.v.noalias() = R.transpose() * (m.v - p.cross(m.w));
    return r;
  }
  /// Force given in b, expressed in a.
  Force act(const Force& f) const {
    Force r;
    r.f.noalias() = R * f.f;
    r.n.noalias() = R * f.n;
    r.n += p.cross(r.f);
    return r;
  }
  /// Force given in a, expressed in b.
  Force actInv(const Force& f) const {
    Force r;
    r.f.noalias() = R.transpose() * f.f;
    r.n.noalias() = R.transpose() * (f.n - p.cross(f.f));
    return r;
  }
  /// Inertia given in b, expressed in a (linear parameters make this exact and cheap).
  Inertia act(const Inertia& in) const {
    Inertia r;
    r.m = in.m;
    const Eigen::Vector3d u = R * in.h;
    r.h = u + in.m * p;
    r.I.noalias() = R * in.I * R.transpose();
    // -[u][p] - [p][u] - m [p]^2, written out.
    const double up = u.dot(p);
    r.I += (2.0 * up + in.m * p.squaredNorm()) * Eigen::Matrix3d::Identity();
    r.I.noalias() -= p * u.transpose() + u * p.transpose() + in.m * (p * p.transpose());
    return r;
  }
  /// The 6x6 matrix acting on motions [v; w] of b to give them in a.
  Matrix6d motionMatrix() const {
    Matrix6d X;
    X.topLeftCorner<3, 3>() = R;
    X.topRightCorner<3, 3>() = skew(p) * R;
    X.bottomLeftCorner<3, 3>().setZero();
    X.bottomRightCorner<3, 3>() = R;
    return X;
  }
  /// The 6x6 matrix acting on forces [f; n] of b to give them in a.
  Matrix6d forceMatrix() const {
    Matrix6d X;
    X.topLeftCorner<3, 3>() = R;
    X.topRightCorner<3, 3>().setZero();
    X.bottomLeftCorner<3, 3>() = skew(p) * R;
    X.bottomRightCorner<3, 3>() = R;
    return X;
  }
  /// Builds from a translation and roll-pitch-yaw angles (URDF: R = Rz(yaw) Ry(pitch) Rx(roll)).
  static SE3 fromXyzRpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy) {
    SE3 X;
    X.R = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
           Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
           Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
              .toRotationMatrix();
    X.p = xyz;
    return X;
  }
};

/// Rotation by angle q about the unit axis a (Rodrigues).
inline Eigen::Matrix3d axisRotation(const Eigen::Vector3d& a, double q) {
  const double s = std::sin(q), c = std::cos(q), t = 1.0 - c;
  Eigen::Matrix3d R;
  R << t * a.x() * a.x() + c, t * a.x() * a.y() - s * a.z(), t * a.x() * a.z() + s * a.y(),
      t * a.x() * a.y() + s * a.z(), t * a.y() * a.y() + c, t * a.y() * a.z() - s * a.x(),
      t * a.x() * a.z() - s * a.y(), t * a.y() * a.z() + s * a.x(), t * a.z() * a.z() + c;
  return R;
}

}  // namespace corniche::model
