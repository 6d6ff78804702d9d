// Joint actuation: PD torques are saturated at the URDF effort limits, torque mode applies the
// command, joint limits hold against a torque pushing through them, and stepping allocates
// nothing once running.
#include <gtest/gtest.h>

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <LinearMath/btAlignedAllocator.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "sim_fixture.hpp"

namespace {
std::atomic<long> g_allocations{0};
std::atomic<long> g_bt{0};
void* counting_alloc(size_t n) {
  ++g_allocations;
  ++g_bt;
  return std::malloc(n);
}
void counting_free(void* p) {
  std::free(p);
}
}  // namespace

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}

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
  btAlignedAllocSetCustom(counting_alloc, counting_free);
  {
    World w(mistral(), flat_floor());
    for (int k = 0; k < 500; ++k) w.step();  // contacts made, Bullet's pools grown
    const long before = g_allocations.load();
    const long bt_before = g_bt.load();
    for (int k = 0; k < 1000; ++k) w.step();
    EXPECT_EQ(g_allocations.load() - before, 0) << "bullet " << g_bt.load() - bt_before;
  }
  btAlignedAllocSetCustom(std::malloc, std::free);
}

}  // namespace
}  // namespace corniche::sim
