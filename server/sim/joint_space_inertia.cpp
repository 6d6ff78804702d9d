// Composite-rigid-body algorithm on Bullet's link data, then the LTL factor of M (Featherstone,
// RBDA Tables 6.2 and 6.3). Everything is expressed in world axes about the base centre of
// mass O: motion vectors [angular; linear velocity of the point at O], forces [moment about O;
// force]. Bullet's link frames sit at the links' centres of mass with diagonal inertia.
#include "server/sim/joint_space_inertia.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace corniche::sim {
namespace {

Eigen::Matrix3d to_matrix(const btQuaternion& q) {
  const btMatrix3x3 R(q);
  Eigen::Matrix3d out;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out(r, c) = R[r][c];
  return out;
}

Eigen::Vector3d to_vector(const btVector3& v) {
  return Eigen::Vector3d(v.x(), v.y(), v.z());
}

}  // namespace

void JointSpaceInertia::resize(const btMultiBody& mb) {
  const int links = mb.getNumLinks();
  n_ = mb.getNumDofs() + 6;
  parent_.assign(static_cast<std::size_t>(n_), -1);
  for (int k = 1; k < 6; ++k) parent_[k] = k - 1;  // the base's 6 x 6 block is dense
  last_dof_.assign(static_cast<std::size_t>(links) + 1, 5);
  for (int i = 0; i < links; ++i) {
    const btMultibodyLink& l = mb.getLink(i);
    const int up = last_dof_[l.m_parent + 1];  // parents come before their children in Bullet
    for (int a = 0; a < l.m_dofCount; ++a) {
      const int d = 6 + l.m_dofOffset + a;
      parent_[d] = a == 0 ? up : d - 1;
    }
    last_dof_[i + 1] = l.m_dofCount > 0 ? 6 + l.m_dofOffset + l.m_dofCount - 1 : up;
  }
  E_.resize(static_cast<std::size_t>(links) + 1);
  c_.resize(static_cast<std::size_t>(links) + 1);
  Ic_.resize(static_cast<std::size_t>(links) + 1);
  S_.resize(static_cast<std::size_t>(n_ - 6));
  L_.setZero(n_, n_);  // entries off the ancestor pattern stay zero
  dinv_.assign(static_cast<std::size_t>(n_), 0.0);
  W_.assign(static_cast<std::size_t>(n_) * 6, 0.0);
  if (keep_) M_.setZero(n_, n_);
}

void JointSpaceInertia::body_inertias(const btMultiBody& mb) {
  const int links = mb.getNumLinks();
  E_[0] = to_matrix(mb.getWorldToBaseRot()).transpose();
  c_[0].setZero();
  for (int i = 0; i < links; ++i) {
    const btMultibodyLink& l = mb.getLink(i);
    const int p = l.m_parent + 1;
    // m_cachedRotParentToThis maps parent-frame vectors to this frame; m_cachedRVector is the
    // parent COM -> this COM offset in this frame
    E_[i + 1].noalias() = E_[p] * to_matrix(l.m_cachedRotParentToThis).transpose();
    c_[i + 1].noalias() = c_[p] + E_[i + 1] * to_vector(l.m_cachedRVector);
  }
  for (int k = 0; k <= links; ++k) {
    const double m = k == 0 ? mb.getBaseMass() : mb.getLink(k - 1).m_mass;
    const Eigen::Vector3d D =
        to_vector(k == 0 ? mb.getBaseInertia() : mb.getLink(k - 1).m_inertiaLocal);
    const Eigen::Matrix3d& E = E_[k];
    const Eigen::Vector3d& c = c_[k];
    Inertia& b = Ic_[k];
    b.m = m;
    b.h = m * c;
    // about O: E diag(D) E^T - m [c]x [c]x (parallel axes)
    b.I.noalias() = E * D.asDiagonal() * E.transpose();
    b.I.diagonal().array() += m * c.squaredNorm();
    b.I.noalias() -= m * c * c.transpose();
  }
  // a subtree's inertia about the common point is the sum of its bodies'
  for (int i = links - 1; i >= 0; --i) {
    Inertia& parent = Ic_[mb.getLink(i).m_parent + 1];
    parent.m += Ic_[i + 1].m;
    parent.h += Ic_[i + 1].h;
    parent.I += Ic_[i + 1].I;
  }
  for (int i = 0; i < links; ++i) {
    const btMultibodyLink& l = mb.getLink(i);
    for (int a = 0; a < l.m_dofCount; ++a) {
      const Eigen::Vector3d u = E_[i + 1] * to_vector(l.m_axes[a].m_topVec);
      // the axis moves the link COM by E bottom; the point at O by that minus u x c
      const Eigen::Vector3d v = E_[i + 1] * to_vector(l.m_axes[a].m_bottomVec) - u.cross(c_[i + 1]);
      S_[l.m_dofOffset + a] << u, v;
    }
  }
}

