// Distance between two convex shapes (GJK with witness points) and between a convex shape and a
// half-space (closed form), for the collision velocity dampers of the whole-body QP (issue 6).
//
// A shape is a convex core (point, segment, box, cylinder) inflated by a radius: a sphere is a
// point + radius, a capsule a segment + radius. GJK runs on the cores' support functions, so the
// distance of inflated shapes stays exact and signed down to −(r_a + r_b). Boxes and cylinders
// that overlap are retried on cores shrunk by a margin and inflated back (rounded edges), which
// gives a signed distance for shallow penetrations (exact on faces, within the margin on edges).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <limits>

namespace corniche::wholebody {

/// A convex shape in its own frame (cylinder and capsule axes along local z).
struct ConvexShape {
  enum class Core { Point, Segment, Box, Cylinder };
  Core core = Core::Point;
  Eigen::Vector3d half = Eigen::Vector3d::Zero();  ///< Box: half extents; Segment: z = half length;
                                                   ///< Cylinder: x = radius, z = half length (m)
  double radius = 0.0;                             ///< inflation (sphere/capsule radius), m, ≥ 0

  static ConvexShape sphere(double r) { return {Core::Point, Eigen::Vector3d::Zero(), r}; }
  static ConvexShape capsule(double r, double length) {
    return {Core::Segment, Eigen::Vector3d(0.0, 0.0, 0.5 * length), r};
  }
  static ConvexShape box(const Eigen::Vector3d& size) { return {Core::Box, 0.5 * size, 0.0}; }
  static ConvexShape cylinder(double r, double length) {
    return {Core::Cylinder, Eigen::Vector3d(r, 0.0, 0.5 * length), 0.0};
  }
  /// Support point of the core (no inflation) along direction d (3, local frame).
  Eigen::Vector3d support(const Eigen::Vector3d& d) const;
  /// Radius of a sphere about the local origin that contains the whole shape (m).
  double bounding_radius() const;
};

/// Result of a distance query. normal points from B to A; p_a − p_b = distance · normal when
/// the shapes are apart.
struct Distance {
  double distance = 0.0;                              ///< signed, m (< 0: penetration)
  Eigen::Vector3d p_a = Eigen::Vector3d::Zero();      ///< (3) witness point on A, world
  Eigen::Vector3d p_b = Eigen::Vector3d::Zero();      ///< (3) witness point on B, world
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< (3) unit, from B to A
  bool valid = true;   ///< false: deep penetration, no normal (distance is an upper bound)
  int iterations = 0;  ///< GJK iterations (all passes)
  bool exact = true;   ///< false: stopped early beyond `stop_beyond`, distance a lower bound
};

/// Distance between shape A placed at X_a and shape B placed at X_b (world). Allocation-free.
/// `guess` (optional, 3, world): a direction from B to A to start from, e.g. the normal of the
/// previous cycle (warm start). `stop_beyond` (m): stop as soon as the distance is known to
/// exceed it (then exact = false, distance is that lower bound, no witnesses).
Distance distance(const ConvexShape& a, const Eigen::Isometry3d& X_a, const ConvexShape& b,
                  const Eigen::Isometry3d& X_b, const Eigen::Vector3d* guess = nullptr,
                  double stop_beyond = std::numeric_limits<double>::infinity());

/// Signed distance between shape A placed at X_a and the half-space {x : n·(x − p) ≤ 0}
/// (n unit outward, world); p_b is A's deepest point projected on the plane.
Distance distance_to_halfspace(const ConvexShape& a, const Eigen::Isometry3d& X_a,
                               const Eigen::Vector3d& p, const Eigen::Vector3d& n);

}  // namespace corniche::wholebody
