// chord_passes_under and terrain_footprint against hand-computed cases (the JVRC-1 palm under
// the corniche plank's edge, a foot on the floor, a step), and their invariance under a rigid
// motion of the whole scene.
#include <gtest/gtest.h>

#include <cmath>

#include "control/stance/approach.hpp"

namespace corniche::stance {
namespace {

Eigen::Isometry3d at(const Eigen::Vector3d& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = p;
  return X;
}

// The corniche plank for JVRC-1: a box x ∈ [0.92, 3.10], y ∈ [0.35, 0.51], z ∈ [0.96, 1.00].
scene::Terrain plank() {
  scene::Terrain t;
  t.name = "plank";
  t.kind = scene::TerrainKind::Box;
  t.pose.position = Eigen::Vector3d(2.01, 0.43, 0.98);
  t.size = Eigen::Vector3d(2.18, 0.16, 0.04);
  return t;
}

TEST(Approach, PlankTopFootprintByHand) {
  const Eigen::Isometry3d X = at(Eigen::Vector3d(1.0, 0.38, 1.0));  // palm target, z up
  const auto f = terrain_footprint(plank(), X);
  ASSERT_EQ(f.size, 4);
  // corners relative to (1.0, 0.38): x −0.08 / 2.10, y −0.03 / 0.13, counter-clockwise
  double area2 = 0.0, xmin = 1e9, xmax = -1e9, ymin = 1e9, ymax = -1e9;
  for (std::size_t i = 0; i < 4; ++i) {
    const auto& p = f.vertices[i];
    const auto& q = f.vertices[(i + 1) % 4];
    area2 += p.x() * q.y() - p.y() * q.x();
    xmin = std::min(xmin, p.x()), xmax = std::max(xmax, p.x());
    ymin = std::min(ymin, p.y()), ymax = std::max(ymax, p.y());
  }
  EXPECT_NEAR(xmin, -0.08, 1e-12);
  EXPECT_NEAR(xmax, 2.10, 1e-12);
  EXPECT_NEAR(ymin, -0.03, 1e-12);
  EXPECT_NEAR(ymax, 0.13, 1e-12);
  EXPECT_NEAR(area2, 2.0 * 2.18 * 0.16, 1e-12);  // positive: CCW
  scene::Terrain floor;
  floor.kind = scene::TerrainKind::Plane;
  EXPECT_EQ(terrain_footprint(floor, X).size, 0);
}

TEST(Approach, PalmUnderThePlankEdgeByHand) {
  const Eigen::Isometry3d X = at(Eigen::Vector3d(1.0, 0.38, 1.0));
  const auto f = terrain_footprint(plank(), X);
  // Palm at (0.75, 0.38, 0.95), 5 cm under the top: the chord reaches the edge x = 0.92 at
  // s = 0.17 / 0.25 = 0.68, height −0.05 + 0.68 · 0.05 = −0.016 m: through the side face.
  EXPECT_TRUE(chord_passes_under({0.75, 0.38, 0.95}, {1.0, 0.38, 1.0}, X, f, 0.005));
  EXPECT_FALSE(chord_passes_under({0.75, 0.38, 0.95}, {1.0, 0.38, 1.0}, X, f, 0.02));
  // From 1 cm over the top the chord stays above the plane: eq. (16).
  EXPECT_FALSE(chord_passes_under({0.75, 0.38, 1.01}, {1.0, 0.38, 1.0}, X, f, 0.005));
  // From (0.75, 0.38, 0.99): entry height −0.01 + 0.68 · 0.01 = −0.0032, within 5 mm.
  EXPECT_FALSE(chord_passes_under({0.75, 0.38, 0.99}, {1.0, 0.38, 1.0}, X, f, 0.005));
  EXPECT_TRUE(chord_passes_under({0.75, 0.38, 0.99}, {1.0, 0.38, 1.0}, X, f, 0.003));
  // Under the plank, over its footprint: beneath the surface.
  EXPECT_TRUE(chord_passes_under({1.5, 0.40, 0.90}, {1.6, 0.38, 1.0}, X, f, 0.005));
  // Moving along the plank from 0.1 m above it (a palm after its retreat): eq. (16).
  EXPECT_FALSE(chord_passes_under({1.2, 0.38, 1.1}, {1.0, 0.38, 1.0}, X, f, 0.005));
  // A chord that passes beside the plank (y < 0.35 all along) and ends off it never enters.
  EXPECT_FALSE(chord_passes_under({0.75, 0.20, 0.90}, {1.0, 0.30, 0.95}, X, f, 0.005));
}

TEST(Approach, FeetOnTheFloorAndOntoAStepByHand) {
  // A foot on a plane terrain: unbounded footprint, only "beneath" counts.
  const Eigen::Isometry3d X = at(Eigen::Vector3d(0.2, 0.1, 0.0));
  const Footprint none;
  EXPECT_FALSE(chord_passes_under({0.0, 0.1, 0.002}, {0.2, 0.1, 0.0}, X, none, 0.005));
  EXPECT_FALSE(chord_passes_under({0.0, 0.1, -0.003}, {0.2, 0.1, 0.0}, X, none, 0.005));
  // Onto a box of the same height (start floor → ridge): the chord enters at the plane.
  scene::Terrain ridge;
  ridge.pose.position = Eigen::Vector3d(1.95, 0.0, -0.5);
  ridge.size = Eigen::Vector3d(1.5, 0.15, 1.0);
  const Eigen::Isometry3d Xr = at(Eigen::Vector3d(1.25, 0.0, 0.0));
  const auto fr = terrain_footprint(ridge, Xr);
  EXPECT_FALSE(chord_passes_under({1.1, 0.0, 0.001}, {1.25, 0.0, 0.0}, Xr, fr, 0.005));
  // Onto a 0.1 m step with its edge at x 1.0, from (0.66, 0.33, 0) to (1.14, 0.33, 0.1): the
  // chord meets x = 1.0 at s = 0.34 / 0.48, height 0.1 (s − 1) = −0.029 m.
  scene::Terrain step;
  step.pose.position = Eigen::Vector3d(1.4, 0.42, 0.05);
  step.size = Eigen::Vector3d(0.8, 1.2, 0.1);
  const Eigen::Isometry3d Xs = at(Eigen::Vector3d(1.14, 0.33, 0.1));
  const auto fs = terrain_footprint(step, Xs);
  EXPECT_TRUE(chord_passes_under({0.66, 0.33, 0.0}, {1.14, 0.33, 0.1}, Xs, fs, 0.005));
  EXPECT_FALSE(chord_passes_under({0.66, 0.33, 0.0}, {1.14, 0.33, 0.1}, Xs, fs, 0.03));
}

TEST(Approach, InvariantUnderARigidMotion) {
  // The same plank case moved and turned as a whole (and the contact turned about its normal):
  // the answers cannot change.
  const Eigen::Isometry3d M = Eigen::Translation3d(0.3, -1.2, 0.4) *
                              Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.2, -0.5, 1.0).normalized());
  scene::Terrain t = plank();
  t.pose.position = M * t.pose.position;
  t.pose.orientation = Eigen::Quaterniond(M.linear());
  Eigen::Isometry3d X = M * at(Eigen::Vector3d(1.0, 0.38, 1.0));
  X.linear() = X.linear() * Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const auto f = terrain_footprint(t, X);
  EXPECT_TRUE(chord_passes_under(M * Eigen::Vector3d(0.75, 0.38, 0.95),
                                 M * Eigen::Vector3d(1.0, 0.38, 1.0), X, f, 0.005));
  EXPECT_FALSE(chord_passes_under(M * Eigen::Vector3d(0.75, 0.38, 1.01),
                                  M * Eigen::Vector3d(1.0, 0.38, 1.0), X, f, 0.005));
  EXPECT_TRUE(chord_passes_under(M * Eigen::Vector3d(1.5, 0.40, 0.90),
                                 M * Eigen::Vector3d(1.6, 0.38, 1.0), X, f, 0.005));
  EXPECT_FALSE(chord_passes_under(M * Eigen::Vector3d(0.75, 0.20, 0.90),
                                  M * Eigen::Vector3d(1.0, 0.30, 0.95), X, f, 0.005));
}

}  // namespace
}  // namespace corniche::stance
