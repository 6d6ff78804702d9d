// Every tuning constant of the whole-body controller with its default (Section V-A table).
#pragma once

#include <Eigen/Core>

namespace corniche::wholebody {

/// Weights and gains of the whole-body QP tasks (cost = Σ weight · ‖task error‖²).
struct TaskWeights {
  double com_xy = 200.0;  ///< CoM position/velocity, x and y (paper: 200)
  double com_z = 20.0;    ///< CoM position/velocity, z (paper: 20)
  /// Angular momentum about x, y. The paper uses 1; with it (tracking the preview's L, or
  /// regulating L to 0) our flat walk in Bullet drifts sideways and falls after ~6 s, while
  /// without it it completes, so the default is 0 (the paper also disables it in V-B).
  double momentum_xy = 0.0;
  double lz_dot = 0.0;  ///< track the preview's L̇z (future-work option; 0 = off)
  /// Posture (paper: 2). Ours acts on q̈ of all 30 joints and the base orientation in rad/s²
  /// (kp 25, kd 10), against the CoM task in m/s²; at 2 it pulls the legs to the stance
  /// posture hard enough that the 0.25 m steps of flat_long let the CoM drift sideways
  /// (L_x builds up in single support) and the robot falls at 3.6 s (the QP then failed on the
  /// dampers). At 0.2 flat_long completes (CoM RMS 1.9 mm) and flat improves (1.5 vs 1.75 mm).
  /// Scale check (13 Dec, 10:33): mc_rtc's PostureTask defaults to stiffness 1 (damping 2), so
  /// the paper's 2 may mean 2 at kp 1; measured: weight 2 with kp 1 / kd 2 still falls on
  /// flat_long (base 0.40 m over the soles at 7.7 s, CoM RMS 9 mm until then), so the gain scale
  /// is not the whole reason; not yet understood, the default stays 0.2 at kp 25 / kd 10.
  double posture = 0.2;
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
  /// True: the momentum task tracks the preview's L and L̇; false: it regulates L to zero
  /// (the preview's own reference, Section III-C), with L̇* = −kd L.
  bool momentum_from_plan = true;
  double posture_kp = 25.0, posture_kd = 10.0;  ///< posture
  double target_kp = 400.0, target_kd = 40.0;   ///< contact targets / swing tracking
  double contact_kd = 20.0;                     ///< drift damping on non-sliding contacts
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
  double contact_timeout = 1.0;    ///< s after the planned contact time before a move fails
  double settle_time = 0.5;        ///< s held after the last stance before reporting completed
  double unload_force = 20.0;      ///< N: a released contact counts as unloaded below this
  double approach_speed = 0.05;    ///< m/s: downward approach after the swing until contact
  double contact_force = 20.0;     ///< N: measured normal force above which a contact is made
  double fall_height = 0.4;        ///< m: the base below this (over the ground) is a fall
  double grasp_force = 45.0;  ///< N: normal force each hand presses on a held object (30 let the
                              ///< 2 kg box slip down the palms on the slope and landing)
  double pickup_reach_time = 1.5;  ///< s to reach the pre-grasp posture
  double grasp_time = 0.5;         ///< s to close the hands
  double lift_height = 0.1;        ///< m to lift the object above its support
  int max_qp_failures = 50;        ///< consecutive QP failures before Status::Failed
};

/// How the controller runs in the loop.
struct ControllerConfig {
  double physics_dt = 1e-3;        ///< s, the simulator's step
  /// Whole-body QP every N physics steps (1 = 1 kHz); in between the joint command is integrated
  /// at the physics rate from the last q̈. N = 5 (200 Hz, the paper's HRP-2 rate) completes all
  /// four server scenes (corniche-server --until-done --wbc-period 5, reduced QP: flat 1.49 mm,
  /// flat_long 1.86 mm, corniche 0.67 mm / 0 %, carry 12.55 mm / 0.05 %) and the corniche
  /// closed-loop gtest, but the carry gtest falls at 34.5 s (stance 33, slope), and with eq. (18)
  /// the carry server run fails at 40.8 s (N = 2, 4 also fail carry): 1 stays the default.
  int wbc_period_steps = 1;
  int preview_period_steps = 100;  ///< preview replan every N physics steps (10 Hz)
  /// True: the QP is linearised at the internally integrated joint state (mc_rtc's open loop,
  /// best with the position-PD loop); false: at the measured state.
  bool internal_joint_state = true;
  /// True: the whole-body QP on (q̈, λ) with τ eliminated (wholebody_qp.hpp; 2.4x fewer
  /// instructions per step on flat, same q̈, λ, τ to 1e-8 per step); false: eq. (18) with τ
  /// variables. Default false for now: in the carry closed-loop gtest the reduced path ends
  /// with the box dropped (hands-box 0.51 m) while eq. (18) holds it (0.19 m): the grasp is
  /// sensitive to solution differences below the solver tolerance; not yet understood.
  bool eliminate_torques = false;
  TaskWeights weights;
  TaskGains gains;
  DamperSettings dampers;
  MachineSettings machine;
};

}  // namespace corniche::wholebody
