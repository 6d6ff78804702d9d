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

// One double-support stance, CoM 0.8 m above the middle of the feet.
std::vector<stance::Stance> standing() {
  std::vector<stance::Stance> st(1);
  st[0].contacts = {testing::foot("left_foot", 0, 0.1), testing::foot("right_foot", 0, -0.1)};
  st[0].com = {0, 0, 0.8};
  st[0].com_given = true;
  return st;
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
  const std::vector<stance::Stance> st = standing();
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

TEST(PreviewController, SampleIsConsistentWithItsDerivatives) {
  const Schedule s = schedule_of(testing::walking_stances(4));
  PreviewController c;
  const PreviewPlan p = plan_ok(c, s, 0.3, at_rest({0, 0, 0.8}));
  const double h = 1e-6;
  for (double t = p.times.front() + 0.01; t < p.times.back() - 0.01; t += 0.037) {
    const PlanPoint a = p.sample(t - h), b = p.sample(t + h), q = p.sample(t);
    if (p.sample_index(t - h) != p.sample_index(t + h)) continue;  // across a boundary
    EXPECT_LT(((b.com - a.com) / (2 * h) - q.com_velocity).norm(), 1e-6);
    EXPECT_LT(((b.com_velocity - a.com_velocity) / (2 * h) - q.com_acceleration).norm(), 1e-5);
    EXPECT_LT(
        ((b.angular_momentum - a.angular_momentum) / (2 * h) - q.angular_momentum_rate).norm(),
        1e-4);
    EXPECT_NEAR(q.lz_dot, p.frame.row(2).dot(q.angular_momentum_rate), 1e-9);
  }
}

TEST(PreviewController, RotatingTheProblemRotatesTheSolution) {
  const Eigen::Matrix3d Q =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  std::vector<stance::Stance> st = testing::corniche_stances(2), rotated = st;
  for (stance::Stance& x : rotated) {
    for (stance::Contact& k : x.contacts) k.pose.prerotate(Q);
    x.com = Q * x.com;
  }
  const Schedule s = schedule_of(st);
  Schedule sr = make_schedule(testing::timed(rotated), kMass, Q * Eigen::Vector3d(0, 0, -9.81), {});
  sr.frame = s.frame * Q.transpose();  // w_i' = Q w_i
  Settings set;
  set.max_contacts = 3;
  PreviewController c(set), cr(set);
  MeasuredState m = at_rest({0, 0, 0.8}), mr;
  m.com_velocity = {0.05, -0.02, 0.01};
  m.angular_momentum = {0.3, -0.2, 0.1};
  mr.com = Q * m.com, mr.com_velocity = Q * m.com_velocity,
  mr.angular_momentum = Q * m.angular_momentum;
  const PreviewPlan p = plan_ok(c, s, 0.5, m), pr = plan_ok(cr, sr, 0.5, mr);
  ASSERT_EQ(p.num_samples, pr.num_samples);
  for (int k = 0; k < p.num_samples; ++k) {
    for (int j = 0; j < p.contact_count[k]; ++j)
      EXPECT_LT((p.wrench(k, j) - pr.wrench(k, j)).norm(), 1e-5 * (1 + p.wrench(k, j).norm()));
    const PlanPoint a = p.sample(p.times[k]), b = pr.sample(pr.times[k]);
    EXPECT_LT((Q * a.com - b.com).norm(), 1e-7);
    EXPECT_LT((Q * a.angular_momentum - b.angular_momentum).norm(), 1e-5);
  }
}

TEST(PreviewController, PickupRaisesNormalForcesByObjectWeight) {
  const std::vector<stance::Stance> st = standing();
  const double m_obj = 2.0, t_pick = 1.0;
  // Object at CoM height in front: the combined CoM moves forward, not up.
  const Schedule s = make_schedule(testing::timed(st), kMass, {0, 0, -9.81},
                                   {{"box", t_pick, m_obj, {0.05, 0.0, 0.8}}});
  PreviewController c;
  const MeasuredState m = at_rest({0, 0, 0.8});
  const PreviewPlan p = plan_ok(c, s, 0.0, m);
  const int kp = p.sample_index(t_pick);
  ASSERT_NEAR(p.times[kp], t_pick, 1e-9);  // the pickup is a sample boundary
  auto normal_sum = [&](int k) {
    double f = 0;
    for (int j = 0; j < p.contact_count[k]; ++j) f += p.wrench_world[k * p.max_contacts + j](2);
    return f;
  };
  EXPECT_NEAR(normal_sum(kp) - normal_sum(kp - 1), m_obj * 9.81, 0.05);
  EXPECT_NEAR(p.mass[kp], kMass + m_obj, 1e-12);
  EXPECT_NEAR(p.mass[kp - 1], kMass, 1e-12);
  // The model CoM jumps to the robot + object CoM.
  const PlanPoint before = p.sample(t_pick - 1e-9), after = p.sample(t_pick);
  EXPECT_NEAR(after.com.x(), (kMass * before.com.x() + m_obj * 0.05) / (kMass + m_obj), 1e-6);
  EXPECT_LT(testing::max_constraint_violation(s, p), 1e-6);
  expect_dynamics_consistent(s, p, m, kMass, 1e-7, 1e-6);
}

TEST(PreviewController, KnownExternalPushIsCompensatedByContactForces) {
  const std::vector<stance::Stance> st = standing();
  Schedule s = make_schedule(testing::timed(st), kMass, {0, 0, -9.81}, {});
  ExternalWrench push;
  push.begin = 0.6;
  push.end = 1.8;
  push.point = {0.0, 0.0, 1.1};
  push.profile = {{0.0, {25.0, 0.0, -10.0}, {0, 0, 0}}};
  s.external = {push};
  PreviewController c;
  const MeasuredState m = at_rest({0, 0, 0.8});
  const PreviewPlan p = plan_ok(c, s, 0.0, m);
  EXPECT_LT(testing::max_constraint_violation(s, p), 1e-6);
  expect_dynamics_consistent(s, p, m, kMass, 1e-7, 1e-6);
  double max_dev = 0;
  for (int k = 0; k < p.num_samples; ++k) {
    const double mid = 0.5 * (p.times[k] + p.times[k + 1]);
    Eigen::Vector3d F = Eigen::Vector3d::Zero();
    for (int j = 0; j < p.contact_count[k]; ++j)
      F += p.wrench_world[k * p.max_contacts + j].head<3>();
    if (mid > push.begin && mid < push.end) {
      EXPECT_LT(F.x(), 0.0) << "contacts push back against the push";
      EXPECT_NEAR(F.z(), kMass * 9.81 + 10.0, 1.0);  // eq. (3) accounts for the known force
    }
    max_dev = std::max(max_dev, (p.sample(p.times[k]).com - Eigen::Vector3d(0, 0, 0.8)).norm());
  }
  EXPECT_LT(max_dev, 0.03) << "the CoM stays in place under the known push";
}

TEST(PreviewController, CeilingOnlyStanceIsInfeasible) {
  std::vector<stance::Stance> st(1);
  st[0].contacts = {testing::make_contact("left_hand", "ceiling", {0, 0, 2.0},
                                          -Eigen::Vector3d::UnitZ(), 0.05, 0.05, 0.5)};
  st[0].com = {0, 0, 1.2};
  st[0].com_given = true;
  const Schedule s = schedule_of(st);
  for (bool check_stances : {true, false}) {  // caught by the stance check, else by the QP
    Settings set;
    set.check_stances = check_stances;
    PreviewController c(set);
    PreviewPlan p = c.make_plan();
    const ReplanResult r = c.replan(s, 0.0, at_rest({0, 0, 1.2}), p);
    EXPECT_EQ(r.status, Status::Infeasible) << r.reason;
    EXPECT_NE(std::string(r.reason).find(check_stances ? "stance 0" : "QP"), std::string::npos)
        << r.reason;
    EXPECT_FALSE(p.valid) << "a failed replan leaves the plan untouched";
  }
}

TEST(PreviewController, ReferenceFarOutsideTheSupportIsReported) {
  std::vector<stance::Stance> st(2);
  for (auto& x : st) {
    x.contacts = {testing::foot("left_foot", 0, 0.1), testing::foot("right_foot", 0, -0.1)};
    x.com_given = true;
  }
  st[0].com = {0, 0, 0.8};
  st[1].com = {3.0, 0, 0.8};  // 3 m ahead of the feet
  st[1].duration = 1.0;
  const Schedule s = schedule_of(st);
  {
    PreviewController c;
    PreviewPlan p = c.make_plan();
    const ReplanResult r = c.replan(s, 0.0, at_rest({0, 0, 0.8}), p);
    EXPECT_EQ(r.status, Status::Infeasible) << r.reason;
    EXPECT_NE(std::string(r.reason).find("stance 1"), std::string::npos) << r.reason;
  }
  {
    Settings set;
    set.check_stances = false;
    PreviewController c(set);
    PreviewPlan p = c.make_plan();
    const ReplanResult r = c.replan(s, 0.0, at_rest({0, 0, 0.8}), p);
    EXPECT_EQ(r.status, Status::ReferenceUnreachable) << r.reason;
    EXPECT_STRNE(r.reason, "");
  }
}

TEST(PreviewController, RecedingHorizonReplansFromMeasuredState) {
  const Schedule s = schedule_of(testing::walking_stances(6));
  Settings set;
  set.max_contacts = 2;
  set.replan_period = 0.1;
  PreviewController c(set);
  PreviewPlan p = c.make_plan();
  EXPECT_TRUE(c.replan_due(0.0));
  MeasuredState m = at_rest({0, 0, 0.8});
  double t = 0.0;
  int iterations_cold = -1;
  for (int i = 0; i < 30; ++i, t += 0.1) {
    ASSERT_TRUE(c.replan_due(t));
    const ReplanResult r = c.replan(s, t, m, p);
    ASSERT_TRUE(r.ok()) << "t = " << t << ": " << r.reason;
    if (i == 0) iterations_cold = r.qp_iterations;
    EXPECT_FALSE(c.replan_due(t + 0.05));
    if (i % 10 == 5) {  // the warm-started optimum is the cold one (convex QP)
      PreviewController cold(set);
      PreviewPlan pc = cold.make_plan();
      ASSERT_TRUE(cold.replan(s, t, m, pc).ok());
      EXPECT_NEAR(pc.cost, p.cost, 1e-7 * (1 + std::abs(p.cost)));
    }
    EXPECT_LT(testing::max_constraint_violation(s, p), 1e-6);
    const PlanPoint q = p.sample(t + 0.1);  // the plan is tracked perfectly
    m = {q.com, q.com_velocity, q.angular_momentum};
  }
  EXPECT_GT(iterations_cold, 0);
  // The walk progressed along its reference.
  EXPECT_GT(m.com.x(), 0.3);
}
TEST(PreviewController, LadderPlansBetterWithTheClimbingDirectionOffTheAxis) {
  // Section II-B: climbing along gravity, prescribing the vertical force (w3 = up) constrains
  // the climb; w3 along the ladder normal instead prescribes the transversal sway.
  const stance::StanceSequence seq = testing::timed(testing::ladder_stances(1));
  ScheduleOptions gravity_frame, ladder_frame;
  ladder_frame.preferred_axis = Eigen::Vector3d::UnitX();
  // Both under the paper's single constant-speed reference (the comparison is about w3).
  gravity_frame.reference_window = ladder_frame.reference_window = 0.0;
  const Schedule sg = make_schedule(seq, kMass, {0, 0, -9.81}, {}, gravity_frame);
  const Schedule sl = make_schedule(seq, kMass, {0, 0, -9.81}, {}, ladder_frame);
  Settings set;
  set.max_contacts = 4;
  set.horizon = 4.0;
  set.samples = 30;
  // Measured while dropping slightly (a perturbation the climb must absorb).
  MeasuredState m = at_rest(seq.stances[0].com);
  m.com_velocity = {0.0, 0.0, -0.1};
  auto sway_and_climb = [&](const Schedule& s, PreviewPlan& p, ReplanResult& r) {
    PreviewController c(set);
    p = c.make_plan();
    r = c.replan(s, 0.0, m, p);
    double sway = 0.0, climb = 0.0;
    if (!r.ok()) return std::make_pair(sway, climb);
    for (int k = 0; k <= p.num_samples; ++k) {
      Eigen::Vector3d ref, v;
      s.com_reference.at(p.times[k], ref, v);
      const PlanPoint q = p.sample(p.times[k]);
      sway = std::max(sway, std::abs(q.com.x() - ref.x()));
      climb = std::max(climb, std::abs(q.com.z() - ref.z()));
    }
    return std::make_pair(sway, climb);
  };
  PreviewPlan pg, pl;
  ReplanResult rg, rl;
  const auto [sway_g, climb_g] = sway_and_climb(sg, pg, rg);
  const auto [sway_l, climb_l] = sway_and_climb(sl, pl, rl);
  ASSERT_TRUE(rl.ok()) << rl.reason;
  EXPECT_LT(testing::max_constraint_violation(sl, pl), 1e-6);
  expect_dynamics_consistent(sl, pl, m, kMass, 1e-7, 1e-6);
  EXPECT_LT(climb_l, 0.1) << "the climb follows its reference";
  std::printf("ladder: gravity frame %s sway %.4f climb %.4f; ladder frame sway %.4f climb %.4f\n",
              to_string(rg.status), sway_g, climb_g, sway_l, climb_l);
  // The gravity-aligned frame prescribes the climb (eq. 3 along the climbing direction): it
  // cannot trade it against the contacts and tracks it worse (or fails).
  if (rg.ok()) {
    EXPECT_GT(climb_g, 1.5 * climb_l);
  }
  EXPECT_LT(sway_l, 0.01);
}
TEST(PreviewController, OptionalYawWeightReducesTheUncontrolledMomentum) {
  const Schedule s = schedule_of(testing::corniche_stances(2));
  Settings set;
  set.max_contacts = 3;
  const MeasuredState m = at_rest(s.com_reference.points.front());
  auto yaw_drift = [&](double weight) {
    set.weights.yaw_rate = weight;
    PreviewController c(set);
    const PreviewPlan p = plan_ok(c, s, 0.5, m);
    EXPECT_LT(testing::max_constraint_violation(s, p), 1e-6);
    expect_dynamics_consistent(s, p, m, kMass, 1e-7, 1e-6);  // L3 still exact a posteriori
    double worst = 0.0;
    for (int k = 0; k <= p.num_samples; ++k)
      worst = std::max(worst, std::abs(p.angular_momentum[k].z()));
    return worst;
  };
  const double paper = yaw_drift(0.0), weighted = yaw_drift(0.1);
  EXPECT_LT(weighted, 0.5 * paper) << paper << " vs " << weighted;
}
}  // namespace
}  // namespace corniche::preview
