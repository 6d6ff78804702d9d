#include "control/preview/schedule.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace corniche::preview {
namespace {

// Douglas–Peucker: keeps the points of [first, last] farther than tol from the chord.
void simplify(const std::vector<Eigen::Vector3d>& p, std::size_t first, std::size_t last,
              double tol, std::vector<bool>& keep) {
  if (last <= first + 1) return;
  const Eigen::Vector3d a = p[first], d = p[last] - a;
  const double dd = d.squaredNorm();
  double worst = -1.0;
  std::size_t at = first;
  for (std::size_t i = first + 1; i < last; ++i) {
    const Eigen::Vector3d v = p[i] - a;
    const double s = dd > 0 ? std::clamp(v.dot(d) / dd, 0.0, 1.0) : 0.0;
    const double dist = (v - s * d).norm();
    if (dist > worst) worst = dist, at = i;
  }
  if (worst > tol) {
    keep[at] = true;
    simplify(p, first, at, tol, keep);
    simplify(p, at, last, tol, keep);
  }
}

// Piecewise-linear s(t) through the knots, held at the end values outside them.
double knot_value(const std::vector<double>& t, const std::vector<double>& a, double x) {
  if (x <= t.front()) return a.front();
  for (std::size_t i = 1; i < t.size(); ++i)
    if (x < t[i]) {
      const double h = t[i] - t[i - 1];
      return h > 0 ? a[i - 1] + (a[i] - a[i - 1]) * (x - t[i - 1]) / h : a[i];
    }
  return a.back();
}

// ∫_{t.front()}^{x} s(τ) dτ of knot_value (x may lie outside the knots).
double knot_integral(const std::vector<double>& t, const std::vector<double>& a, double x) {
  if (x <= t.front()) return a.front() * (x - t.front());
  double sum = 0.0;
  for (std::size_t i = 1; i < t.size(); ++i) {
    const double hi = std::min(x, t[i]);
    const double h = t[i] - t[i - 1];
    if (hi > t[i - 1] && h > 0) {
      const double a_hi = a[i - 1] + (a[i] - a[i - 1]) * (hi - t[i - 1]) / h;
      sum += 0.5 * (a[i - 1] + a_hi) * (hi - t[i - 1]);
    }
    if (x <= t[i]) return sum;
  }
  return sum + a.back() * (x - t.back());
}

}  // namespace

void ExternalWrench::at(double t, Eigen::Vector3d& force, Eigen::Vector3d& moment) const {
  force.setZero();
  moment.setZero();
  if (t < begin || t >= end || profile.empty()) return;
  if (t <= profile.front().time) {
    force = profile.front().force, moment = profile.front().moment;
    return;
  }
  for (std::size_t i = 1; i < profile.size(); ++i) {
    if (t < profile[i].time) {
      const Knot &a = profile[i - 1], &b = profile[i];
      const double s = (t - a.time) / (b.time - a.time);
      force = (1 - s) * a.force + s * b.force;
      moment = (1 - s) * a.moment + s * b.moment;
      return;
    }
  }
  force = profile.back().force, moment = profile.back().moment;
}

void ReferencePath::at(double t, Eigen::Vector3d& position, Eigen::Vector3d& velocity) const {
  velocity.setZero();
  if (points.size() < 2 || !(end > begin) || arc.back() <= 0.0) {
    position = points.empty() ? Eigen::Vector3d::Zero() : points.back();
    if (!points.empty() && t < begin) position = points.front();
    return;
  }
  const double total = arc.back();
  double s = 0.0, speed = 0.0;
  if (window > 0.0 && knot_time.size() >= 2 && knot_arc.size() == knot_time.size()) {
    // Windowed reading of the paper's constant speed (Section III-C): with one sequence-wide
    // speed, slow stances (2.5 s hand placements after a walk) slow the walk itself and the CoM
    // ends behind the feet; the speed averaged over the stances within `window` follows each
    // part and stays continuous (the paper's objection to per-stance interpolation was abrupt
    // acceleration changes; here the acceleration is bounded by Δspeed / window).
    const double h = 0.5 * window;
    s = (knot_integral(knot_time, knot_arc, t + h) - knot_integral(knot_time, knot_arc, t - h)) /
        window;
    speed =
        (knot_value(knot_time, knot_arc, t + h) - knot_value(knot_time, knot_arc, t - h)) / window;
  } else {
    if (t <= begin || t >= end) {
      position = t <= begin ? points.front() : points.back();
      return;
    }
    speed = total / (end - begin);
    s = speed * (t - begin);
  }
  s = std::clamp(s, 0.0, total);
  std::size_t i = 1;
  while (i + 1 < points.size() && arc[i] < s) ++i;
  const double seg = arc[i] - arc[i - 1];
  const Eigen::Vector3d dir =
      seg > 0 ? Eigen::Vector3d((points[i] - points[i - 1]) / seg) : Eigen::Vector3d::Zero();
  position = points[i - 1] + (s - arc[i - 1]) * dir;
  velocity = speed * dir;
}

