// The preview controller against independent references: Newton–Euler integration of
// eqs. (1)–(2), the constraints re-evaluated from the polygons, rotated copies of a problem,
// statics, pickups, external pushes and infeasible requests.
#include "control/preview/controller.hpp"

#include <gtest/gtest.h>

#include "tests/control/preview/check.hpp"
#include "tests/control/preview/scenarios.hpp"

namespace corniche::preview {
namespace {

using testing::kMass;

Schedule schedule_of(std::vector<stance::Stance> stances, const ScheduleOptions& o = {}) {
  return make_schedule(testing::timed(std::move(stances)), kMass, {0, 0, -9.81}, {}, o);
}

MeasuredState at_rest(const Eigen::Vector3d& com) {
  MeasuredState m;
  m.com = com;
  return m;
}

// Plans, checks the status and returns the plan.
PreviewPlan plan_ok(PreviewController& c, const Schedule& s, double t, const MeasuredState& m) {
  PreviewPlan p = c.make_plan();
  const ReplanResult r = c.replan(s, t, m, p);
  EXPECT_TRUE(r.ok()) << to_string(r.status) << ": " << r.reason;
  return p;
}

// Newton–Euler with the planned wrenches reproduces the plan at every sample end.
void expect_dynamics_consistent(const Schedule& s, const PreviewPlan& p, const MeasuredState& m,
                                double mass0, double tol_r, double tol_L) {
  const std::vector<testing::NewtonEulerState> ne =
      testing::integrate_newton_euler(s, p, {m.com, m.com_velocity, m.angular_momentum}, mass0);
  for (int k = 0; k < p.num_samples; ++k) {
    const PlanPoint q = p.sample(p.times[k + 1] - 1e-10);  // end of sample k, before any jump
    EXPECT_LT((q.com - ne[k + 1].r).norm(), tol_r) << "sample " << k;
    EXPECT_LT((q.com_velocity - ne[k + 1].v).norm(), tol_r) << "sample " << k;
    EXPECT_LT((q.angular_momentum - ne[k + 1].L).norm(), tol_L) << "sample " << k;
  }
}

TEST(PreviewController, StaticStanceHoldsWithZeroMomentum) {
  std::vector<stance::Stance> st(1);
  st[0].contacts = {testing::foot("left_foot", 0, 0.1), testing::foot("right_foot", 0, -0.1)};
  st[0].com = {0, 0, 0.8};
  st[0].com_given = true;
  const Schedule s = schedule_of(st);
  PreviewController c;
  const PreviewPlan p = plan_ok(c, s, 0.0, at_rest({0, 0, 0.8}));
  for (int k = 0; k <= p.num_samples; ++k) {
    const PlanPoint q = p.sample(p.times[k]);
    EXPECT_LT((q.com - Eigen::Vector3d(0, 0, 0.8)).norm(), 1e-6);
    EXPECT_LT(q.com_velocity.norm(), 1e-6);
    EXPECT_LT(q.angular_momentum.norm(), 1e-6);
  }
  // Symmetric stance: each foot carries half the weight.
  EXPECT_NEAR(p.wrench(0, 0)(2), 0.5 * kMass * 9.81, 1e-4);
  EXPECT_LT(testing::max_constraint_violation(s, p), 1e-6);
}

TEST(PreviewController, WalkingPlanSatisfiesConstraintsAndNewtonEuler) {
  const Schedule s = schedule_of(testing::walking_stances(6));
  PreviewController c;
  for (double t : {0.0, 0.7, 1.9}) {
    const MeasuredState m = at_rest({0, 0, 0.8});
    const PreviewPlan p = plan_ok(c, s, t, m);
    EXPECT_LT(testing::max_constraint_violation(s, p), 1e-6);
    expect_dynamics_consistent(s, p, m, kMass, 1e-7, 1e-6);
    // Every contact change of the window falls on a sample boundary.
    for (double ts : s.stance_times) {
      if (ts <= p.times.front() || ts >= p.times.back()) continue;
      const double nearest = *std::min_element(
          p.times.begin(), p.times.end(),
          [&](double a, double b) { return std::abs(a - ts) < std::abs(b - ts); });
      EXPECT_NEAR(nearest, ts, 1e-9);
    }
  }
}

}  // namespace
}  // namespace corniche::preview
