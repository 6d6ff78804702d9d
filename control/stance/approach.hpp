// Which way a moving link should come onto its target surface: eq. (16)'s lifted swing, or the
// rise / across / descend path of the stance machine (control/wholebody/stance_machine.hpp).
//
// Eq. (16) lifts its waypoint perpendicular to the chord p0 → p1 by d⊥ |p1 − p0| (~3 cm on a
// 0.25 m move). That clears a surface the link starts on or above, but a link starting beside
// and below a raised surface (a palm under a plank's edge) follows the chord into the surface's
// body and lands on its near edge. The test is geometric: the chord is checked against the
// prism over the surface's footprint (the face of the environment body the contact lies on).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "control/scene/scene.hpp"

namespace corniche::stance {

/// A contact face's outline in its contact frame's xy: a convex CCW polygon of `size` vertices
/// (a box face has 4); size 0: unbounded (a plane terrain). Fixed storage: no allocation.
struct Footprint {
  std::array<Eigen::Vector2d, 4> vertices;  ///< (size x 2) m, CCW
  int size = 0;
};

/// True when the chord p0 → p1 passes under the target surface: either p0 is over the footprint
/// and more than `tolerance` under the surface's plane (the link is beneath the surface), or p0
/// is outside the footprint and the chord enters the footprint's prism more than `tolerance`
/// under the plane (it crosses the body's side face). `X_world_surface`: a frame with its origin
/// on the surface plane and z the outward normal; `footprint`: (n x 2) convex CCW polygon in
/// that frame's xy. Points, m, in the world. Never allocates.
bool chord_passes_under(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                        const Eigen::Isometry3d& X_world_surface, const Footprint& footprint,
                        double tolerance);

/// The footprint of a terrain's contact face in the contact frame X_world_contact's xy (CCW
/// about its z): for a box, the face whose outward normal is closest to the contact normal, its
/// corners projected onto the contact plane; size 0 for a plane (unbounded). Never allocates.
Footprint terrain_footprint(const scene::Terrain& terrain,
                            const Eigen::Isometry3d& X_world_contact);

}  // namespace corniche::stance
