// The structured preview solve (Riccati factor of the condensed Hessian + solve_factored, the
// default) against the reference path (H formed by condense, dense Cholesky in the solver) and
// IPOPT on that independently formed H: same Hessian, same optimum, same plan, over receding-
// horizon replans of walking (padded slots), the corniche, carrying (mass change), four
// contacts, and with the optional yaw weight (non-diagonal control weight).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "control/preview/controller.hpp"
#include "control/qp/reference/ipopt_reference.hpp"
#include "tests/control/preview/scenarios.hpp"

namespace corniche::preview {
namespace {

struct Case {
  const char* name;
  std::vector<stance::Stance> stances;
  int contacts;
  bool pickup;
  double yaw;
};

TEST(PreviewStructured, SameHessianOptimumAndPlanAsTheDensePath) {
  using namespace testing;
  const Case cases[] = {{"walking, 4 slots", walking_stances(4), 4, false, 0.0},
                        {"corniche", corniche_stances(2), 3, false, 0.0},
                        {"carrying", walking_stances(4), 2, true, 0.0},
                        {"four contacts", four_contact_stances(), 4, false, 0.0},
                        {"corniche, yaw weight", corniche_stances(2), 3, false, 1e-2}};
  qp::reference::IpoptQp ipopt(1e-10);
  for (const Case& c : cases) {
    std::vector<stance::Pickup> pickups;
    if (c.pickup) pickups.push_back({"box", 1.05, 2.0, {0.5, 0.0, 0.9}});
    const Schedule s = make_schedule(timed(c.stances), kMass, {0, 0, -9.81}, pickups);
    Settings set;
    set.max_contacts = c.contacts;
    set.weights.yaw_rate = c.yaw;
    Settings dense_set = set;
    dense_set.structured_qp = false;
    PreviewController structured(set), dense(dense_set);
    PreviewPlan ps = structured.make_plan(), pd = dense.make_plan();
    MeasuredState m;
    m.com = s.com_reference.points.front();
    int compared = 0;
    for (double t = 0.0; t < s.final_time; t += 0.3) {
      const ReplanResult rs = structured.replan(s, t, m, ps);
      const ReplanResult rd = dense.replan(s, t, m, pd);
      ASSERT_TRUE(rd.ok()) << c.name << " t " << t << ": " << rd.reason;
      ASSERT_TRUE(rs.ok()) << c.name << " t " << t << ": " << rs.reason;
      const qp::Problem& qs = structured.last_problem();  // H = F Fᵀ from the Riccati factor
      const qp::Problem& qd = dense.last_problem();       // H formed by condense
      const double hmax = qd.H.cwiseAbs().maxCoeff();
      const Eigen::MatrixXd Hd = qd.H.selfadjointView<Eigen::Lower>();
      // the structured path packs the active slots first: compare slot block by slot block
      const int K = set.samples, S = set.max_contacts;
      double h_err = 0.0, g_err = 0.0;
      for (int i = 0; i < K * S; ++i) {
        const int ci = structured.wrench_column(i / S, i % S);
        ASSERT_EQ(dense.wrench_column(i / S, i % S), 6 * i);
        g_err =
            std::max(g_err, (qs.g.segment<6>(ci) - qd.g.segment<6>(6 * i)).cwiseAbs().maxCoeff());
        for (int j = 0; j < K * S; ++j) {
          const int cj = structured.wrench_column(j / S, j % S);
          h_err = std::max(
              h_err,
              (qs.H.block<6, 6>(ci, cj) - Hd.block<6, 6>(6 * i, 6 * j)).cwiseAbs().maxCoeff());
        }
      }
      EXPECT_LE(h_err, 1e-10 * hmax) << c.name << " t " << t;
      EXPECT_LE(g_err, 1e-12 * (1.0 + qd.g.lpNorm<Eigen::Infinity>()));
      const double scale = 1.0 + std::abs(pd.cost);
      EXPECT_NEAR(ps.cost, pd.cost, 1e-8 * scale) << c.name << " t " << t;
      // the planned wrenches and CoM agree (the problem is ill-conditioned: compare at the
      // scale of the weight, m g)
      for (int i = 0; i < static_cast<int>(ps.wrench_world.size()); ++i)
        EXPECT_LE((ps.wrench_world[i] - pd.wrench_world[i]).lpNorm<Eigen::Infinity>(),
                  1e-4 * kMass * 9.81)
            << c.name << " t " << t << " slot " << i;
      for (int k = 0; k <= ps.num_samples; ++k)
        EXPECT_LE((ps.com[k] - pd.com[k]).norm(), 1e-6) << c.name << " t " << t << " k " << k;
      // IPOPT on the H formed independently of the factor
      if (compared++ < 2) {
        const qp::reference::IpoptResult ref = ipopt.solve(qd);
        ASSERT_TRUE(ref.optimal) << "IPOPT status " << ref.status;
        EXPECT_NEAR(ps.cost, ref.objective, 1e-6 * (1.0 + std::abs(ref.objective))) << c.name;
      }
      // receding horizon: the next replan starts from this plan's state a little later
      const PlanPoint q = ps.sample(t + 0.3);
      m.com = q.com;
      m.com_velocity = q.com_velocity;
      m.angular_momentum = q.angular_momentum;
    }
    EXPECT_GT(compared, 3) << c.name;
  }
}

}  // namespace
}  // namespace corniche::preview