std::string Schedule::check() const {
  if (!(robot_mass > 0.0) || !std::isfinite(robot_mass)) return "robot mass must be > 0";
  if (!gravity.allFinite()) return "gravity is not finite";
  if (!frame.allFinite() ||
      (frame * frame.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-9 ||
      frame.determinant() < 0)
    return "frame W must be a right-handed orthonormal basis (rows w1, w2, w3)";
  if (phases.empty()) return "no phase";
  for (std::size_t i = 0; i < phases.size(); ++i) {
    if (i > 0 && std::abs(phases[i].begin - phases[i - 1].end) > 1e-9)
      return "phases are not contiguous";
    for (int c : phases[i].contacts)
      if (c < 0 || c >= static_cast<int>(contacts.size())) return "phase names an unknown contact";
  }
  for (const ContactModel& c : contacts) {
    if (c.num_edges < 3 || c.num_edges > kMaxEdges)
      return "contact '" + c.name + "' polygon must have 3.." + std::to_string(kMaxEdges) +
             " edges";
    if (!(c.friction >= 0.0)) return "contact '" + c.name + "' friction must be >= 0";
  }
  // Releases take away what pickups added: the model mass must stay > 0 in time order.
  std::vector<const MassChange*> by_time;
  for (const MassChange& m : mass_changes) {
    if (!(m.mass != 0.0) || !std::isfinite(m.mass) || !std::isfinite(m.time) ||
        !m.position.allFinite())
      return "mass change must have a finite mass != 0, time and position";
    by_time.push_back(&m);
  }
  std::stable_sort(by_time.begin(), by_time.end(),
                   [](const MassChange* a, const MassChange* b) { return a->time < b->time; });
  double total = robot_mass;
  for (const MassChange* m : by_time)
    if ((total += m->mass) <= 0.0) return "a mass change (release) leaves the model mass <= 0";
  for (const ExternalWrench& e : external)
    if (e.profile.empty() || !(e.end >= e.begin)) return "external wrench needs a profile";
  if (com_reference.points.empty()) return "no CoM reference";
  return {};
}

int Schedule::phase_at(double t) const {
  int k = 0;
  const int n = static_cast<int>(phases.size());
  while (k + 1 < n && t >= phases[k + 1].begin) ++k;
  return k;
}

Eigen::Matrix3d frame_from_axis(const Eigen::Vector3d& axis, const Eigen::Vector3d& hint) {
  const Eigen::Vector3d w3 = axis.normalized();
  Eigen::Vector3d w1 = hint - hint.dot(w3) * w3;
  if (w1.norm() < 1e-6) {
    const Eigen::Vector3d other =
        std::abs(w3.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    w1 = other - other.dot(w3) * w3;
  }
  w1.normalize();
  Eigen::Matrix3d R;
  R.row(0) = w1.transpose();
  R.row(1) = w3.cross(w1).transpose();
  R.row(2) = w3.transpose();
  return R;
}

Eigen::Matrix3d gravity_aligned_frame(const Eigen::Vector3d& gravity) {
  return frame_from_axis(-gravity);
}

Schedule make_schedule(const stance::StanceSequence& seq, double robot_mass,
                       const Eigen::Vector3d& gravity, const std::vector<stance::Pickup>& pickups,
                       const ScheduleOptions& options) {
  Schedule s;
  s.robot_mass = robot_mass;
  s.gravity = gravity;
  s.frame = options.preferred_axis.norm() > 0 ? frame_from_axis(options.preferred_axis)
                                              : gravity_aligned_frame(gravity);
  // Contact table: one entry per distinct surface pair and pose across the sequence.
  std::vector<const stance::Contact*> known;
  const double inf = std::numeric_limits<double>::infinity();
  for (std::size_t v = 0; v < seq.stances.size(); ++v) {
    Phase ph;
    ph.begin = seq.times[v];
    ph.end = v + 1 < seq.times.size() ? seq.times[v + 1] : inf;
    ph.com = seq.stances[v].com;
    ph.label = seq.stances[v].label.empty()
                   ? "stance " + std::to_string(v)
                   : "stance " + std::to_string(v) + " (" + seq.stances[v].label + ")";
    for (const stance::Contact& c : seq.stances[v].contacts) {
      if (c.on_object) continue;
      int id = -1;
      for (std::size_t i = 0; i < known.size(); ++i)
        if (stance::same_contact(*known[i], c)) id = static_cast<int>(i);
      if (id < 0) {
        if (c.polygon.size() > static_cast<std::size_t>(kMaxEdges))
          throw std::invalid_argument("contact '" + c.robot_surface + "': more than " +
                                      std::to_string(kMaxEdges) + " polygon edges");
        ContactModel m;
        m.name = c.robot_surface;
        m.rotation = c.pose.linear();
        m.position = c.pose.translation();
        m.friction = c.friction;
        const std::vector<stance::CopRow> rows = stance::cop_rows(c.polygon);
        m.num_edges = static_cast<int>(rows.size());
        for (std::size_t j = 0; j < rows.size(); ++j) m.cop[j] = rows[j].coeffs;
        id = static_cast<int>(known.size());
        known.push_back(&c);
        s.contacts.push_back(m);
      }
      ph.contacts.push_back(id);
    }
    s.phases.push_back(std::move(ph));
  }
  s.stance_times = seq.times;

  // CoM reference: stance CoMs simplified into gross segments, constant speed first → last.
  std::vector<Eigen::Vector3d> coms;
  for (const stance::Stance& st : seq.stances) coms.push_back(st.com);
  std::vector<bool> keep(coms.size(), false);
  keep.front() = keep.back() = true;
  simplify(coms, 0, coms.size() - 1, options.path_tolerance, keep);
  for (std::size_t i = 0; i < coms.size(); ++i) {
    if (!keep[i]) continue;
    if (!s.com_reference.points.empty() && (coms[i] - s.com_reference.points.back()).norm() < 1e-9)
      continue;
    const double arc =
        s.com_reference.points.empty()
            ? 0.0
            : s.com_reference.arc.back() + (coms[i] - s.com_reference.points.back()).norm();
    s.com_reference.points.push_back(coms[i]);
    s.com_reference.arc.push_back(arc);
  }
  s.com_reference.begin = seq.times.front();
  s.com_reference.end = seq.times.back();
  // Knots: each stance CoM projected on its gross segment (kept points exactly), monotone.
  if (options.reference_window > 0.0 && s.com_reference.points.size() >= 2) {
    const ReferencePath& r = s.com_reference;
    std::size_t seg = 1;
    double last = 0.0;
    for (std::size_t v = 0; v < coms.size(); ++v) {
      const Eigen::Vector3d d = r.points[seg] - r.points[seg - 1];
      const double len = r.arc[seg] - r.arc[seg - 1];
      const double along =
          len > 0 ? std::clamp((coms[v] - r.points[seg - 1]).dot(d) / len, 0.0, len) : 0.0;
      last = std::max(last, r.arc[seg - 1] + along);
      s.com_reference.knot_time.push_back(seq.times[v]);
      s.com_reference.knot_arc.push_back(last);
      // A kept point ends its segment: the next stances are on the next one.
      if (keep[v] && seg + 1 < r.points.size() && (coms[v] - r.points[seg]).norm() < 1e-9) ++seg;
    }
    s.com_reference.knot_arc.back() = r.arc.back();
    s.com_reference.window = options.reference_window;
  }
  s.final_com = coms.back();
  s.final_time = seq.times.back();
  for (const stance::Pickup& p : pickups) s.mass_changes.push_back({p.time, p.mass, p.position});
  if (const std::string why = s.check(); !why.empty()) throw std::invalid_argument(why);
  return s;
}

}  // namespace corniche::preview
