// Eq. (17) against hand-computed values; eq. (16) swing against its defining conditions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "control/stance/swing.hpp"
#include "control/stance/timing.hpp"

namespace corniche::stance {
namespace {

TEST(Timing, PaperDefaultsMatchEquation17ByHand) {
  const TimingParameters p;
  // t_ν = 0: no slow-down, Δt = d / v0.
  EXPECT_NEAR(transition_duration(p, 0.0, 0.75, p.v0_distance), 1.0, 1e-12);
  // t_ν = 2: (2/√50)² = 0.08 → Δt = 0.5/0.5 · 0.92.
  EXPECT_NEAR(transition_duration(p, 2.0, 0.5, p.v0_length), 0.92, 1e-12);
  // Beyond τ = 4 the factor stays 1 − 16/50 = 0.68.
  EXPECT_NEAR(transition_duration(p, 10.0, 1.5, p.v0_distance), 2.0 * 0.68, 1e-12);
  // A zero distance still takes min_duration.
  EXPECT_NEAR(transition_duration(p, 1.0, 0.0, p.v0_distance), p.min_duration, 1e-12);
}

TEST(Timing, RejectsAlphaNotAboveTau) {
  TimingParameters p;
  p.alpha_squared = 9.0;  // α = 3 < τ = 4: timings could become negative
  EXPECT_STRNE(p.check(), "");
  EXPECT_STREQ(TimingParameters{}.check(), "");
}

TEST(Swing, PerpendicularFollowsThePaperDefinition) {
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d v(0.3, 0.1, 0.05);
  const Eigen::Vector3d lift = perpendicular(v, up, false);
  EXPECT_NEAR(lift.dot(v), 0.0, 1e-12);            // n · v = 0
  EXPECT_GT(lift.dot(up), 0.0);                    // n · z ≥ 0
  EXPECT_NEAR(lift.dot(v.cross(up)), 0.0, 1e-12);  // n in plane(v, z)
  EXPECT_NEAR(lift.norm(), v.norm(), 1e-12);
  const Eigen::Vector3d literal = perpendicular(v, up, true);  // n/‖n‖ × v
  EXPECT_NEAR((literal - (lift / lift.norm()).cross(v)).norm(), 0.0, 1e-12);
  EXPECT_TRUE(perpendicular(up, up, false).isZero());  // vertical move: no lift direction
}

TEST(Swing, CubicThroughWaypointArrivesWithZeroVelocity) {
  const Eigen::Vector3d p0(0, 0.1, 0), p1(0.4, 0.1, 0.05);
  const SwingTrajectory s(p0, p1, Eigen::Vector3d::UnitZ(), 1.0, 1.8);
  const Eigen::Vector3d expected_wp =
      p0 + 0.1 * (p1 - p0) + 0.15 * perpendicular(p1 - p0, Eigen::Vector3d::UnitZ(), false);
  EXPECT_LT((s.waypoint() - expected_wp).norm(), 1e-12);
  EXPECT_LT((s.position(1.0) - p0).norm(), 1e-12);
  EXPECT_LT((s.position(s.waypoint_time()) - expected_wp).norm(), 1e-12);
  EXPECT_LT((s.position(1.8) - p1).norm(), 1e-12);
  EXPECT_LT(s.velocity(1.8).norm(), 1e-12);
  // Velocity and acceleration are the derivatives of the position (central differences).
  for (double t = 1.05; t < 1.8; t += 0.1) {
    const double h = 1e-6;
    EXPECT_LT(((s.position(t + h) - s.position(t - h)) / (2 * h) - s.velocity(t)).norm(), 1e-7);
    EXPECT_LT(((s.velocity(t + h) - s.velocity(t - h)) / (2 * h) - s.acceleration(t)).norm(), 1e-5);
  }
  // Length: longer than the chord, equal to a fine polyline sum.
  double poly = 0.0;
  for (int i = 0; i < 20000; ++i)
    poly += (s.position(1.0 + 0.8 * (i + 1) / 20000) - s.position(1.0 + 0.8 * i / 20000)).norm();
  EXPECT_NEAR(s.length(), poly, 1e-6);
  EXPECT_GT(s.length(), (p1 - p0).norm());
}

TEST(Swing, ReplanFromActualPositionKeepsTargetAndArrivalTime) {
  const Eigen::Vector3d p0(0, 0, 0), p1(0.3, 0, 0);
  SwingTrajectory s(p0, p1, Eigen::Vector3d::UnitZ(), 0.0, 1.0);
  // Before the waypoint: the new path starts at the actual point and still meets the waypoint.
  const Eigen::Vector3d actual = s.position(0.05) + Eigen::Vector3d(0.01, -0.01, 0.0);
  s.replan(actual, 0.05);
  EXPECT_LT((s.position(0.05) - actual).norm(), 1e-12);
  EXPECT_LT((s.position(s.waypoint_time()) - s.waypoint()).norm(), 1e-12);
  EXPECT_LT((s.position(1.0) - p1).norm(), 1e-12);
  EXPECT_LT(s.velocity(1.0).norm(), 1e-12);
  // After the waypoint: Hermite from the actual point, velocity continuous, zero at arrival.
  const Eigen::Vector3d v_before = s.velocity(0.6);
  const Eigen::Vector3d late = s.position(0.6) + Eigen::Vector3d(0, 0.02, 0);
  s.replan(late, 0.6);
  EXPECT_LT((s.position(0.6) - late).norm(), 1e-12);
  EXPECT_LT((s.velocity(0.6) - v_before).norm(), 1e-9);
  EXPECT_LT((s.position(1.0) - p1).norm(), 1e-12);
  EXPECT_LT(s.velocity(1.0).norm(), 1e-12);
}

// A restart is eq. (16) from the actual point: its waypoint is the one the paper's formula gives
// for (actual, target), unlike a replan, which keeps the planned waypoint.
TEST(Swing, RestartRecomputesTheWaypointFromTheActualPosition) {
  const Eigen::Vector3d planned_start(0.17, 0.31, 0.90), target(0.95, 0.38, 1.0);
  const Eigen::Vector3d up(0, 0, 1), actual(0.75, 0.35, 0.95);
  SwingParameters params;
  params.d_parallel = 0.2;
  params.d_perp = 0.3;
  SwingTrajectory s(planned_start, target, up, 5.0, 6.5, params);
  s.restart(actual, 5.2);
  const Eigen::Vector3d v = target - actual;
  const Eigen::Vector3d expected_wp = actual + 0.2 * v + 0.3 * perpendicular(v, up, false);
  EXPECT_LT((s.waypoint() - expected_wp).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(s.start_time(), 5.2);
  EXPECT_DOUBLE_EQ(s.end_time(), 6.5);
  EXPECT_LT((s.position(5.2) - actual).norm(), 1e-12);
  EXPECT_LT((s.position(s.waypoint_time()) - expected_wp).norm(), 1e-12);
  EXPECT_LT((s.position(6.5) - target).norm(), 1e-12);
  EXPECT_LT(s.velocity(6.5).norm(), 1e-12);
  // the hand goes from where it is toward the target: at most the few mm behind it that the
  // lift direction's backward tilt gives, where a replan returns through the planned waypoint,
  // 0.5 m behind
  SwingTrajectory replanned(planned_start, target, up, 5.0, 6.5, params);
  replanned.replan(actual, 5.2);
  double min_restart = actual.x(), min_replan = actual.x();
  for (double t = 5.2; t <= 6.5; t += 0.01) {
    min_restart = std::min(min_restart, s.position(t).x());
    min_replan = std::min(min_replan, replanned.position(t).x());
  }
  EXPECT_GT(min_restart, actual.x() - 0.01);
  EXPECT_LT(min_replan, actual.x() - 0.4);
  // before the planned start the restart begins at the planned start time
  SwingTrajectory early(planned_start, target, up, 5.0, 6.5);
  early.restart(actual, 4.0);
  EXPECT_DOUBLE_EQ(early.start_time(), 5.0);
  EXPECT_LT((early.position(5.0) - actual).norm(), 1e-12);
  // past the arrival time it holds the target
  SwingTrajectory late(planned_start, target, up, 5.0, 6.5);
  late.restart(actual, 7.0);
  EXPECT_LT((late.position(7.0) - target).norm(), 1e-12);
}

}  // namespace
}  // namespace corniche::stance
