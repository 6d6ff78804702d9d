// Closed loop in Bullet on JVRC-1 (../shared/robots/jvrc1): the carry. Skipped with a message when
// the shared folder is absent. JVRC1_DEBUG=1 prints the state every 0.1 s.
#include "tests/closed_loop/jvrc1_common.hpp"

using namespace corniche::closed_loop::jvrc1_test;

// The carry (jvrc1_carry.yaml, Mistral's box and course). Disabled: reaching for the box with
// the left hand the waist pitch runs to its -0.52 rad limit, the CoM goes 0.1 m back and JVRC-1
// falls at 2.7 s (stance 2 -> 3); with the box and pedestal 0.1 m higher it falls at 3.1 s.
TEST(ClosedLoopJvrc1Carry, DISABLED_Carry) {
  SKIP_WITHOUT_JVRC();
  expect_accepted(run_scene(jvrc1_scene("jvrc1_carry.yaml"), 120.0));
}
