// What the preview controller plans over: contacts, their phases, the CoM reference path,
// mass changes (object pickup) and known external wrenches. Built once per stance sequence
// (setup, allocates); read without allocation by every replan.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "control/stance/from_scene.hpp"
#include "control/stance/sequence.hpp"

namespace corniche::preview {

/// Largest number of polygon edges of one contact (rows of eq. (11) per contact).
inline constexpr int kMaxEdges = 8;

/// One contact as the preview sees it: world placement, friction and CoP half-planes.
struct ContactModel {
  std::string name;                                        ///< robot surface name (for reports)
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< R_world_contact, col 2 = normal
  Eigen::Vector3d position = Eigen::Vector3d::Zero();      ///< (3) world, wrench reference point
  double friction = 1.0;                                   ///< μ of eq. (10)
  int num_edges = 0;
  std::array<Eigen::Vector3d, kMaxEdges> cop{};  ///< eq. (11) rows on (l̃x, l̃y, f̃z)
};

/// A time interval with a fixed set of active support contacts.
struct Phase {
  double begin = 0.0, end = 0.0;                  ///< s; the last phase ends at +inf
  std::vector<int> contacts;                      ///< indices into Schedule::contacts
  Eigen::Vector3d com = Eigen::Vector3d::Zero();  ///< (3) reference CoM of its stance, world
  std::string label;                              ///< the stance's label or index, for reasons
};

/// A known wrench on the robot applied at a known world point over [begin, end) (Section II-C).
/// The profile is piecewise linear between knots (one knot = constant); sampled per sample at
/// its midpoint (zero-order hold like the contact wrenches).
struct ExternalWrench {
  double begin = 0.0, end = 0.0;                    ///< s
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< (3) world application point
  struct Knot {
    double time = 0.0;                                 ///< s
    Eigen::Vector3d force = Eigen::Vector3d::Zero();   ///< (3) world, N
    Eigen::Vector3d moment = Eigen::Vector3d::Zero();  ///< (3) world, N m (pure couple)
  };
  std::vector<Knot> profile;  ///< sorted by time, at least one

  /// Force and couple at time t (zero outside [begin, end)).
  void at(double t, Eigen::Vector3d& force, Eigen::Vector3d& moment) const;
};

/// A mass joining the reduced model at `time` (object pickup, Section IV, third approach), or
/// leaving it (mass < 0: the object put down). The object is taken or left at rest at
/// `position`: m r jumps by mass·position, m ṙ and L are kept.
struct MassChange {
  double time = 0.0;
  double mass = 0.0;  ///< kg, ≠ 0 (< 0: a release); the model mass stays > 0 at all times
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< (3) object CoM, world
};

/// A polyline CoM reference (Section III-C's gross segments). Without knots it is traversed at
/// one constant speed between `begin` and `end`. With knots (make_schedule) the arc length
/// travelled is the stance-by-stance piecewise-linear s(t) through (knot_time, knot_arc)
/// averaged over a sliding window of `window` seconds: a constant speed over the stances of the
/// window, which follows the fast and slow parts of a long sequence, with bounded acceleration
/// (at most the speed change over the window divided by it).
struct ReferencePath {
  std::vector<Eigen::Vector3d> points;  ///< (n x 3) world, n ≥ 1
  std::vector<double> arc;              ///< cumulative length at each point
  double begin = 0.0, end = 0.0;        ///< s: at points.front() / points.back()
  std::vector<double> knot_time;        ///< (m) stance times t_ν, sorted (empty: constant speed)
  std::vector<double> knot_arc;         ///< (m) arc length of stance ν's CoM, non-decreasing
  double window = 0.0;                  ///< s, averaging window (> 0 to use the knots)

  /// Reference position and velocity (world) at time t, held at the ends.
  void at(double t, Eigen::Vector3d& position, Eigen::Vector3d& velocity) const;
};

/// Everything one preview replan needs besides the measured state and the gains.
struct Schedule {
  double robot_mass = 0.0;                                 ///< kg
  Eigen::Vector3d gravity = Eigen::Vector3d(0, 0, -9.81);  ///< (3) world, m/s²
  /// Rows w1, w2, w3 of the preview frame W in world coordinates (w3 = preferred axis, eq. 3).
  Eigen::Matrix3d frame = Eigen::Matrix3d::Identity();
  std::vector<ContactModel> contacts;
  std::vector<Phase> phases;         ///< sorted, contiguous
  std::vector<double> stance_times;  ///< t_ν of the stance sequence
  ReferencePath com_reference;
  Eigen::Vector3d final_com = Eigen::Vector3d::Zero();  ///< (3) last stance CoM, world
  double final_time = 0.0;                              ///< s, last stance time
  std::vector<ExternalWrench> external;
  std::vector<MassChange> mass_changes;

  /// Empty if consistent (orthonormal right-handed frame, sorted phases, valid contacts...),
  /// else the reason.
  std::string check() const;
  /// Index of the phase active at time t (the last one after its begin).
  int phase_at(double t) const;
};

/// Options for make_schedule.
struct ScheduleOptions {
  /// Douglas–Peucker tolerance for the CoM path "gross segments", m: 0 keeps every stance CoM,
  /// a large value gives the straight segment first → last stance (Section III-C).
  double path_tolerance = 0.1;
  /// Preferred axis w3 (world); zero means against gravity (the gravity-aligned frame).
  Eigen::Vector3d preferred_axis = Eigen::Vector3d::Zero();
  /// Sliding window of the CoM reference's speed, s (ReferencePath::window); 0 gives the single
  /// constant speed first → last stance. 3 s = the preview window (Section V-A): the paper's
  /// constant speed, read over the stances each receding-horizon window sees. On corniche
  /// 1.5 s still lets the robot fall in the first hand placement, 3 s keeps it up (CoM RMS
  /// 1.8 mm); flat completes with both.
  double reference_window = 3.0;
};

/// The gravity-aligned frame: w3 = −g/|g|, w1 the world x axis made orthogonal to w3.
Eigen::Matrix3d gravity_aligned_frame(const Eigen::Vector3d& gravity);
/// A right-handed frame with w3 = axis (normalised), w1 as close to `hint` as possible.
Eigen::Matrix3d frame_from_axis(const Eigen::Vector3d& axis,
                                const Eigen::Vector3d& hint = Eigen::Vector3d::UnitX());

/// Builds the schedule of a timed stance sequence (contacts on objects are not supports).
/// Throws std::invalid_argument on inconsistent input (setup only).
Schedule make_schedule(const stance::StanceSequence& seq, double robot_mass,
                       const Eigen::Vector3d& gravity, const std::vector<stance::Pickup>& pickups,
                       const ScheduleOptions& options = {});

}  // namespace corniche::preview
