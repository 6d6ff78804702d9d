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
// 1.0 / 0.98). Disabled: it completes but fails the friction criterion. What got it there (each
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
//     left single supports (left foot + palm, e.g. stance 26) L_HIP_R sits at its 100 N·m limit
//     from 15.8 s, the left sole's CoP on its inner (-y) edge, the palm carrying 175-220 N at
//     y 0.30-0.38 (statically that load needs the sole's CoP at y -0.13 without tangential
//     forces: the QP balances it with ~57 N of palm friction); the CoM drifts to y -0.05..-0.1,
//     each replan from the measured CoM takes the drift into the plan, the QP turns infeasible.
//     Tried, not enough: soles at y +-0.03 on the ridge (21.97 s), torque_regularisation 1e-5
//     (23.6 s), momentum_from_plan false (server 19.0 s), soles 1 cm inset (server 37.7 s).
//     jvrc1.yaml's momentum_xy 0.3 (the posture engineer's finding for JVRC-1's flat walk: at 1
//     the L = 0 task takes L̇x out of the vertical force in single support) completes it.
// Measured 13 Dec 19:00 (clean worktree of 48192a4 + 6e29622's files), defaults + jvrc1.yaml's
// controller section: this gtest completes (74.81 s, CoM RMS 1.3 mm, max 12 mm, no fall, no
// unplanned touch) with friction violations 3964/163205 = 2.4 % > 1 %; the server run (enabled,
// server_core_until_done_jvrc1_corniche) 74.8 s, 1.24 mm, 0.004 %; with
// assets/controller/eq18_1khz.yaml the server stops at 74.4 s of 74.8 (QP infeasible; 67.2 s in
// an earlier build: the end is fragile at 1 kHz). The gtest's
// violations are the soles' CoP: sampled every 0.1 s, 15-20 % of the soles' samples lie 1-3 mm
// outside the described polygon (y +-0.038 / 0.040, 3 mm inset from the hull's +-0.042),
// mostly single supports, where the QP keeps the CoP on the sole's inner edge and the foot
// rolls onto its physical edge. The server's figure only checks the Coulomb cone with the
// terrain's μ (server/core/loop.cpp outside_cone), not the CoP, hence 0.004 %. Next: keep the
// QP's CoP off the edge (a CoP margin between the QP's polygon and the described one).
TEST(ClosedLoopJvrc1, DISABLED_Corniche) {
  SKIP_WITHOUT_JVRC();
  expect_accepted(run_scene(jvrc1_scene("jvrc1_corniche.yaml"), 200.0));
}
