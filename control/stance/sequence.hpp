// Stances, the transitions between them and their timings (Section III-B).
//
// A transition ν → ν+1 is a *support* when both stances have the same contacts (the CoM moves
// on sustained contacts) and a *move* when exactly one contact is made or released. During the
// transition the contacts of stance ν are active: a released contact leaves at t_{ν+1} (after
// the CoM has moved over the remaining support), a made contact arrives at t_{ν+1} (at the end
// of its swing). Durations follow eq. (17): the CoM distance for supports and releases, the
// swing path length of eq. (16) for contacts made.
#pragma once

#include <Eigen/Core>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "control/stance/contact.hpp"
#include "control/stance/swing.hpp"
#include "control/stance/timing.hpp"

namespace corniche::stance {

/// A set of simultaneously active contacts and its statically stable reference CoM.
struct Stance {
  std::vector<Contact> contacts;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();  ///< (3) reference CoM of the stance, m
  bool com_given = false;                         ///< false: `com` was estimated from the contacts
  std::optional<double> duration;  ///< s: overrides eq. (17) for the transition into this stance
  std::string label;
};

enum class TransitionKind { Support, Move };
enum class MoveKind { None, Make, Release };

/// The transition from stance `from` to stance `from + 1`.
struct Transition {
  TransitionKind kind = TransitionKind::Support;
  MoveKind move = MoveKind::None;
  int from = 0;
  int moving_contact = -1;        ///< Make: index in stance from+1; Release: index in stance from
  double distance = 0.0;          ///< d (CoM distance) or l (swing length) used by eq. (17), m
  double start = 0.0, end = 0.0;  ///< s
  std::optional<SwingTrajectory> swing;  ///< for Make: the link's path (eq. 16)
};

/// Thrown at setup when a stance list cannot be sequenced; what() names the stance and reason.
class SequenceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Options for building a sequence.
struct SequenceOptions {
  TimingParameters timing;
  SwingParameters swing;
  /// Where a robot surface is before its first contact (from forward kinematics of the initial
  /// posture), by surface name. Absent surfaces start 0.2 m off the target along its normal.
  std::map<std::string, Eigen::Vector3d> initial_surface_positions;
  /// Height of the reference CoM above the supports when a stance gives no CoM, m.
  double com_height = 0.8;
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();  ///< against gravity, for CoM estimates
};

/// A timed stance sequence: times[ν] is when stance ν is reached (times[0] = start time).
struct StanceSequence {
  std::vector<Stance> stances;
  std::vector<Transition> transitions;  ///< size stances − 1
  std::vector<double> times;            ///< size stances

  /// Index of the stance whose contacts are active at time t (the last one after the end).
  int active_stance(double t) const;
  double end_time() const { return times.empty() ? 0.0 : times.back(); }
};

/// Classifies the transitions, estimates missing reference CoMs, builds the swings and the
/// timings of eq. (17) from `start_time`. Throws SequenceError (setup only).
StanceSequence build_sequence(std::vector<Stance> stances, const SequenceOptions& options,
                              double start_time = 0.0);

/// Reference CoM estimate of a stance without one: mean of the support contacts facing up (all
/// contacts if none does) raised by `com_height` along `up`.
Eigen::Vector3d estimate_com(const Stance& stance, double com_height, const Eigen::Vector3d& up);

}  // namespace corniche::stance
