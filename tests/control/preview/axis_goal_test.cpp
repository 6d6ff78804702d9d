// The preferred-axis reference of III-C (constant velocity from the measured CoM to a goal along
// w3) against its closed form: with AxisGoal::Window the goal is the CoM reference path at the
// window's end, with AxisGoal::Final the last stance's CoM at the last stance time; both are the
// same once the sequence ends within the window.
#include <gtest/gtest.h>

#include <cmath>

#include "control/preview/controller.hpp"
#include "tests/control/preview/scenarios.hpp"

namespace corniche::preview {
namespace {

using testing::kMass;

// Standing 10 s with the CoM at 0.85 m, then 10 s down to 0.75 m (same feet): a long sequence
// whose last stance is far lower than the stances of the first windows.
Schedule standing_then_lower() {
  std::vector<stance::Stance> st(3);
  for (std::size_t i = 0; i < st.size(); ++i) {
    st[i].contacts = {testing::foot("left_foot", 0, 0.1), testing::foot("right_foot", 0, -0.1)};
    st[i].com = {0, 0, i < 2 ? 0.85 : 0.75};
    st[i].com_given = true;
    if (i > 0) st[i].duration = 10.0;
  }
  return make_schedule(testing::timed(std::move(st)), kMass, {0, 0, -9.81}, {});
}

PreviewPlan plan_with(Settings::AxisGoal goal, const Schedule& s, double t, double z0) {
  Settings set;
  set.axis_goal = goal;
  PreviewController c(set);
  PreviewPlan p = c.make_plan();
  MeasuredState m;
  m.com = {0, 0, z0};
  const ReplanResult r = c.replan(s, t, m, p);
  EXPECT_TRUE(r.ok()) << to_string(r.status) << ": " << r.reason;
  return p;
}

// r3 at the end of sample `last` (the one ending at the goal time) for a CoM at rest at z0
// joining the constant velocity v with time constant tau: ∫ v (1 − e^(−s/τ)) ds up to that
// sample, over which the speed goes to 0 linearly (the plan's constant acceleration per sample).
double closed_form(const PreviewPlan& p, int last, double z0, double v, double tau) {
  const double s = p.times[last] - p.times[0], T = p.times[last + 1] - p.times[last];
  const double v_last = v * (1.0 - std::exp(-s / tau));
  return z0 + v * (s - tau * (1.0 - std::exp(-s / tau))) + 0.5 * T * v_last;
}

TEST(PreviewAxisGoal, WindowGoalRestoresTheHeightOfTheWindowsStances) {
  const Schedule s = standing_then_lower();
  const Settings defaults;
  const double H = defaults.horizon, tau = defaults.axis_velocity_time_constant;
  ASSERT_EQ(defaults.axis_goal, Settings::AxisGoal::Window);
  // The CoM has sunk to 0.80 m at t = 0; the path stays at 0.85 m over the first window.
  Eigen::Vector3d ref, vref;
  s.com_reference.at(H, ref, vref);
  ASSERT_NEAR(ref.z(), 0.85, 1e-9);
  const PreviewPlan w = plan_with(Settings::AxisGoal::Window, s, 0.0, 0.80);
  const PreviewPlan f = plan_with(Settings::AxisGoal::Final, s, 0.0, 0.80);
  const int K = w.num_samples;
  // Window: 0.05 m up over the 3 s window; Final: 0.05 m down over the 20 s to the last stance.
  EXPECT_NEAR(w.com[K].z(), closed_form(w, K - 1, 0.80, 0.05 / H, tau), 5e-4);
  EXPECT_NEAR(f.com[K].z(), closed_form(f, K - 1, 0.80, -0.05 / 20.0, tau), 5e-4);
  EXPECT_GT(w.com[K].z(), 0.84);
  EXPECT_LT(f.com[K].z(), 0.80);
  // The vertical force sum is what the planned height needs: m (a3 + g) on every sample.
  for (int k = 0; k < K; ++k)
    EXPECT_NEAR(w.prescribed_force[k], kMass * (w.com_acceleration[k].z() + 9.81), 1e-9);
}

TEST(PreviewAxisGoal, BothGoalsAgreeWhenTheSequenceEndsInTheWindow) {
  const Schedule s = standing_then_lower();
  const PreviewPlan w = plan_with(Settings::AxisGoal::Window, s, 18.5, 0.78);
  const PreviewPlan f = plan_with(Settings::AxisGoal::Final, s, 18.5, 0.78);
  for (int k = 0; k <= w.num_samples; ++k) EXPECT_EQ(w.com[k], f.com[k]) << "sample " << k;
  // Goal 0.75 m at the last stance, 1.5 s away (-0.02 m/s), at rest from then on.
  const double tau = Settings{}.axis_velocity_time_constant;
  int last = 0;
  while (w.times[last + 1] < 20.0 - 1e-9) ++last;
  ASSERT_NEAR(w.times[last + 1], 20.0, 1e-9);  // the grid has a sample boundary at the event
  EXPECT_NEAR(w.com[last + 1].z(), closed_form(w, last, 0.78, -0.03 / 1.5, tau), 5e-4);
  for (int k = last + 1; k <= w.num_samples; ++k)
    EXPECT_NEAR(w.com[k].z(), w.com[last + 1].z(), 1e-12) << "sample " << k;
}

}  // namespace
}  // namespace corniche::preview
