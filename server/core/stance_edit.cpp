#include "server/core/stance_edit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "control/scene/geometry.hpp"

namespace corniche::core {

namespace {

std::string metres(double d) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f m", d);
  return buf;
}

// Distance from a contact pose to the named environment surface (terrain or object box).
std::optional<double> surface_distance(const scene::Scene& s, const scene::Contact& k) {
  if (const scene::Terrain* t = s.find_terrain(k.environment_surface)) {
    return std::abs(scene::signed_distance(*t, k.pose.position));
  }
  if (const scene::Object* o = s.find_object(k.environment_surface)) {
    return std::abs(scene::signed_distance(*o, k.pose.position));
  }
  return std::nullopt;
}

const scene::Contact* find_contact(const scene::Stance& s, const std::string& surface) {
  for (const scene::Contact& k : s.contacts) {
    if (k.robot_surface == surface) return &k;
  }
  return nullptr;
}

// A robot surface that moves between two consecutive stances must be able to make the stride.
std::optional<Reply> check_stride(const Command& c, const scene::Stance& a, const scene::Stance& b,
                                  const EditContext& ctx, const std::string& field) {
  for (const scene::Contact& kb : b.contacts) {
    const scene::Contact* ka = find_contact(a, kb.robot_surface);
    if (ka == nullptr) continue;
    const double d = (kb.pose.position - ka->pose.position).norm();
    if (d > ctx.max_stride) {
      return reject(c, ReplyCode::Infeasible, field,
                    field + ": '" + kb.robot_surface + "' would move " + metres(d) +
                        " between consecutive stances (more than " + metres(ctx.max_stride) +
                        "): the preview cannot plan it");
    }
  }
  return std::nullopt;
}

// The same placement: one robot surface on one environment surface at one pose, within the
// tolerances with which the controller's sequence matches contacts (control/stance
// same_contact: 1 mm, 1 mrad), so that a hand-written stance matches a generated one.
bool same_placement(const scene::Contact& a, const scene::Contact& b) {
  return a.robot_surface == b.robot_surface && a.environment_surface == b.environment_surface &&
         (a.pose.position - b.pose.position).norm() <= 1e-3 &&
         a.pose.orientation.angularDistance(b.pose.orientation) <= 1e-3;
}

bool holds(const scene::Stance& s, const scene::Contact& k) {
  return std::any_of(s.contacts.begin(), s.contacts.end(),
                     [&](const scene::Contact& c) { return same_placement(c, k); });
}

// Contacts made or released between two consecutive stances (Section III-B: a transition is a
// support when none, a move when exactly one).
int changed_contacts(const scene::Stance& a, const scene::Stance& b) {
  int n = 0;
  for (const scene::Contact& k : a.contacts) n += holds(b, k) ? 0 : 1;
  for (const scene::Contact& k : b.contacts) n += holds(a, k) ? 0 : 1;
  return n;
}

// An edit may not leave a transition that makes or releases several contacts (the controller
// could not sequence it, Section III-B), unless the old sequence already had such transitions
// around the edit (test scenes of hold brains): then it may only not get worse.
std::optional<Reply> check_transitions(const Command& c, const std::vector<scene::Stance>& before,
                                       const std::vector<scene::Stance>& after, int first, int last,
                                       const std::string& field) {
  const int n = static_cast<int>(before.size()), m = static_cast<int>(after.size());
  int was = 1;
  for (int i = std::max(1, first); i <= std::min(n - 1, last + 2); ++i)
    was = std::max(was, changed_contacts(before[i - 1], before[i]));
  for (int i = std::max(1, first); i <= std::min(m - 1, last + 1); ++i) {
    const int now = changed_contacts(after[i - 1], after[i]);
    if (now <= was) continue;
    return reject(c, ReplyCode::Infeasible, field,
                  field + ": the transition from stance " + std::to_string(i - 1) + " to stance " +
                      std::to_string(i) + " would change " + std::to_string(now) +
                      " contacts (a transition makes or releases at most one)");
  }
  return std::nullopt;
}

}  // namespace

bool is_stance_edit(CommandKind k) {
  return k == CommandKind::InsertStance || k == CommandKind::UpdateStance ||
         k == CommandKind::DeleteStance || k == CommandKind::MoveContact ||
         k == CommandKind::SetTiming;
}

int resolve_stance(const Command& c, const std::vector<scene::Stance>& stances) {
  if (c.stance_index >= 0) {
    return c.stance_index < static_cast<int>(stances.size()) ? c.stance_index : -1;
  }
  for (std::size_t i = 0; i < stances.size(); ++i) {
    if (stances[i].label == c.stance_label) return static_cast<int>(i);
  }
  return -1;
}

std::optional<Reply> check_stance(const Command& c, const scene::Stance& s, const EditContext& ctx,
                                  const std::string& field) {
  const auto& surfaces = *ctx.robot_surfaces;
  for (std::size_t i = 0; i < s.contacts.size(); ++i) {
    const scene::Contact& k = s.contacts[i];
    const std::string f = field + ".contacts[" + std::to_string(i) + "]";
    if (!surfaces.empty() &&
        std::find(surfaces.begin(), surfaces.end(), k.robot_surface) == surfaces.end()) {
      return reject(c, ReplyCode::UnknownSurface, f + ".robot_surface",
                    f + ".robot_surface '" + k.robot_surface + "' is not a robot surface");
    }
    const std::optional<double> d = surface_distance(*ctx.scene, k);
    if (!d) {
      return reject(c, ReplyCode::UnknownSurface, f + ".environment_surface",
                    f + ".environment_surface '" + k.environment_surface +
                        "' is no terrain or object of scene '" + ctx.scene->name + "'");
    }
    if (*d > ctx.surface_tolerance) {
      return reject(c, ReplyCode::ContactOffSurface, f + ".pose",
                    f + ".pose lies " + metres(*d) + " from surface '" + k.environment_surface +
                        "' (tolerance " + metres(ctx.surface_tolerance) + ")");
    }
    for (std::size_t j = 0; j < i; ++j) {
      const double span = (s.contacts[j].pose.position - k.pose.position).norm();
      if (span > ctx.max_contact_span) {
        return reject(c, ReplyCode::Infeasible, f + ".pose",
                      f + ".pose is " + metres(span) + " from '" + s.contacts[j].robot_surface +
                          "' (more than " + metres(ctx.max_contact_span) +
                          "): the preview cannot plan it");
      }
    }
  }
  return std::nullopt;
}

