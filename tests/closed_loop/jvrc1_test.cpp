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

// The corniche (jvrc1_corniche.yaml: plank top at 1.0 m, from x 0.92, the first two palms at
// 1.0 / 0.98, the palms yawed -45 deg: fingers forward and outboard). What got it there (each
// measured with JVRC1_DEBUG):
// (1) The first palm swing twisted the chest: a link never in contact had its eq. (16) swing
//     planned from its place in posture 0; swings now restart from the actual position (4345dbf).
// (2) The palm starts only 0.03-0.07 m under the plank top, beside its end: eq. (16)'s ~3 cm
//     lift dragged the hand onto the plank's near edge 0.15-0.2 m short (wrist link 44-65 N on
//     it, soles' CoP on the heel edge, fall at 7 s). The stance machine's rise / across /
//     descend path is now chosen geometrically (stance::chord_passes_under, 13 Dec: the chord
//     enters the plank's footprint 1.6 cm under its top), not by a 0.12 m depth.
// (3) The CoM sank 0.88 -> 0.70 m over the shuffle: the preview's preferred-axis goal is the
//     reference at the window's end (1dabd31).
// (4) Ridge shuffle, falls at 17.9 s (this gtest) / 39.3 s (server) at momentum_xy 1: in the
//     left single supports (left foot + palm) L_HIP_R sits at its 100 N·m limit, the left sole's
//     CoP on its inner (-y) edge, the CoM drifts to y -0.05..-0.1 and the QP turns infeasible.
//     jvrc1.yaml's momentum_xy 0.3 (the posture engineer's finding for JVRC-1's flat walk: at 1
//     the L = 0 task takes L̇x out of the vertical force in single support) completes it.
// (5) The friction figure and the end (13 Dec, session 7). With the former palm frame (the
//     wrist's side, a 6 x 8 cm polygon 1 cm short of the thumb that actually touches) the run
//     fell at 74.27 s of 74.8 (QP infeasible after the hand left the plank) and 2.3 % of the
//     samples failed the friction figure: JVRC1_COP=1 showed they were all the palm's, sliding
//     at the friction limit (|f_t| 0.61 f_z, mu 0.6, 0.8 deg of roll) in 11 % of its samples;
//     the soles' CoP stays within 5 mm of their polygons (p99 3-4 mm). The palm is now the
//     thumb's 2 x 8 cm face (jvrc1.yaml); with the palms unyawed its long side lay across the
//     plank, the hand sat on one thumb corner and JVRC-1 fell at 17.9 s as in (4); yawed -30,
//     -45 and -60 it completes at the defaults and with eq18_1khz.yaml (generate_jvrc1.py's
//     PALM_YAW has the figures).
// (6) The soles' CoP (JVRC1_COP=1, this gtest): 7 % / 10 % of the left / right sole samples lie
//     outside their polygons, all in single supports (move_release, move_swing), by at most
//     4.7 mm (p99 3.3 mm: the foot rolling onto the mesh hull's edge, 3 mm outside the polygon),
//     inside the acceptance's 1 cm. A CoP margin in the QP does not keep it in: with the sole
//     polygons the QP uses shrunk 3 mm (hand-computed, a jvrc1.yaml variant) the run completes the
//     same (server 0.033 %) and the measured CoP still reaches the same place (p99 3.2-3.3 mm, max
//     4.2-4.3 mm outside the described polygons; as many samples outside the shrunk ones): the
//     single supports' balance needs the CoP at whichever edge the QP has and the foot rolls
//     there. So no CoP margin setting was added.
// Measured 13 Dec 21:00-21:40 (clean build of 199cabf with these files, loaded machine): server
// at the defaults 74.81 s, CoM RMS 1.32 mm, friction 0.043 %; eq18_1khz.yaml 74.81 s, 1.30 mm,
// 0.031 %; this gtest 74.81 s, 1.3 mm (max 12 mm), friction 194/160107 = 0.12 % (eq18_1khz.yaml
// through JVRC1_CONTROLLER: 1.3 mm, 201/159889), no fall, no unplanned touch.
TEST(ClosedLoopJvrc1, Corniche) {
  SKIP_WITHOUT_JVRC();
  expect_accepted(run_scene(jvrc1_scene("jvrc1_corniche.yaml"), 200.0));
}
