// The windowed constant-speed CoM reference (ReferencePath with knots, Section III-C) against
// values integrated by hand, its velocity against finite differences of its position, and the
// single constant speed when the window is 0.
#include <gtest/gtest.h>

#include "control/preview/schedule.hpp"

namespace {

using corniche::preview::ReferencePath;

// A 1 m straight path: 0.5 m in the first second (0.5 m/s), the rest in the next 2 s (0.25 m/s).
ReferencePath two_speed_path(double window) {
  ReferencePath r;
  r.points = {Eigen::Vector3d::Zero(), Eigen::Vector3d(1.0, 0.0, 0.0)};
  r.arc = {0.0, 1.0};
  r.begin = 0.0;
  r.end = 3.0;
  r.knot_time = {0.0, 1.0, 3.0};
  r.knot_arc = {0.0, 0.5, 1.0};
  r.window = window;
  return r;
}

double x_at(const ReferencePath& r, double t, double* v = nullptr) {
  Eigen::Vector3d p, vel;
  r.at(t, p, vel);
  if (v != nullptr) *v = vel.x();
  return p.x();
}

TEST(ReferencePath, WindowAveragesTheStanceByStanceArc) {
  const ReferencePath r = two_speed_path(1.0);
  double v = 0.0;
  // t = 2: the window [1.5, 2.5] lies on the slow piece: s = 0.5 + 0.25·1, speed 0.25.
  EXPECT_NEAR(x_at(r, 2.0, &v), 0.75, 1e-12);
  EXPECT_NEAR(v, 0.25, 1e-12);
  // t = 0.25: ∫_0^0.75 0.5 τ dτ = 0.140625 (s = 0 before the start); speed (0.375 − 0) / 1.
  EXPECT_NEAR(x_at(r, 0.25, &v), 0.140625, 1e-12);
  EXPECT_NEAR(v, 0.375, 1e-12);
  // t = 1: ∫_0.5^1 0.5 τ dτ + ∫_1^1.5 (0.5 + 0.25 (τ − 1)) dτ = 0.1875 + 0.28125.
  EXPECT_NEAR(x_at(r, 1.0, &v), 0.46875, 1e-12);
  EXPECT_NEAR(v, 0.375, 1e-12);
  // Held at the end once the window is past the last stance.
  EXPECT_NEAR(x_at(r, 3.6, &v), 1.0, 1e-12);
  EXPECT_EQ(v, 0.0);
}

TEST(ReferencePath, WindowedVelocityIsTheDerivativeAndContinuous) {
  const ReferencePath r = two_speed_path(1.0);
  const double h = 1e-6;
  double prev = 0.0;
  for (double t = -0.4; t < 3.6; t += 0.01) {
    double v = 0.0;
    x_at(r, t, &v);
    const double fd = (x_at(r, t + h) - x_at(r, t - h)) / (2 * h);
    EXPECT_NEAR(v, fd, 1e-6) << "t " << t;
    // Continuous speed: acceleration at most Δspeed / window = 0.5 m/s² (here 0.01 s steps).
    if (t > -0.4) {
      EXPECT_LE(std::abs(v - prev), 0.5 * 0.01 + 1e-9) << "t " << t;
    }
    prev = v;
  }
}

TEST(ReferencePath, ZeroWindowIsOneConstantSpeed) {
  const ReferencePath r = two_speed_path(0.0);
  double v = 0.0;
  EXPECT_NEAR(x_at(r, 1.5, &v), 0.5, 1e-12);  // 1 m over 3 s
  EXPECT_NEAR(v, 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(x_at(r, -1.0), 0.0, 1e-12);
  EXPECT_NEAR(x_at(r, 4.0), 1.0, 1e-12);
}

}  // namespace
