// Closed loop in Bullet on JVRC-1 (../shared/robots/jvrc1): the flat walk and the corniche. Skipped
// with a message when the shared folder is absent. JVRC1_DEBUG=1 prints the state every 0.1 s.
#include "tests/closed_loop/jvrc1_common.hpp"

using namespace corniche::closed_loop::jvrc1_test;

// 2 m in 0.2 m steps (20 steps, 11.5 s simulated; ~2-5 s wall, as Mistral's flat walk). Needs
// the exact mesh hulls of server/sim/shapes.cpp (b669419): with the sampled hull it fell at 3.3 s.
TEST(ClosedLoopJvrc1, FlatWalk) {
  SKIP_WITHOUT_JVRC();
  expect_accepted(run_scene(jvrc1_scene("jvrc1_flat.yaml"), 60.0));
}

// The corniche (jvrc1_corniche.yaml, plank top at 1.0 m). Disabled: in a HEAD snapshot with the
// exact foot hulls the first palm lands on the plank, but over the ridge shuffle the CoM sinks
// from the stances' 0.88 m to 0.73 m (CoM z is tracked at weight 20 while the palm holds) and
// JVRC-1 falls at 12.8 s (stance 20 of 117, friction 7 %). With 0.6 s on every transition it
// sinks the same way (13.6 s).
TEST(ClosedLoopJvrc1, DISABLED_Corniche) {
  SKIP_WITHOUT_JVRC();
  expect_accepted(run_scene(jvrc1_scene("jvrc1_corniche.yaml"), 200.0));
}
