// Every tuning constant of the whole-body controller with its default (Section V-A table).
#pragma once

#include <Eigen/Core>

namespace corniche::wholebody {

/// Weights and gains of the whole-body QP tasks (cost = Σ weight · ‖task error‖²).
struct TaskWeights {
  double com_xy = 200.0;  ///< CoM position/velocity, x and y (paper: 200)
  double com_z = 20.0;    ///< CoM position/velocity, z (paper: 20)
  /// Angular momentum about the CoM, x and y (paper: 1), in Tasks/mc_rtc's units: the task is
  /// A_G,ang q̈ + Ȧ_G,ang v = L̇* with the centroidal momentum matrix (kg m²/s² rows, not
  /// normalised by mass or inertia), as tasks::MomentumTask (eval = h* − h from
  /// rbd::CentroidalMomentumMatrix). HRP-2 and Mistral both weigh ~58 kg, so the paper's 1 on
  /// that task is the same trade-off against the CoM task (200 on m/s²) for us: 1 N m of L̇
  /// error costs as much as 0.07 m/s² of CoM acceleration error. Measured (13 Dec): with 1 and
  /// no base_orientation task, flat_long falls at 15.1 s: regulating L makes the torso drift
  /// (the swing foot sweeps an area about the CoM each step, so L ≈ 0 forces a net body
  /// rotation: chest_pitch reaches its −0.19 rad limit, the base pitches 0.3–0.6 rad and the
  /// CoM sinks from 0.76 to 0.57 m); with base_orientation 2 every scene completes (see there).
  /// What bounds this weight (measured 13 Dec 18:00–18:20 on JVRC-1's flat walk, posture 2,
  /// per-QP-step task costs and re-solves with one task changed): in single support the QP's
  /// CoP sits on the sole's edge for the whole phase, so the x,y momentum rate can only come
  /// from the vertical force, ∂L̇/∂z̈ = m l (l: horizontal CoM-to-CoP lever, m the mass), and the
  /// momentum task pulls on the CoM z task (com_z) with weight momentum_xy (m l)². The paper's
  /// ordering (CoM z before momentum) holds while momentum_xy (m l)² < com_z. Mistral
  /// (58.1 kg; flat_long's single supports: l median 1.0 cm, p90 2.5 cm, max 5.6 cm) has
  /// (m l)² ≤ 2.2 at p90, so 1 keeps it. JVRC-1 (62.4 kg, 0.5 s transitions: its CoM stays
  /// 4.9 cm median, 7.8 cm p90, 11 cm max beside the support's CoP) has 23.7 at p90: at 1 the
  /// CoM z falls 1–3.6 m/s² behind every single support (L̇x error 5–12 N m), the replans from
  /// the measured CoM turn that sag into the plan (0.864 → 0.48 m by 2.6 s) and it falls at
  /// 2.8 s (the same at 1 kHz eq. (18): 3.75 s). Not the posture (its re-solve without any
  /// posture row has the same sag), the targets or the τ regularisation (re-solves without
  /// them: same). So JVRC-1's description sets 0.3 (controller: section, tests/control/model/
  /// data/jvrc1.yaml; momentum_xy (m l_p90)² = 7.1 < 20): with the other defaults its flat
  /// walk completes at 0.1, 0.2, 0.3, 0.5 (CoM RMS 1.2, 1.1, 1.0, 1.0 mm) and falls at 0.7
  /// (4.9 s) and 1 (2.8 s); at 1 kHz eq. (18) 0.2–0.5 complete. Mistral keeps 1: its carry
  /// falls at 0.3 (a wrist pressed by the box at 11.4 s) and completes at 0.5 and 1.
  double momentum_xy = 1.0;
  double lz_dot = 0.0;  ///< track the preview's L̇z (future-work option; 0 = off)
  /// Posture (paper: 2), the joints only as mc_rtc's PostureTask (q̈ in rad/s², kp 25, kd 10),
  /// with the two task choices of TaskGains that make the paper's 2 work: the posture off the
  /// limbs that carry a contact or a contact target (posture_on_contact_limbs false) and L
  /// regulated to zero (momentum_from_plan false).
  /// Why 2 failed with the posture on every joint (flat_long, 200 Hz reduced QP, each task's
  /// cost and the posture error per joint logged every QP step, 13 Dec 15:00-16:00): the
  /// reference is the target stance's posture, statically stable, its CoM over the supports
  /// (single-support stances 0.09 m over the support foot), while the preview's CoM cuts across
  /// the weight shifts (plan CoM y within ±0.015 m over the first 2 s). The support leg's joints
  /// are already fixed by the contact, the CoM and the base orientation, so their posture error
  /// (0.3-0.5 rad on hip and ankle pitch/roll from every transition start, up to 1 rad on the
  /// swing leg) can only shrink by turning the base against base_orientation (2): at 2 the base
  /// rolls 0.3 rad during the second step, both hip rolls -0.3 rad, and the QP goes infeasible:
  /// fall at 3.1 s (0.2 and 0.35 completed, 0.5 fell at 20.5 s, 1 at 7.8 s). Not the cause
  /// alone: kp 0 / kd 0 (a q̈ penalty) fell at 15 s. Not a fix: a reference moving from the
  /// transition start's configuration to the target posture with the CoM plan's progress (2:
  /// 4.9 s), because the plan never reaches the postures' CoMs sideways. Tracking the preview's
  /// L instead of regulating it, the base pitches 0.3-0.5 rad (chest pitch on its limit) and
  /// flat_long falls at 30.5 s.
  /// With the two choices, measured 13 Dec 18:10-18:20 (corniche-server --until-done, HEAD
  /// e8adfe5 + these defaults as a controller file): Mistral flat 0.73 mm, flat_long 1.02 mm,
  /// corniche 0.79 mm (friction violations 0.02 %), carry 1.40 mm (0.06 %); torque mode flat
  /// 0.59 mm, corniche 0.61 mm; eq. (18) at 1 kHz flat 0.72, flat_long 1.04, corniche 0.81,
  /// carry 1.34 mm. JVRC-1's flat walk fell at 2.8 s with these defaults alone: its CoM sank
  /// at the end of every single support; the cause is the momentum task's pull on the vertical
  /// force (see momentum_xy), not the posture: with momentum_xy 0.3 it completes (1.0 mm, 200 Hz
  /// reduced and 1 kHz eq. (18)). Its description (jvrc1.yaml's controller: section, its
  /// owner's choice) sets momentum_xy 0.3 and keeps posture 0.2 with both gains at their former
  /// values, at which its corniche and carry were measured. The former default 0.2 (with the
  /// posture on every joint and the preview's L tracked) remains as
  /// assets/controller/posture_0_2.yaml. Open: with the legs
  /// free, a leg's redundancy is set by the CoM, base and contact tasks alone, and JVRC-1's
  /// carry straightens a knee (0.01-0.05 rad) from its reach on (jvrc-carry, 13 Dec).
  /// Earlier gains with the posture on every joint (eq. (18), 1 kHz): kp 1 / kd 2 (mc_rtc's
  /// stiffness) falls at 7.65 s, kp 1 / kd 0.2 at 10.35 s, kp 0.25 / kd 1 at 7.9 s.
  double posture = 2.0;
  /// Base (free-flyer) orientation to the stance posture's, on its 3 rotational dof, rad/s².
  /// Not a row of the paper's table: mc_rtc's PostureTask has no free-flyer rows (Tasks zeroes
  /// them), so this is a separate body-orientation task, weighted as the paper's posture (2).
  /// It is what holds the torso against the drift that momentum regulation causes (above):
  /// momentum_xy 1 with it, at N = 1 eq. (18), flat_long 44.1 s CoM RMS 1.9 mm, corniche 74.1 s
  /// 0.7 mm, carry 45.8 s 13.1 mm (box held), JVRC-1 flat 2.0 mm (closed-loop gtests, 13 Dec);
  /// at N = 5 with the reduced QP (closed_loop::run): flat_long 1.8 mm, corniche 0.7 mm,
  /// carry 13.1 mm, JVRC-1 flat 2.0 mm. The corniche passes with the momentum task on, so the
  /// paper's V-B switch (WholeBodyReference::momentum_task off) is not needed.
  double base_orientation = 2.0;
  double target_position = 20.0;      ///< contact target position (paper: 20)
  double target_orientation = 150.0;  ///< contact target orientation (paper: 150)
  double wrist_force = 1e-3;        ///< holding force on both wrists, per N² of normal force error
  double object_com_penalty = 5.0;  ///< V-C: penalise the held object's acceleration (m/s²)⁻²
  double force_regularisation = 1e-6;         ///< on generator coefficients λ (keeps H definite)
  double torque_regularisation = 1e-7;        ///< on joint torques
  double acceleration_regularisation = 1e-6;  ///< on q̈ (keeps H definite)
};

/// Feedback gains turning task errors into desired accelerations (ẍ* = ẍ_ref + Kd ė + Kp e).
struct TaskGains {
  double com_kp = 100.0, com_kd = 20.0;  ///< CoM tracking
  double momentum_kd = 10.0;             ///< angular momentum (L̇* = -kd L)
  /// True: the momentum task tracks the preview's L and L̇; false (default): it regulates L to
  /// zero (the preview's own reference, Section III-C), with L̇* = −kd L. With the posture at
  /// the paper's 2, tracking the preview's L pitches the base (see TaskWeights::posture).
  bool momentum_from_plan = false;
  double posture_kp = 25.0, posture_kd = 10.0;  ///< posture (joints)
  double base_kp = 25.0, base_kd = 10.0;        ///< base orientation
  double target_kp = 400.0, target_kd = 40.0;   ///< contact targets / swing tracking
  double contact_kd = 20.0;                     ///< drift damping on non-sliding contacts
  /// True (mc_rtc's PostureTask): the posture task on every joint. False (default): not on the
  /// joints of a limb that carries an active contact or contact target (the unbranched chain
  /// from that link up to the base or a branching body: a leg; an arm, not the chest). Those
  /// joints are then set by the contact, CoM, base orientation and target tasks alone: the
  /// stance postures' legs (CoM statically over the supports) disagree with the preview's CoM,
  /// and that is what a posture weight of 2 fights (see TaskWeights::posture).
  bool posture_on_contact_limbs = false;
};

/// Limits and velocity dampers (joint limits, collision avoidance).
struct DamperSettings {
  double joint_interval = 0.1;        ///< rad: the damper acts within this of a joint limit
  double joint_safety = 0.01;         ///< rad: kept away from the limit
  double joint_damping = 5.0;         ///< 1/s, damper gain ξ
  double velocity_limit_scale = 1.0;  ///< fraction of the URDF velocity limit used
  double collision_interval = 0.05;   ///< m: collision damper active distance
  double collision_safety = 0.01;     ///< m
  double collision_damping = 5.0;     ///< 1/s
};

/// Timing of the stance state machine.
struct MachineSettings {
  double contact_timeout = 1.0;  ///< s after the planned contact time before a move fails
  double settle_time = 0.5;      ///< s held after the last stance before reporting completed
  double unload_force = 20.0;    ///< N: a released contact counts as unloaded below this
  double approach_speed = 0.05;  ///< m/s: downward approach after the swing until contact
  double contact_force = 20.0;   ///< N: measured normal force above which a contact is made
  double fall_height = 0.4;      ///< m: the base below this (over the ground) is a fall
  double grasp_force = 45.0;     ///< N: normal force each hand presses on a held object (30 let the
                                 ///< 2 kg box slip down the palms on the slope and landing)
  double pickup_reach_time = 1.5;  ///< s to reach the pre-grasp posture
  double grasp_time = 0.5;         ///< s to close the hands
  double lift_height = 0.1;        ///< m to lift the object above its support
  int max_qp_failures = 50;        ///< consecutive QP failures before Status::Failed
};

/// Where each preview replan starts (Controller's replan; the preview's x̂0 of eq. (15)): the
/// previous plan's state at the replan time, moved toward the measured state just enough to lie
/// within these offsets of it, per component in the preview's frame W (preview::StartBounds).
/// 0 = the measured state, a large value = the previous plan (open loop). See controller.cpp.
/// Measured (13 Dec 20:50-21:20, corniche-server --until-done on HEAD 199cabf's files; CoM RMS
/// against the plan; "JVRC-1 paper": its description's pins set back to the paper's weights):
/// - Measured start (the default): Mistral flat 0.73 mm, flat_long 1.02, corniche 0.79, carry
///   1.77; JVRC-1 flat 2.2 mm; JVRC-1 corniche falls at 74.27 s, carry at 6.35 s. Per replan
///   the measured-minus-plan offset is 0.3-1.8 mm RMS horizontally, 1-3 mm in height on Mistral
///   (the offsets sum to -40 mm of height over the flat walk); JVRC-1 paper sags 1-13 mm per
///   replan, its plan height goes 0.864 -> 0.55 m and it falls at 2.37 s.
/// - From the plan (all bounds large): JVRC-1 paper completes (14.8 mm), but Mistral's flat walk
///   builds a lateral oscillation against the plan (y ±50 mm, 29.7 mm RMS).
/// - Height only from the plan (com_axis 0.05, velocity_axis 0.25): JVRC-1 paper still falls
///   (2.75 s, sideways). Horizontal only (com_horizontal 0.002, velocity_horizontal 0.02):
///   JVRC-1 paper completes at 2.1 mm (the ratchet is horizontal: the height sag per replan drops
///   to ~1 mm), Mistral flat 2.4 mm, corniche 1.35 mm, but the Mistral carry falls at 25.5 s on
///   the stair climb and the JVRC-1 corniche at 34.0 s (a slip at 32 s is not re-anchored).
/// - Both (assets/controller/replan_bounded.yaml: 0.002 m, 0.05 m, 0.02 m/s, 0.25 m/s,
///   angular_momentum 2): JVRC-1 paper completes (7.4 mm), JVRC-1 flat 7.0 mm; Mistral completes
///   everything, flat 4.8 mm, flat_long 5.8, corniche 5.6 (friction 0.085 %), carry 18.6 (the
///   plan climbs the stairs faster than the robot: its CoM 3-5 cm under the plan). JVRC-1
///   corniche falls at 35.3 s, carry at 6.8 s. A height bound of 0.02 m makes the Mistral carry
///   fall at 25.4 s; 0.005 m / 0.05 m/s horizontally makes flat_long fall at 9.7 s.
/// The default stays the measured start: no bound set completes every scene, and Mistral's CoM
/// RMS, which then no longer includes the re-anchoring every 0.1 s, is 2-10x today's.
struct ReplanSettings {
  double com_horizontal = 0.0;       ///< m, CoM along w1, w2
  double com_axis = 0.0;             ///< m, CoM along the preferred axis w3
  double velocity_horizontal = 0.0;  ///< m/s, CoM velocity along w1, w2
  double velocity_axis = 0.0;        ///< m/s, CoM velocity along w3
  double angular_momentum = 0.0;     ///< kg m²/s, centroidal angular momentum (3-vector norm)
  /// s, the sliding window of the CoM reference's speed (preview::ScheduleOptions's
  /// reference_window; 0 = one constant speed first -> last stance). Default 3 s, the preview
  /// window; with 1 s the Mistral corniche falls at 8.1 s. JVRC-1's carry needs 1 s with the
  /// bounds above (27.5 s at 3 s, 38.4 s at 1.5 s; 45.8 s completed at 1 s): its carried
  /// steps onto the stair speed up after slower ones, and a 3 s average runs 4-7.6 cm behind
  /// the stance CoMs there (jvrc-carry, 13 Dec).
  double reference_window = 3.0;
};

/// How the controller runs in the loop.
struct ControllerConfig {
  double physics_dt = 1e-3;  ///< s, the simulator's step
  /// Whole-body QP every N physics steps (1 = 1 kHz); in between the joint command is integrated
  /// at the physics rate from the last q̈. Default 5: 200 Hz, the paper's HRP-2 rate ("lower-level
  /// control in less than 5 ms"), which the issue's 10x real time needs. Carry used to fail at
  /// N > 1 (the box slipped and turned in the palms; fixed by re-anchoring the grasp at every
  /// transition, stance_machine.cpp); every enabled closed-loop and until_done test passes at 5.
  int wbc_period_steps = 5;
  int preview_period_steps = 100;  ///< preview replan every N physics steps (10 Hz)
  /// True: the QP is linearised at the internally integrated joint state (mc_rtc's open loop,
  /// best with the position-PD loop); false: at the measured state.
  bool internal_joint_state = true;
  /// True (default): the whole-body QP on (q̈, λ) with τ eliminated (wholebody_qp.hpp; 2.4x
  /// fewer instructions per step on flat, same q̈, λ, τ to 1e-8 per step); false: eq. (18) with
  /// τ variables (the reference path). The carry gtest once ended with the box dropped on the
  /// reduced path only: the box was slipping in the grasp with both (turned 0.8 rad, 9 cm down
  /// the palms with eq. (18)), and which run lost it was chance; fixed at its cause (above).
  bool eliminate_torques = true;
  TaskWeights weights;
  TaskGains gains;
  DamperSettings dampers;
  MachineSettings machine;
  ReplanSettings replan;
};

}  // namespace corniche::wholebody
