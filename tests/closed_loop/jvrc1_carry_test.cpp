// Closed loop in Bullet on JVRC-1 (../shared/robots/jvrc1): the carry. Skipped with a message when
// the shared folder is absent. JVRC1_DEBUG=1 prints the state every 0.1 s; JVRC1_CONTROLLER=file
// applies a controller file over the robot's settings (what the server's --controller does).
#include <cstdlib>

#include "control/wholebody/config_file.hpp"
#include "tests/closed_loop/jvrc1_common.hpp"

using namespace corniche::closed_loop::jvrc1_test;

namespace {

/// The settings the server uses for JVRC-1: defaults < the robot's `controller:` section <
/// JVRC1_CONTROLLER's file.
cw::ControllerConfig carry_config() {
  cw::ControllerConfig c =
      cw::load_controller_section(CORNICHE_SOURCE_DIR "/tests/control/model/data/jvrc1.yaml",
                                  "controller", cw::ControllerConfig{})
          .value_or(cw::ControllerConfig{});
  if (const char* f = std::getenv("JVRC1_CONTROLLER")) c = cw::load_controller_config(f, c);
  return c;
}

}  // namespace

// The carry (jvrc1_carry.yaml: Mistral's box and course, the pedestal's front face set back
// 0.08 m, see generate_jvrc1_carry.py). Disabled: it falls at 14.7 s. Measured (13 Dec,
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
// - Now: 14.7 s, the box pressing the pelvis (base_link, 1099 N). Also measured: with weights
//   com_z 200 (paper 20) the CoM height holds through the first carried single support (it sank
//   0.85 -> 0.80 m at 20) but the box then presses the pelvis at 8.0 s; lift_height 0.2 / 0.3
//   (default 0.1) give static torques 0.57 / 0.72 τ_max but the box or the left elbow is pressed
//   at 5.1 s; the palms touch the box with the thumb (it stands 1 cm proud of the palm face: CoP
//   0.078 m along a ±0.04 m palm), most of the friction violations.
TEST(ClosedLoopJvrc1Carry, DISABLED_Carry) {
  SKIP_WITHOUT_JVRC();
  const auto s = jvrc1_scene("jvrc1_carry.yaml");
  if (std::getenv("JVRC1_DEBUG") != nullptr) trace(s, 120.0);
  const auto r = cl::run(jvrc1(), s, carry_config(), 120.0);
  std::printf("%s: completed %d t %.2f s com rms %.4f max %.4f friction %ld/%ld min base %.3f %s\n",
              s.name.c_str(), r.completed, r.sim_time, r.com_rms, r.com_max, r.friction_violations,
              r.contact_samples, r.min_base_height, r.failure.c_str());
  expect_accepted(r);
}
