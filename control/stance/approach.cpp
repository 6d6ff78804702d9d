#include "control/stance/approach.hpp"

#include <algorithm>
#include <cmath>

namespace corniche::stance {

bool chord_passes_under(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                        const Eigen::Isometry3d& X_world_surface, const Footprint& footprint,
                        double tolerance) {
  const Eigen::Vector3d a = X_world_surface.inverse() * p0;  // surface frame: z = height
  const Eigen::Vector3d b = X_world_surface.inverse() * p1;
  // Clip the chord's xy against the convex footprint (Cyrus-Beck): s ∈ [s_in, s_out] inside.
  double s_in = 0.0, s_out = 1.0;
  const int n = footprint.size;
  for (int i = 0; i < n && s_in <= s_out; ++i) {
    const Eigen::Vector2d& v0 = footprint.vertices[static_cast<std::size_t>(i)];
    const Eigen::Vector2d& v1 = footprint.vertices[static_cast<std::size_t>((i + 1) % n)];
    const Eigen::Vector2d e = v1 - v0;
    // inside (left of the CCW edge): cross(e, q − v0) ≥ 0, linear in s
    const auto side = [&](const Eigen::Vector3d& q) {
      return e.x() * (q.y() - v0.y()) - e.y() * (q.x() - v0.x());
    };
    const double fa = side(a), fb = side(b);
    if (fa < 0.0 && fb < 0.0) return false;  // the chord never reaches the footprint
    if (fa < 0.0) s_in = std::max(s_in, fa / (fa - fb));
    if (fb < 0.0) s_out = std::min(s_out, fa / (fa - fb));
  }
  if (s_in > s_out) return false;
  const double h_entry = a.z() + s_in * (b.z() - a.z());
  return h_entry < -tolerance;  // s_in = 0: p0 itself is over the footprint
}

Footprint terrain_footprint(const scene::Terrain& terrain,
                            const Eigen::Isometry3d& X_world_contact) {
  Footprint out;
  if (terrain.kind == scene::TerrainKind::Plane) return out;
  const Eigen::Isometry3d X_world_box = terrain.pose.isometry();
  const Eigen::Vector3d n_box = X_world_box.linear().transpose() * X_world_contact.linear().col(2);
  int axis = 0;
  n_box.cwiseAbs().maxCoeff(&axis);
  const double sign = n_box(axis) >= 0.0 ? 1.0 : -1.0;
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  const Eigen::Vector3d h = 0.5 * terrain.size;
  const double corners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  const Eigen::Isometry3d X_contact_box = X_world_contact.inverse() * X_world_box;
  for (const auto& c : corners) {
    Eigen::Vector3d q = Eigen::Vector3d::Zero();
    q(axis) = sign * h(axis);
    q(u) = c[0] * h(u);
    q(v) = c[1] * h(v);
    out.vertices[static_cast<std::size_t>(out.size++)] = (X_contact_box * q).head<2>();
  }
  // CCW about the contact z: the corner order above is CCW about +axis; reverse if the face's
  // projection came out clockwise.
  double area2 = 0.0;
  for (std::size_t i = 0; i < 4; ++i) {
    const Eigen::Vector2d& p = out.vertices[i];
    const Eigen::Vector2d& q = out.vertices[(i + 1) % 4];
    area2 += p.x() * q.y() - p.y() * q.x();
  }
  if (area2 < 0.0) std::reverse(out.vertices.begin(), out.vertices.end());
  return out;
}

}  // namespace corniche::stance
