// preview::replan_start: the initial state of a replan (measured + sat(plan − measured) per
// component in W) against hand-computed cases, in the gravity frame and a turned one.
#include "control/preview/replan_start.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace cp = corniche::preview;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void expect_near(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const char* what) {
  EXPECT_LT((a - b).norm(), 1e-12)
      << what << ": got " << a.transpose() << ", want " << b.transpose();
}

cp::MeasuredState measured() {
  cp::MeasuredState m;
  m.com = {0.10, -0.02, 0.80};
  m.com_velocity = {0.10, 0.0, 0.0};
  m.angular_momentum = {1.0, 2.0, 2.0};
  return m;
}

cp::PlanPoint plan() {
  cp::PlanPoint p;
  p.t = 1.3;
  p.mass = 58.0;
  p.com = {0.103, -0.016, 0.85};  // 3 mm, 4 mm (5 mm horizontally), 5 cm over the measured one
  p.com_velocity = {0.10, 0.01, -0.10};
  p.angular_momentum = Eigen::Vector3d::Zero();  // 3 kg m²/s from the measured L
  return p;
}

}  // namespace

TEST(ReplanStart, BoundsZeroGiveTheMeasuredStateAndNoBoundsThePlan) {
  const cp::MeasuredState m = measured();
  const cp::PlanPoint p = plan();
  const cp::MeasuredState a = cp::replan_start(m, p, Eigen::Matrix3d::Identity(), {});
  expect_near(a.com, m.com, "com");
  expect_near(a.com_velocity, m.com_velocity, "velocity");
  expect_near(a.angular_momentum, m.angular_momentum, "L");
  const cp::StartBounds open{kInf, kInf, kInf, kInf, kInf};
  const cp::MeasuredState b = cp::replan_start(m, p, Eigen::Matrix3d::Identity(), open);
  expect_near(b.com, p.com, "com");
  expect_near(b.com_velocity, p.com_velocity, "velocity");
  expect_near(b.angular_momentum, p.angular_momentum, "L");
}

TEST(ReplanStart, EachComponentIsBoundedByItsNormInTheGravityFrame) {
  cp::StartBounds b;
  b.com_horizontal = 0.002;      // the 5 mm offset cut to 2 mm along (3, 4)/5
  b.com_axis = 0.02;             // the 5 cm offset cut to 2 cm
  b.velocity_horizontal = 0.02;  // the 0.01 m/s offset is within: kept
  b.velocity_axis = 0.25;        // the -0.1 m/s offset is within: kept
  b.angular_momentum = 1.5;      // the 3 kg m²/s offset (-1, -2, -2) halved
  const cp::MeasuredState s = cp::replan_start(measured(), plan(), Eigen::Matrix3d::Identity(), b);
  expect_near(s.com, {0.10 + 0.0012, -0.02 + 0.0016, 0.82}, "com");
  expect_near(s.com_velocity, {0.10, 0.01, -0.10}, "velocity");
  expect_near(s.angular_momentum, {0.5, 1.0, 1.0}, "L");
}

TEST(ReplanStart, TheAxisIsThePreviewFramesW3) {
  // W with w3 along world x (w1 = world y, w2 = world z): the "height" is world x.
  Eigen::Matrix3d R;
  R << 0, 1, 0,  //
      0, 0, 1,   //
      1, 0, 0;
  cp::MeasuredState m;
  cp::PlanPoint p;
  p.com = {0.1, 0.03, 0.04};         // 0.1 along w3, (0.03, 0.04) along (w1, w2): 5 cm
  p.com_velocity = {0.0, 0.3, 0.4};  // 0.5 m/s along (w1, w2), none along w3
  cp::StartBounds b;
  b.com_horizontal = 0.01;
  b.com_axis = 0.05;
  b.velocity_horizontal = 0.1;
  b.velocity_axis = 0.0;
  const cp::MeasuredState s = cp::replan_start(m, p, R, b);
  expect_near(s.com, {0.05, 0.006, 0.008}, "com");
  expect_near(s.com_velocity, {0.0, 0.06, 0.08}, "velocity");
  expect_near(s.angular_momentum, Eigen::Vector3d::Zero(), "L");
}
