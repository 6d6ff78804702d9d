#include "control/stance/sequence.hpp"

#include <cmath>

namespace corniche::stance {
namespace {

// Index in `in` of a contact matching `c`, or −1.
int find_contact(const std::vector<Contact>& in, const Contact& c) {
  for (std::size_t i = 0; i < in.size(); ++i)
    if (same_contact(in[i], c)) return static_cast<int>(i);
  return -1;
}

std::string name_of(const Stance& s, std::size_t index) {
  return "stance " + std::to_string(index) + (s.label.empty() ? "" : " (" + s.label + ")");
}

// Classifies a → b: support (same sets), make (b = a + one), release (b = a − one).
void classify(const Stance& a, const Stance& b, std::size_t index, Transition& tr) {
  int missing_in_b = -1, missing_count = 0, new_in_b = -1, new_count = 0;
  for (std::size_t i = 0; i < a.contacts.size(); ++i)
    if (find_contact(b.contacts, a.contacts[i]) < 0) missing_in_b = int(i), ++missing_count;
  for (std::size_t i = 0; i < b.contacts.size(); ++i)
    if (find_contact(a.contacts, b.contacts[i]) < 0) new_in_b = int(i), ++new_count;
  if (missing_count == 0 && new_count == 0) {
    tr.kind = TransitionKind::Support;
  } else if (missing_count == 0 && new_count == 1) {
    tr.kind = TransitionKind::Move;
    tr.move = MoveKind::Make;
    tr.moving_contact = new_in_b;
  } else if (missing_count == 1 && new_count == 0) {
    tr.kind = TransitionKind::Move;
    tr.move = MoveKind::Release;
    tr.moving_contact = missing_in_b;
  } else {
    throw SequenceError(name_of(b, index + 1) + ": the transition from " + name_of(a, index) +
                        " changes " + std::to_string(missing_count + new_count) +
                        " contacts; a transition makes or releases at most one");
  }
}

// Start of the swing of surface `name`: its last contact pose before stance `index`, else the
// initial position, else 0.2 m off the target along its normal.
Eigen::Vector3d swing_start(const std::vector<Stance>& stances, std::size_t index,
                            const Contact& target, const SequenceOptions& o) {
  for (std::size_t s = index + 1; s-- > 0;)
    for (const Contact& c : stances[s].contacts)
      if (c.robot_surface == target.robot_surface) return c.position();
  const auto it = o.initial_surface_positions.find(target.robot_surface);
  if (it != o.initial_surface_positions.end()) return it->second;
  return target.position() + 0.2 * target.normal();
}

}  // namespace

int StanceSequence::active_stance(double t) const {
  int k = 0;
  while (k + 1 < static_cast<int>(times.size()) && t >= times[k + 1]) ++k;
  return k;
}

Eigen::Vector3d estimate_com(const Stance& stance, double com_height, const Eigen::Vector3d& up) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), all = Eigen::Vector3d::Zero();
  int n = 0, n_all = 0;
  for (const Contact& c : stance.contacts) {
    if (c.on_object) continue;
    all += c.position(), ++n_all;
    if (c.normal().dot(up) > std::cos(M_PI / 4)) sum += c.position(), ++n;
  }
  if (n == 0) sum = all, n = n_all;
  if (n == 0) return com_height * up;
  return sum / n + com_height * up;
}

StanceSequence build_sequence(std::vector<Stance> stances, const SequenceOptions& o,
                              double start_time) {
  if (const char* why = o.timing.check(); *why) throw SequenceError(std::string("timing: ") + why);
  if (stances.empty()) throw SequenceError("the stance sequence is empty");
  for (std::size_t s = 0; s < stances.size(); ++s) {
    for (const Contact& c : stances[s].contacts) {
      const std::string why = check_polygon(c.polygon);
      if (!why.empty())
        throw SequenceError(name_of(stances[s], s) + ": contact '" + c.robot_surface + "': " + why);
      if (!(c.friction >= 0.0) || !std::isfinite(c.friction))
        throw SequenceError(name_of(stances[s], s) + ": contact '" + c.robot_surface +
                            "': friction must be finite and >= 0");
    }
    if (!stances[s].com_given) stances[s].com = estimate_com(stances[s], o.com_height, o.up);
  }

  StanceSequence seq;
  seq.times.push_back(start_time);
  for (std::size_t s = 0; s + 1 < stances.size(); ++s) {
    Transition tr;
    tr.from = static_cast<int>(s);
    classify(stances[s], stances[s + 1], s, tr);
    const double t_nu = seq.times.back();
    tr.start = t_nu;
    if (tr.move == MoveKind::Make) {
      const Contact& target = stances[s + 1].contacts[tr.moving_contact];
      const Eigen::Vector3d p0 = swing_start(stances, s, target, o);
      // Length first on a unit-time swing (the length does not depend on the timing).
      SwingTrajectory unit(p0, target.position(), target.normal(), 0.0, 1.0, o.swing);
      tr.distance = unit.length();
      const double dt =
          stances[s + 1].duration
              ? *stances[s + 1].duration
              : transition_duration(o.timing, t_nu - start_time, tr.distance, o.timing.v0_length);
      tr.end = t_nu + dt;
      tr.swing = SwingTrajectory(p0, target.position(), target.normal(), tr.start, tr.end, o.swing);
    } else {
      tr.distance = (stances[s + 1].com - stances[s].com).norm();
      const double dt =
          stances[s + 1].duration
              ? *stances[s + 1].duration
              : transition_duration(o.timing, t_nu - start_time, tr.distance, o.timing.v0_distance);
      tr.end = t_nu + dt;
    }
    if (!(tr.end > tr.start))
      throw SequenceError(name_of(stances[s + 1], s + 1) + ": duration must be > 0");
    seq.times.push_back(tr.end);
    seq.transitions.push_back(std::move(tr));
  }
  seq.stances = std::move(stances);
  return seq;
}

}  // namespace corniche::stance
