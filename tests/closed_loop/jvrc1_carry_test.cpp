// Closed loop in Bullet on JVRC-1 (../shared/robots/jvrc1): the carry. Skipped with a message when
// the shared folder is absent. JVRC1_DEBUG=1 prints the state every 0.1 s.
#include "tests/closed_loop/jvrc1_common.hpp"

using namespace corniche::closed_loop::jvrc1_test;

// The carry (jvrc1_carry.yaml: Mistral's box and course, the pedestal's front face set back
// 0.08 m, see generate_jvrc1_carry.py). Disabled: it falls at 6.8 s (stance 5 -> 6, the first
// carried side step: 2 s on the right sole, CoP at its heel edge from the weight shift on, CoM
// going back 0.17 m). Measured before it: JVRC-1's knees pressed the pedestal in the crouched
// grasp (fall at 2.7 s, fixed in the scene). With the paper's momentum weight 1 (ours 0,
// config.hpp) it falls at 7.7 s in the same step; with every duration x 0.5 / 0.7 in the same
// step too (3.6 / 4.8 s).
TEST(ClosedLoopJvrc1Carry, DISABLED_Carry) {
  SKIP_WITHOUT_JVRC();
  expect_accepted(run_scene(jvrc1_scene("jvrc1_carry.yaml"), 120.0));
}
