// Joint actuation: PD torques are saturated at the URDF effort limits, torque mode applies the
// command, joint limits hold against a torque pushing through them, and stepping allocates
// nothing once running.
#include <gtest/gtest.h>

#include "sim_fixture.hpp"
#include "tests/support/allocation_counter.hpp"

namespace corniche::sim {
namespace {

using testing::flat_floor;
using testing::mistral;

TEST(SimActuation, PdTorqueSaturatesAtTheEffortLimit) {
  World w(mistral(), flat_floor());
  const model::Model& m = mistral().model;
  const int elbow = m.jointId("l_elbow");
  Eigen::VectorXd q_ref = w.initial_q().tail(m.nj), v_ref = Eigen::VectorXd::Zero(m.nj);
  q_ref[elbow] -= 2.0;  // kp * 2 rad is far above the limit
  w.set_position_targets(q_ref, v_ref);
  w.step();
  EXPECT_DOUBLE_EQ(std::abs(w.applied_torques()[elbow]), m.tau_max[elbow]);
  EXPECT_LT(w.applied_torques()[elbow], 0.0);
  // an unsaturated joint gets exactly kp e + kd (0 - v) from the state before the step
  EXPECT_LT(std::abs(w.applied_torques()[m.jointId("r_elbow")]), m.tau_max[elbow]);
}

TEST(SimActuation, TorqueModeDrivesAJointToItsLimitAndTheLimitHolds) {
  World w(mistral(), flat_floor());
  const model::Model& m = mistral().model;
  const int yaw = m.jointId("l_shoulder_yaw");
  w.set_mode(JointMode::Torque);
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(m.nj);
  tau[yaw] = 20.0;  // pushes towards the upper limit
  w.set_torques(tau);
  for (int k = 0; k < 1500; ++k) w.step();
  EXPECT_NEAR(w.applied_torques()[yaw], 20.0, 1e-12);
  EXPECT_NEAR(w.q()[7 + yaw], m.q_upper[yaw], 0.02);
  EXPECT_LT(w.q()[7 + yaw], m.q_upper[yaw] + 0.02);
}

TEST(SimActuation, SteppingDoesNotAllocate) {
  // Bullet's aligned allocator and operator new both end in malloc, which the counter sees.
  ASSERT_TRUE(corniche::test::allocation_counting_works());
  World w(mistral(), flat_floor());
  for (int k = 0; k < 500; ++k) w.step();  // contacts made, Bullet's pools grown
  EXPECT_EQ(corniche::test::allocations_during([&] {
              for (int k = 0; k < 1000; ++k) w.step();
            }),
            0);
}

}  // namespace
}  // namespace corniche::sim