void JointSpaceInertia::fill_mass_matrix(const btMultiBody& mb) {
  // lower triangle only, on the ancestor pattern: M(i, j), j an ancestor dof of i
  const int links = mb.getNumLinks();
  for (int i = 0; i < links; ++i) {
    const btMultibodyLink& l = mb.getLink(i);
    const Inertia& Y = Ic_[i + 1];
    for (int a = 0; a < l.m_dofCount; ++a) {
      const int da = 6 + l.m_dofOffset + a;
      const Eigen::Vector3d u = S_[l.m_dofOffset + a].head<3>();
      const Eigen::Vector3d v = S_[l.m_dofOffset + a].tail<3>();
      // the force the subtree of i needs for a unit rate of dof a (the same at every ancestor:
      // one common point and axes)
      Eigen::Matrix<double, 6, 1> F;
      F.head<3>() = Y.I * u + Y.h.cross(v);
      F.tail<3>() = Y.m * v - Y.h.cross(u);
      double* row = L_.row(da).data();
      for (int b = 0; b <= a; ++b) row[6 + l.m_dofOffset + b] = S_[l.m_dofOffset + b].dot(F);
      for (int j = l.m_parent; j >= 0; j = mb.getLink(j).m_parent) {
        const btMultibodyLink& lj = mb.getLink(j);
        for (int b = 0; b < lj.m_dofCount; ++b)
          row[6 + lj.m_dofOffset + b] = S_[lj.m_dofOffset + b].dot(F);
      }
      for (int k = 0; k < 6; ++k) row[k] = fixed_base_ ? 0.0 : F[k];
    }
  }
  // the base block: the whole robot's inertia [[I, [h]x], [[h]x^T, m 1]]
  const Inertia& all = Ic_[0];
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c <= r; ++c) L_(r, c) = 0.0;
  if (fixed_base_) {
    for (int r = 0; r < 6; ++r) L_(r, r) = 1.0;  // the base does not move (solve() zeroes it)
    return;
  }
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c <= r; ++c) L_(r, c) = all.I(r, c);
    L_(3 + r, 3 + r) = all.m;
  }
  // rows 3..5, columns 0..2: [h]x^T
  const Eigen::Vector3d& h = all.h;
  L_(3, 1) = h.z();
  L_(3, 2) = -h.y();
  L_(4, 0) = -h.z();
  L_(4, 2) = h.x();
  L_(5, 0) = h.y();
  L_(5, 1) = -h.x();
}

bool JointSpaceInertia::factorize(const btMultiBody& mb) {
  if (n_ != mb.getNumDofs() + 6 || E_.size() != static_cast<std::size_t>(mb.getNumLinks()) + 1)
    resize(mb);
  fixed_base_ = mb.hasFixedBase();
  body_inertias(mb);
  fill_mass_matrix(mb);
  if (keep_) {
    M_ = L_;
    for (int i = 0; i < n_; ++i)
      for (int j = 0; j < i; ++j) M_(j, i) = M_(i, j);
  }
  // LTL: M = L^T L, eliminating from the leaves; only ancestor entries fill in
  valid_ = false;
  for (int k = n_ - 1; k >= 0; --k) {
    if (!(L_(k, k) > 0.0)) return false;
    const double d = std::sqrt(L_(k, k));
    L_(k, k) = d;
    dinv_[k] = 1.0 / d;
    for (int i = parent_[k]; i >= 0; i = parent_[i]) L_(k, i) /= d;
    for (int i = parent_[k]; i >= 0; i = parent_[i])
      for (int j = i; j >= 0; j = parent_[j]) L_(i, j) -= L_(k, i) * L_(k, j);
  }
  valid_ = true;
  return true;
}

void JointSpaceInertia::solve(const double* b, double* x) const {
  if (x != b)
    for (int i = 0; i < n_; ++i) x[i] = b[i];
  if (fixed_base_)
    for (int i = 0; i < 6; ++i) x[i] = 0.0;
  // y = L^-T b: from the leaves to the root; a b on one chain stays on its ancestors
  for (int i = n_ - 1; i >= 0; --i) {
    if (x[i] == 0.0) continue;
    const double yi = x[i] * dinv_[i];
    x[i] = yi;
    const double* Li = L_.row(i).data();
    for (int j = parent_[i]; j >= 0; j = parent_[j]) x[j] -= Li[j] * yi;
  }
  // x = L^-1 y: from the root to the leaves
  for (int i = 0; i < n_; ++i) {
    const double* Li = L_.row(i).data();
    double s = x[i];
    for (int j = parent_[i]; j >= 0; j = parent_[j]) s -= Li[j] * x[j];
    x[i] = s * dinv_[i];
  }
}

