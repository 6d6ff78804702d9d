// Closed loop in Bullet on JVRC-1 (../shared/robots/jvrc1): the carry, with the server's settings
// for JVRC-1 (jvrc1_config()). Skipped with a message when the shared folder is absent.
// JVRC1_DEBUG=1 prints the state every 0.1 s; JVRC1_CONTROLLER=file applies a controller file;
// JVRC1_ROBOT=file.yaml runs another robot description (a variant of jvrc1.yaml).
#include "tests/closed_loop/jvrc1_common.hpp"

using namespace corniche::closed_loop::jvrc1_test;

// The carry (jvrc1_carry.yaml: Mistral's course; the box 0.18 m deep with its centre at z 0.925,
// the palms 0.05 m from its back face, the pedestal 0.2 m wide with its front face set back
// 0.08 m: see generate_jvrc1_carry.py, which has the measurements behind each), with the
// scene's controller file data/jvrc1_carry_controller.yaml over jvrc1_config(): replan's
// bounded start and a 1 s reference window (ReplanSettings::reference_window, 7bb72a0).
// Server (corniche-server --robot tests/control/model/data/jvrc1.yaml
// --scene tests/closed_loop/data/jvrc1_carry.yaml --controller
// tests/closed_loop/data/jvrc1_carry_controller.yaml): 45.801 s, CoM RMS 17.9 mm, friction
// 0.009 %; with eq18_1khz's two keys too (data/jvrc1_carry_eq18.yaml) 18.4 mm, 0.005 %. The CoM
// RMS is close to the 2 cm: with the bounded start the plan no longer re-anchors on the
// robot every 0.1 s, and the robot climbs the stair 3-5 cm under the plan (replan, config.hpp).
// JVRC1_ROBOT / JVRC1_CONTROLLER / JVRC1_SCENE run variants (jvrc1_common.hpp;
// JVRC1_CONTROLLER applies before the scene's file).
// Measured 13 Dec 21:00-22:05 (clean worktrees of 199cabf, then of 4ff7ed4: the palm frames on
// the thumb's face since e29f3ea, ControllerConfig::replan since 1d7a95d; jvrc1.yaml's pins;
// traces CL_DEBUG=1 CL_DEBUG2=1, run_scene.hpp):
// - 199cabf's palm frames: 5.5 s (the box presses L_ELBOW_P_S, 47 N; 10.5 s on 915389a). Thumb
//   palms (4ff7ed4): 25.1 s, CoM RMS 1.4 mm, friction 62/80469 = 0.08 %; eq18_1khz.yaml 25.1 s.
// - 25.1 s, the stair: the right foot steps onto the 0.1 m stair (stance 22, knee 1.04 rad in
//   its posture, then 1.10-1.25 in the run) and takes the weight in the release 22->23 at its
//   knee's 100 N·m; the preview replans from the measured CoM, so the plan sinks with it (plan
//   z 0.934 -> 0.902 m while stance 23 is at 0.947) and the knee folds in the next swing. Not
//   the stance postures: their static torques are within 0.85 tau_max (stance 23: 85 N·m at
//   0.96 rad), and with PostureSettings::torque_ratio 0.6-0.75 instead of 0.85 (stance 23's
//   knee 0.84-0.87 rad) it falls at the same 25.0-25.1 s.
// - replan's bounded start (controller `replan:` com_horizontal 0.002,
//   com_axis 0.05, velocity_horizontal 0.02, velocity_axis 0.25, angular_momentum 2): the plan
//   no longer sinks; 27.5 s at 200 Hz (the box hits R_ELBOW_P_S), 38.8 s with eq18_1khz.yaml
//   (the box hits the pelvis on the slope). At 27.5 s the single support on the stair (stance
//   25) starts with the sole's CoP on its heel edge and L_KNEE at 100 N·m (0.87 rad; its
//   posture 0.66 rad, 54 N·m): at each stance time the plan's CoM is 1.7-2.5 cm short of the
//   stance's in x on the flat, 4.1 and 7.6 cm on the climb (stances 23, 25). The slope's single
//   supports fail the same way (heel CoP, knee at 100 N·m).
// - It COMPLETES with that bounded start and the preview's reference window at 1 s
//   (preview::ScheduleOptions::reference_window, 3 s; measured with a local edit of
//   schedule.cpp, then with the config field of 7bb72a0, same figures): gtest 45.80 s, CoM RMS
//   17.9 mm, friction 16/150565 (eq18_1khz 18.4 mm, 24/150535); server 45.801 s, 17.9 mm,
//   0.009 %, and with eq18_1khz.yaml 18.4 mm, 0.005 %; the same on 199cabf + the thumb palms.
//   Window 1.5 s: 38.4 s; window 1 s with the measured start: 10.1 s (R_HIP_Y_S on the pedestal).
//   The 3 s window averages the arc speed over ±1.5 s, so where the carried steps onto the stair
//   speed up the reference runs behind the stance CoMs (replan). Window 1 s is no global default:
//   Mistral's corniche falls at 8.1 s with it (carry, JVRC-1 flat complete).
// - A 0.05 / 0.07 m stair (scene variants, not committed): 38.4 / 26.2 s at the defaults, 39.8 /
//   39.7 s with the bounded replan (the slope). JVRC-1's knee, 100 N·m for 64 kg with the box,
//   limits the climb; Mistral's course is kept.
// - The paper's defaults (no pins: posture 2, momentum_xy 1, posture_on_contact_limbs false,
//   momentum_from_plan false): 6.7 s (the box presses L_ELBOW_P_S; with the bounded replan
//   5.9 s, and the 1 s window too 5.95 s; momentum_xy 0.3 6.3 s). The left arm is free of the
//   posture during its reach swing (a contact target): L_SHOULDER_Y on its limit (1.56) by 1.0 s,
//   L_ELBOW_P -0.52 -> -0.01 by 2.0 s; the legs, free as contact limbs, straighten their knees to
//   0.01-0.10 rad by 1.5 s (the stance postures have 0.7-1.1). Posture 2 with the other pins and
//   the bounded replan: 7.8 s (R_HIP_Y_S on the pedestal).
TEST(ClosedLoopJvrc1Carry, Carry) {
  SKIP_WITHOUT_JVRC();
  const cw::ControllerConfig config = cw::load_controller_config(
      CORNICHE_SOURCE_DIR "/tests/closed_loop/data/jvrc1_carry_controller.yaml", jvrc1_config());
  expect_accepted(run_scene(jvrc1_scene("jvrc1_carry.yaml"), 120.0, config));
}
