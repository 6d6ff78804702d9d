// The preview QP solved by control/qp agrees with IPOPT (an interior-point reference) on the
// walking, corniche and four-contact problems.
#include <gtest/gtest.h>

#include "control/preview/controller.hpp"
#include "control/qp/reference/ipopt_reference.hpp"
#include "tests/control/preview/scenarios.hpp"

namespace corniche::preview {
namespace {

TEST(PreviewIpopt, SameOptimumAsIpopt) {
  using namespace testing;
  struct Case {
    std::vector<stance::Stance> stances;
    int contacts;
  };
  const Case cases[] = {
      {walking_stances(4), 2}, {corniche_stances(2), 3}, {four_contact_stances(), 4}};
  qp::reference::IpoptQp ipopt(1e-10);
  for (const Case& c : cases) {
    const Schedule s = make_schedule(timed(c.stances), kMass, {0, 0, -9.81}, {});
    Settings set;
    set.max_contacts = c.contacts;
    PreviewController ctl(set);
    PreviewPlan plan = ctl.make_plan();
    MeasuredState m;
    m.com = s.com_reference.points.front();
    for (double t : {0.0, 1.1}) {
      const ReplanResult r = ctl.replan(s, t, m, plan);
      ASSERT_TRUE(r.ok()) << r.reason;
      const qp::Problem& p = ctl.last_problem();
      const qp::reference::IpoptResult ref = ipopt.solve(p);
      ASSERT_TRUE(ref.optimal) << "IPOPT status " << ref.status;
      // Objective of eq. (8) (without γ) equal to the reference's within its tolerance.
      const double scale = 1.0 + std::abs(ref.objective);
      EXPECT_NEAR(plan.cost, ref.objective, 1e-6 * scale) << c.contacts << " contacts, t = " << t;
    }
  }
}

}  // namespace
}  // namespace corniche::preview
