// The state a replan starts from: the previous plan's state at the replan time, moved toward the
// measured state just enough that it is never farther from it than a bound per component
// (preferred-axis frame W). Bounds 0 give the measured state, unbounded ones the previous plan.
#pragma once

#include <Eigen/Core>

#include "control/preview/controller.hpp"
#include "control/preview/plan.hpp"

namespace corniche::preview {

/// Largest offset allowed between a replan's initial state and the measured state, per
/// component in the frame W of the schedule (w1, w2 horizontal, w3 the preferred axis). Each
/// group is bounded by its Euclidean norm (w1-w2 pairs as a 2-vector). 0 = start from the
/// measured state; +inf = start from the previous plan (open loop).
struct StartBounds {
  double com_horizontal = 0.0;       ///< m, CoM along w1, w2
  double com_axis = 0.0;             ///< m, CoM along w3
  double velocity_horizontal = 0.0;  ///< m/s, CoM velocity along w1, w2
  double velocity_axis = 0.0;        ///< m/s, CoM velocity along w3
  double angular_momentum = 0.0;     ///< kg m²/s, L (3-vector) about the CoM
};

/// The initial state of a replan at time `previous.t`: measured + sat(previous − measured) per
/// group of `bounds`, the differences taken in the W coordinates of `frame` (rows w1, w2, w3).
/// `previous` must be the previous plan sampled at the replan time with the same model mass.
MeasuredState replan_start(const MeasuredState& measured, const PlanPoint& previous,
                           const Eigen::Matrix3d& frame, const StartBounds& bounds);

}  // namespace corniche::preview