void JointSpaceInertia::chain(int link, std::vector<int>& out) const {
  out.clear();
  for (int i = last_dof_[static_cast<std::size_t>(link + 1)]; i >= 0; i = parent_[i])
    out.push_back(i);
  std::reverse(out.begin(), out.end());
}

void JointSpaceInertia::chain_half_solve(const int* path, int m, double* Z, int width) const {
  // solve()'s first sweep restricted to the path: row path[t]'s ancestors are path[0, t)
  if (fixed_base_)
    for (int t = 0; t < m && path[t] < 6; ++t)
      for (int c = 0; c < width; ++c) Z[t * width + c] = 0.0;
  for (int t = m - 1; t >= 0; --t) {
    const int i = path[t];
    double* zt = Z + t * width;
    for (int c = 0; c < width; ++c) zt[c] *= dinv_[i];
    const double* Li = L_.row(i).data();
    for (int u = 0; u < t; ++u) {
      const double l = Li[path[u]];
      double* zu = Z + u * width;
      for (int c = 0; c < width; ++c) zu[c] -= l * zt[c];
    }
  }
}

void JointSpaceInertia::forward_solve(double* x) const {
  for (int i = 0; i < n_; ++i) {
    const double* Li = L_.row(i).data();
    double s = x[i];
    for (int j = parent_[i]; j >= 0; j = parent_[j]) s -= Li[j] * x[j];
    x[i] = s * dinv_[i];
  }
}

void JointSpaceInertia::solve_columns(double* X, int count) const {
  // the same two sweeps as solve(), six right-hand sides side by side (W_(i, c))
  double* W = W_.data();
  for (int i = 0; i < n_; ++i)
    for (int c = 0; c < 6; ++c) W[i * 6 + c] = c < count ? X[c * n_ + i] : 0.0;
  if (fixed_base_)
    for (int i = 0; i < 36; ++i) W[i] = 0.0;
  for (int i = n_ - 1; i >= 0; --i) {
    double* wi = W + i * 6;
    bool zero = true;
    for (int c = 0; c < 6; ++c) zero = zero && wi[c] == 0.0;
    if (zero) continue;
    for (int c = 0; c < 6; ++c) wi[c] *= dinv_[i];
    const double* Li = L_.row(i).data();
    for (int j = parent_[i]; j >= 0; j = parent_[j]) {
      double* wj = W + j * 6;
      const double l = Li[j];
      for (int c = 0; c < 6; ++c) wj[c] -= l * wi[c];
    }
  }
  for (int i = 0; i < n_; ++i) {
    double* wi = W + i * 6;
    const double* Li = L_.row(i).data();
    for (int j = parent_[i]; j >= 0; j = parent_[j]) {
      const double* wj = W + j * 6;
      const double l = Li[j];
      for (int c = 0; c < 6; ++c) wi[c] -= l * wj[c];
    }
    for (int c = 0; c < 6; ++c) wi[c] *= dinv_[i];
  }
  for (int c = 0; c < count; ++c)
    for (int i = 0; i < n_; ++i) X[c * n_ + i] = W[i * 6 + c];
}

void JointSpaceInertia::link_jacobian(const btMultiBody& mb, int link, const btVector3& p,
                                      double* J) const {
  std::fill(J, J + 6 * n_, 0.0);
  const btVector3 d = p - mb.getBasePos();
  const Eigen::Vector3d r(d.x(), d.y(), d.z());
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    e[k] = 1.0;
    // base: v_p = v + w x r, so e . v_p = e . v + (r x e) . w
    const Eigen::Vector3d w = r.cross(e);
    for (int c = 0; c < 3; ++c) J[k * n_ + c] = w[c];
    J[k * n_ + 3 + k] = 1.0;
    J[(3 + k) * n_ + k] = 1.0;
  }
  for (int j = link; j >= 0; j = mb.getLink(j).m_parent) {
    const btMultibodyLink& l = mb.getLink(j);
    for (int a = 0; a < l.m_dofCount; ++a) {
      const Eigen::Matrix<double, 6, 1>& s = S_[l.m_dofOffset + a];
      // the dof moves the point at O by s.tail and turns about s.head: v_p = v_O + u x r
      const Eigen::Vector3d v = s.tail<3>() + s.head<3>().cross(r);
      const int col = 6 + l.m_dofOffset + a;
      for (int k = 0; k < 3; ++k) {
        J[k * n_ + col] = v[k];
        J[(3 + k) * n_ + col] = s[k];
      }
    }
  }
}

}  // namespace corniche::sim
