// A replan never allocates once the controller and the plan are sized: malloc is interposed in
// this binary and counted while replan runs (receding horizon, pickup, push, failures).
#include <gtest/gtest.h>

#include <cmath>

#include "control/preview/controller.hpp"
#include "tests/control/preview/scenarios.hpp"
#include "tests/support/allocation_counter.hpp"

namespace corniche::preview {
namespace {

TEST(PreviewNoAllocation, ReplanNeverAllocates) {
  ASSERT_TRUE(test::allocation_counting_works());

  Schedule s = make_schedule(testing::timed(testing::walking_stances(6)), testing::kMass,
                             {0, 0, -9.81}, {{"box", 1.0, 2.0, {0.4, 0.0, 0.9}}});
  ExternalWrench push;
  push.begin = 0.5, push.end = 2.5, push.point = {0, 0, 1};
  push.profile = {{0.5, {10, 0, 0}, {0, 0, 0}}, {2.5, {-10, 5, 0}, {0, 0, 1}}};
  s.external = {push};
  Settings set;
  set.max_contacts = 2;
  PreviewController c(set);
  PreviewPlan plan = c.make_plan();
  MeasuredState m;
  m.com = s.com_reference.points.front();
  int ok = 0;
  for (double t = 0.0; t < 4.0; t += 0.1) {
    ReplanResult r;
    EXPECT_EQ(test::allocations_during([&] { r = c.replan(s, t, m, plan); }), 0) << "t = " << t;
    ok += r.ok();
    const PlanPoint q = plan.sample(t + 0.1);
    m = {q.com, q.com_velocity, q.angular_momentum};
  }
  EXPECT_GT(ok, 30);
  // A failing replan does not allocate either.
  MeasuredState bad = m;
  bad.com.x() = std::nan("");
  ReplanResult r;
  EXPECT_EQ(test::allocations_during([&] { r = c.replan(s, 0.0, bad, plan); }), 0);
  EXPECT_EQ(r.status, Status::InvalidInput);
}

// The structured and the dense solve paths at the sizes the closed loop and the benchmark use:
// 20 samples with the default 4 slots (2 padded while walking) and 40 samples x 4 contacts
// (structured path only there: the dense reference path's Cholesky of a 960 x 960 H lets
// Eigen's product blocking reach the heap).
TEST(PreviewNoAllocation, BothSolvePathsAtLargeSizesNeverAllocate) {
  ASSERT_TRUE(test::allocation_counting_works());
  struct Config {
    std::vector<stance::Stance> stances;
    int samples;
  };
  const Config configs[] = {{testing::walking_stances(6), 20},
                            {testing::four_contact_stances(), 40}};
  for (const Config& cfg : configs) {
    const Schedule s =
        make_schedule(testing::timed(cfg.stances), testing::kMass, {0, 0, -9.81}, {});
    for (const bool structured : {true, false}) {
      if (!structured && cfg.samples > 20) continue;
      Settings set;
      set.samples = cfg.samples;
      set.max_contacts = 4;
      set.structured_qp = structured;
      PreviewController c(set);
      PreviewPlan plan = c.make_plan();
      MeasuredState m;
      m.com = s.com_reference.points.front();
      int ok = 0, replans = 0;
      for (double t = 0.0; t < 1.0; t += 0.1, ++replans) {
        ReplanResult r;
        EXPECT_EQ(test::allocations_during([&] { r = c.replan(s, t, m, plan); }), 0)
            << "K " << cfg.samples << " structured " << structured << " t = " << t;
        ok += r.ok();
        const PlanPoint q = plan.sample(t + 0.1);
        m = {q.com, q.com_velocity, q.angular_momentum};
      }
      EXPECT_EQ(ok, replans);
    }
  }
}

}  // namespace
}  // namespace corniche::preview
