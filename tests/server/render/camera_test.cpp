#include "server/render/camera.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace corniche::render {
namespace {

TEST(Camera, TargetProjectsToImageCentre) {
  Camera c;
  c.target = {0.3f, -0.2f, 0.9f};
  c.azimuth = 1.1f;
  c.elevation = 0.4f;
  const auto p = c.project(c.target, 640, 480);
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->x(), 320.0f, 1e-3f);
  EXPECT_NEAR(p->y(), 240.0f, 1e-3f);
}

TEST(Camera, UpIsUpAndRightIsRightOnScreen) {
  // Looking along -x from the eye at +x: world +z goes up, world -y goes right... by hand:
  // eye on +x axis looking at the origin, right = z x back = z x x = y.
  Camera c;
  c.target = Eigen::Vector3f::Zero();
  c.azimuth = 0.0f;
  c.elevation = 0.0f;
  const auto up = c.project({0, 0, 0.5f}, 640, 480);
  const auto right = c.project({0, 0.5f, 0}, 640, 480);
  ASSERT_TRUE(up && right);
  EXPECT_LT(up->y(), 240.0f);
  EXPECT_NEAR(up->x(), 320.0f, 1e-3f);
  EXPECT_GT(right->x(), 320.0f);
  // Pinhole model: offset = f * x / depth with f = (h/2) / tan(fovy/2).
  const float f = 240.0f / std::tan(0.5f * c.fovy);
  EXPECT_NEAR(right->x() - 320.0f, f * 0.5f / c.distance, 1e-2f);
}

TEST(Camera, PointBehindTheEyeHasNoPixel) {
  Camera c;
  const Eigen::Vector3f behind = c.eye() + (c.eye() - c.target);
  EXPECT_FALSE(c.project(behind, 640, 480));
}

TEST(Camera, OrbitAndZoomStayInRange) {
  Camera c;
  c.orbit(0.0f, 10.0f);
  EXPECT_LE(c.elevation, 1.5f);
  c.zoom(1e6f);
  EXPECT_LE(c.distance, 50.0f);
  c.zoom(-1.0f);  // ignored
  EXPECT_LE(c.distance, 50.0f);
  c.zoom(1e-9f);
  EXPECT_GE(c.distance, 0.3f);
}

}  // namespace
}  // namespace corniche::render
