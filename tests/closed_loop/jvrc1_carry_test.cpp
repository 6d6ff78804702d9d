// Closed loop in Bullet on JVRC-1 (../shared/robots/jvrc1): the carry, with the server's settings
// for JVRC-1 (jvrc1_config()). Skipped with a message when the shared folder is absent.
// JVRC1_DEBUG=1 prints the state every 0.1 s; JVRC1_CONTROLLER=file applies a controller file;
// JVRC1_ROBOT=file.yaml runs another robot description (a variant of jvrc1.yaml; no trace).
#include <cstdlib>

#include "tests/closed_loop/jvrc1_common.hpp"

using namespace corniche::closed_loop::jvrc1_test;

// The carry (jvrc1_carry.yaml: Mistral's course; the box 0.18 m deep with its centre at z 0.925,
// the palms 0.05 m from its back face, the pedestal 0.2 m wide with its front face set back
// 0.08 m: see generate_jvrc1_carry.py, which has the measurements behind each). Disabled
// (measured 13 Dec 18:20 on a clean worktree of e8adfe5 + this scene, defaults):
// - e8adfe5's scene (0.3 m box at z 0.825): falls at 7.0 s (the right knee pressed into the
//   pedestal after the CoM sank in the first carried single support, the knee from 0.5 to 1.5
//   rad); the box pitched 0.6 rad in the lift (its centre 6 cm ahead of the thumbs, the only part
//   of JVRC-1's hand that touches it).
// - This scene: the box stays level through the lift, the carried postures are near standing
//   (CoM 0.885 m, knees 0.6-0.7 rad); from the first single support (6.4 s) each thumb touches
//   the box at one point (nothing resists its turning about the line between them) and the CoM
//   sinks 0.90 -> 0.64 m: base under 0.4 m at 10.5 s, friction violations 2.5 %.
// - With the palm frames on the thumb's face (tests/control/model/data/jvrc1.yaml; asked of its
//   owner in requests.md; run with JVRC1_ROBOT=that variant): 21.0 s, friction violations
//   0.004 %, the CoM sinking in a single support on the floor of the course (base under 0.4 m);
//   with weights.momentum_xy 0.3: 26.1 s (the box presses the pelvis); com_z 200: 14.0 s and
//   eq18_1khz.yaml: 13.7 s (the left forearm pressed by the box).
// - The sinking: the preview replans from the measured CoM and its velocity every 0.1 s; in a
//   carried single support the measured CoM falls ~3 mm below the plan per replan at com_z 20,
//   the next plan continues that velocity, and the support knee bends to its 100 N·m (the
//   ratchet JVRC-1 flat shows with the momentum task at weight 1: L̇x taken through the vertical
//   force in single support).
TEST(ClosedLoopJvrc1Carry, DISABLED_Carry) {
  SKIP_WITHOUT_JVRC();
  const auto s = jvrc1_scene("jvrc1_carry.yaml");
  if (const char* f = std::getenv("JVRC1_ROBOT")) {
    const auto robot = cm::loadRobotDescription(f);
    const auto r = cl::run(robot, s, jvrc1_config(), 120.0);
    std::printf("%s (%s): completed %d t %.2f s com rms %.4f friction %ld/%ld %s\n", s.name.c_str(),
                f, r.completed, r.sim_time, r.com_rms, r.friction_violations, r.contact_samples,
                r.failure.c_str());
    expect_accepted(r);
    return;
  }
  expect_accepted(run_scene(s, 120.0));
}
