// Closed loop in Bullet on JVRC-1 (../shared/robots/jvrc1): the carry, with the server's settings
// for JVRC-1 (jvrc1_config()). Skipped with a message when the shared folder is absent.
// JVRC1_DEBUG=1 prints the state every 0.1 s; JVRC1_CONTROLLER=file applies a controller file.
#include "tests/closed_loop/jvrc1_common.hpp"

using namespace corniche::closed_loop::jvrc1_test;

// The carry (jvrc1_carry.yaml: Mistral's box and course, the pedestal's front face set back
// 0.08 m, see generate_jvrc1_carry.py). Disabled: it falls at 10.9 s at 83b1bc9 (right hip yaw
// link pressed by the pedestal, 1148 N), 14.7 s at 2e69fc9 + a542ef5 (the box pressing the
// pelvis, 1099 N; the server the same, 13.1 s with eq18_1khz.yaml). Measured (13 Dec,
// JVRC1_DEBUG and the postures' static torques, posture.hpp's static_torques):
// - The carried single-support postures asked more of the support knee than JVRC-1's 100 N·m:
//   crouched (knee 1.2 rad) to bring the shoulders down to the box (no wrist pitch: the forearm
//   is horizontal at the box's height), their static torques reached 1.0-1.2 τ_max, and from
//   the weight shift on the knee sat at 100 N·m, the CoM sank (the preview restarting from it)
//   and the robot fell at 6.8-11 s. The posture generator now holds static torques within 0.85
//   τ_max, with the box's weight on the hands (PostureContact::load).
// - In those postures the free leg went 0.54 m forward and 0.22 m up (a counterweight), and the
//   released foot was dragged along the floor towards it (37-224 N touch-downs before its
//   swing): a released foot is now placed 0.05 m over its last contact (controller.cpp).
// - After those two: the support knee still reaches 100 N·m in the later single supports (the
//   dynamic load over the 0.85 static share) and the CoM sinks 0.80 -> 0.65 m. Also: with weights
//   com_z 200 (paper 20) the CoM height holds through the first carried single support (it sank
//   0.85 -> 0.80 m at 20) but the box then presses the pelvis at 8.0 s; lift_height 0.15 / 0.2
//   (default 0.1) give single-support static torques 0.72 / 0.64 τ_max, but with 0.2 the box
//   presses the pelvis at 5.1 s (with 0.3 the left elbow); the palms touch the box with the thumb
//   (it stands 1 cm proud of the palm face: CoP 0.078 m along a ±0.04 m palm), most of the friction
//   violations.
TEST(ClosedLoopJvrc1Carry, DISABLED_Carry) {
  SKIP_WITHOUT_JVRC();
  expect_accepted(run_scene(jvrc1_scene("jvrc1_carry.yaml"), 120.0));
}
