// Every tuning constant of the preview controller, with its default (Section III-C).
#pragma once

#include "control/qp/solver.hpp"

namespace corniche::preview {

/// Diagonal weights of eq. (8). W_x applies to the state of eq. (13) as is (m r in kg m, m ṙ in
/// kg m/s, L in kg m²/s); W_u to the local contact wrenches (N, N m). Paper's guidance: zero
/// angular momentum with a high weight, speed above position, W_u much lower than W_x.
struct Weights {
  double position = 1.0;            ///< on m r1, m r2
  double velocity = 10.0;           ///< on m ṙ1, m ṙ2
  double angular_momentum = 100.0;  ///< on L1, L2 (reference zero)
  double force = 1e-5;              ///< on f̃x, f̃y, f̃z of every contact
  double moment = 1e-4;             ///< on l̃x, l̃y, l̃z of every contact
  /// Not in the paper (which leaves L̇ along w3 uncontrolled): weight on (L̇3)² T per sample,
  /// with L̇3 linearised about the reference CoM. 0 keeps the paper's formulation; a small
  /// value (e.g. 1e-2) limits the yaw momentum drift of asymmetric stances (hand on a side
  /// plank). The a posteriori L̇z of the plan is exact either way.
  double yaw_rate = 0.0;
};

/// Sizes and gains of a PreviewController (fixed at construction).
struct Settings {
  int samples = 20;      ///< K: samples in the preview window
  double horizon = 3.0;  ///< window length, s (Section V-A: 3 s, 20 points)
  int max_contacts = 4;  ///< contact slots per sample (wrench variables are 6 per slot)
  int max_edges = 4;     ///< CoP rows of eq. (11) per contact (polygon edges), ≤ kMaxEdges
  Weights weights;
  double replan_period = 0.1;  ///< s, receding-horizon period (replan_due)
  /// Time constant with which the preferred-axis velocity joins its constant reference, s.
  double axis_velocity_time_constant = 0.2;
  /// Shortest time over which the preferred-axis coordinate is brought to its goal, s.
  double axis_settle_time = 1.0;
  /// Goal of the preferred-axis reference (III-C: constant velocity from the current CoM to a
  /// goal CoM along w3, "divided by the difference between final and current times").
  enum class AxisGoal {
    /// The CoM reference path (III-C's gross segments, the one w1, w2 track) at the end of the
    /// preview window, or the last stance's CoM when the sequence ends within it: the height
    /// the window's stances call for. Heading for a last stance tens of seconds away instead
    /// gives a near-zero speed from wherever the CoM is, which restores no height: JVRC-1's
    /// CoM sank 0.88 -> 0.70 m over the corniche's hand-held shuffle (stances at 0.86-0.91 m).
    Window,
    /// Always the last stance's CoM at the last stance time (the paper's literal wording).
    Final,
  };
  AxisGoal axis_goal = AxisGoal::Window;
  /// Check that every stance of the window can hold the robot statically at its reference CoM
  /// (an infeasible stance is reported Infeasible with the stance named).
  bool check_stances = true;
  /// A plan whose CoM (w1, w2) ends the window farther than this from its reference is
  /// reported ReferenceUnreachable, m. The constant-speed reference of III-C may lead or lag the
  /// stances by a few decimetres on long sequences: this only catches gross failures.
  double max_tracking_error = 1.0;
  /// Warm start: carry the previous working set over by time (sample k takes the rows its
  /// contacts had in the old sample at the same time) rather than by row index.
  bool shift_warm_start = true;
  /// Structured solve: the factor of the condensed Hessian comes from a backward Riccati
  /// recursion (qp::CondensedFactor, O(K² nu² ·6)) and the QP is solved by
  /// Solver::solve_factored; H itself is never formed. false forms H (condense) and lets the
  /// solver factorise it densely (O(K³ nu³)): the reference path, same optimum.
  bool structured_qp = true;
  qp::Settings qp;  ///< warm start on by default
};

}  // namespace corniche::preview