EditResult edit_stances(const Command& c, const EditContext& ctx) {
  EditResult r;
  const std::vector<scene::Stance>& cur = *ctx.stances;
  const int n = static_cast<int>(cur.size());
  const std::string name = c.stance_index >= 0 ? "stance_index" : "stance_label";
  const std::string what = c.stance_index >= 0 ? "stance " + std::to_string(c.stance_index)
                                               : "stance '" + c.stance_label + "'";

  // which stance, and may it still change?
  int index = -1;
  if (c.kind == CommandKind::InsertStance) {
    if (c.stance_index > n) {
      r.rejection =
          reject(c, ReplyCode::UnknownStance, "stance_index",
                 "stance_index " + std::to_string(c.stance_index) +
                     " is past the end of the sequence (" + std::to_string(n) + " stances)");
      return r;
    }
    index = c.stance_index;
  } else {
    index = resolve_stance(c, cur);
    if (index < 0) {
      r.rejection = reject(c, ReplyCode::UnknownStance, name,
                           what + " does not exist (" + std::to_string(n) + " stances)");
      return r;
    }
  }
  if (index < ctx.first_editable) {
    r.rejection = reject(c, ReplyCode::StanceLocked, name,
                         what + " is already executed or in progress (stances before " +
                             std::to_string(ctx.first_editable) + " are locked)");
    return r;
  }

  // the edit itself, on a copy; [first, last] are the stances it changes
  std::vector<scene::Stance> next = cur;
  std::string field = "stance";
  int first = index, last = index;
  switch (c.kind) {
    case CommandKind::InsertStance:
      next.insert(next.begin() + index, c.stance);
      break;
    case CommandKind::UpdateStance:
      next[index] = c.stance;
      break;
    case CommandKind::DeleteStance:
      next.erase(next.begin() + index);
      break;
    case CommandKind::MoveContact: {
      const scene::Stance& s = cur[index];
      auto it = std::find_if(s.contacts.begin(), s.contacts.end(), [&](const scene::Contact& k) {
        return k.robot_surface == c.robot_surface;
      });
      if (it == s.contacts.end()) {
        r.rejection = reject(c, ReplyCode::UnknownSurface, "robot_surface",
                             "robot_surface '" + c.robot_surface + "' is not a contact of " + what);
        return r;
      }
      // A contact that stays put is the same placement in a run of consecutive stances (from the
      // stance that makes it to the last one holding it): moving it moves the whole run, so
      // that every transition still makes or releases one contact.
      const scene::Contact placed = *it;
      while (first > 0 && holds(cur[first - 1], placed)) --first;
      while (last + 1 < n && holds(cur[last + 1], placed)) ++last;
      if (first < ctx.first_editable) {
        r.rejection = reject(
            c, ReplyCode::StanceLocked, name,
            "'" + c.robot_surface + "' of " + what + " is the placement made at stance " +
                std::to_string(first) + " and held until stance " + std::to_string(last) +
                ", already executed or in progress (stances before " +
                std::to_string(ctx.first_editable) + " are locked): it cannot move any more");
        return r;
      }
      for (int i = first; i <= last; ++i) {
        for (scene::Contact& k : next[i].contacts) {
          if (!same_placement(k, placed)) continue;
          k.pose = c.pose;
          if (!c.environment_surface.empty()) k.environment_surface = c.environment_surface;
        }
      }
      field = "pose";
      break;
    }
    case CommandKind::SetTiming:
      next[index].duration = c.duration;
      break;
    default:
      r.rejection = reject(c, ReplyCode::InvalidArgument, "kind", "not a stance edit");
      return r;
  }

  // the changed stances must be usable, and so must the transitions around them
  if (c.kind == CommandKind::DeleteStance) last = index - 1;  // only the joint moves
  if (c.kind != CommandKind::DeleteStance && c.kind != CommandKind::SetTiming) {
    for (int i = first; i <= last; ++i) {
      if (auto bad = check_stance(c, next[i], ctx, "stance")) {
        if (c.kind == CommandKind::MoveContact) {  // name the command's own fields
          bad->field = bad->code == ReplyCode::UnknownSurface ? "environment_surface" : "pose";
          bad->message = bad->field + ": " + bad->message;
        }
        r.rejection = bad;
        return r;
      }
    }
  }
  const int m = static_cast<int>(next.size());
  for (int i = std::max(1, first); i <= std::min(m - 1, last + 1); ++i) {
    if (auto bad = check_stride(c, next[i - 1], next[i], ctx, field)) {
      r.rejection = bad;
      return r;
    }
  }
  if (auto bad = check_transitions(c, cur, next, first, last, field)) {
    r.rejection = bad;
    return r;
  }
  r.stances = std::move(next);
  r.index = index;
  r.first_changed = first;
  return r;
}

}  // namespace corniche::core
