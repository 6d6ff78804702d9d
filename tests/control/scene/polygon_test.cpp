// scene::inside_convex_polygon against hand-computed cases and a second method (ray casting).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "control/scene/geometry.hpp"

namespace corniche::scene {
namespace {

Eigen::Matrix2Xd square(double half_x, double half_y, bool clockwise) {
  Eigen::Matrix2Xd v(2, 4);
  v << half_x, -half_x, -half_x, half_x, half_y, half_y, -half_y, -half_y;
  if (clockwise) v = v.rowwise().reverse().eval();
  return v;
}

TEST(InsideConvexPolygon, RectangleEitherOrientationWithMargin) {
  for (const bool cw : {false, true}) {
    const Eigen::Matrix2Xd v = square(0.1, 0.05, cw);
    EXPECT_TRUE(inside_convex_polygon({0.0, 0.0}, v, 0.0));
    EXPECT_TRUE(inside_convex_polygon({0.099, -0.049}, v, 0.0));
    EXPECT_FALSE(inside_convex_polygon({0.101, 0.0}, v, 0.0));
    EXPECT_FALSE(inside_convex_polygon({0.0, -0.051}, v, 0.0));
    // 1 cm of margin outward: 9 mm past an edge is in, 11 mm is out
    EXPECT_TRUE(inside_convex_polygon({0.109, 0.0}, v, 0.01));
    EXPECT_FALSE(inside_convex_polygon({0.111, 0.0}, v, 0.01));
    // near a corner the margin applies per edge (a square, not a rounded, offset)
    EXPECT_TRUE(inside_convex_polygon({0.109, 0.059}, v, 0.01));
  }
}

TEST(InsideConvexPolygon, PointAndLineContactsHaveNoCondition) {
  EXPECT_TRUE(inside_convex_polygon({5.0, 5.0}, Eigen::Matrix2Xd(2, 0), 0.0));
  Eigen::Matrix2Xd line(2, 2);
  line << 0.0, 1.0, 0.0, 0.0;
  EXPECT_TRUE(inside_convex_polygon({5.0, 5.0}, line, 0.0));
}

// Even-odd ray casting along +x: an independent point-in-polygon test.
bool ray_cast_inside(const Eigen::Vector2d& p, const Eigen::Matrix2Xd& v) {
  bool inside = false;
  for (Eigen::Index i = 0, j = v.cols() - 1; i < v.cols(); j = i++) {
    const Eigen::Vector2d a = v.col(i), b = v.col(j);
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      inside = !inside;
  }
  return inside;
}

TEST(InsideConvexPolygon, AgreesWithRayCastingOnRandomConvexPolygons) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 50; ++trial) {
    // vertices at increasing angles on an ellipse: convex, counter-clockwise
    const int n = 3 + trial % 6;
    std::vector<double> angles(n);
    for (double& a : angles) a = M_PI * (u(rng) + 1.0);
    std::sort(angles.begin(), angles.end());
    Eigen::Matrix2Xd v(2, n);
    for (int k = 0; k < n; ++k) v.col(k) << 0.2 * std::cos(angles[k]), 0.1 * std::sin(angles[k]);
    for (int s = 0; s < 200; ++s) {
      const Eigen::Vector2d p(0.25 * u(rng), 0.15 * u(rng));
      // skip points within 1e-9 of an edge line, where the two methods may round differently
      bool near_edge = false;
      for (int k = 0; k < n; ++k) {
        const Eigen::Vector2d a = v.col(k), e = v.col((k + 1) % n) - a;
        near_edge |= std::abs(e.x() * (p.y() - a.y()) - e.y() * (p.x() - a.x())) < 1e-9;
      }
      if (near_edge) continue;
      ++checked;
      ASSERT_EQ(inside_convex_polygon(p, v, 0.0), ray_cast_inside(p, v))
          << "trial " << trial << " point " << p.transpose();
    }
  }
  EXPECT_GT(checked, 9000);
}

}  // namespace
}  // namespace corniche::scene
