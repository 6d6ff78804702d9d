// Reference distance between two boxes, feature by feature (for the collision tests): the
// point-box distance minimised along every edge of A (convex along an edge: golden-section
// search; covers A's vertices and edge-edge/edge-face pairs) and over the vertices of B
// (face-vertex pairs). Independent of the GJK under test; 0 when the boxes overlap.
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

namespace corniche::test {

/// Distance from world point p to the box at X with half extents h.
inline double point_box(const Eigen::Isometry3d& X, const Eigen::Vector3d& h,
                        const Eigen::Vector3d& p) {
  const Eigen::Vector3d l = X.inverse() * p;
  return (l - l.cwiseMax(-h).cwiseMin(h)).norm();
}

/// Distance between box A (X_a, half extents h_a) and box B (X_b, h_b).
inline double box_box_by_features(const Eigen::Isometry3d& Xa, const Eigen::Vector3d& ha,
                                  const Eigen::Isometry3d& Xb, const Eigen::Vector3d& hb) {
  auto vertex = [](const Eigen::Isometry3d& X, const Eigen::Vector3d& h, int v) {
    return Eigen::Vector3d(X * Eigen::Vector3d((v & 1) ? h.x() : -h.x(), (v & 2) ? h.y() : -h.y(),
                                               (v & 4) ? h.z() : -h.z()));
  };
  double best = std::numeric_limits<double>::infinity();
  for (int v = 0; v < 8; ++v) best = std::min(best, point_box(Xa, ha, vertex(Xb, hb, v)));
  for (int v = 0; v < 8; ++v)
    for (int axis = 0; axis < 3; ++axis) {
      if (v & (1 << axis)) continue;  // each edge once, from its lower end
      const Eigen::Vector3d p0 = vertex(Xa, ha, v), p1 = vertex(Xa, ha, v | (1 << axis));
      auto f = [&](double t) { return point_box(Xb, hb, p0 + t * (p1 - p0)); };
      double lo = 0.0, hi = 1.0;
      const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
      for (int it = 0; it < 200; ++it) {
        const double m1 = hi - phi * (hi - lo), m2 = lo + phi * (hi - lo);
        if (f(m1) < f(m2))
          hi = m2;
        else
          lo = m1;
      }
      best = std::min({best, f(0.5 * (lo + hi)), f(0.0), f(1.0)});
    }
  return best;
}

}  // namespace corniche::test
