// Small geometric queries on scene bodies (pure functions, no physics).
#pragma once

#include <optional>

#include "control/scene/scene.hpp"

namespace corniche::scene {

/// Pose on the upward-facing top surface of a terrain element below world point (x, y):
/// position on the surface, orientation = yaw about world z, then tilted so local z is the
/// surface normal. Empty if (x, y) is not above the top face.
std::optional<Pose> top_surface_pose(const Terrain& t, double x, double y, double yaw);

/// Same, taking the highest terrain element whose top face lies below (x, y); empty if none.
std::optional<Pose> ground_pose(const Scene& s, double x, double y, double yaw);

/// Signed distance from a world point to the surface of the body (negative inside).
double signed_distance(const Terrain& t, const Eigen::Vector3d& p_world);

/// Signed distance from a world point to the surface of an object box at its scene pose.
double signed_distance(const Object& o, const Eigen::Vector3d& p_world);

/// Whether a point of a contact's plane (e.g. its measured centre of pressure) lies in the
/// convex polygon `vertices` (2 x n, either orientation), `margin` m of slack outward. A polygon
/// of fewer than 3 vertices (a point or line contact) has no such condition: true.
bool inside_convex_polygon(const Eigen::Vector2d& p,
                           const Eigen::Ref<const Eigen::Matrix2Xd>& vertices, double margin);

}  // namespace corniche::scene
