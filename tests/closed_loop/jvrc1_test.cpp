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

// The corniche (jvrc1_corniche.yaml, plank top at 1.0 m). Disabled; measured with JVRC1_DEBUG on
// the tree of 13 Dec 12:10-12:55 (server run: falls at 13.1 s, com_rms 5.8 mm, friction 1.0 %):
// (1) cl::run stops at 5.79 s, first palm swing (stance 10->11): "unplanned contact: right_hand
// pressed by plank". While the left hand rises (5.1-5.9 s) the QP twists the chest WAIST_Y
// 0 -> 0.75 rad (limit 0.785) and leans WAIST_P to -0.48 (limit -0.52; the target posture has
// 0.30 / -0.19); the right wrist sweeps from y -0.27 to +0.24 and that hand presses up under the
// plank's inner edge (41-183 N); the left hand grazes the plank's near end (x 0.80) while rising
// at x 0.73-0.76; the left sole's CoP sits on its heel edge with the right sole at 25 N. Not the
// palm yaw (--palm-yaw -45 / -90: same touch at 5.70 / 6.03 s), the hand speed (hand_move_s 4:
// 6.04 s) or the plank distance (palm_y 0.32: 5.75 s); posture weight 1 or 2, com_z 200,
// momentum 1 or WAIST_Y locked fall earlier. Swing tracking at target kp 100 / kd 20 (instead
// of 400 / 40) lands the palm with no unplanned touch (QP infeasible at 10.2 s, stance 16): the
// target tracking's stiffness drives the twist. (2) Over the palm-held shuffle the preview's CoM
// z follows the measured one (1-3 mm apart at every sample) from 0.88 down to 0.70 m while the
// stances' CoMs are 0.855-0.906: the preferred axis restarts from the measured CoM at every
// replan at the constant speed to the *last* stance (control/preview/controller.cpp r3_final),
// so nothing restores the height. The whole-body tracking the target stance's CoM z instead
// (a scratch patch of controller.cpp) holds 0.87 m through the shuffle (0.866 against 0.797 at
// 8.5 s) but falls at the next palm placement (stance 16->17, 10 s). With the working tree of
// 13:00 (momentum_xy 1, base_orientation 2) the arms swing up in the approach walk and the left
// hand pressed the plank's end (3.39 s): the plank now starts at x 0.88 (generate_jvrc1.py), and
// the run falls in the first palm swing (6.3 s, chest on the floor); with target kp 100 / kd 20
// it reaches 12.8 s (stance 21, QP infeasible; 13.4 s, stance 16, with hand_move_s 4).
TEST(ClosedLoopJvrc1, DISABLED_Corniche) {
  SKIP_WITHOUT_JVRC();
  expect_accepted(run_scene(jvrc1_scene("jvrc1_corniche.yaml"), 200.0));
}
