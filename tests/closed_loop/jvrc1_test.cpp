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

// The corniche (jvrc1_corniche.yaml, plank top at 1.0 m). Disabled. Measured with JVRC1_DEBUG
// (HEAD of 13 Dec 15:00, load ~10, run of cl::run: falls at 6.3 s, chest on the floor):
// (1) CAUSE of the first palm swing's chest twist (stance 10->11): the eq. (16) swing of a link
// never in contact before starts where it was in posture 0 (stance::build_sequence swing_start
// -> initial_surface_positions), before the 0.7 m walk: its waypoint is (0.169, 0.314, 0.903)
// for the target (0.95, 0.38, 1.0) while the wrist is at x 0.75 at 5.0 s, and the machine's
// SwingTrajectory::replan keeps that waypoint, so the palm target runs 0.6 m backwards (wrist
// x 0.75 -> -0.07 in 0.6 s, WAIST_Y to 0.75 rad, the right hand sweeping under the plank); at
// target kp 100 / kd 20 it merely tracks that path less. With the swing rebuilt from the
// palm's actual position (eq. (16), a scratch patch of stance_machine.cpp, asked for in
// coord/requests.md) the palm goes straight to the plank: with the plank from x 0.92 the run
// reaches 7.7 s, the palm landing on its edge (wrist link 24-70 N on the plank, palm surface
// 1-11 N) with both soles' CoP on the heel edge, then falls back. With the plank from 0.88 the
// left hand, carried forward at z 0.97-1.0 in the approach walk (WAIST_P -0.28, the arms
// swinging up with the momentum task), presses the plank's end at 3.5 s (44-87 N).
// (2) Over the palm-held shuffle (reached at target kp 100 / kd 20) the CoM sank 0.88 -> 0.70 m:
// the preferred-axis reference headed for the last stance ~70 s away, i.e. restarted from the
// measured height at every replan. preview::Settings::axis_goal = Window (the default since
// 13 Dec: the CoM reference path at the window's end, tests/control/preview/axis_goal_test.cpp)
// is the preview's fix. On a HEAD copy with (a) the swing rebuilt from the actual position,
// (b) stance_machine's kAboveDepth 0.12 -> 0 (the palm starts only 0.03-0.07 m under the plank's
// top, so eq. (16)'s ~3 cm lift dragged the hand onto the plank 0.15-0.2 m short: wrist link
// 44-65 N on it, soles' CoP on the heel edge, fall at 7.0 s) and (c) the plank from x 0.92 with
// the first two palm placements 5 cm further (1.0, 0.98), the run goes to 43.2 s (stance 64->65,
// single support on the ridge, CoM drifting to y -0.094, QP infeasible, then the base falls)
// with the CoM at 0.878-0.884 m at 41-42 s: the height no longer sinks. (a), (b) are asked of
// stance_machine's owner (coord/requests.md); (c) is not committed (only measured with them).
TEST(ClosedLoopJvrc1, DISABLED_Corniche) {
  SKIP_WITHOUT_JVRC();
  expect_accepted(run_scene(jvrc1_scene("jvrc1_corniche.yaml"), 200.0));
}
