// The timing heuristic of eq. (17): stance transition durations from spatial information only.
#pragma once

namespace corniche::stance {

/// Constants of eq. (17), paper defaults (Section III-B).
struct TimingParameters {
  double v0_distance = 0.75;  ///< v0,d, m/s: initial speed for support transitions (CoM distance)
  double v0_length = 0.5;     ///< v0,l, m/s: initial speed for move transitions (swing length)
  double kappa = 2.0;         ///< κ: degree of the speed-up
  double tau = 4.0;           ///< τ, s: time over which the transitions speed up
  double alpha_squared = 50.0;  ///< α², s²: final-speed time scale (α > τ keeps timings positive)
  /// Ours, not the paper's: a transition never lasts less than this (a zero CoM distance would
  /// otherwise give a zero-length transition), s.
  double min_duration = 0.3;

  /// Empty if usable, else the reason (v0 > 0, κ > 0, τ ≥ 0, α > τ, min_duration ≥ 0).
  const char* check() const;
};

/// Duration of the transition that starts at t_ν, eq. (17):
/// Δt = ({d, l} / v0) (1 − (min(t_ν, τ) / α)^κ), then at least `min_duration`.
/// `distance` is d (CoM distance) or l (swing path length), m; `v0` the matching speed, m/s.
double transition_duration(const TimingParameters& p, double t_nu, double distance, double v0);

}  // namespace corniche::stance
