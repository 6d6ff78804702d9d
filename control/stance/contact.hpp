// A contact between a robot surface and an environment surface, and its contact polygon.
//
// Conventions: the contact frame is the robot surface frame while in contact; its z axis is the
// contact normal pointing out of the environment into the robot (the direction of the normal
// force on the robot). Polygons are given counter-clockwise about that z axis.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace corniche::stance {

/// One CoP half-plane of eq. (11): coeffs · (l̃x, l̃y, f̃z) ≥ 0 keeps the CoP on the inner side of
/// one polygon edge (local contact frame).
struct CopRow {
  Eigen::Vector3d coeffs = Eigen::Vector3d::Zero();  ///< (3) on (l̃x, l̃y, f̃z)
};

/// A contact of a stance: robot surface on environment surface at a world pose.
struct Contact {
  std::string robot_surface;        ///< robot surface name (robot description)
  std::string link;                 ///< link carrying the robot surface (may be empty)
  std::string environment_surface;  ///< terrain or object name of the scene
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< X_world_contact
  double friction = 1.0;                                   ///< μ ≥ 0 (eq. 10)
  std::vector<Eigen::Vector2d> polygon;  ///< (n x 2) vertices in the contact frame, CCW
  /// True when the environment surface is a movable object (a grasp): the contact carries the
  /// object, it is not a support with the environment (Section IV, third approach).
  bool on_object = false;

  /// World position of the contact frame origin (the point where the wrench is expressed).
  Eigen::Vector3d position() const { return pose.translation(); }
  /// World contact normal (z axis of the contact frame).
  Eigen::Vector3d normal() const { return pose.linear().col(2); }
};

/// The half-planes of eq. (11), one per polygon edge, in the contact frame (size = vertices).
/// Derivation: the CoP is p = (−l̃y, l̃x)/f̃z; it is left of edge v_j→v_{j+1} when
/// e × (p − v_j) ≥ 0; multiplying by f̃z ≥ 0 gives e_x l̃x + e_y l̃y + (e_y v_jx − e_x v_jy) f̃z ≥ 0.
std::vector<CopRow> cop_rows(const std::vector<Eigen::Vector2d>& polygon);

/// Empty if the polygon is usable (≥ 3 vertices, finite, convex, counter-clockwise, non-zero
/// area), else the reason.
std::string check_polygon(const std::vector<Eigen::Vector2d>& polygon);

/// True when both contacts are the same surface pair at the same pose (1 mm, 1 mrad).
bool same_contact(const Contact& a, const Contact& b);

}  // namespace corniche::stance
