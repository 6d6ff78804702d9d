#include "control/scene/geometry.hpp"

#include <cmath>
#include <limits>

namespace corniche::scene {
namespace {

// Pose on a planar face (centre c, outward normal n, in-plane half-extents along u, v; a zero
// half-extent means unbounded) under the vertical line through (x, y).
std::optional<Pose> on_face(const Eigen::Vector3d& c, const Eigen::Vector3d& n,
                            const Eigen::Vector3d& u, const Eigen::Vector3d& v, double hu,
                            double hv, double x, double y, double yaw) {
  if (n.z() < 1e-6) return std::nullopt;  // not facing up
  // point p = (x, y, z) with n . (p - c) = 0
  const double z = c.z() - (n.x() * (x - c.x()) + n.y() * (y - c.y())) / n.z();
  const Eigen::Vector3d p(x, y, z);
  const double tol = 1e-9;
  if (hu > 0.0 && std::abs(u.dot(p - c)) > hu + tol) return std::nullopt;
  if (hv > 0.0 && std::abs(v.dot(p - c)) > hv + tol) return std::nullopt;
  Pose pose;
  pose.position = p;
  pose.orientation = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), n) *
                     Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  pose.orientation.normalize();
  return pose;
}

double box_distance(const Pose& pose, const Eigen::Vector3d& size, const Eigen::Vector3d& p) {
  const Eigen::Vector3d local = pose.orientation.conjugate() * (p - pose.position);
  const Eigen::Vector3d q = local.cwiseAbs() - 0.5 * size;
  const double outside = q.cwiseMax(0.0).norm();
  const double inside = std::min(q.maxCoeff(), 0.0);
  return outside + inside;
}

}  // namespace

std::optional<Pose> top_surface_pose(const Terrain& t, double x, double y, double yaw) {
  const Eigen::Matrix3d R = t.pose.orientation.toRotationMatrix();
  if (t.kind == TerrainKind::Plane)
    return on_face(t.pose.position, R.col(2), R.col(0), R.col(1), 0.0, 0.0, x, y, yaw);
  // the most upward-facing of the six faces
  int axis = 0;
  double sign = 1.0;
  for (int a = 0; a < 3; ++a)
    if (std::abs(R(2, a)) > std::abs(R(2, axis))) axis = a;
  sign = R(2, axis) >= 0.0 ? 1.0 : -1.0;
  const int ia = (axis + 1) % 3, ib = (axis + 2) % 3;
  const Eigen::Vector3d n = sign * R.col(axis);
  const Eigen::Vector3d c = t.pose.position + 0.5 * t.size[axis] * n;
  return on_face(c, n, R.col(ia), R.col(ib), 0.5 * t.size[ia], 0.5 * t.size[ib], x, y, yaw);
}

std::optional<Pose> ground_pose(const Scene& s, double x, double y, double yaw) {
  std::optional<Pose> best;
  for (const Terrain& t : s.terrain) {
    const auto p = top_surface_pose(t, x, y, yaw);
    if (p && (!best || p->position.z() > best->position.z() + 1e-9)) best = p;
  }
  return best;
}

double signed_distance(const Terrain& t, const Eigen::Vector3d& p_world) {
  if (t.kind == TerrainKind::Plane)
    return (t.pose.orientation * Eigen::Vector3d::UnitZ()).dot(p_world - t.pose.position);
  return box_distance(t.pose, t.size, p_world);
}

double signed_distance(const Object& o, const Eigen::Vector3d& p_world) {
  return box_distance(o.pose, o.size, p_world);
}

bool inside_convex_polygon(const Eigen::Vector2d& p,
                           const Eigen::Ref<const Eigen::Matrix2Xd>& vertices, double margin) {
  const int n = static_cast<int>(vertices.cols());
  if (n < 3) return true;
  double area2 = 0.0;  // twice the signed area: its sign is the polygon's orientation
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector2d a = vertices.col(k), b = vertices.col((k + 1) % n);
    area2 += a.x() * b.y() - a.y() * b.x();
  }
  const double orient = area2 >= 0.0 ? 1.0 : -1.0;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector2d a = vertices.col(k), e = vertices.col((k + 1) % n) - a;
    const double cross = e.x() * (p.y() - a.y()) - e.y() * (p.x() - a.x());
    if (orient * cross < -margin * e.norm()) return false;  // farther than margin outside edge k
  }
  return true;
}

}  // namespace corniche::scene
